"""Decoding the graph's messages from their serialized CDR with the rosbags codec.

Why: rclpy turns every taken message into Python objects through its
generated C conversion, which builds each nested message twice (defaults,
then values); for nav_msgs/Odometry that is about 70-100 us per message on
this class of machine, against about 30 us for rosbags' generated decoder
of the same bytes. The nodes subscribe raw to their large inputs and decode
here; the result has the same field names as the rclpy message. Bytes that
do not decode are an input error, counted by the caller, not a crash.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from pathlib import Path
from typing import Any

from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from marine_common.ros.topics import Topic


def marine_msgs_dir() -> Path:
    """Directory of the installed marine_msgs .msg files."""
    from ament_index_python.packages import get_package_share_directory

    return Path(get_package_share_directory("marine_msgs")) / "msg"


@lru_cache(maxsize=1)
def typestore():
    """rosbags typestore of ROS 2 Jazzy plus marine_msgs (from the installed .msg files)."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types: dict[str, Any] = {}
    for path in sorted(marine_msgs_dir().glob("*.msg")):
        types.update(get_types_from_msg(path.read_text(encoding="utf-8"), f"marine_msgs/msg/{path.stem}"))
    store.register(types)
    return store


def decoder(topic: Topic) -> Callable[[bytes], Any]:
    """bytes -> message of ``topic``'s type; raises ValueError on bytes that do not decode."""
    decode, name = typestore().deserialize_cdr, topic.type_name

    def run(data: bytes) -> Any:
        try:
            return decode(data, name)
        except Exception as exc:  # the codec raises several kinds on truncated or garbled bytes
            raise ValueError(f"undecodable {name} ({len(data)} bytes): {exc}") from None

    return run


# A message decoded by rosbags' typestore: an object with the fields of the .msg definition (nested the
# same way), not an instance of the rclpy message class. What ``subscribe_decoded`` callbacks receive.
Decoded = Any


def subscribe_decoded(
    node: Any, topic: Topic, callback: Callable[[Decoded], None], reject: Callable[[str], None]
) -> Any:
    """A raw subscription to ``topic`` whose messages reach ``callback`` decoded by rosbags'
    typestore (``Decoded``: faster than rclpy's deserialization; ``reject`` gets errors)."""
    decode = decoder(topic)

    def on_raw(data: bytes) -> None:
        try:
            msg = decode(data)
        except ValueError as exc:
            reject(str(exc))
            return
        callback(msg)

    return node.create_subscription(topic.msg_class(), topic.name, on_raw, topic.qos(), raw=True)
