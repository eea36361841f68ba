"""Scenario files: what one run is, mapped onto the three nodes' parameters.

A scenario YAML names the duration, dt, mode, initial state, reference,
disturbance, actuator options and, per node, a parameter file and
overrides. Paths are relative to the scenario file. See
``config/scenarios/paper_ellipse.yaml``.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from marine_common.finite import all_finite
from marine_common.ros.graph_nodes import CONSEQUENCE, LOOP_NODES, NODES, RECORDER
from marine_sim.config import SimConfig

SETTABLE_NODES = (*LOOP_NODES, RECORDER, CONSEQUENCE)  # the nodes whose parameters a run may set (--set)


class ScenarioError(ValueError):
    """The scenario file is invalid; the message says where."""


TOP_KEYS = (
    "name",
    "description",
    "duration",
    "dt",
    "mode",
    "initial_pose",
    "initial_velocity",
    "disturbance",
    "reference",
    "actuators",
    "nodes",
    "vessel_file",
    "events",
    "current",
    "sea",
    "foreign_publishers",
    "pilot",
    "limits",
)
# scenario current key -> marine_sim parameter
CURRENT_KEYS = {
    "type": "current",
    "speed": "current_speed",
    "direction": "current_direction",
    "speed_sigma": "current_speed_sigma",
    "direction_sigma": "current_direction_sigma",
    "time_constant": "current_time_constant",
    "seed": "current_seed",
    "ramp_start": "current_ramp_start",
    "ramp_duration": "current_ramp_duration",
}
EVENT_KEYS = ("t", "thruster", "fault", "force", "angle", "factor", "announce")
# 'actuators': none (ideal thrusters, the paper) or vessel (each thruster's dynamics from the vessel
# file, for the plant and the allocator alike)
ACTUATOR_CHOICES = ("none", "vessel")
NODE_ENTRY_KEYS = ("params_file", "overrides")


def check_names(names: Any, known: Any, what: str) -> None:
    """ScenarioError for the first of ``names`` not in ``known``, with the closest valid name."""
    known = sorted(known)
    for name in names:
        if name not in known:
            close = difflib.get_close_matches(str(name), known, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; valid: {', '.join(known)}"
            raise ScenarioError(f"unknown {what} {name!r}{hint}")


def node_parameter_names(node: str) -> set[str]:
    """Every parameter ``node`` declares (its parameter specs, ``executor`` included) and use_sim_time."""
    return set(NODES[node].specs()) | {"use_sim_time"}


def check_node_parameters(node: str, names: Any, where: str) -> None:
    """ScenarioError naming ``where`` (a file or an option) for a parameter ``node`` does not have."""
    try:
        check_names(names, node_parameter_names(node), f"{node} parameter")
    except ScenarioError as exc:
        raise ScenarioError(f"{where}: {exc}") from None


@dataclass
class Scenario:
    name: str
    path: Path | None
    duration: float
    dt: float
    mode: str
    description: str = ""
    params_files: dict[str, Path | None] = field(default_factory=dict)
    overrides: dict[str, dict[str, Any]] = field(default_factory=dict)
    raw: dict[str, Any] = field(default_factory=dict)

    def params_file(self, node: str) -> Path:
        """The node's base parameter file: the scenario's, else its package's (``graph_nodes``)."""
        return self.params_files.get(node) or NODES[node].params_path()

    def node_overrides(self, node: str) -> dict[str, Any]:
        """Parameters the scenario sets on ``node`` (after its parameter file)."""
        return dict(self.overrides.get(node, {}))


def _number(data: dict, key: str, default: float | None, positive: bool = True) -> float:
    value = data.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScenarioError(f"'{key}' must be a finite number, got {value!r}")
    if positive and value <= 0:
        raise ScenarioError(f"'{key}' must be positive, got {value}")
    return float(value)


def _triple(data: dict, key: str, default: list[float]) -> list[float]:
    value = data.get(key, default)
    if not isinstance(value, list) or len(value) != 3:
        raise ScenarioError(f"'{key}' must be a list of 3 numbers, got {value!r}")
    out = []
    for v in value:
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise ScenarioError(f"'{key}' must hold finite numbers, got {value!r}")
        out.append(float(v))
    return out


