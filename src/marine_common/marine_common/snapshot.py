"""A loop's state as plain numbers and text, and back: what a consequence analysis restarts from.

``state_of(obj)`` walks an object's attributes (dataclasses, plain objects,
slots, lists, tuples, dicts, sets, numpy arrays and random generators) and
returns its leaves by path: None, bool, int, float, str, or a numeric array.
Containers add their length (``.#``) or keys (``.keys``), dataclass objects
their class (``.@``), so that what a fresh object lacks (a held measurement,
a previous solution) can be rebuilt. ``restore_state(obj, leaves)`` writes
the leaves back into an object built the same way (from the same
parameters), in place.

What the walk leaves out, and why:
- functions, methods, classes and modules: code, not state;
- objects of the ``opaque`` classes (a solver's C workspace): the object
  that owns one states what of it matters with ``snapshot_extra() -> dict``
  and takes it back with ``restore_extra(dict)``;
- attributes a class lists in ``SNAPSHOT_SKIP``: built from the parameters
  and never changed, so the restore target has them already.

A restore that meets a structure it cannot fill (an object where the target
has another, a class outside the project) raises SnapshotError naming the
path; the target is then half written and must be dropped, which is why the
targets are always built fresh for the purpose.
"""

from __future__ import annotations

import ast
import dataclasses
import enum
import hashlib
import importlib
import math
import types
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from marine_common.configs import as_parameters

Leaf = None | bool | int | float | str | np.ndarray
SKIP_ATTRIBUTE = "SNAPSHOT_SKIP"  # a class's tuple of attribute names the walk leaves out
# Only the project's dataclasses are rebuilt from a snapshot (it may come from a topic).
PROJECT_PACKAGES = ("marine_common", "marine_sim", "ship_controller", "thrust_allocator", "marine_bringup")


class SnapshotError(ValueError):
    """A snapshot that cannot be taken or restored as stated (the path names where)."""


def _is_code(value: Any) -> bool:
    if isinstance(value, (types.FunctionType, types.MethodType, types.BuiltinFunctionType, types.ModuleType, type)):
        return True
    return callable(value) and not dataclasses.is_dataclass(value) and not hasattr(value, "__dict__")


def _attributes(obj: Any) -> dict[str, Any]:
    """An object's own attributes (``__dict__`` and every ``__slots__`` of its classes), code and
    ``SNAPSHOT_SKIP`` names left out."""
    names: dict[str, Any] = dict(vars(obj)) if hasattr(obj, "__dict__") else {}
    skip: set[str] = set()
    for cls in type(obj).__mro__:
        skip.update(getattr(cls, SKIP_ATTRIBUTE, ()))
        for slot in getattr(cls, "__slots__", ()):
            if slot not in names and slot not in ("__dict__", "__weakref__") and hasattr(obj, slot):
                names[slot] = getattr(obj, slot)
    return {k: v for k, v in names.items() if k not in skip and not _is_code(v)}


def _key(key: Any, path: str) -> str:
    if isinstance(key, bool) or not isinstance(key, (str, int, tuple)):
        raise SnapshotError(f"{path}: a key of type {type(key).__name__} cannot be stated")
    return repr(key)


def state_of(obj: Any, opaque: tuple[type, ...] = ()) -> dict[str, Leaf]:
    """Every leaf of ``obj`` by path (module docstring)."""
    leaves: dict[str, Leaf] = {}
    _Walk(leaves, opaque).walk(obj, "")
    return leaves


class _Walk:
    """One walk: an object met again (shared, as a network held by two parts) is stated once, at the
    first path, and the later paths say where (``.=``)."""

    def __init__(self, leaves: dict[str, Leaf], opaque: tuple[type, ...]) -> None:
        self.leaves, self.opaque = leaves, opaque
        self.seen: dict[int, tuple[str, Any]] = {}  # id -> (first path, the object: kept, so no id is reused)

    def walk(self, value: Any, path: str) -> None:
        if isinstance(value, (list, dict, set)) or (
            not isinstance(value, (tuple, frozenset, np.ndarray, np.generic, enum.Enum, bool, int, float, str))
            and value is not None
            and (hasattr(value, "__dict__") or hasattr(type(value), "__slots__"))
        ):
            first = self.seen.get(id(value))
            if first is not None:
                self.leaves[path + ".="] = first[0]
                return
            self.seen[id(value)] = (path, value)
        _walk(value, path, self.leaves, self.opaque, self)


