"""The console's server side: which requests it answers, and the JSON it transcodes from CDR."""

from __future__ import annotations

import http.client
import json
import math
from pathlib import Path

import pytest
from rclpy.serialization import serialize_message

from marine_common.ros.cdr import decoder
from marine_common.ros.topics import CONTROLLER_STATE, GUIDANCE
from marine_msgs.msg import ControllerState, Guidance, GuidanceAlarm
from marine_operator.guidance.limits import LIMIT_NAMES
from marine_operator.live_view.console_channels import GUIDANCE_SCHEMA, STATE_SCHEMA, guidance_json, state_json
from marine_operator.live_view.console_site import ConsoleSite, check_request, security_headers

PAGE = Path(__file__).resolve().parents[1] / "console"


@pytest.mark.parametrize(
    ("path", "host", "origin", "status"),
    [
        ("/", "127.0.0.1:8766", None, 200),
        ("/console.js", "localhost:8766", "http://localhost:8766", 200),
        ("/index.html?ws=8765", "[::1]:8766", None, 200),
        ("/favicon.ico", "127.0.0.1:8766", None, 204),
        ("/", "evil.example:8766", None, 403),  # a DNS name rebound to 127.0.0.1
        ("/", "127.0.0.1:9999", None, 403),
        ("/", None, None, 403),
        ("/console.js", "127.0.0.1:8766", "http://evil.example", 403),
        ("/console.js", "127.0.0.1:8766", "null", 403),
        ("/../setup.py", "127.0.0.1:8766", None, 404),
        ("/config/live_view.yaml", "127.0.0.1:8766", None, 404),
    ],
)
def test_only_this_machines_browser_gets_the_three_files(path, host, origin, status):
    assert check_request(path, host, origin, 8766).status == status


def test_the_headers_forbid_framing_and_name_the_views_socket():
    headers = security_headers(8765)
    assert "frame-ancestors 'none'" in headers["Content-Security-Policy"]
    assert "connect-src ws://127.0.0.1:8765 ws://localhost:8765;" in headers["Content-Security-Policy"]
    assert headers["X-Frame-Options"] == "DENY"


def test_the_site_serves_the_page_and_refuses_a_foreign_host():
    refused: list[str] = []
    site = ConsoleSite(PAGE, "127.0.0.1", 0, 8765, refused.append)
    try:
        conn = http.client.HTTPConnection("127.0.0.1", site.port, timeout=5)
        conn.request("GET", "/")
        reply = conn.getresponse()
        body = reply.read().decode()
        assert reply.status == 200 and 'src="console.js"' in body
        assert reply.getheader("X-Frame-Options") == "DENY"
        conn.request("GET", "/", headers={"Host": f"rebound.example:{site.port}"})
        reply = conn.getresponse()
        assert reply.status == 403 and b"not this machine's console" in reply.read()
        conn.close()
    finally:
        site.stop()
    assert site.refused_count == 1 and "rebound.example" in refused[0]


def test_the_page_uses_no_inline_script_or_style():
    """The CSP allows only the site's own files: an inline script or style attribute would not run."""
    html = (PAGE / "index.html").read_text()
    assert "<script>" not in html and " style=" not in html and "onclick" not in html


def guidance() -> Guidance:
    msg = Guidance(mode="joystick", commanded_by="pilot_topic", thruster_names=["a", "b"])
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 300_000_000
    msg.thruster_load, msg.thruster_angle_deg = [0.25, 0.8125], [90.0, 145.5]
    msg.command_utilization, msg.position_deviation_m, msg.heading_deviation_deg = 0.5, 0.0123, -1.25
    msg.limit_state = Guidance.AMBER
    for i, name in enumerate(LIMIT_NAMES):
        setattr(msg, name, 1.0 + i)
    msg.active = [GuidanceAlarm(name="heading", level=1, raised_s=11.0, cleared_s=-1.0, value=3.1, limit=3.0)]
    return msg


def test_guidance_reaches_the_page_as_its_message_says():
    body = guidance_json(decoder(GUIDANCE)(serialize_message(guidance())))
    assert set(body) == set(GUIDANCE_SCHEMA["properties"])
    assert body["t_s"] == pytest.approx(12.3)
    assert body["thruster_load"] == [0.25, 0.8125] and body["thruster_angle_deg"] == [90.0, 145.5]
    assert body["limit_state"] == 1 and body["heading_deviation_deg"] == -1.25
    assert [body[n] for n in LIMIT_NAMES] == [1.0 + i for i in range(len(LIMIT_NAMES))]
    assert body["active"] == [
        {"name": "heading", "level": 1, "raised_s": 11.0, "cleared_s": -1.0, "value": 3.1, "limit": 3.0}
    ]
    assert json.loads(json.dumps(body, allow_nan=False)) == body


def test_the_state_reaches_the_page_with_the_mode_and_the_counters():
    msg = ControllerState(mode="auto_heading", commanded_by="script", pilot_fresh=True, pilot_ignored=4)
    msg.eta, msg.setpoint, msg.pilot_command = [1.0, 2.0, 0.5], [1.0, 2.5, 0.5], [0.0, 0.25, 0.0]
    msg.tau_commanded.force.x, msg.tau_commanded.force.y, msg.tau_commanded.torque.z = 0.1, -0.2, 0.3
    body = state_json(decoder(CONTROLLER_STATE)(serialize_message(msg)))
    assert set(body) == set(STATE_SCHEMA["properties"])
    assert body["mode"] == "auto_heading" and body["commanded_by"] == "script" and body["pilot_ignored"] == 4
    assert body["tau"] == [0.1, -0.2, 0.3] and body["setpoint"] == [1.0, 2.5, 0.5]


def test_a_non_finite_value_is_not_sent_as_json():
    msg = guidance()
    msg.position_deviation_m = math.nan
    with pytest.raises(ValueError):
        json.dumps(guidance_json(decoder(GUIDANCE)(serialize_message(msg))), allow_nan=False)


def test_the_consequence_reaches_the_page_each_case_with_nothing_json_cannot_carry():
    from marine_common.ros.topics import CONSEQUENCE
    from marine_msgs.msg import ConsequenceAnalysis, ConsequenceCase
    from marine_operator.live_view.console_channels import CONSEQUENCE_SCHEMA, consequence_json

    msg = ConsequenceAnalysis(static_alarm=True, dynamic_state="verdict", dynamic_cut_s=20.0)
    msg.header.stamp.sec = 21
    held = ConsequenceCase(name="tunnel", static_margin=2.5, static_holds=True, dynamic_known=True, verdict="ok")
    held.peak_position_m, held.peak_position_after_s, held.recovery_s = 0.004, 1.5, math.inf
    lost = ConsequenceCase(name="main_port", static_margin=math.nan, static_holds=True, dynamic_known=False)
    lost.peak_position_m = math.nan
    msg.cases = [held, lost]
    body = consequence_json(decoder(CONSEQUENCE)(serialize_message(msg)))
    assert set(body) == set(CONSEQUENCE_SCHEMA["properties"])
    assert body["t_s"] == 21.0 and body["static_alarm"] and body["dynamic_state"] == "verdict"
    assert body["cases"][0] == {
        "name": "tunnel",
        "static_margin": 2.5,
        "static_holds": True,
        "verdict": "ok",
        "peak_position_m": 0.004,
        "peak_position_after_s": 1.5,
    }
    assert body["cases"][1]["static_margin"] is None and body["cases"][1]["peak_position_m"] is None
    assert json.loads(json.dumps(body, allow_nan=False)) == body
