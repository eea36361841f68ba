"""The delivery check (delivery.py): a gap between planned and applied that lasts is an alarm."""

import numpy as np
import pytest

from thrust_allocator.supervision.delivery import (
    PLAN_NOT_DELIVERED,
    UNDELIVERED_STEPS,
    DeliveryMonitor,
    DeliverySettings,
    allowed_gap_s,
)

PLANNED = np.array([1.0, 0.5, 0.2])
DT = 0.01


def test_the_allowed_time_is_the_thrusters_lag_or_a_floor_of_steps():
    settings = DeliverySettings(0.05, 3.0, 10)
    assert allowed_gap_s(settings, [0.24, 0.1, 0.0], DT) == pytest.approx(0.72)
    assert allowed_gap_s(settings, [], DT) == pytest.approx(0.1)  # ideal thrusters: the floor
    assert allowed_gap_s(settings, [0.01], DT) == pytest.approx(0.1)


def test_a_gap_shorter_than_allowed_is_no_alarm_and_a_longer_one_is_until_it_closes():
    monitor = DeliveryMonitor(0.05, 0.05)
    off = PLANNED + np.array([0.0, 0.06, 0.0])  # 0.06 N off in sway: above the threshold
    for k in range(5):  # 0.00-0.04 s: within the 0.05 s allowed
        assert monitor.observe(k * DT, PLANNED, off).events == []
    assert monitor.alarm is None
    monitor.observe(0.05, PLANNED, PLANNED)  # closed in time: forgotten
    assert monitor.gap_since_s is None
    events = []
    for k in range(10, 17):
        notices = monitor.observe(k * DT, PLANNED, off)
        events += [kind for kind, _ in notices.events]
        if k == 15:  # 0.05 s after the gap opened at 0.10 s
            assert notices.errors and notices.errors[0].startswith("plan not delivered since t = 0.100 s")
    assert events == [PLAN_NOT_DELIVERED, UNDELIVERED_STEPS, UNDELIVERED_STEPS]
    assert monitor.alarm is not None and monitor.largest_gap == pytest.approx(0.06)
    closed = monitor.observe(0.17, PLANNED, PLANNED + 0.04)  # below the threshold: delivered
    assert monitor.alarm is None and closed.infos[0].startswith("t = 0.170 s: the thrusters deliver the plan again")


def test_the_largest_component_counts_in_either_direction():
    monitor = DeliveryMonitor(0.05, 0.0)
    assert monitor.observe(0.0, PLANNED, PLANNED - [0.0, 0.0, 0.051]).errors  # allowed 0 s: at once
    monitor = DeliveryMonitor(0.05, 0.0)
    assert not monitor.observe(0.0, PLANNED, PLANNED + 0.049).errors


@pytest.mark.parametrize("threshold, allowed", [(0.0, 1.0), (np.nan, 1.0), (0.1, -1.0), (0.1, np.inf)])
def test_bad_settings_are_refused(threshold, allowed):
    with pytest.raises(ValueError, match="delivery check"):
        DeliveryMonitor(threshold, allowed)
