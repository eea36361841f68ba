"""The recorder's configuration: every parameter with its default, written once.

Each field is a ``param``: its default and its description. The recorder
declares its ROS parameters from them, and ``config/recorder.yaml`` is
written from them (``scripts/write_parameter_files.py``; a test checks it).
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.configs import param
from marine_common.ros.topics import TOPICS


@dataclass(frozen=True)
class RecorderConfig:
    """recorder parameters: every topic of the graph into an MCAP bag."""

    output: str = param("", "Bag directory to create (must not exist); required")
    topics: tuple[str, ...] = param(tuple(f"{t.name}:{t.type_name}" for t in TOPICS), "topic:type entries to record")
    progress_period: float = param(1.0, "Wall seconds between progress lines")
    drain_time: float = param(0.1, "Wall seconds without messages that end the drain at shutdown")
    queue_depth: int = param(10000, "Subscription history depth (messages per topic)")
    reserve_bytes: int = param(
        16 * 1024 * 1024,
        "Bytes kept free on the bag's disk: below them recording stops while the bag can still be closed "
        "(summary, index, metadata.yaml) and the run's report written",
    )
    space_check_period: float = param(0.1, "Wall seconds between free-space checks")
    ballast_bytes: int = param(
        4 * 1024 * 1024,
        "Bytes of the reserve held in a file beside the bag from its start, let go to close it when a write "
        "fails (a disk filled faster than the checks); 0: none (bag_disk.py)",
    )
