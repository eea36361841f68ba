"""/visualization markers (visualization_msgs/MarkerArray) from earth-frame points: message building only.

Points are [north, east] (m) in ``world_ned``; z is 0 (the water plane). RViz
and Foxglove draw them in that frame as published.
"""

from __future__ import annotations

import numpy as np
from geometry_msgs.msg import Point
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker

from marine_common.frames import WORLD_FRAME
from marine_common.ros.conversions import set_stamp


def marker(ns: str, index: int, kind: int, points_ne: np.ndarray, stamp_ns: int, rgba, width_m: float) -> Marker:
    """One LINE_STRIP or ARROW marker through ``points_ne`` (k, 2)."""
    m = Marker()
    m.header.frame_id = WORLD_FRAME
    set_stamp(m.header.stamp, stamp_ns)
    m.ns, m.id, m.type, m.action = ns, index, kind, Marker.ADD
    m.pose.orientation.w = 1.0
    m.scale.x = width_m
    if kind == Marker.ARROW:
        m.scale.y, m.scale.z = 2.0 * width_m, 2.0 * width_m  # head diameter and length
    m.color = ColorRGBA(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=float(rgba[3]))
    m.points = [Point(x=float(n), y=float(e), z=0.0) for n, e in points_ne]
    return m
