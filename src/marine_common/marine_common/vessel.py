"""The vessel description: rigid-body data and thrusters, from one YAML file.

The plant (marine_sim) reads all of it; the thrust allocator reads the
thrusters; the controller reads none of it (paper section 4.1: the model is
unknown to the control system). See ``config/vessels/cybership2.yaml``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from marine_common.actuator_model import NO_DYNAMICS, TURNABLE_TYPES, ThrusterDynamics
from marine_common.finite import all_finite
from marine_common.thrust_regions import (
    PolygonRegion,
    Region,
    RegionError,
    SegmentRegion,
    disk_vertices,
    sector_vertices,
)
from marine_common.thruster_geometry import configuration_matrix
from marine_common.wave_drift import Waterline
from marine_common.wind_load import WindArea

THRUSTER_TYPES = ("fixed", "rotatable", "propeller_rudder")


class VesselError(ValueError):
    """The vessel description is invalid; the message names the offending key."""


@dataclass(frozen=True)
class RigidBody:
    """Rigid-body and hydrodynamic data of the 3-DOF model (paper eq. (3), section 4.1).

    ``mass_matrix``: M (3, 3) in kg, kg m, kg m^2. Damping coefficients, each
    (3,): ``d11`` = [const, |u|, u^2]; ``d22``, ``d23``, ``d32``, ``d33`` =
    [const, |v|, |r|] (units N s/m, N s^2/m^2 and the like).
    """

    mass_matrix: np.ndarray
    d11: np.ndarray
    d22: np.ndarray
    d23: np.ndarray
    d32: np.ndarray
    d33: np.ndarray


@dataclass(frozen=True)
class Thruster:
    """One thruster: name, type, position (L_x, L_y) in m, its convex region pieces and how its force
    follows a setpoint (``actuator_model``; none unless the vessel file gives ``dynamics``)."""

    name: str
    type: str
    position_m: np.ndarray
    regions: tuple[Region, ...]
    dynamics: ThrusterDynamics = NO_DYNAMICS

    @property
    def turnable(self) -> bool:
        """Whether its force can turn (rudder or azimuth): the angle rate applies to it."""
        return self.type in TURNABLE_TYPES


@dataclass(frozen=True)
class Vessel:
    name: str
    rigid_body: RigidBody
    thrusters: tuple[Thruster, ...]
    scale: float = 1.0  # lambda: full-scale length over this vessel's (Froude); 1 for a full-scale vessel
    wind: WindArea | None = None  # projected areas and wind coefficients; None: the file gives none
    waterline: Waterline | None = None  # the waterline polygon, for wave drift; None: the file gives none
    # a single failure that takes out several thrusters at once (a switchboard, a bus): name -> thruster names
    failure_groups: tuple[tuple[str, tuple[str, ...]], ...] = ()

    @property
    def positions_m(self) -> np.ndarray:
        """Thruster positions, shape (h, 2), m."""
        return np.array([t.position_m for t in self.thrusters])

    @property
    def configuration_matrix(self) -> np.ndarray:
        """B of paper eq. (30), shape (3, 2h)."""
        return configuration_matrix(self.positions_m)

    @property
    def thruster_names(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.thrusters)


def _vector(data: dict[str, Any], key: str, length: int, where: str) -> np.ndarray:
    if key not in data:
        raise VesselError(f"{where}: missing '{key}'")
    try:
        value = np.asarray(data[key], dtype=float)
    except (TypeError, ValueError) as exc:
        raise VesselError(f"{where}.{key}: not a list of numbers ({exc})") from None
    if value.shape != (length,):
        raise VesselError(f"{where}.{key}: expected {length} numbers, got shape {value.shape}")
    if not all_finite(value):
        raise VesselError(f"{where}.{key}: non-finite value")
    return value


def _number(data: dict[str, Any], key: str, where: str) -> float:
    if key not in data:
        raise VesselError(f"{where}: missing '{key}'")
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise VesselError(f"{where}.{key}: expected a finite number, got {value!r}")
    return float(value)


def _parse_rigid_body(data: Any) -> RigidBody:
    if not isinstance(data, dict):
        raise VesselError("rigid_body: expected a mapping")
    try:
        mass = np.asarray(data.get("mass_matrix"), dtype=float)
    except (TypeError, ValueError):
        raise VesselError("rigid_body.mass_matrix: not a 3x3 list of numbers") from None
    if mass.shape != (3, 3) or not all_finite(mass):
        raise VesselError("rigid_body.mass_matrix: expected a finite 3x3 matrix")
    if not np.allclose(mass, mass.T):
        raise VesselError("rigid_body.mass_matrix: not symmetric")
    if np.min(np.linalg.eigvalsh(mass)) <= 0.0:
        raise VesselError("rigid_body.mass_matrix: not positive definite")
    damping = data.get("damping")
    if not isinstance(damping, dict):
        raise VesselError("rigid_body.damping: expected a mapping with d11, d22, d23, d32, d33")
    coeffs = {k: _vector(damping, k, 3, "rigid_body.damping") for k in ("d11", "d22", "d23", "d32", "d33")}
    return RigidBody(mass_matrix=mass, **coeffs)


# A region shape's builder: (mode, number, data) -> the piece, where number(key) reads a finite
# number of the region's mapping (VesselError when missing) and data is the whole mapping.
ShapeBuilder = Callable[[str, Callable[[str], float], dict[str, Any]], Region]


def _segment(mode: str, number: Callable[[str], float], data: dict[str, Any]) -> Region:
    return SegmentRegion(mode, number("angle_deg"), number("t_min"), number("t_max"))


def _sector(mode: str, number: Callable[[str], float], data: dict[str, Any]) -> Region:
    vertices, error = sector_vertices(
        number("angle_deg"), number("half_width_deg"), number("radius"), number("max_error")
    )
    return PolygonRegion(mode, vertices, error)


def _disk(mode: str, number: Callable[[str], float], data: dict[str, Any]) -> Region:
    vertices, error = disk_vertices(number("radius"), number("max_error"))
    return PolygonRegion(mode, vertices, error)


def _polygon(mode: str, number: Callable[[str], float], data: dict[str, Any]) -> Region:
    try:
        vertices = np.asarray(data.get("vertices"), dtype=float)
    except (TypeError, ValueError):
        raise RegionError("vertices: not a list of [u_x, u_y] pairs") from None
    return PolygonRegion(mode, vertices, 0.0)


# The shapes a vessel file may give a region piece: the one place that knows them by name.
SHAPES: dict[str, ShapeBuilder] = {"segment": _segment, "sector": _sector, "disk": _disk, "polygon": _polygon}


def register_shape(name: str, build: ShapeBuilder) -> None:
    """Add a region shape to the vessel files' vocabulary (ValueError if the name is taken). Its
    pieces must be convex and hold the origin, as every piece (``thrust_regions``)."""
    if name in SHAPES:
        raise ValueError(f"region shape {name!r} exists already")
    SHAPES[name] = build


def _parse_region(data: Any, where: str) -> Region:
    if not isinstance(data, dict):
        raise VesselError(f"{where}: expected a mapping")
    mode = data.get("mode")
    if not isinstance(mode, str) or not mode:
        raise VesselError(f"{where}: missing 'mode' name")
    shape = data.get("shape")
    build = SHAPES.get(shape) if isinstance(shape, str) else None
    if build is None:
        raise VesselError(f"{where}: unknown shape {shape!r} ({', '.join(SHAPES)})")
    try:
        return build(mode, lambda key: _number(data, key, where), data)
    except RegionError as exc:
        raise VesselError(f"{where}: {exc}") from None


def _parse_thruster(data: Any, index: int) -> Thruster:
    where = f"thrusters[{index}]"
    if not isinstance(data, dict):
        raise VesselError(f"{where}: expected a mapping")
    name = data.get("name")
    if not isinstance(name, str) or not name:
        raise VesselError(f"{where}: missing 'name'")
    where = f"thrusters[{index}] ({name})"
    kind = data.get("type")
    if kind not in THRUSTER_TYPES:
        raise VesselError(f"{where}: type must be one of {THRUSTER_TYPES}, got {kind!r}")
    position = _vector(data, "position", 2, where)
    pieces = data.get("regions")
    if not isinstance(pieces, list) or not pieces:
        raise VesselError(f"{where}: 'regions' must be a non-empty list")
    regions = tuple(_parse_region(p, f"{where}.regions[{i}]") for i, p in enumerate(pieces))
    modes = [r.mode for r in regions]
    if len(set(modes)) != len(modes):
        raise VesselError(f"{where}: duplicate mode names {modes}")
    return Thruster(name=name, type=kind, position_m=position, regions=regions, dynamics=_parse_dynamics(data, where))


DYNAMICS_KEYS = tuple(f.name for f in fields(ThrusterDynamics))  # a vessel file's keys are its fields


def _parse_dynamics(data: dict[str, Any], where: str) -> ThrusterDynamics:
    """A thruster's ``dynamics`` mapping (keys ``DYNAMICS_KEYS``, each optional, 0 = none)."""
    given = data.get("dynamics")
    if given is None:
        return NO_DYNAMICS
    if not isinstance(given, dict):
        raise VesselError(f"{where}.dynamics: expected a mapping with {', '.join(DYNAMICS_KEYS)}")
    unknown = sorted(set(given) - set(DYNAMICS_KEYS))
    if unknown:
        raise VesselError(f"{where}.dynamics: unknown key(s) {unknown} (known: {', '.join(DYNAMICS_KEYS)})")
    try:
        return ThrusterDynamics(**{k: given[k] for k in DYNAMICS_KEYS if k in given})
    except ValueError as exc:
        raise VesselError(f"{where}.dynamics: {exc}") from None


