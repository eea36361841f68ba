"""The pilot's parts without ROS: input checks and dead man, scripted events, the jog setpoint model,
the rejoin offset and the bumpless transfer."""

from __future__ import annotations

import math

import numpy as np
import pytest

from marine_common.notices import RejectedInputError
from ship_controller.bumpless import SwitchTransfer
from ship_controller.modes import MODES
from ship_controller.pilot_events import parse_pilot_events
from ship_controller.pilot_input import PilotInput
from ship_controller.references import EllipseReference
from ship_controller.rejoin import Rejoin
from ship_controller.setpoint_model import PositionSetpoint, SetpointLimits

DT = 0.01


def test_bad_commands_are_refused_and_values_past_one_clamped():
    pilot = PilotInput(timeout_s=1.5, ramp_per_s=2.0, max_rate_hz=100.0)
    for bad in ([math.nan, 0, 0], [0, math.inf, 0], [0, 0, -math.inf], [1, 2]):
        with pytest.raises(RejectedInputError):
            pilot.take(np.array(bad, dtype=float), 0.0, 0.0)
    assert pilot.accepted == 0 and pilot.last_s is None
    assert pilot.take(np.array([1e9, -3.0, 0.5]), 0.0, 0.0) is True
    np.testing.assert_array_equal(pilot.target, [1.0, -1.0, 0.5])
    assert pilot.clamped == 1


def test_a_500_hz_burst_is_cut_to_100_hz():
    pilot = PilotInput(1.5, 2.0, 100.0)
    taken = 0
    for k in range(50):  # 0.1 s of messages 2 ms apart
        try:
            pilot.take(np.array([0.1, 0.0, 0.0]), 0.0, k * 0.002)
            taken += 1
        except RejectedInputError as exc:
            assert "burst" in str(exc)
    assert taken == 10  # one per 10 ms


def test_the_dead_man_ramps_to_zero_after_the_timeout():
    pilot = PilotInput(timeout_s=1.5, ramp_per_s=2.0, max_rate_hz=100.0)
    pilot.take(np.array([0.0, 0.6, -0.4]), 0.0, 0.0)
    used = []
    for k in range(1, 301):
        used.append(pilot.step(k * DT, DT).copy())
    used = np.array(used)
    assert np.allclose(used[100], [0.0, 0.6, -0.4])  # held while fresh
    # zero within the timeout plus the ramp from 0.6 at 2 per second (0.3 s), not before the timeout
    assert np.allclose(used[round((1.5 + 0.3) / DT) + 1 :], 0.0)
    assert np.all(np.abs(used[round(0.3 / DT) + 1 : round(1.5 / DT) - 1, 1] - 0.6) < 1e-12)  # after the ramp up


def test_a_scripted_command_holds_until_the_next():
    pilot = PilotInput(1.5, 2.0, 100.0)
    pilot.take(np.array([0.0, 0.5, 0.0]), 0.0, None)
    for k in range(1, 1001):
        pilot.step(k * DT, DT)
    assert pilot.fresh(10.0) and pilot.used[1] == pytest.approx(0.5)


def test_scripted_events_parse_and_bad_ones_say_why():
    events = parse_pilot_events("10 mode auto_heading; 12 command 0 0.4 0; 20 mode joystick", MODES)
    assert [(e.t_s, e.switch_to, e.command) for e in events] == [
        (10.0, "auto_heading", ()),
        (12.0, "", (0.0, 0.4, 0.0)),
        (20.0, "joystick", ()),
    ]
    for bad, word in (("1 mode sail", "mode must be"), ("1 command 0 1", "3 finite"), ("-1 mode joystick", "T >= 0")):
        with pytest.raises(ValueError, match=word):
            parse_pilot_events(bad, MODES)


LIMITS = SetpointLimits(0.5, 0.1, math.radians(5.0), 0.05, math.radians(2.0))


