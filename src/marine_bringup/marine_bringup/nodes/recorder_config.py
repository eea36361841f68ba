"""The recorder's configuration: every parameter with its default, written once.

The recorder declares its ROS parameters from :class:`RecorderConfig`'s
defaults and ``config/recorder.yaml`` repeats them for users (a test checks
that they agree).
"""

from __future__ import annotations

from dataclasses import dataclass

from marine_common.ros.topics import TOPICS


@dataclass(frozen=True)
class RecorderConfig:
    output: str = ""  # bag directory to create (must not exist); required
    topics: tuple[str, ...] = tuple(f"{t.name}:{t.type_name}" for t in TOPICS)  # "topic:pkg/msg/Type" to record
    progress_period: float = 1.0  # wall s between progress lines on stdout
    drain_time: float = 0.1  # wall s without messages that end the drain at shutdown
    queue_depth: int = 10000  # subscription history depth (messages per topic)
    # Bytes kept free on the bag's disk: below them recording stops while the bag can still be closed
    # (summary, index, metadata.yaml) and the run's report written.
    reserve_bytes: int = 16 * 1024 * 1024
    space_check_period: float = 0.1  # wall s between checks of the free space
    # Of the reserve, bytes held in a file beside the bag from its start, let go to close the bag when
    # a write fails (a disk filled faster than the checks); 0: none (bag_disk.py).
    ballast_bytes: int = 4 * 1024 * 1024
