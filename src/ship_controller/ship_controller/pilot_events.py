"""The scripted pilot: timed events in a scenario, applied at their sim times.

The ROS string parameter ``pilot_events`` holds ``;``-separated events:
``"T mode NAME"`` (a mode request) or ``"T command SURGE SWAY YAW"`` (a
command, body frame FRD, each in [-1, 1]). The orchestrator writes it from a
scenario's ``pilot:`` list, so that a lockstep exercise replays exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.finite import all_finite

SCRIPT_STATION = "script"  # the station the scripted pilot commands as


@dataclass(frozen=True)
class PilotEvent:
    t_s: float
    switch_to: str = ""  # the mode asked for, or ""
    command: tuple[float, ...] = ()  # a command (3 values), or ()

    def __str__(self) -> str:
        if self.switch_to:
            return f"{self.t_s:g} mode {self.switch_to}"
        return f"{self.t_s:g} command " + " ".join(f"{c:g}" for c in self.command)


def parse_pilot_event(text: str, modes: tuple[str, ...]) -> PilotEvent:
    """One event; ValueError with the reason."""
    words = text.split()
    try:
        t_s = float(words[0]) if words else float("nan")
    except ValueError:
        t_s = float("nan")
    if len(words) < 2 or not (all_finite([t_s]) and t_s >= 0.0):
        raise ValueError(f"pilot event {text!r}: expected 'T mode NAME' or 'T command SURGE SWAY YAW', T >= 0")
    if words[1] == "mode":
        if len(words) != 3 or words[2] not in modes:
            raise ValueError(f"pilot event {text!r}: mode must be one of {', '.join(modes)}")
        return PilotEvent(t_s, switch_to=words[2])
    if words[1] == "command":
        try:
            values = tuple(float(w) for w in words[2:])
        except ValueError:
            values = ()
        if len(values) != 3 or not all_finite(values):
            raise ValueError(f"pilot event {text!r}: command takes 3 finite numbers")
        return PilotEvent(t_s, command=values)
    raise ValueError(f"pilot event {text!r}: the action is mode or command, got {words[1]!r}")


def parse_pilot_events(text: str, modes: tuple[str, ...]) -> list[PilotEvent]:
    return [parse_pilot_event(part, modes) for part in text.split(";") if part.strip()]
