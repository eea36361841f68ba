"""marine_msgs/LoopSnapshot to and from ``snapshot.LoopSnapshot``: every leaf exact (floats as float64,
integers as int64, text as text), the parameters as JSON (floats in their shortest exact form)."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from marine_common.ros.conversions import set_stamp, stamp_to_ns
from marine_common.snapshot import Leaf, LoopSnapshot
from marine_msgs.msg import LoopSnapshot as LoopSnapshotMsg

INT64 = (-(2**63), 2**63 - 1)


def fill_snapshot(msg: LoopSnapshotMsg, snap: LoopSnapshot) -> LoopSnapshotMsg:
    """``msg`` with ``snap`` in it (ValueError for a leaf the message cannot carry)."""
    set_stamp(msg.header.stamp, snap.t_ns)
    msg.node, msg.vessel_hash = snap.node, snap.vessel_hash
    msg.parameters_json = json.dumps(snap.parameters, allow_nan=True)
    kinds, dims, shape, floats, integers, texts = [], [], [], [], [], []
    for name, value in snap.state.items():
        kind, axes, numbers = _encode(name, value)
        kinds.append(kind)
        dims.append(len(axes))
        shape.extend(axes)
        if kind == LoopSnapshotMsg.TEXT:
            texts.append(value)
        elif kind == LoopSnapshotMsg.BIGINT:
            texts.append(str(value))
        elif kind in (LoopSnapshotMsg.FLOAT, LoopSnapshotMsg.COMPLEX):
            floats.append(numbers)
        elif kind != LoopSnapshotMsg.NONE:
            integers.append(numbers)
    msg.names = list(snap.state)
    msg.kinds, msg.dims, msg.shape = kinds, dims, shape
    msg.floats = np.concatenate(floats).tolist() if floats else []
    msg.integers = np.concatenate(integers).astype(np.int64).tolist() if integers else []
    msg.texts = texts
    return msg


def _encode(name: str, value: Leaf) -> tuple[int, list[int], np.ndarray | None]:
    if value is None:
        return LoopSnapshotMsg.NONE, [], None
    if isinstance(value, str):
        return LoopSnapshotMsg.TEXT, [], None
    if isinstance(value, bool):
        return LoopSnapshotMsg.BOOL, [], np.array([int(value)])
    if isinstance(value, int):
        if not INT64[0] <= value <= INT64[1]:
            return LoopSnapshotMsg.BIGINT, [], None
        return LoopSnapshotMsg.INT, [], np.array([value])
    if isinstance(value, float):
        return LoopSnapshotMsg.FLOAT, [], np.array([value])
    array = np.asarray(value)
    axes = list(array.shape)
    kind = array.dtype.kind
    if kind == "b":
        return LoopSnapshotMsg.BOOL, axes, array.astype(np.int64).ravel()
    if kind in "iu":
        return LoopSnapshotMsg.INT, axes, array.astype(np.int64).ravel()
    if kind == "c":
        return LoopSnapshotMsg.COMPLEX, axes, np.column_stack([array.real.ravel(), array.imag.ravel()]).ravel()
    return LoopSnapshotMsg.FLOAT, axes, array.astype(float).ravel()


class _Pools:
    """The message's number and text arrays, read in order (``snapshot_of``)."""

    def __init__(self, msg: Any) -> None:
        self.pools = {
            "shape": list(msg.shape),
            "floats": np.asarray(msg.floats, dtype=float),
            "integers": np.asarray(msg.integers, dtype=np.int64),
            "texts": list(msg.texts),
        }
        self.at = dict.fromkeys(self.pools, 0)

    def take(self, pool: str, count: int) -> Any:
        source, start = self.pools[pool], self.at[pool]
        if start + count > len(source):
            raise ValueError(f"{pool}: {len(source)} entries, the leaves need more")
        self.at[pool] = start + count
        return source[start : start + count]

    def leaf(self, name: str, kind: int, ndim: int) -> Leaf:
        axes = [int(a) for a in self.take("shape", int(ndim))]
        size, scalar = math.prod(axes), ndim == 0
        if kind == LoopSnapshotMsg.NONE:
            return None
        if kind == LoopSnapshotMsg.TEXT:
            return self.take("texts", 1)[0]
        if kind == LoopSnapshotMsg.BIGINT:
            digits = self.take("texts", 1)[0]
            try:
                return int(digits)
            except ValueError:
                raise ValueError(f"{name}: {digits!r} is not an integer") from None
        if kind == LoopSnapshotMsg.BOOL:
            values = self.take("integers", size)
            return bool(values[0]) if scalar else values.astype(bool).reshape(axes)
        if kind == LoopSnapshotMsg.INT:
            values = self.take("integers", size)
            return int(values[0]) if scalar else values.reshape(axes)
        if kind == LoopSnapshotMsg.FLOAT:
            values = self.take("floats", size)
            return float(values[0]) if scalar else values.reshape(axes)
        if kind == LoopSnapshotMsg.COMPLEX:
            pairs = self.take("floats", 2 * size).reshape(-1, 2)
            return (pairs[:, 0] + 1j * pairs[:, 1]).reshape(axes)
        raise ValueError(f"{name}: unknown kind {kind}")

    def check_used(self) -> None:
        for pool, source in self.pools.items():
            if self.at[pool] != len(source):
                raise ValueError(f"{pool}: {len(source) - self.at[pool]} entries left over")


def snapshot_of(msg: Any) -> LoopSnapshot:
    """The snapshot a message carries (ValueError naming what is malformed)."""
    names, kinds, dims = list(msg.names), list(msg.kinds), list(msg.dims)
    if not (len(names) == len(kinds) == len(dims)):
        raise ValueError(f"{len(names)} names, {len(kinds)} kinds and {len(dims)} dims: one each per leaf")
    try:
        parameters = json.loads(msg.parameters_json)
    except ValueError as exc:
        raise ValueError(f"parameters_json: {exc}") from None
    if not isinstance(parameters, dict):
        raise ValueError("parameters_json: expected a JSON object")
    pools = _Pools(msg)
    state = {name: pools.leaf(name, kind, ndim) for name, kind, ndim in zip(names, kinds, dims, strict=True)}
    pools.check_used()
    return LoopSnapshot(msg.node, stamp_to_ns(msg.header.stamp), msg.vessel_hash, parameters, state)


class SnapshotPublisher:
    """A loop node's /snapshot/<node>: its loop's snapshot at each cut on the ``period_s`` grid of
    sim time (steps whose time is a multiple of it); ``period_s`` 0: none. Counted in the node's
    published messages; a snapshot that cannot be stated is an event, never an exception."""

    def __init__(self, node: Any, health: Any, topic: Any, period_s: float) -> None:
        self._health = health
        self._pub = health.publisher(topic) if period_s > 0.0 else None
        self.period_ns = round(period_s * 1e9)
        self._msg = LoopSnapshotMsg()
        self._last_ns = -1  # the last cut published: a step answered twice (a repeated status) is one cut

    def due(self, step_ns: int) -> bool:
        return self._pub is not None and step_ns > self._last_ns and step_ns >= 0 and step_ns % self.period_ns == 0

    def publish(self, step_ns: int, take: Any) -> None:
        """``take(step_ns)``'s snapshot out, if the cut after ``step_ns`` is on the grid."""
        if not self.due(step_ns):
            return
        self._last_ns = step_ns
        try:
            self._pub.publish(fill_snapshot(self._msg, take(step_ns)))
        except ValueError as exc:  # SnapshotError or a leaf the message cannot carry
            self._health.event("snapshots_failed", f"snapshot after t = {step_ns / 1e9:.3f} s not taken: {exc}")
