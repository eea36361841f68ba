"""The console page in a real browser (headless Chromium), on a real-time run with --pilot.

It presses a mode button and the bag shows the mode change; it drags the pad
and the force follows the drag; a page without the token is refused; the
values the page shows equal /guidance to the displayed digit. On a run with
the online consequence analysis, its panel shows /consequence to the digit,
and its alarms are in the alarm list. Run by ``scripts/check_console.sh``
(``-m browser``); the main suite deselects it.
"""

from __future__ import annotations

import math
import time
from decimal import ROUND_HALF_UP, Decimal

import numpy as np
import pytest

from graph_helpers import free_port, read_with_rosbags, scenario, stamp_s, start_live_run
from marine_bringup.harness.browser import headless_chromium, page_errors

pytestmark = [pytest.mark.graph, pytest.mark.browser]

SNAPSHOT = """
const text = (id) => document.getElementById(id).textContent;
return {
  t: text("guidance-t"), position: text("position-deviation"), heading: text("heading-deviation"),
  utilization: text("utilization"),
  rows: Array.from(document.querySelectorAll("#thrusters tbody tr"))
    .map((r) => [r.dataset.name, r.cells[1].textContent, r.cells[3].textContent]),
};
"""
CONSEQUENCE = """
const text = (id) => document.getElementById(id).textContent;
return {
  t: text("consequence-t"), state: text("consequence-state"),
  rows: Array.from(document.querySelectorAll("#consequence tbody tr"))
    .map((r) => Array.from(r.cells).map((c) => c.textContent)),
  alarms: Array.from(document.querySelectorAll("#alarms tbody tr")).map((r) => r.cells[1].textContent),
};
"""
DRAG_PX = 70  # from the pad's centre; the pad is 220 px: 0.64 of full deflection
HOLD_S = 3.0


def js_fixed(x: float, digits: int) -> str:
    """``x.toFixed(digits)`` as JavaScript writes it (the exact value, halves away from zero)."""
    return str(Decimal(x).quantize(Decimal(1).scaleb(-digits), rounding=ROUND_HALF_UP))


def wait_text(driver, element_id: str, check, timeout_s: float = 15.0) -> str:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        value = driver.find_element("id", element_id).text
        if check(value):
            return value
        time.sleep(0.1)
    raise AssertionError(f"#{element_id} is {value!r} after {timeout_s} s")


def drag(driver, dx: int, dy: int) -> None:
    """Press the pad's centre, move by (dx, dy) px, hold ``HOLD_S``, release."""
    from selenium.webdriver.common.action_chains import ActionChains

    pad = driver.find_element("id", "pad")
    ActionChains(driver).move_to_element(pad).click_and_hold().move_by_offset(dx, dy).pause(HOLD_S).release().perform()


def test_the_console_steers_in_a_browser_and_shows_the_guidance(tmp_path):
    console_port = free_port()
    port, thread, held = start_live_run(tmp_path, "console", 26.0, pilot=True, console_port=console_port)
    browser = headless_chromium()
    try:
        shown, pressed_at = drive(browser, held, port, console_port)
    finally:
        browser.quit()  # before the run's end: on two cores a busy browser slows the graph's stop
    thread.join(timeout=120.0)
    check_bag(held["r"], shown, pressed_at)


def drive(browser, held: dict, port: int, console_port: int) -> tuple[list[dict], float]:
    """The browser's part: (what the page showed, sim s when the joystick mode was pressed)."""
    orch = held["orch"]
    orch = held["orch"]
    url = orch.console_url
    assert f":{console_port}/?ws={port}#token=" in url

    # A page without the token: its mode button and its drag are refused, and it says so.
    browser.get(url.split("#")[0])
    stranger = browser.current_window_handle
    wait_text(browser, "link", lambda v: v == "online")
    wait_text(browser, "mode", lambda v: v == "auto_track")
    browser.find_element("css selector", '#modes button[data-mode="auto_position"]').click()
    assert "refused" in wait_text(browser, "reply", lambda v: "refused" in v)
    drag(browser, DRAG_PX, 0)
    assert "not in command" in wait_text(browser, "status", lambda v: "not in command" in v)

    # The pilot's page, with the token: it takes command as it connects.
    browser.switch_to.new_window("window")
    browser.get(url)
    wait_text(browser, "command", lambda v: v == "in command")
    wait_text(browser, "guidance-t", lambda v: v != "-")
    shown = []
    for _ in range(6):
        shown.append(browser.execute_script(SNAPSHOT))
        time.sleep(0.4)
    browser.find_element("css selector", '#modes button[data-mode="joystick"]').click()
    wait_text(browser, "mode", lambda v: v == "joystick")
    pressed_at = held["t"]
    drag(browser, DRAG_PX, 0)  # to starboard
    time.sleep(0.5)
    drag(browser, 0, -DRAG_PX)  # ahead
    shown.append(browser.execute_script(SNAPSHOT))
    errors = page_errors(browser)
    browser.switch_to.window(stranger)
    errors += page_errors(browser)
    assert errors == []
    return shown, pressed_at


