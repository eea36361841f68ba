"""The live view's pure parts: schemas from the installed definitions, the frames of the 3D view,
the address option and the layout file."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from marine_common.ros.topics import TOPICS
from marine_operator.live_view.ros2_schema import SEPARATOR, ros2msg_schema
from marine_operator.live_view.server import parse_address
from marine_operator.live_view.vessel_scene import ROOT_FRAME, VesselScene

ROOT = Path(__file__).resolve().parents[3]
LAYOUTS = (ROOT / "config" / "foxglove" / "marine_live_view.json", ROOT / "config" / "foxglove" / "marine_pilot.json")


@pytest.mark.parametrize("topic", TOPICS, ids=lambda t: t.name)
def test_the_schema_decodes_what_rclpy_serializes(topic):
    """Each registry type's schema, read by the mcap ROS 2 decoder, decodes rclpy's own CDR."""
    from mcap.records import Schema
    from mcap_ros2.decoder import DecoderFactory
    from rclpy.serialization import serialize_message

    text = ros2msg_schema(topic.type_name)
    assert text.count(f"\n{SEPARATOR}\nMSG: ") == text.count("MSG: ")  # each used type once, after its line
    used = [line[5:] for line in text.splitlines() if line.startswith("MSG: ")]
    assert len(used) == len(set(used)) and topic.type_name not in used
    msg = topic.msg_class()()
    if hasattr(msg, "header"):
        msg.header.frame_id = "base_link_frd"
        msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 345
    decode = DecoderFactory().decoder_for(
        "cdr", Schema(id=1, name=topic.type_name, encoding="ros2msg", data=text.encode())
    )
    decoded = decode(serialize_message(msg))
    if hasattr(msg, "header"):
        assert (decoded.header.frame_id, decoded.header.stamp.sec, decoded.header.stamp.nanosec) == (
            "base_link_frd",
            12,
            345,
        )


def _decoded(message):
    """A foxglove message read back through its protobuf schema (the mcap protobuf decoder)."""
    from mcap.records import Schema
    from mcap_protobuf.decoder import DecoderFactory

    schema = message.get_schema()
    return DecoderFactory().decoder_for(
        "protobuf", Schema(id=1, name=schema.name, encoding=schema.encoding, data=schema.data)
    )(message.encode())


def _rotate(q, v):
    x, y, z, w = q
    u = np.array([x, y, z])
    v = np.asarray(v, dtype=float)
    return v + 2.0 * np.cross(u, np.cross(u, v) + w * v)


def _in_world(tfs, frame: str, point) -> np.ndarray:
    """A point of ``frame`` in the root frame, through the chain of transforms (child -> parent)."""
    by_child = {t.child_frame_id: t for t in tfs}
    p = np.asarray(point, dtype=float)
    while frame != ROOT_FRAME:
        t = by_child[frame]
        q = (t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w)
        p = _rotate(q, p) + np.array([t.translation.x, t.translation.y, t.translation.z])
        frame = t.parent_frame_id
    return p


@pytest.mark.parametrize("psi_deg", [0.0, 30.0, 90.0, -135.0])
def test_the_ship_seen_from_above_is_north_up_and_not_mirrored(psi_deg):
    """world is east-north-up: the bow points along the heading (north = +y, east = +x), starboard is
    to its right seen from above (z up), and a thruster sits where the body puts it."""
    scene = VesselScene(("bow",), np.array([[1.0, 0.5]]))
    north, east, psi = 3.0, -2.0, math.radians(psi_deg)
    tfs = list(_decoded(scene.static_transforms()).transforms)
    tfs += list(_decoded(scene.pose_transform(0, (north, east, psi))).transforms)
    centre = _in_world(tfs, "base_link_frd", (0.0, 0.0, 0.0))
    assert np.allclose(centre, [east, north, 0.0])
    bow = _in_world(tfs, "base_link_frd", (1.0, 0.0, 0.0)) - centre
    assert np.allclose(bow, [math.sin(psi), math.cos(psi), 0.0])  # heading clockwise from north
    starboard = _in_world(tfs, "base_link_frd", (0.0, 1.0, 0.0)) - centre
    assert np.cross(bow, starboard)[2] < 0  # right of the bow, seen from above: not mirrored
    down = _in_world(tfs, "base_link_frd", (0.0, 0.0, 1.0)) - centre
    assert np.allclose(down, [0.0, 0.0, -1.0])
    thruster = _in_world(tfs, "thruster/bow", (0.0, 0.0, 0.0)) - centre
    assert np.allclose(thruster, 1.0 * bow + 0.5 * starboard)


def test_the_scene_draws_one_arrow_per_thruster_along_its_force():
    from marine_common.drawing import ARROW_M_PER_N, hull_outline
    from marine_common.frames import quaternion_to_yaw

    scene = VesselScene(("a", "b", "c"), np.array([[1.0, 0.0], [-0.5, 0.1], [-0.5, -0.1]]))
    (entity,) = _decoded(scene.scene(5, np.array([[0.0, 2.0], [0.0, 0.0], [-1.0, 0.5]]))).entities
    assert (entity.frame_id, entity.frame_locked, entity.timestamp.nanos) == ("base_link_frd", True, 5)
    (hull,) = entity.lines
    assert len(hull.points) == len(hull_outline()) - 1  # a closed loop, its first point not repeated
    first, second = entity.arrows  # "b" has no force: no arrow
    for arrow, (lx, ly), (fx, fy) in ((first, (1.0, 0.0), (0.0, 2.0)), (second, (-0.5, -0.1), (-1.0, 0.5))):
        assert (arrow.pose.position.x, arrow.pose.position.y) == (lx, ly)
        q = arrow.pose.orientation
        assert math.isclose(quaternion_to_yaw(q.x, q.y, q.z, q.w), math.atan2(fy, fx), abs_tol=1e-12)
        assert math.isclose(arrow.shaft_length + arrow.head_length, ARROW_M_PER_N * math.hypot(fx, fy))
    assert not _decoded(scene.scene(5, None)).entities[0].arrows  # before the first setpoints


def test_the_address_option():
    assert parse_address("8765") == ("127.0.0.1", 8765)
    assert parse_address("") == ("127.0.0.1", 8765)  # --foxglove alone: the defaults of config/live_view.yaml
    assert parse_address("0.0.0.0:9000") == ("0.0.0.0", 9000)
    assert parse_address("[::1]:9000") == ("::1", 9000)
    for bad in ("port", "70000", ":80x", "host:", ":"):
        with pytest.raises(ValueError):
            parse_address(bad)


@pytest.mark.parametrize("layout_file", LAYOUTS, ids=lambda p: p.name)
def test_the_layout_reads_fields_that_exist(layout_file):
    """Every message path of a Foxglove layout names a served topic and a field of its type."""
    from marine_common.frames import BODY_FRAME

    layout = json.loads(layout_file.read_text())
    types = {t.name: t.msg_class() for t in TOPICS}
    panels = layout["configById"].values()
    paths = [p["value"] for panel in panels for p in panel.get("paths", [])]
    paths += [panel["topicPath"] for panel in panels if "topicPath" in panel]
    assert len(paths) >= 9
    for path in paths:
        topic, _, fields = path.partition(".")
        cls = types[topic]
        for field in filter(None, fields.split(".")):
            name = field.partition("[")[0]
            kind = cls.get_fields_and_field_types()[name]  # e.g. 'sequence<marine_msgs/ThrusterSetpoint>'
            kind = kind.removeprefix("sequence<").removesuffix(">").partition("[")[0]
            if "/" in kind:
                package, _, type_name = kind.partition("/")
                cls = getattr(__import__(f"{package}.msg", fromlist=[type_name]), type_name)
    if "3D!vessel" in layout["configById"]:
        assert layout["configById"]["3D!vessel"]["followTf"] == BODY_FRAME
    topics = [panel["topic"] for panel in panels if "topic" in panel]  # Teleop publishes there
    services = [panel["serviceName"] for panel in panels if "serviceName" in panel]
    assert all(t in types for t in topics) and all(
        s in ("/pilot/take_command", "/ship_controller/set_mode") for s in services
    )
    assert set(layout["configById"]) <= set(json.dumps(layout["layout"]).replace('"', " ").split())