def parse_scenario(data: Any, path: Path | None = None) -> Scenario:
    """The scenario of a mapping (a scenario file's YAML); ScenarioError names what is wrong.

    Its top-level keys become each node's overrides (the plant's, the controller's reference, the
    allocator's), then its ``nodes`` entries (a parameter file, overrides of its own) apply on top."""
    if not isinstance(data, dict):
        raise ScenarioError("a scenario is a mapping")
    base = path.parent if path is not None else Path.cwd()
    check_names(data, TOP_KEYS, "scenario key")
    plant = SimConfig()
    mode = data.get("mode", plant.mode)
    if mode not in ("lockstep", "realtime"):
        raise ScenarioError(f"'mode' must be lockstep or realtime, got {mode!r}")
    scenario = Scenario(
        name=str(data.get("name") or (path.stem if path else "scenario")),
        path=path,
        duration=_number(data, "duration", None),
        dt=_number(data, "dt", plant.dt),
        mode=mode,
        description=str(data.get("description", "")),
        raw=data,
    )
    sim = _plant_overrides(data, scenario.dt)
    allocator: dict[str, Any] = {"actuator_dynamics": sim["actuator_dynamics"], "dt": scenario.dt}
    if data.get("events"):
        sim["fault_events"], allocator["thruster_events"] = thruster_events(data["events"])
    if data.get("limits") is not None:
        _check_limits(data["limits"])
    controller = _controller_overrides(data)
    if data.get("pilot"):
        controller["pilot_events"] = pilot_events(data["pilot"])
    derived = {"marine_sim": sim, "ship_controller": controller, "thrust_allocator": allocator}
    for node in LOOP_NODES:
        derived[node].update(_foreign_overrides(data))
    _node_entries(scenario, data.get("nodes", {}) or {}, derived, base)
    vessel = data.get("vessel_file")
    if vessel is not None:
        resolved = (base / vessel).resolve()
        if not resolved.is_file():
            raise ScenarioError(f"vessel_file: no file {resolved}")
        scenario.overrides["marine_sim"]["vessel_file"] = str(resolved)
        scenario.overrides["thrust_allocator"]["vessel_file"] = str(resolved)
    if data.get("sea") is not None:
        scenario.overrides["marine_sim"].update(_sea_overrides(data, resolved if vessel is not None else None))
    return scenario


def _sea_overrides(data: dict, vessel_file: Path | None) -> dict[str, Any]:
    """marine_sim's parameters of the scenario's full-scale ``sea``, at its vessel's scale."""
    from marine_bringup.scenarios.sea import SeaError, sea_parameters
    from marine_common.vessel import VesselError, load_vessel_file

    if data.get("current") is not None and (data["sea"] or {}).get("current") is not None:
        raise ScenarioError("give the current once: 'current' (model scale) or 'sea.current' (full scale)")
    try:
        scale = load_vessel_file(vessel_file or "").scale
        return sea_parameters(data["sea"], scale)
    except (SeaError, VesselError) as exc:
        raise ScenarioError(str(exc)) from None


def _plant_overrides(data: dict, dt: float) -> dict[str, Any]:
    """marine_sim's parameters from the scenario's initial state, disturbance, actuators and current."""
    plant = SimConfig()
    sim: dict[str, Any] = {
        "dt": dt,
        "initial_pose": _triple(data, "initial_pose", list(plant.initial_pose)),
        "initial_velocity": _triple(data, "initial_velocity", list(plant.initial_velocity)),
    }
    disturbance = data.get("disturbance", plant.disturbance)
    if isinstance(disturbance, list):
        sim["disturbance"], sim["disturbance_constant"] = "constant", _triple(data, "disturbance", [])
    elif disturbance in ("paper", "none"):
        sim["disturbance"] = disturbance
    else:
        raise ScenarioError(f"'disturbance' must be paper, none or [X, Y, N], got {disturbance!r}")
    actuators = data.get("actuators", "none")
    if actuators not in ACTUATOR_CHOICES:
        raise ScenarioError(
            f"'actuators' must be none (ideal thrusters) or vessel (the vessel file's dynamics), got {actuators!r}"
        )
    sim["actuator_dynamics"] = actuators == "vessel"
    current = data.get("current")
    if current is not None:
        if not isinstance(current, dict) or "type" not in current:
            raise ScenarioError("'current' must be a mapping with a type (none, constant, gauss_markov, ramp)")
        check_names(current, CURRENT_KEYS, "key in 'current'")
        sim.update({CURRENT_KEYS[k]: v for k, v in current.items()})
    return sim