def _scalar(value: Any, path: str) -> tuple[bool, Leaf]:
    """(whether ``value`` is a leaf, the leaf)."""
    if value is None or isinstance(value, (bool, int, float, str)):
        return True, value
    if isinstance(value, enum.Enum):
        return True, value.name
    if isinstance(value, np.generic):
        return True, value.item()
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "biufc":
            raise SnapshotError(f"{path}: an array of dtype {value.dtype} cannot be stated")
        return True, value.copy()
    return False, None


def _walk(value: Any, path: str, leaves: dict[str, Leaf], opaque: tuple[type, ...], walk: _Walk) -> None:
    leaf, stated = _scalar(value, path)
    if leaf:
        leaves[path] = stated
    elif isinstance(value, np.random.Generator):
        walk.walk(value.bit_generator.state, path + ".rng")
    elif opaque and isinstance(value, opaque):
        return
    elif isinstance(value, (list, tuple)):
        leaves[path + ".#"] = len(value)
        for i, item in enumerate(value):
            walk.walk(item, f"{path}[{i}]")
    elif isinstance(value, (set, frozenset)):
        leaves[path + ".set"] = repr(sorted(_key(k, path) for k in value))  # literals: names, numbers
    elif isinstance(value, dict):
        leaves[path + ".keys"] = repr([_key(k, path) for k in value])
        for k, item in value.items():
            walk.walk(item, f"{path}{{{_key(k, path)}}}")
    else:
        _walk_object(value, path, leaves, walk)


def _walk_object(value: Any, path: str, leaves: dict[str, Leaf], walk: _Walk) -> None:
    if dataclasses.is_dataclass(value):
        leaves[path + ".@"] = f"{type(value).__module__}:{type(value).__qualname__}"
    for name, item in _attributes(value).items():
        walk.walk(item, f"{path}.{name}")
    extra = getattr(value, "snapshot_extra", None)
    if extra is not None:
        for name, item in extra().items():
            walk.walk(item, f"{path}.+{name}")


def restore_state(obj: Any, leaves: dict[str, Leaf], opaque: tuple[type, ...] = ()) -> None:
    """Write ``leaves`` (``state_of`` of an object built as ``obj`` was) into ``obj`` (module docstring)."""
    _assign(obj, "", _Leaves(leaves), opaque)


class _Leaves(dict):
    """The snapshot's leaves, with the attribute names under each object path (an attribute the
    source set after its construction is one the fresh target lacks)."""

    def __init__(self, leaves: dict[str, Leaf]) -> None:
        super().__init__(leaves)
        self.attributes: dict[str, set[str]] = {}
        for key in leaves:
            for i, ch in enumerate(key):
                if ch == "." and i + 1 < len(key) and (key[i + 1].isalpha() or key[i + 1] == "_"):
                    end = i + 1
                    while end < len(key) and key[end] not in ".[{":
                        end += 1
                    self.attributes.setdefault(key[:i], set()).add(key[i + 1 : end])


_MARKS = {"set", "keys", "rng"}  # the walk's own suffixes, not attribute names


def _assign(obj: Any, path: str, leaves: _Leaves, opaque: tuple[type, ...]) -> None:
    """Set each attribute of ``obj`` from ``leaves`` (in place where it is an object)."""
    present = _attributes(obj)
    for name, current in present.items():
        new = _value(current, f"{path}.{name}", leaves, opaque)
        if new is not current:
            object.__setattr__(obj, name, new)  # frozen dataclasses too: the target is built for this
    for name in leaves.attributes.get(path, set()) - set(present) - _MARKS:
        object.__setattr__(obj, name, _rebuild(f"{path}.{name}", leaves))
    extra = getattr(obj, "restore_extra", None)
    if extra is not None:
        prefix = f"{path}.+"
        names = {k[len(prefix) :].split("[")[0].split(".")[0] for k in leaves if k.startswith(prefix)}
        extra({name: _rebuild(prefix + name, leaves) for name in names})


def _value(current: Any, path: str, leaves: dict[str, Leaf], opaque: tuple[type, ...]) -> Any:
    """The restored value of what is now ``current`` at ``path``."""
    if path + ".=" in leaves or (opaque and isinstance(current, opaque)):
        return current  # shared: restored at its first path (the target shares it as the source did)
    if isinstance(current, np.random.Generator):
        current.bit_generator.state = _rebuild(path + ".rng", leaves)
        return current
    if path in leaves:  # a leaf (or None) in the snapshot
        return _leaf(current, leaves[path])
    if current is None or _scalar(current, path)[0]:
        return _rebuild(path, leaves)  # None (or a leaf) in the target, a structure in the snapshot
    if isinstance(current, (list, tuple)):
        return _sequence(current, path, leaves, opaque)
    if isinstance(current, (set, frozenset)):
        return type(current)(_set_items(_need(leaves, path + ".set")))
    if isinstance(current, dict):
        return _mapping(current, path, leaves, opaque)
    if path + ".@" in leaves and leaves[path + ".@"] != f"{type(current).__module__}:{type(current).__qualname__}":
        return _rebuild(path, leaves)  # another dataclass in the snapshot
    _assign(current, path, leaves, opaque)
    return current


