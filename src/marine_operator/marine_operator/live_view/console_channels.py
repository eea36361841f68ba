"""What the console page reads, as JSON: the live view transcodes it from the graph's CDR.

The page decodes no CDR. With ``--pilot`` the view serves two more channels,
message encoding ``json`` with a JSON Schema each:

- ``/console/guidance``: each /guidance message (10 Hz of sim time), its
  fields as the .msg names them, the stamp as ``t_s`` (sim s);
- ``/console/state``: the latest /controller_state of the view's tick
  (the mode, who commands, the pose and the pilot's counters);
- ``/console/consequence``: each /consequence (a run with ``--consequence``):
  per single failure its static margin and its predicted peak and verdict.

A decoded message here is one of rosbags' typestore (``marine_common.ros.cdr``).
"""

from __future__ import annotations

from typing import Any

from marine_common.finite import finite_or_none
from marine_common.ros.conversions import stamp_to_ns
from marine_operator.guidance.limits import LIMIT_NAMES

CONSOLE_GUIDANCE = "/console/guidance"
CONSOLE_STATE = "/console/state"
CONSOLE_CONSEQUENCE = "/console/consequence"

_NUMBER = {"type": "number"}
_TEXT = {"type": "string"}
_NUMBERS = {"type": "array", "items": _NUMBER}
_ALARM = {
    "type": "object",
    "properties": {
        "name": _TEXT,
        "level": {"type": "integer", "description": "1 warning, 2 alarm"},
        "raised_s": _NUMBER,
        "cleared_s": {"type": "number", "description": "-1 while active"},
        "value": _NUMBER,
        "limit": _NUMBER,
    },
}
GUIDANCE_SCHEMA = {
    "title": "marine_console/Guidance",
    "description": "marine_msgs/msg/Guidance as JSON; t_s: its stamp (sim s)",
    "type": "object",
    "properties": {
        "t_s": _NUMBER,
        "mode": _TEXT,
        "commanded_by": _TEXT,
        "thruster_names": {"type": "array", "items": _TEXT},
        "thruster_load": _NUMBERS,
        "thruster_angle_deg": _NUMBERS,
        "command_utilization": _NUMBER,
        "position_deviation_m": _NUMBER,
        "heading_deviation_deg": _NUMBER,
        "limit_state": {"type": "integer", "description": "0 green, 1 amber, 2 red"},
        **{name: _NUMBER for name in LIMIT_NAMES},
        "active": {"type": "array", "items": _ALARM},
        "changed": {"type": "array", "items": _ALARM},
    },
}
STATE_SCHEMA = {
    "title": "marine_console/State",
    "description": "Part of marine_msgs/msg/ControllerState as JSON; t_s: its stamp (sim s)",
    "type": "object",
    "properties": {
        "t_s": _NUMBER,
        "mode": _TEXT,
        "commanded_by": _TEXT,
        "eta": _NUMBERS,
        "setpoint": _NUMBERS,
        "tau": _NUMBERS,
        "pilot_command": _NUMBERS,
        "pilot_fresh": {"type": "boolean"},
        "switch_transfer": {"type": "boolean"},
        "pilot_refused": {"type": "integer"},
        "pilot_ignored": {"type": "integer"},
        "pilot_clamped": {"type": "integer"},
    },
}


_MAYBE = {"type": ["number", "null"], "description": "null: not known (no load direction, no verdict)"}
CONSEQUENCE_SCHEMA = {
    "title": "marine_console/Consequence",
    "description": "Part of marine_msgs/msg/ConsequenceAnalysis as JSON; t_s: its stamp (sim s)",
    "type": "object",
    "properties": {
        "t_s": _NUMBER,
        "static_alarm": {"type": "boolean"},
        "dynamic_alarm": {"type": "boolean"},
        "dynamic_state": _TEXT,
        "dynamic_cut_s": _NUMBER,
        "cases": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "name": _TEXT,
                    "static_margin": _MAYBE,
                    "static_holds": {"type": "boolean"},
                    "verdict": _TEXT,
                    "peak_position_m": _MAYBE,
                    "peak_position_after_s": _MAYBE,
                },
            },
        },
    },
}


def consequence_json(msg: Any) -> dict[str, Any]:
    """A decoded marine_msgs/ConsequenceAnalysis -> the ``/console/consequence`` object."""
    return {
        "t_s": _t_s(msg),
        "static_alarm": bool(msg.static_alarm),
        "dynamic_alarm": bool(msg.dynamic_alarm),
        "dynamic_state": msg.dynamic_state,
        "dynamic_cut_s": float(msg.dynamic_cut_s),
        "cases": [
            {
                "name": c.name,
                "static_margin": finite_or_none(c.static_margin),
                "static_holds": bool(c.static_holds),
                "verdict": c.verdict if c.dynamic_known else "",
                "peak_position_m": finite_or_none(c.peak_position_m) if c.dynamic_known else None,
                "peak_position_after_s": finite_or_none(c.peak_position_after_s) if c.dynamic_known else None,
            }
            for c in msg.cases
        ],
    }


def _t_s(msg: Any) -> float:
    return stamp_to_ns(msg.header.stamp) * 1e-9


def _alarm(a: Any) -> dict[str, Any]:
    return {
        "name": a.name,
        "level": int(a.level),
        "raised_s": float(a.raised_s),
        "cleared_s": float(a.cleared_s),
        "value": float(a.value),
        "limit": float(a.limit),
    }


def guidance_json(msg: Any) -> dict[str, Any]:
    """A decoded marine_msgs/Guidance -> the ``/console/guidance`` object."""
    return {
        "t_s": _t_s(msg),
        "mode": msg.mode,
        "commanded_by": msg.commanded_by,
        "thruster_names": list(msg.thruster_names),
        "thruster_load": [float(v) for v in msg.thruster_load],
        "thruster_angle_deg": [float(v) for v in msg.thruster_angle_deg],
        "command_utilization": float(msg.command_utilization),
        "position_deviation_m": float(msg.position_deviation_m),
        "heading_deviation_deg": float(msg.heading_deviation_deg),
        "limit_state": int(msg.limit_state),
        **{name: float(getattr(msg, name)) for name in LIMIT_NAMES},
        "active": [_alarm(a) for a in msg.active],
        "changed": [_alarm(a) for a in msg.changed],
    }


def state_json(msg: Any) -> dict[str, Any]:
    """A decoded marine_msgs/ControllerState -> the ``/console/state`` object (tau: [X N, Y N, N Nm])."""
    w = msg.tau_commanded
    return {
        "t_s": _t_s(msg),
        "mode": msg.mode,
        "commanded_by": msg.commanded_by,
        "eta": [float(v) for v in msg.eta],
        "setpoint": [float(v) for v in msg.setpoint],
        "tau": [float(w.force.x), float(w.force.y), float(w.torque.z)],
        "pilot_command": [float(v) for v in msg.pilot_command],
        "pilot_fresh": bool(msg.pilot_fresh),
        "switch_transfer": bool(msg.switch_transfer),
        "pilot_refused": int(msg.pilot_refused),
        "pilot_ignored": int(msg.pilot_ignored),
        "pilot_clamped": int(msg.pilot_clamped),
    }
