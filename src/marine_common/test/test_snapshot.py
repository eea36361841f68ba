"""marine_common.snapshot: a state out as plain leaves and back into an object built anew."""

from dataclasses import dataclass, field

import numpy as np
import pytest

from marine_common.snapshot import (
    LoopSnapshot,
    SnapshotError,
    check_snapshot,
    differing,
    restore_state,
    state_of,
    vessel_file_hash,
)
from marine_common.timed_events import TimedEvent  # a project dataclass, rebuilt from leaves


@dataclass
class Part:
    weights: np.ndarray = field(default_factory=lambda: np.zeros(3))
    count: int = 0


class Opaque:
    """Stands for a solver's C workspace."""


class Loop:
    SNAPSHOT_SKIP = ("constant",)

    def __init__(self) -> None:
        self.part = Part()
        self.shared = self.part  # one object reached twice
        self.rng = np.random.default_rng(7)
        self.previous: tuple[np.ndarray, tuple[int, ...]] | None = None
        self.held: TimedEvent | None = None
        self.sent: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self.names = {"a", "b"}
        self.history = [1.0, -np.inf]
        self.workspace = Opaque()
        self.constant = np.arange(5.0)
        self.on_tick = lambda: None  # code: left out

    def run(self, steps: int) -> None:
        for k in range(steps):
            self.part.weights += self.rng.normal(size=3)
            self.part.count += 1
            self.previous = (self.part.weights.copy(), (k, k + 1))
            self.held = TimedEvent(float(k), f"t{k}", "failed", tuple(self.part.weights.tolist()))
            self.sent = {k: (np.ones(2) * k, np.zeros(3))}
            self.names.add(f"n{k}")
            self.history.append(float(k))
            self.late = k  # an attribute the constructor does not make


def test_a_state_restored_into_a_fresh_object_goes_on_the_same():
    a = Loop()
    a.run(4)
    leaves = state_of(a, (Opaque,))
    assert ".constant" not in leaves and ".on_tick" not in leaves and not any("workspace" in k for k in leaves)
    assert leaves[".shared.="] == ".part"
    b = Loop()
    restore_state(b, leaves, (Opaque,))
    assert differing(leaves, state_of(b, (Opaque,))) == []
    assert b.shared is b.part and b.late == 3 and b.held == a.held
    a.run(3)
    b.run(3)
    assert differing(state_of(a, (Opaque,)), state_of(b, (Opaque,))) == []


def test_only_the_projects_dataclasses_are_rebuilt():
    a = Loop()
    a.run(1)
    leaves = state_of(a)
    leaves[".held.@"] = "os:system"
    with pytest.raises(SnapshotError, match="not the project's"):
        restore_state(Loop(), leaves)


def test_a_structure_the_target_lacks_is_refused_with_its_path():
    leaves = state_of(Loop())
    del leaves[".part.count"]
    with pytest.raises(SnapshotError, match=r"\.part\.count"):
        restore_state(Loop(), leaves)


def test_check_refuses_another_node_another_vessel_and_non_finite_state(tmp_path):
    vessel = tmp_path / "vessel.yaml"
    vessel.write_text("name: a\n")
    state = {".plant.state": np.zeros(6), ".bound": -np.inf}
    good = LoopSnapshot("marine_sim", 0, vessel_file_hash(str(vessel)), {"vessel_file": str(vessel)}, state)
    check_snapshot(good, "marine_sim", (".plant.state",))  # an infinity outside the physical state is fine
    with pytest.raises(SnapshotError, match="expected"):
        check_snapshot(good, "thrust_allocator", ())
    bad = LoopSnapshot("marine_sim", 0, good.vessel_hash, good.parameters, {".plant.state": np.full(6, np.nan)})
    with pytest.raises(SnapshotError, match=r"non-finite \.plant\.state"):
        check_snapshot(bad, "marine_sim", (".plant.state",))
    vessel.write_text("name: b\n")
    with pytest.raises(SnapshotError, match="another vessel"):
        check_snapshot(good, "marine_sim", ())