def test_a_jog_moves_the_setpoint_by_speed_times_time_in_the_body_frame():
    psi = math.radians(30.0)
    model = PositionSetpoint(np.array([1.0, 2.0, psi]), np.zeros(3), LIMITS)
    for _ in range(1000):  # 10 s at 0.02 m/s surge
        model.step(np.array([0.02, 0.0, 0.0]), DT)
    moved = model.setpoint - np.array([1.0, 2.0, psi])
    np.testing.assert_allclose(moved[:2], 0.2 * np.array([math.cos(psi), math.sin(psi)]), atol=1e-12)
    # with the rate fed forward the reference runs with the setpoint, then settles on it
    sample = model.step(np.array([0.02, 0.0, 0.0]), DT)
    assert np.hypot(*(sample.eta[:2] - model.setpoint[:2])) < 2e-3
    for _ in range(3000):
        sample = model.step(np.zeros(3), DT)
    assert np.hypot(*(sample.eta[:2] - model.setpoint[:2])) < 1e-6


def test_the_reference_model_keeps_its_limits_and_starts_at_the_ship():
    eta, eta_dot = np.array([0.0, 0.0, 0.0]), np.array([0.08, 0.0, 0.0])
    model = PositionSetpoint(eta, eta_dot, LIMITS)
    first = model.step(np.zeros(3), DT)
    assert np.allclose(first.eta, eta + eta_dot * DT, atol=1e-5)  # no jump: it moves on as the ship moved
    for _ in range(3000):
        s = model.step(np.array([1.0, 1.0, 1.0]), DT)  # a jog faster than the model may go
        assert math.hypot(*s.eta_dot[:2]) <= LIMITS.speed_m_s + 1e-12
        assert math.hypot(*s.eta_ddot[:2]) <= LIMITS.accel_m_s2 + 1e-12
        assert abs(s.eta_ddot[2]) <= LIMITS.yaw_accel_rad_s2 + 1e-12


def test_rejoin_starts_at_the_ship_and_ends_on_the_reference():
    ref = EllipseReference()
    t0, eta, eta_dot = 50.0, np.array([1.0, -1.0, 2.0]), np.array([0.05, 0.0, 0.01])
    rejoin = Rejoin(t0, eta, eta_dot, ref.sample(t0), omega=0.2)
    at = rejoin.apply(t0, ref.sample(t0))
    np.testing.assert_allclose(at.eta[:2], eta[:2], atol=1e-12)
    assert math.remainder(at.eta[2] - eta[2], 2 * math.pi) == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(at.eta_dot, eta_dot, atol=1e-12)
    # the derivatives are those of the offset: a finite difference agrees
    h = 1e-5
    a, b = rejoin.apply(t0 + 3.0, ref.sample(t0 + 3.0)), rejoin.apply(t0 + 3.0 + h, ref.sample(t0 + 3.0 + h))
    np.testing.assert_allclose((b.eta - a.eta) / h, a.eta_dot, atol=1e-4)
    np.testing.assert_allclose((b.eta_dot - a.eta_dot) / h, a.eta_ddot, atol=1e-4)
    later = t0 + 250.0
    assert rejoin.done(later)
    np.testing.assert_allclose(rejoin.apply(later, ref.sample(later)).eta, ref.sample(later).eta, atol=1e-12)


def test_a_switch_does_not_move_the_command_and_the_gap_closes_within_the_bound():
    rng = np.random.default_rng(3)
    transfer = SwitchTransfer(window_s=1.0, growth=np.array([2.0, 2.0, 1.0]))
    sent, t = [], 0.0
    for k in range(200):  # a command with small step changes
        t = k * DT
        sent.append(transfer.step(t, DT, np.array([1.0, 0.5, 0.2]) + 0.01 * rng.standard_normal(3)))
    window_max = np.abs(np.diff(np.array(sent[-101:]), axis=0)).max(axis=0)
    transfer.switch()
    new = np.array([-3.0, 2.0, -1.0])  # far away, and constant
    after = []
    for k in range(200, 800):
        after.append(transfer.step(k * DT, DT, new))
    after = np.array(after)
    np.testing.assert_array_equal(after[0], sent[-1])  # the switch step: no change at all
    changes = np.abs(np.diff(np.vstack([sent[-1], after]), axis=0))
    tau = np.arange(len(after)) * DT
    bound = window_max + np.outer(tau, [2.0, 2.0, 1.0]) * DT
    assert np.all(changes <= bound + 1e-12)
    done = int(np.argmax(~np.any(after != new, axis=1)))
    gap = np.abs(sent[-1] - new)
    assert not transfer.active and done * DT <= math.sqrt(2.0 * gap.max() / 1.0) + 0.05