def _foreign_overrides(data: dict) -> dict[str, Any]:
    """Every loop node's foreign-publisher parameters from the scenario's ``foreign_publishers``
    (``policy``: stop or warn; ``allow``: node names of a second source)."""
    from marine_common.publisher_census import POLICIES, node_names

    foreign = data.get("foreign_publishers")
    if foreign is None:
        return {}
    if not isinstance(foreign, dict):
        raise ScenarioError("'foreign_publishers' must be a mapping {policy: stop|warn, allow: [node names]}")
    check_names(foreign, ("policy", "allow"), "key in 'foreign_publishers'")
    out: dict[str, Any] = {}
    if "policy" in foreign:
        if foreign["policy"] not in POLICIES:
            raise ScenarioError(f"foreign_publishers.policy must be stop or warn, got {foreign['policy']!r}")
        out["foreign_publisher_policy"] = foreign["policy"]
    try:
        allow = node_names(foreign.get("allow"))
    except ValueError as exc:
        raise ScenarioError(f"foreign_publishers.allow: {exc}") from None
    if allow:  # an empty list stays out of the parameter files: ROS reads `[]` as not set
        out["foreign_publisher_allow"] = allow
    return out


def _controller_overrides(data: dict) -> dict[str, Any]:
    """ship_controller's parameters from the scenario's reference."""
    from ship_controller.controller import REFERENCE_KEYS

    reference = data.get("reference", {"type": "ellipse"})
    if isinstance(reference, str):
        reference = {"type": reference}
    if not isinstance(reference, dict) or reference.get("type") not in ("ellipse", "station_keeping", "waypoints"):
        raise ScenarioError("'reference' must name a type: ellipse, station_keeping or waypoints")
    check_names(reference, ["type", *(k for k in REFERENCE_KEYS if k != "reference")], "key in 'reference'")
    return {"reference": reference["type"], **{k: v for k, v in reference.items() if k != "type"}}


def _node_entries(scenario: Scenario, nodes: Any, derived: dict[str, dict[str, Any]], base: Path) -> None:
    """Each node's parameter file and overrides: ``derived`` (from the top-level keys), then its own."""
    if not isinstance(nodes, dict) or set(nodes) - set(LOOP_NODES):
        raise ScenarioError(f"'nodes' may only name {', '.join(LOOP_NODES)}")
    for node in LOOP_NODES:
        entry = nodes.get(node, {}) or {}
        if not isinstance(entry, dict):
            raise ScenarioError(f"nodes.{node} must be a mapping")
        check_names(entry, NODE_ENTRY_KEYS, f"key in 'nodes.{node}'")
        scenario.params_files[node] = _node_params_file(node, entry.get("params_file"), base)
        own = entry.get("overrides", {}) or {}
        if not isinstance(own, dict):
            raise ScenarioError(f"nodes.{node}.overrides must be a mapping")
        check_node_parameters(node, own, f"nodes.{node}.overrides")
        scenario.overrides[node] = {**derived[node], **own}


def _node_params_file(node: str, params_file: str | None, base: Path) -> Path | None:
    """A node entry's parameter file, resolved from ``base`` and checked; None: the package's."""
    if params_file is None:
        return None
    resolved = (base / params_file).resolve()
    if not resolved.is_file():
        raise ScenarioError(f"nodes.{node}.params_file: no file {resolved}")
    try:
        file_values = read_params_file(resolved)
    except (OSError, yaml.YAMLError, AttributeError) as exc:
        raise ScenarioError(f"nodes.{node}.params_file {resolved}: not a ROS parameter file ({exc})") from None
    check_node_parameters(node, file_values, f"nodes.{node}.params_file {resolved}")
    return resolved


def _check_limits(limits: Any) -> None:
    """ScenarioError for a ``limits`` mapping that is not OperationalLimits' (model scale, m, deg, fractions)."""
    from marine_operator.guidance.limits import limits_with

    if not isinstance(limits, dict) or not all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in limits.values()
    ):
        raise ScenarioError("'limits' must map limit names to numbers (docs/pilot.md)")
    try:
        limits_with(1.0, limits)
    except ValueError as exc:
        raise ScenarioError(str(exc)) from None


