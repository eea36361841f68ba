"""Reading what a damaged bag holds, and rewriting it whole.

A recorder killed by -9, or a full disk, leaves an MCAP file without its
summary and footer (and the rosbag2 directory without ``metadata.yaml``):
the indexed readers refuse it ("File end magic is invalid"). Its records up
to the cut are still sound. ``recover`` reads them in order with mcap's
streaming reader and stops at the first incomplete record; ``reindex``
writes what was recovered as a new, closed bag (summary, index and
metadata.yaml), as ``ros2 bag reindex`` does for rosbag2.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from marine_common.ros.cdr import typestore


class BagError(ValueError):
    """Not a bag, or nothing in it can be read."""


@dataclass
class Recovery:
    """What a streaming read of a bag's MCAP file found."""

    path: Path
    closed: bool  # the file ended with its footer (a finished recording)
    reason: str  # why the read stopped early ("" when closed)
    topics: dict[int, tuple[str, str]] = field(default_factory=dict)  # channel id -> (topic, type name)
    messages: list[tuple[int, int, bytes]] = field(default_factory=list)  # (channel id, log time ns, CDR)
    bytes_read: int = 0
    size: int = 0

    def summary(self) -> str:
        if self.closed:
            return f"{self.path.name}: closed, {len(self.messages)} messages"
        return (
            f"{self.path.name} was not closed ({self.reason}): recovered {len(self.messages)} messages from "
            f"the first {self.bytes_read} of {self.size} bytes"
        )

    def as_dict(self) -> dict[str, Any]:
        return {
            "closed": self.closed,
            "reason": self.reason,
            "recovered_messages": len(self.messages),
            "bytes_read": self.bytes_read,
            "size": self.size,
        }


def mcap_file(bag_dir: Path) -> Path:
    files = sorted(Path(bag_dir).glob("*.mcap"))
    if len(files) != 1:
        raise BagError(f"{bag_dir}: expected one .mcap file, found {len(files)}")
    return files[0]


def recover(bag_dir: str | Path) -> Recovery:
    """Every complete record of the bag's MCAP file, in file order."""
    from mcap.records import Channel, Footer, Message, Schema
    from mcap.stream_reader import StreamReader

    path = mcap_file(Path(bag_dir))
    schemas: dict[int, str] = {}
    out = Recovery(path, closed=False, reason="", size=path.stat().st_size)
    with open(path, "rb") as stream:
        try:
            for record in StreamReader(stream, skip_magic=False, emit_chunks=False).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record.name
                elif isinstance(record, Channel):
                    out.topics[record.id] = (record.topic, schemas.get(record.schema_id, ""))
                elif isinstance(record, Message):
                    if record.channel_id in out.topics:
                        out.messages.append((record.channel_id, record.log_time, bytes(record.data)))
                elif isinstance(record, Footer):
                    out.closed = True
                out.bytes_read = stream.tell()
        except Exception as exc:  # a cut record fails in several ways (EndOfFile, struct.error, CRC, ...)
            out.reason = f"{type(exc).__name__} {exc}".strip()
    if not out.closed and not out.reason:
        out.reason = "no footer"
    if not out.topics:
        raise BagError(f"{path}: no readable channel ({out.reason or 'empty'})")
    return out


def recovered_messages(recovery: Recovery, topics: tuple[str, ...] | None = None) -> dict[str, list[tuple[int, Any]]]:
    """{topic: [(log time ns, decoded message), ...]} like ``bag.read_bag``; undecodable bytes are skipped."""
    store = typestore()
    out: dict[str, list[tuple[int, Any]]] = defaultdict(list)
    for channel, log_time, data in recovery.messages:
        topic, type_name = recovery.topics[channel]
        if topics is not None and topic not in topics:
            continue
        try:
            out[topic].append((log_time, store.deserialize_cdr(data, type_name)))
        except Exception:  # the codec raises several kinds on bytes that do not decode
            continue
    return dict(out)


def reindex(bag_dir: str | Path, out_dir: str | Path) -> Recovery:
    """Write what ``bag_dir`` holds as a new, closed rosbag2 directory ``out_dir`` (must not exist)."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    recovery = recover(bag_dir)
    out_dir = Path(out_dir)
    if out_dir.exists():
        raise BagError(f"{out_dir} exists: give a new folder for the rewritten bag")
    store = typestore()
    writer = Writer(out_dir, version=9, storage_plugin=StoragePlugin.MCAP)
    writer.open()
    try:
        connections = {
            channel: writer.add_connection(topic, type_name, typestore=store)
            for channel, (topic, type_name) in recovery.topics.items()
        }
        for channel, log_time, data in recovery.messages:
            writer.write(connections[channel], log_time, data)
    finally:
        writer.close()
    return recovery
