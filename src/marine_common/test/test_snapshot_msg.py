"""marine_msgs/LoopSnapshot: every kind of leaf through the message exactly; a malformed one refused."""

import numpy as np
import pytest

from marine_common.ros.snapshot_msg import fill_snapshot, snapshot_of
from marine_common.snapshot import LoopSnapshot, differing
from marine_msgs.msg import LoopSnapshot as LoopSnapshotMsg

STATE = {
    ".none": None,
    ".flag": True,
    ".count": -7,
    ".big": 2**127 + 12345,  # a PCG64 generator's state word
    ".x": 0.1 + 0.2,
    ".inf": -np.inf,
    ".name": "auto_position",
    ".matrix": np.arange(6.0).reshape(2, 3) / 7.0,
    ".mask": np.array([True, False, True]),
    ".steps": np.array([[1, 2], [3, 4]], dtype=np.int64),
    ".complex": np.array([1 + 2j, -0.5j]),
    ".empty": np.zeros((0, 2)),
}


def snapshot() -> LoopSnapshot:
    return LoopSnapshot("marine_sim", 20_000_000_000, "0123456789abcdef", {"dt": 0.01, "mode": "lockstep"}, STATE)


def test_every_leaf_comes_back_exactly():
    back = snapshot_of(fill_snapshot(LoopSnapshotMsg(), snapshot()))
    assert (back.node, back.t_ns, back.vessel_hash, back.parameters) == (
        "marine_sim",
        20_000_000_000,
        "0123456789abcdef",
        {"dt": 0.01, "mode": "lockstep"},
    )
    assert differing(back.state, STATE) == []
    assert back.state[".big"] == 2**127 + 12345 and back.state[".matrix"].shape == (2, 3)


@pytest.mark.parametrize(
    ("spoil", "why"),
    [
        (lambda m: setattr(m, "kinds", list(m.kinds)[:-1]), "one each per leaf"),
        (lambda m: setattr(m, "floats", list(m.floats)[:-1]), "floats"),
        (lambda m: setattr(m, "integers", [*m.integers, 1]), "left over"),
        (lambda m: setattr(m, "parameters_json", "[1, 2]"), "JSON object"),
        (lambda m: setattr(m, "parameters_json", "{"), "parameters_json"),
        (lambda m: setattr(m, "kinds", [9] * len(m.kinds)), "unknown kind"),
    ],
)
def test_a_malformed_message_is_refused_with_what_is_wrong(spoil, why):
    msg = fill_snapshot(LoopSnapshotMsg(), snapshot())
    spoil(msg)
    with pytest.raises(ValueError, match=why):
        snapshot_of(msg)