def parse_vessel(data: Any) -> Vessel:
    """Build a :class:`Vessel` from parsed YAML; raises VesselError with a reason."""
    if not isinstance(data, dict):
        raise VesselError("vessel description: expected a mapping at the top level")
    thrusters = data.get("thrusters")
    if not isinstance(thrusters, list) or not thrusters:
        raise VesselError("thrusters: expected a non-empty list")
    parsed = tuple(_parse_thruster(t, i) for i, t in enumerate(thrusters))
    names = [t.name for t in parsed]
    if len(set(names)) != len(names):
        raise VesselError(f"thrusters: duplicate names {names}")
    scale = data.get("scale", 1.0)
    if isinstance(scale, bool) or not isinstance(scale, (int, float)) or not (math.isfinite(scale) and scale > 0):
        raise VesselError(f"scale: expected a positive number (full-scale length / this vessel's), got {scale!r}")
    return Vessel(
        name=str(data.get("name", "vessel")),
        rigid_body=_parse_rigid_body(data.get("rigid_body")),
        thrusters=parsed,
        scale=float(scale),
        wind=_parse_wind(data.get("wind")),
        waterline=_parse_waterline(data.get("waterline")),
        failure_groups=_parse_failure_groups(data.get("failure_groups"), names),
    )


def _parse_failure_groups(given: Any, names: list[str]) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """The optional ``failure_groups``: a mapping of group name to the thrusters it feeds."""
    if given is None:
        return ()
    if not isinstance(given, dict):
        raise VesselError("failure_groups: expected a mapping of group name to a list of thruster names")
    groups = []
    for group, members in given.items():
        if not isinstance(members, list) or len(members) < 2 or not all(isinstance(m, str) for m in members):
            raise VesselError(f"failure_groups.{group}: expected a list of two or more thruster names")
        unknown = sorted(set(members) - set(names))
        if unknown or len(set(members)) != len(members):
            raise VesselError(
                f"failure_groups.{group}: unknown or repeated thruster(s) {unknown or members} "
                f"(vessel has {', '.join(names)})"
            )
        if str(group) in names:
            raise VesselError(f"failure_groups.{group}: a group may not take a thruster's name")
        groups.append((str(group), tuple(members)))
    return tuple(groups)


