"""The controller's running tracking sums against the report's windows computed from whole arrays."""

import numpy as np
import pytest

from marine_bringup.analysis.metrics import window_metrics
from marine_common.tracking_windows import TrackingWindows, windows_from_values


def series(duration_s: float, seed: int = 3) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration_s + 1e-9, 0.01).round(2)
    return t, np.abs(rng.normal(0.0, 0.01, t.size)), rng.normal(0.0, 0.002, t.size)


@pytest.mark.parametrize("duration_s", [0.0, 12.5, 30.0, 45.0, 60.0, 130.0])
def test_running_sums_give_the_report_windows(duration_s):
    t, position, heading = series(duration_s)
    running = TrackingWindows()
    for k in range(t.size):
        running.add(float(t[k]), float(position[k]), float(heading[k]))
    windows, final = windows_from_values(running.as_values())
    expected = window_metrics(t, position, heading)
    assert [(w["t0"], w["t1"]) for w in windows] == [(w["t0"], w["t1"]) for w in expected]
    for got, want in zip(windows, expected, strict=True):
        assert got["max_position_error_m"] == want["max_position_error_m"]
        for key in ("rms_position_error_m", "rms_heading_error_deg"):
            assert got[key] == pytest.approx(want[key], rel=1e-12)
    assert final == position[-1]


def test_a_window_holds_its_end_and_not_what_follows():
    running = TrackingWindows(((0.0, 1.0),))
    for t, e in ((0.0, 3.0), (1.0, 4.0), (1.01, 100.0)):
        running.add(t, e, 0.0)
    (window,), _ = windows_from_values(running.as_values())
    assert window == {
        "t0": 0.0,
        "t1": 1.0,
        "rms_position_error_m": pytest.approx(np.sqrt(12.5)),
        "max_position_error_m": 4.0,
        "rms_heading_error_deg": 0.0,
    }


def test_time_going_back_starts_the_sums_again():
    running = TrackingWindows()
    running.add(5.0, 1.0, 0.1)
    running.add(2.0, 0.25, 0.0)
    (window,), final = windows_from_values(running.as_values())
    assert (window["t0"], window["t1"], window["max_position_error_m"], final) == (0.0, 2.0, 0.25, 0.25)


def test_nothing_yet_and_other_key_values():
    assert TrackingWindows().as_values() == {}
    assert windows_from_values({"rejected_total": "0"}) is None
