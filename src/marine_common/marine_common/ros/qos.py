"""QoS profiles of the graph's topics."""

from __future__ import annotations

from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Control-loop and analysis topics: reliable so that lockstep and the recorder
# lose nothing; a deep history so that a briefly slower reader (the recorder)
# is not overrun by a fast lockstep loop.
CONTROL_DEPTH = 1000


def control_qos(depth: int = CONTROL_DEPTH) -> QoSProfile:
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.VOLATILE,
    )


def diagnostics_qos() -> QoSProfile:
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)


def status_qos(depth: int = 10) -> QoSProfile:
    """A latched topic: the latest ``depth`` kept for a reader that joins later (a node's /diagnostics:
    ten, for the orchestrator waiting for the graph's endpoints to match); compatible with volatile
    readers."""
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=depth,
        reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL,
    )