def _parse_waterline(given: Any) -> Waterline | None:
    """The optional ``waterline``: a list of [x, y] points (m, FRD about the CG)."""
    if given is None:
        return None
    try:
        points = np.array(given, dtype=float)
        return Waterline(points)
    except (TypeError, ValueError) as exc:
        raise VesselError(f"waterline: {exc}") from None


WIND_KEYS = tuple(f.name for f in fields(WindArea))


def _parse_wind(given: Any) -> WindArea | None:
    """The optional ``wind`` section (keys ``WIND_KEYS``, all needed)."""
    if given is None:
        return None
    if not isinstance(given, dict):
        raise VesselError(f"wind: expected a mapping with {', '.join(WIND_KEYS)}")
    unknown, missing = sorted(set(given) - set(WIND_KEYS)), [k for k in WIND_KEYS if k not in given]
    if unknown or missing:
        raise VesselError(f"wind: unknown key(s) {unknown}, missing {missing} (keys: {', '.join(WIND_KEYS)})")
    values = {}
    for key in WIND_KEYS:
        value = given[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise VesselError(f"wind.{key}: expected a number, got {value!r}")
        values[key] = float(value)
    try:
        return WindArea(**values)
    except ValueError as exc:
        raise VesselError(str(exc)) from None


def load_vessel(path: str | Path) -> Vessel:
    """Read and validate a vessel description YAML file."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise VesselError(f"cannot read vessel description {path}: {exc.strerror}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise VesselError(f"{path}: not valid YAML ({exc})") from None
    try:
        return parse_vessel(data)
    except VesselError as exc:
        raise VesselError(f"{path}: {exc}") from None


def load_vessel_file(vessel_file: str | Path) -> Vessel:
    """The nodes' ``vessel_file`` parameter: a description file, or empty for the default Cybership II."""
    return load_vessel(vessel_file or default_vessel_path())


def vessel_path(name: str) -> Path:
    """A vessel description shipped with this package, ``config/vessels/<name>.yaml`` (installed share/ or
    source tree)."""
    source = Path(__file__).resolve().parent.parent / "config" / "vessels" / f"{name}.yaml"
    if source.is_file():
        return source
    try:
        from ament_index_python.packages import get_package_share_directory

        return Path(get_package_share_directory("marine_common")) / "config" / "vessels" / f"{name}.yaml"
    except (ImportError, LookupError):
        return source


def default_vessel_path() -> Path:
    """The Cybership II description shipped with this package."""
    return vessel_path("cybership2")