def check_bag(result, shown: list[dict], pressed_at: float) -> None:
    assert result.exit_code == 0, result.reason
    assert not result.killed
    messages = read_with_rosbags(result.out_dir / "bag")
    states = [(stamp_s(m), m) for _, m in messages["/controller_state"]]
    assert all(m.mode != "auto_position" for _, m in states)  # the page without the token moved nothing
    switched = [t for t, m in states if m.mode == "joystick"]
    assert switched and switched[0] <= pressed_at + 0.5
    assert all(m.commanded_by == "pilot_topic" for t, m in states if m.mode == "joystick")

    # The force follows the drag: each drag's steady part, in fractions of the axes' largest forces.
    capacity = messages["/allocation_capacity"][-1][1]
    x_max, y_max = capacity.axis_max.force.x, capacity.axis_max.force.y
    joy = [m for t, m in states if m.mode == "joystick" and m.pilot_fresh and not m.switch_transfer]
    right = [m for m in joy if m.pilot_command[1] > 0.5]
    ahead = [m for m in joy if m.pilot_command[0] > 0.5]
    assert len(right) > 100 and len(ahead) > 100, (len(right), len(ahead))
    for steps, along, across, along_max, across_max in (
        (right, "y", "x", y_max, x_max),
        (ahead, "x", "y", x_max, y_max),
    ):
        force = np.array(
            [[getattr(m.tau_commanded.force, along), getattr(m.tau_commanded.force, across)] for m in steps]
        )
        assert np.median(force[:, 0]) > 0.5 * along_max
        assert np.max(np.abs(force[:, 1])) < 0.02 * across_max
    drag_fraction = DRAG_PX / 110.0
    assert np.median([m.pilot_command[1] for m in right]) == pytest.approx(drag_fraction, abs=0.02)

    # What the page showed is /guidance's value of the stamp it showed, to the digit shown.
    guidance = {js_fixed(stamp_s(m), 1): m for _, m in messages["/guidance"]}
    for snap in shown:
        g = guidance[snap["t"]]
        assert snap["position"] == js_fixed(g.position_deviation_m * 1e3, 1)
        assert snap["heading"] == js_fixed(g.heading_deviation_deg, 2)
        assert snap["utilization"] == js_fixed(g.command_utilization * 100, 1)
        expected = [
            [name, f"{js_fixed(load * 100, 1)} %", f"{js_fixed(angle, 0)} deg"]
            for name, load, angle in zip(g.thruster_names, g.thruster_load, g.thruster_angle_deg, strict=True)
        ]
        assert snap["rows"] == expected


def test_the_console_shows_the_consequence_analysis_as_published(tmp_path):
    """A run with --consequence in a current the worst failure cannot balance: the panel's rows are
    /consequence's of the time shown, and the static alarm is in the alarm list."""
    console_port = free_port()
    path = scenario(
        tmp_path,
        name="console_consequence",
        duration=50.0,
        mode="realtime",
        initial_pose=[0.0, 0.0, 0.0],
        reference={"type": "station_keeping", "station_target": [0.0, 0.0, 0.0]},
        disturbance="none",
        current={"type": "constant", "speed": 0.15, "direction": math.pi / 2},
        nodes={"thrust_allocator": {"solver": "daqp"}},
    )
    port, thread, held = start_live_run(
        tmp_path, "console_consequence", 50.0, pilot=True, console_port=console_port, path=path, consequence=True
    )
    browser = headless_chromium()
    try:
        browser.get(held["orch"].console_url)
        wait_text(browser, "consequence-state", lambda v: v.startswith("dynamic from the cut"), timeout_s=60.0)
        shown = [browser.execute_script(CONSEQUENCE) for _ in range(3)]
        assert page_errors(browser) == []
    finally:
        browser.quit()
    thread.join(timeout=120.0)
    result = held["r"]
    assert result.exit_code == 0, result.reason
    messages = read_with_rosbags(result.out_dir / "bag")
    analyses = {js_fixed(stamp_s(m), 1): m for _, m in messages["/consequence"]}
    for snap in shown:
        a = analyses[snap["t"]]
        assert snap["state"] == f"dynamic from the cut at {js_fixed(a.dynamic_cut_s, 0)} s"
        expected = []
        for c in a.cases:
            margin = "no load" if math.isnan(c.static_margin) else js_fixed(c.static_margin, 2)
            peak = f"{js_fixed(c.peak_position_m * 1000, 1)} mm" if c.dynamic_known else "-"
            at = f"{js_fixed(c.peak_position_after_s, 1)} s" if c.dynamic_known else "-"
            verdict = c.verdict if c.dynamic_known else "-"
            expected.append([c.name, margin, "holds" if c.static_holds else "fails", peak, at, verdict])
        assert snap["rows"] == expected
        if a.static_alarm:
            assert "consequence_static" in snap["alarms"]
    assert any(a.static_alarm for a in analyses.values())  # the beam current: a main out cannot balance it
