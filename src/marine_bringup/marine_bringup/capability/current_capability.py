"""Current capability: the slowest constant current from a direction that the vessel, at rest,
can no longer balance with its thrusters.

The load is the plant's own: eq. (3) at rest (nu = 0, nu_dot = 0) in a current
of body velocity nu_c reads tau = C(nu_r) nu_r + D(nu_r) nu_r with
nu_r = -nu_c, and it is taken from the plant's derivative
(``HullModel.derivative_values``, the code the plant integrates) at tau = 0:
tau = -M nu_dot. The load is not a ray in the speed (its direction turns as
the damping's terms grow at different rates), so the first speed at which it
leaves the attainable set is bracketed by a scan from rest and then bisected.

Directions here are where the current comes from, relative to the bow
(0 = head-on, positive to starboard), as in DP practice; the plant's
``current_direction`` is where the water flows to, from north clockwise:
:func:`flows_to_direction` converts, once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from marine_common.force_capability import ForceCapability
from marine_common.frames import wrap_angle
from marine_sim.dynamics import HullModel

SPEED_TOL_M_S = 1e-4  # m/s: the bisection's bracket at the end
MAX_SPEED_M_S = 3.0  # m/s: a vessel that holds beyond is reported as holding this much (inf)
MAX_STEP_M_S = 0.05  # m/s: the scan's largest step (a narrower failing window could be stepped over)
MIN_STEP_M_S = 0.005  # m/s: the scan's smallest step


def flows_to_direction(beta_from_rad: float, heading_rad: float) -> float:
    """The plant's ``current_direction`` (rad from north, clockwise: where the water flows to) of
    a current coming from ``beta_from_rad`` off the bow (positive to starboard) onto a vessel
    heading ``heading_rad``."""
    return wrap_angle(heading_rad + beta_from_rad + math.pi)


def current_load(hull: HullModel, speed_m_s: float, beta_from_rad: float) -> np.ndarray:
    """The thrust [X, Y, N] (N, N, Nm) that holds the vessel at rest in a current of ``speed_m_s``
    from ``beta_from_rad`` off the bow (module docstring); shape (3,)."""
    heading = 0.0  # the load depends on the current relative to the hull only
    to = flows_to_direction(beta_from_rad, heading)
    current_ned = (speed_m_s * math.cos(to), speed_m_s * math.sin(to))
    rest = (0.0, 0.0, heading, 0.0, 0.0, 0.0)
    nu_dot = np.array(hull.derivative_values(rest, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0), current_ned)[3:])
    return -hull.mass_matrix @ nu_dot


@dataclass(frozen=True)
class CurrentCapability:
    speed_m_s: float  # the first speed the vessel does not hold (inf: holds MAX_SPEED_M_S)
    load_n: tuple[float, float, float]  # the load at that speed (N, N, Nm)
    evaluations: int  # capability searches made


def current_capability(force: ForceCapability, hull: HullModel, beta_from_rad: float) -> CurrentCapability:
    """The first speed (to ``SPEED_TOL_M_S``) of a current from ``beta_from_rad`` that ``force``'s
    vessel cannot balance at rest."""
    evaluations = 0
    hint: tuple[int, ...] | None = None

    def margin(speed: float) -> float:
        """lambda* / |load|: at least 1 where the load is attainable."""
        nonlocal evaluations, hint
        load = current_load(hull, speed, beta_from_rad)
        size = float(np.linalg.norm(load))
        if size == 0.0:
            return math.inf
        found = force.capability(load / size, hint)
        evaluations += 1
        hint = found.combination
        return found.lam / size

    held, speed = 0.0, MIN_STEP_M_S
    while True:
        ratio = margin(speed)
        if ratio < 1.0:
            break
        held = speed
        if speed >= MAX_SPEED_M_S:
            load = current_load(hull, MAX_SPEED_M_S, beta_from_rad)
            return CurrentCapability(math.inf, tuple(float(x) for x in load), evaluations)
        # the load grows about as the speed squared: aim near the exit, within the scan's steps
        guess = speed * math.sqrt(ratio) if math.isfinite(ratio) else speed + MAX_STEP_M_S
        speed = min(MAX_SPEED_M_S, speed + min(MAX_STEP_M_S, max(MIN_STEP_M_S, guess - speed)))
    lost = speed
    while lost - held > SPEED_TOL_M_S:
        middle = 0.5 * (held + lost)
        if margin(middle) >= 1.0:
            held = middle
        else:
            lost = middle
    load = current_load(hull, lost, beta_from_rad)
    return CurrentCapability(lost, tuple(float(x) for x in load), evaluations)