def _leaf(current: Any, given: Leaf) -> Any:
    if isinstance(current, np.ndarray) and isinstance(given, np.ndarray):
        if current.flags.writeable and current.shape == given.shape and current.dtype == given.dtype:
            current[...] = given  # in place: views of it elsewhere stay views
            return current
        return given.copy()
    if isinstance(current, enum.Enum) and isinstance(given, str):
        return type(current)[given]
    if isinstance(current, np.generic) and given is not None:
        return type(current)(given)
    return _copy(given)


def _sequence(current: list | tuple, path: str, leaves: dict[str, Leaf], opaque: tuple[type, ...]) -> Any:
    count = _need(leaves, path + ".#")
    if count == len(current):
        items = [_value(item, f"{path}[{i}]", leaves, opaque) for i, item in enumerate(current)]
    else:
        items = [_rebuild(f"{path}[{i}]", leaves) for i in range(count)]
    if isinstance(current, list):
        current[:] = items
        return current
    return type(current)(*items) if hasattr(current, "_fields") else tuple(items)


def _mapping(current: dict, path: str, leaves: dict[str, Leaf], opaque: tuple[type, ...]) -> dict:
    keys = ast.literal_eval(_need(leaves, path + ".keys"))
    if keys == [_key(k, path) for k in current]:
        for k in list(current):
            current[k] = _value(current[k], f"{path}{{{_key(k, path)}}}", leaves, opaque)
    else:
        rebuilt = {ast.literal_eval(k): _rebuild(f"{path}{{{k}}}", leaves) for k in keys}
        current.clear()
        current.update(rebuilt)
    return current


def _need(leaves: dict[str, Leaf], path: str) -> Any:
    if path not in leaves:
        raise SnapshotError(f"{path}: not in the snapshot (the loop's structure differs)")
    return leaves[path]


def _set_items(text: str) -> list[Any]:
    return [ast.literal_eval(k) for k in ast.literal_eval(text)]


def _copy(value: Leaf) -> Leaf:
    return value.copy() if isinstance(value, np.ndarray) else value


def _rebuild(path: str, leaves: dict[str, Leaf]) -> Any:
    """The value at ``path`` from the leaves alone: a leaf, a tuple, a dict or a project dataclass."""
    if path in leaves:
        return _copy(leaves[path])
    if path + ".#" in leaves:
        return tuple(_rebuild(f"{path}[{i}]", leaves) for i in range(leaves[path + ".#"]))
    if path + ".set" in leaves:
        return set(_set_items(leaves[path + ".set"]))
    if path + ".keys" in leaves:
        return {
            ast.literal_eval(k): _rebuild(f"{path}{{{k}}}", leaves) for k in ast.literal_eval(leaves[path + ".keys"])
        }
    if path + ".@" in leaves:
        cls = _project_dataclass(leaves[path + ".@"], path)
        fields = {f.name: _rebuild(f"{path}.{f.name}", leaves) for f in dataclasses.fields(cls) if f.init}
        return cls(**fields)
    if path.endswith(".rng"):
        raise SnapshotError(f"{path}: no generator state in the snapshot")
    raise SnapshotError(f"{path}: not in the snapshot (the loop's structure differs)")


def _project_dataclass(name: str, path: str) -> type:
    module, _, qualname = name.partition(":")
    if module.split(".")[0] not in PROJECT_PACKAGES:
        raise SnapshotError(f"{path}: class {name} is not the project's")
    cls: Any = importlib.import_module(module)
    for part in qualname.split("."):
        cls = getattr(cls, part, None)
    if not (isinstance(cls, type) and dataclasses.is_dataclass(cls)):
        raise SnapshotError(f"{path}: {name} is not a dataclass")
    return cls


def differing(a: dict[str, Leaf], b: dict[str, Leaf]) -> list[str]:
    """The paths whose leaves differ (NaN equal to NaN), or that only one has; sorted."""
    out = set(a) ^ set(b)
    for path in set(a) & set(b):
        x, y = a[path], b[path]
        if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
            same = (
                isinstance(x, np.ndarray)
                and isinstance(y, np.ndarray)
                and x.shape == y.shape
                and np.array_equal(x, y, equal_nan=x.dtype.kind == "f" and y.dtype.kind == "f")
            )
        elif isinstance(x, float) and isinstance(y, float):
            same = x == y or (math.isnan(x) and math.isnan(y))
        else:
            same = type(x) is type(y) and x == y
        if not same:
            out.add(path)
    return sorted(out)


