"""The plant: hull, disturbance, ocean current, the sea and thrusters integrated together with RK4.

Time is an integer step count k (t = k dt), so that stamps are exact and two
runs of the same scenario give the same numbers. The heading is integrated
continuously and only wrapped for output.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from marine_common.actuator_model import ThrusterDynamics
from marine_common.finite import all_finite
from marine_common.vessel import Vessel
from marine_sim.actuators import ThrusterBank, vessel_dynamics
from marine_sim.config import SimConfig
from marine_sim.current import NoCurrent, make_current
from marine_sim.disturbance import Disturbance, PaperDisturbance, make_disturbance
from marine_sim.dynamics import HullModel
from marine_sim.integrator import rk4_step
from marine_sim.sea import SeaLoads, WaveSpec, WindSpec

# A model ship beyond these is a numerical failure, not a manoeuvre.
MAX_SPEED_M_S = 50.0
MAX_YAW_RATE_RAD_S = 50.0


class PlantDivergedError(RuntimeError):
    """The integration produced a non-finite or absurd state."""


class Plant:
    """Cybership II (or any vessel description) in closed form for a fixed dt."""

    def __init__(
        self,
        vessel: Vessel,
        *,
        dt: float = SimConfig.dt,
        eta0: np.ndarray = SimConfig.initial_pose,
        nu0: np.ndarray = SimConfig.initial_velocity,
        disturbance: Disturbance | None = None,
        actuator_dynamics: ThrusterDynamics | Sequence[ThrusterDynamics] | None = None,
        current: NoCurrent | None = None,
        sea: SeaLoads | None = None,
    ) -> None:
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f"dt must be a positive finite number of seconds, got {dt}")
        self.dt = float(dt)
        self.dt_ns = round(self.dt * 1e9)
        self.hull = HullModel(vessel.rigid_body)
        self.thrusters = ThrusterBank(vessel, actuator_dynamics)
        self.disturbance = disturbance if disturbance is not None else PaperDisturbance()
        self.current = current if current is not None else NoCurrent()
        self.sea = sea  # None: no wind (the paper)
        self.eta0 = np.array(eta0, dtype=float)
        self.nu0 = np.array(nu0, dtype=float)
        if self.eta0.shape != (3,) or self.nu0.shape != (3,):
            raise ValueError("eta0 and nu0 must have 3 elements each")
        if not (all_finite(self.eta0) and all_finite(self.nu0)):
            raise ValueError("eta0 and nu0 must be finite")
        self.step_index = 0
        self.state = np.concatenate([self.eta0, self.nu0])
        self.applied_tau = np.zeros(3)

    @property
    def t(self) -> float:
        """Sim time (s)."""
        return self.step_index * self.dt

    @property
    def t_ns(self) -> int:
        """Sim time (ns), exact."""
        return self.step_index * self.dt_ns

    @property
    def eta(self) -> np.ndarray:
        """[x, y, psi] (m, m, rad), heading continuous (not wrapped)."""
        return self.state[:3]

    @property
    def nu(self) -> np.ndarray:
        """[u, v, r] (m/s, m/s, rad/s)."""
        return self.state[3:]

    def reset(self) -> None:
        """Back to the initial pose and velocity at rest thrusters; the clock keeps running."""
        self.state = np.concatenate([self.eta0, self.nu0])
        self.thrusters.reset()
        self.applied_tau = np.zeros(3)

    def command(self, forces_n: np.ndarray, pieces: Sequence[int] | None = None) -> int:
        """Thruster force command (h, 2) N for the coming steps, each meant for its piece of ``pieces``
        (None: found); returns the clipped count."""
        return self.thrusters.command(forces_n, pieces)

    def step(self, tau_n: np.ndarray | None = None) -> None:
        """Advance one dt: thrusters, then RK4 of eqs. (3)-(4) under tau = B U (eq. (30)).

        ``tau_n`` ([X, Y, N] in N, N, Nm) bypasses the thrusters and applies that
        generalized force directly (ideal actuators, for controller studies).
        """
        if tau_n is None:
            self.thrusters.advance(self.dt)
            tau = self.thrusters.generalized_force()
        else:
            tau = np.asarray(tau_n, dtype=float)
        self.applied_tau = tau
        tau_t = (float(tau[0]), float(tau[1]), float(tau[2]))
        hull, disturbance = self.hull, self.disturbance
        current = self.current.velocity_ned()  # held over the step
        if self.sea is not None:  # the sea's load at the step's start, held over it
            sea = self.sea.load(self.t, float(self.state[2]), self.state[3:])
            paper = disturbance

            def disturbance(t: float) -> tuple[float, float, float]:
                # Delta opposes the thrust (M nu_dot + C nu + D nu + Delta = tau, paper eq. (3)); a load pushes.
                d = paper(t)
                return (d[0] - sea[0], d[1] - sea[1], d[2] - sea[2])

        def f(t: float, s: list[float]) -> tuple[float, ...]:
            return hull.derivative_values(s, tau_t, disturbance(t), current)

        new = rk4_step(f, self.t, self.state.tolist(), self.dt)
        if not all_finite(new) or (max(abs(new[3]), abs(new[4])) > MAX_SPEED_M_S or abs(new[5]) > MAX_YAW_RATE_RAD_S):
            raise PlantDivergedError(
                f"integration diverged at t = {self.t:.3f} s: state {np.array2string(np.array(new), precision=4)} "
                f"under tau {np.array2string(tau, precision=3)}"
            )
        self.state = np.array(new)
        self.step_index += 1
        self.current.advance(self.dt)


def build_plant(config: SimConfig, vessel: Vessel) -> Plant:
    """The plant of ``config`` (raises ValueError with a reason)."""
    return Plant(
        vessel,
        dt=config.dt,
        eta0=np.array(config.initial_pose),
        nu0=np.array(config.initial_velocity),
        disturbance=make_disturbance(config.disturbance, np.array(config.disturbance_constant)),
        actuator_dynamics=vessel_dynamics(vessel) if config.actuator_dynamics else None,
        current=current_of(config),
        sea=sea_of(config, vessel),
    )


def sea_of(config: SimConfig, vessel: Vessel) -> SeaLoads | None:
    """The sea of ``config`` (None: no wind and no waves, the paper's plant); ValueError with a reason."""
    wind = waves = None
    if config.wind_speed != 0.0:
        wind = WindSpec(config.wind_speed, config.wind_direction, config.wind_gust, config.wind_seed)
    if config.waves_hs != 0.0:
        waves = WaveSpec(
            config.waves_hs,
            config.waves_tp,
            config.waves_gamma,
            config.waves_direction,
            config.waves_seed,
            config.waves_drift,
        )
    return None if wind is None and waves is None else SeaLoads(vessel, wind, waves, config.sea_ramp_duration)


def current_of(config: SimConfig):
    """The ocean current of ``config`` (a new one, at its start: the same sequence every time)."""
    return make_current(
        config.current,
        config.current_speed,
        config.current_direction,
        config.current_speed_sigma,
        config.current_direction_sigma,
        config.current_time_constant,
        config.current_seed,
        config.current_ramp_start,
        config.current_ramp_duration,
    )
