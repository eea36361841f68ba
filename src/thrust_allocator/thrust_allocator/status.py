"""The statuses of an allocation step: marine_msgs/AllocationStatus STATUS_* (a test checks that
they agree)."""

STATUS_OPTIMAL = 0
STATUS_FALLBACK_PREVIOUS = 1
STATUS_FALLBACK_PROJECTED = 2
STATUS_REJECTED_INPUT = 3
STATUS_UNCONSTRAINED = 4
STATUS_SUBOPTIMAL = 5
STATUS_NAMES = {
    STATUS_OPTIMAL: "optimal",
    STATUS_FALLBACK_PREVIOUS: "fallback_previous",
    STATUS_FALLBACK_PROJECTED: "fallback_projected",
    STATUS_REJECTED_INPUT: "rejected_input",
    STATUS_UNCONSTRAINED: "unconstrained",
    STATUS_SUBOPTIMAL: "suboptimal",
}
# The statuses of a step whose setpoints are not the optimum of its QPs over every combination.
NOT_OPTIMAL = frozenset((STATUS_FALLBACK_PREVIOUS, STATUS_FALLBACK_PROJECTED, STATUS_SUBOPTIMAL))