@dataclass(frozen=True)
class LoopSnapshot:
    """One node's loop at step ``t_ns`` of the cut (docs/consequence.md): plain numbers and text."""

    node: str  # the graph node whose loop it is
    t_ns: int  # the step the cut follows (ns): the loop has taken every message of it, none of the next
    vessel_hash: str  # ``vessel_file_hash`` of the vessel file the loop was built from
    parameters: dict[str, Any]  # the parameters in force, as the node's YAML takes them
    state: dict[str, Leaf]  # ``state_of`` the loop


def vessel_file_hash(vessel_file: str) -> str:
    """The identity of a vessel file (its bytes' SHA-256, 16 hex digits); "" the default vessel."""
    from marine_common.vessel import default_vessel_path

    data = Path(vessel_file or default_vessel_path()).read_bytes()
    return hashlib.sha256(data).hexdigest()[:16]


def take_snapshot(loop: Any, node: str, t_ns: int, opaque: tuple[type, ...] = ()) -> LoopSnapshot:
    """``loop``'s snapshot (its ``config`` as the parameters, the rest as state; the loop's class
    lists ``config`` in ``SNAPSHOT_SKIP``)."""
    config = loop.config
    vessel_file = getattr(config, "vessel_file", None)  # a model-free controller has none
    identity = "" if vessel_file is None else vessel_file_hash(vessel_file)
    return LoopSnapshot(node, int(t_ns), identity, as_parameters(config), state_of(loop, opaque))


def check_snapshot(snapshot: LoopSnapshot, node: str, finite: tuple[str, ...]) -> None:
    """SnapshotError unless ``snapshot`` is ``node``'s, of the vessel file its parameters name as it is
    now, with every leaf under the ``finite`` paths finite (the physical state; other leaves may
    hold infinities on purpose, a bound not yet known)."""
    if snapshot.node != node:
        raise SnapshotError(f"a snapshot of {snapshot.node!r} where {node!r} was expected")
    if "vessel_file" not in snapshot.parameters:
        if snapshot.vessel_hash:
            raise SnapshotError(f"{node}: a vessel hash without a vessel file")
    else:
        _check_vessel(snapshot, node)
    for path, value in snapshot.state.items():
        if path.startswith(finite) and not _finite(value):
            raise SnapshotError(f"{node}: non-finite {path}")


def _check_vessel(snapshot: LoopSnapshot, node: str) -> None:
    try:
        now = vessel_file_hash(str(snapshot.parameters["vessel_file"]))
    except OSError as exc:
        raise SnapshotError(f"{node}: vessel file not readable: {exc}") from None
    if now != snapshot.vessel_hash:
        raise SnapshotError(f"{node}: from another vessel (hash {snapshot.vessel_hash}, the file now {now})")


def _finite(value: Leaf) -> bool:
    if isinstance(value, np.ndarray):
        return value.dtype.kind not in "fc" or bool(np.isfinite(value).all())
    return not isinstance(value, float) or math.isfinite(value)


def restored(cls: type, config_class: type, snapshot: LoopSnapshot, opaque: tuple[type, ...] = (), prepare=None):
    """A new ``cls`` built from the snapshot's parameters, ``prepare(loop, snapshot)`` (the structure
    its state needs, e.g. a reconfiguration), then its state restored."""
    from marine_common.configs import from_mapping

    loop = cls(from_mapping(config_class, snapshot.parameters))
    if prepare is not None:
        prepare(loop, snapshot)
    restore_state(loop, snapshot.state, opaque)
    return loop


def with_leaves(snapshot: LoopSnapshot, values: dict[str, Leaf]) -> LoopSnapshot:
    """``snapshot`` with each path of ``values`` set to that leaf, what was under it before dropped
    (a held message made None: its fields go)."""
    under = tuple(p + mark for p in values for mark in (".", "[", "{"))
    state = {k: v for k, v in snapshot.state.items() if k not in values and not k.startswith(under)}
    return dataclasses.replace(snapshot, state={**state, **values})


def leaf_value(snapshot: LoopSnapshot, path: str) -> Any:
    """The value at ``path`` of the snapshot's state, rebuilt from its leaves."""
    return _rebuild(path, _Leaves(snapshot.state))