def pilot_events(events: Any) -> str:
    """A scenario's ``pilot`` list ({t, mode} or {t, command: [surge, sway, yaw]}) -> ship_controller's
    ``pilot_events`` (ship_controller/pilot_events.py)."""
    from ship_controller.modes import MODES
    from ship_controller.pilot_events import parse_pilot_event

    if not isinstance(events, list):
        raise ScenarioError("'pilot' must be a list of {t, mode} or {t, command: [surge, sway, yaw]}")
    texts = []
    for i, event in enumerate(events):
        where = f"pilot[{i}]"
        if not isinstance(event, dict):
            raise ScenarioError(f"{where} must be a mapping")
        check_names(event, ("t", "mode", "command"), f"key in '{where}'")
        if ("mode" in event) == ("command" in event):
            raise ScenarioError(f"{where}: give one of mode or command")
        command = event.get("command")
        if command is not None and not (isinstance(command, list) and len(command) == 3):
            raise ScenarioError(f"{where}: command is [surge, sway, yaw], each in [-1, 1]")
        what = f"mode {event['mode']}" if "mode" in event else "command " + " ".join(str(c) for c in command)
        text = f"{event.get('t')} {what}"
        try:
            parse_pilot_event(text, MODES)
        except ValueError as exc:
            raise ScenarioError(f"{where}: {exc}") from None
        texts.append(text)
    return "; ".join(texts)


def thruster_events(events: Any) -> tuple[str, str]:
    """A scenario's ``events`` list -> (marine_sim ``fault_events``, thrust_allocator ``thruster_events``).

    Each event: ``{t, thruster, fault}`` with fault stuck_zero, stuck_at (``force`` N,
    ``angle`` deg), reduced (``factor``) or recover; ``announce`` (default true) also
    tells the allocator at the same time (stuck: failed, reduced: derated, recover: ok).
    """
    from marine_common.timed_events import TimedEvent
    from marine_sim.faults import FAULT_ACTIONS

    if not isinstance(events, list):
        raise ScenarioError("'events' must be a list of {t, thruster, fault, ...}")
    faults, announced = [], []
    for i, event in enumerate(events):
        where = f"events[{i}]"
        if not isinstance(event, dict):
            raise ScenarioError(f"{where} must be a mapping")
        check_names(event, EVENT_KEYS, f"key in '{where}'")
        fault = event.get("fault")
        if fault not in FAULT_ACTIONS:
            raise ScenarioError(f"{where}.fault must be one of {', '.join(FAULT_ACTIONS)}, got {fault!r}")
        args = {"stuck_at": ("force", "angle"), "reduced": ("factor",)}.get(fault, ())
        try:
            t = float(event["t"])
            values = tuple(float(event[k]) for k in args)
        except (KeyError, TypeError, ValueError):
            raise ScenarioError(f"{where}: {fault} needs numbers t{''.join(', ' + k for k in args)}") from None
        if not all_finite((t, *values)) or t < 0.0:
            raise ScenarioError(f"{where}: t must be finite and >= 0, the arguments finite")
        thruster = str(event.get("thruster", ""))
        faults.append(str(TimedEvent(t, thruster, fault, values)))
        if event.get("announce", True):
            if fault == "reduced" and values[0] < 1.0:
                told = TimedEvent(t, thruster, "derated", values)
            else:
                told = TimedEvent(t, thruster, "failed" if fault.startswith("stuck") else "ok")
            announced.append(str(told))
    return "; ".join(faults), "; ".join(announced)


def load_scenario(path: str | Path) -> Scenario:
    path = Path(path).resolve()
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ScenarioError(f"cannot read scenario {path}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{path}: not valid YAML ({exc})") from None
    try:
        return parse_scenario(data, path)
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None


def read_params_file(path: Path) -> dict[str, Any]:
    """The ``ros__parameters`` of every block of a ROS parameter file, merged in file order."""
    values: dict[str, Any] = {}
    for block in (yaml.safe_load(Path(path).read_text(encoding="utf-8")) or {}).values():
        values.update((block or {}).get("ros__parameters", {}))
    return values


def params_yaml(node: str, values: dict[str, Any]) -> str:
    """A ROS parameter file (``/**: ros__parameters:``) holding ``values`` for ``node``."""
    return yaml.safe_dump({"/**": {"ros__parameters": values}}, sort_keys=True)


def parse_parameter_sets(items: list[str]) -> dict[str, dict[str, Any]]:
    """``NODE.PARAM=VALUE`` strings (VALUE in YAML) -> {node: {param: value}}; ScenarioError names a bad one."""
    out: dict[str, dict[str, Any]] = {}
    for item in items:
        target, sep, text = item.partition("=")
        node, dot, param = target.partition(".")
        if not sep or not dot or not param or node not in SETTABLE_NODES:
            raise ScenarioError(
                f"--set {item!r}: expected NODE.PARAM=VALUE with NODE one of {', '.join(SETTABLE_NODES)}"
            )
        try:
            out.setdefault(node, {})[param] = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise ScenarioError(f"--set {item!r}: VALUE is not YAML ({exc})") from None
    return out
