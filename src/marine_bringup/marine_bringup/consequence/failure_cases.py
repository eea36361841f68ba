"""The single failures a consequence analysis considers: each thruster, and each group of the
vessel file's ``failure_groups`` (a switchboard or bus that feeds several thrusters).

IMO MSC/Circ.645 section 3.4.2.4 and MSC.1/Circ.1580 ask for the worst-case
single failure; a thruster already out (``in_use``) is not a case of its own,
and every case starts from the thrusters still in use.
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.thruster_health import in_use, with_capacity
from marine_common.vessel import Vessel


@dataclass(frozen=True)
class FailureCase:
    name: str  # the thruster's name, or the group's
    thrusters: tuple[str, ...]  # the thrusters it takes out


def failure_cases(vessel: Vessel) -> tuple[FailureCase, ...]:
    """Each thruster in use alone, then each group with a thruster in use (its members in use)."""
    working = in_use(vessel)
    cases = [FailureCase(name, (name,)) for name in working]
    for group, members in vessel.failure_groups:
        still = tuple(m for m in members if m in working)
        if still:
            cases.append(FailureCase(group, still))
    return tuple(cases)


def after_failure(vessel: Vessel, case: FailureCase) -> Vessel:
    """``vessel`` with the case's thrusters failed (their only piece the origin)."""
    return with_capacity(vessel, dict.fromkeys(case.thrusters, 0.0))
