"""What the controller node does with its inputs, without ROS: the policy between messages and the law.

It owns the controller (law and reference), the RBF network, the pairing of
measurements with the allocator's statuses (``allocation_sync.py``) and the
node's live parameters. The node translates messages into the calls below
and publishes what they return:

* ``take_measurement`` refuses odometry whose stamp does not increase;
* ``take_status`` refuses a non-finite limit shortfall;
* ``step`` runs the controller and never gives a non-finite command (the
  law restarts from zero weights instead);
* ``apply`` takes a whole new parameter set as one change: it rebuilds what
  the changed keys need (network, law, reference) and updates the rest in
  place, or refuses the set with the reason and changes nothing.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from marine_common.finite import all_finite
from marine_common.notices import Notices, RejectedInputError
from ship_controller.allocation_sync import AllocationSync, Measurement
from ship_controller.controller import (
    NETWORK_KEYS,
    REFERENCE_KEYS,
    ControllerStep,
    ShipController,
    build_law,
    build_network,
    build_reference,
    check_parameters,
    update_law,
)


@dataclass
class LoopStep:
    step: ControllerStep
    shortfall: np.ndarray | None  # (3,) the allocator's limit shortfall used (N, N, Nm); None: not known
    reset: bool  # the law gave a non-finite command: it was reset and a zero command is sent


@dataclass
class ConfigChange:
    changed: set[str]  # the parameter names whose values changed
    notices: Notices = field(default_factory=Notices)  # what the change did that a log should say


class ControlLoop:
    def __init__(self, p: dict[str, Any]) -> None:
        """From the node's parameter values (raises ValueError with a reason)."""
        self.params = dict(p)
        self.network = build_network(p) if p["law"] == "rbfnn" else None
        self.controller = ShipController(build_law(p, self.network), build_reference(p))
        self.sync = AllocationSync(p["anti_windup"])
        self.last_odom_ns: int | None = None

    def apply(self, p: dict[str, Any]) -> ConfigChange:
        """The new parameter values ``p`` as one change (ValueError with the reason: nothing changed)."""
        check_parameters(p)
        changed = {k for k in p if p[k] != self.params.get(k)}
        notices = Notices()
        rebuild_law = bool(changed & {"law", *NETWORK_KEYS})
        network = self.network if p["law"] == "rbfnn" else None
        if p["law"] == "rbfnn" and (network is None or changed & set(NETWORK_KEYS)):
            network = build_network(p)
            notices.infos.append(
                f"network rebuilt: n = {p['hidden_nodes']}, sigma = {p['sigma']}, seed = {p['seed']}; "
                "weights reset to zero"
            )
        law = build_law(p, network) if rebuild_law else self.controller.law
        reference = build_reference(p) if changed & set(REFERENCE_KEYS) else self.controller.reference
        update_law(law, p)
        self.network = network
        self.controller.replace_parts(law, reference)
        self.sync.needed = p["anti_windup"]
        self.params = dict(p)
        return ConfigChange(changed, notices)

    def take_measurement(self, stamp_ns: int, eta: np.ndarray, nu: np.ndarray) -> tuple[Measurement | None, bool]:
        """(the measurement to process now, or None while it waits for a status; a held one was
        superseded). Raises RejectedInputError for a stamp that does not increase."""
        if self.last_odom_ns is not None and stamp_ns <= self.last_odom_ns:
            last = self.last_odom_ns / 1e9
            raise RejectedInputError(f"time not increasing ({stamp_ns / 1e9:.3f} s after {last:.3f} s)")
        self.last_odom_ns = stamp_ns
        return self.sync.on_measurement(Measurement(stamp_ns, eta, nu))

    def take_status(self, stamp_ns: int, shortfall: np.ndarray) -> tuple[Measurement | None, bool]:
        """(a held measurement now ready, statuses are back after a timeout). Raises RejectedInputError for
        a non-finite shortfall."""
        if not all_finite(shortfall):
            raise RejectedInputError("non-finite limit_shortfall")
        return self.sync.on_status(stamp_ns, shortfall)

    def step(self, m: Measurement) -> LoopStep:
        """One controller step for ``m``; the command it gives is the one to publish."""
        shortfall = self.sync.shortfall()
        step = self.controller.step(m.stamp_ns / 1e9, m.eta, m.nu, shortfall)
        reset = not all_finite(step.output.tau)
        if reset:
            self.controller.law.reset()
            step.output.tau = np.zeros(3)
        self.sync.commanded(m.stamp_ns)
        return LoopStep(step, shortfall, reset)
