"""Conversions between messages and numpy arrays (no arithmetic beyond unit packing).

Generalized forces travel as geometry_msgs/Wrench in the body frame FRD:
force.x = surge X (N), force.y = sway Y (N), torque.z = yaw moment N (Nm).
Times travel as integer nanoseconds so that lockstep stamps compare exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from builtin_interfaces.msg import Time
from geometry_msgs.msg import Wrench
from nav_msgs.msg import Odometry

from marine_common.finite import all_finite
from marine_common.frames import BODY_FRAME, WORLD_FRAME, quaternion_to_yaw, wrap_angle, yaw_to_quaternion

NS_PER_S = 1_000_000_000


def status_values(status: Any) -> tuple[str, dict[str, str]]:
    """(node name, {key: value}) of one diagnostic_msgs/DiagnosticStatus (the name is its hardware_id,
    as ``NodeHealth`` fills it, else its name)."""
    return status.hardware_id or status.name, {kv.key: kv.value for kv in status.values}


def stamp_to_ns(stamp: Time) -> int:
    return stamp.sec * NS_PER_S + stamp.nanosec


def ns_to_stamp(ns: int) -> Time:
    return Time(sec=ns // NS_PER_S, nanosec=ns % NS_PER_S)


def set_stamp(stamp: Time, ns: int) -> None:
    """Write ``ns`` into an existing stamp (a message built once and reused, no new Time per step)."""
    stamp.sec, stamp.nanosec = divmod(ns, NS_PER_S)


def wrench_to_array(msg: Wrench) -> np.ndarray:
    """[X, Y, N] (N, N, Nm), shape (3,)."""
    return np.array([msg.force.x, msg.force.y, msg.torque.z])


def fill_wrench(msg: Wrench, tau: np.ndarray) -> Wrench:
    """Write [X, Y, N] (3,) into ``msg`` (the other components stay zero)."""
    msg.force.x, msg.force.y, msg.torque.z = tau.tolist()  # Python floats, as the message fields take
    return msg


def fill_odometry(msg: Odometry, stamp_ns: int, eta: np.ndarray, nu: np.ndarray) -> Odometry:
    """Pose eta = [x, y, psi] in world_ned, twist nu = [u, v, r] in base_link_frd."""
    set_stamp(msg.header.stamp, stamp_ns)
    msg.header.frame_id = WORLD_FRAME
    msg.child_frame_id = BODY_FRAME
    pose, twist = msg.pose.pose, msg.twist.twist
    x, y, psi = eta.tolist()
    pose.position.x, pose.position.y = x, y
    qx, qy, qz, qw = yaw_to_quaternion(wrap_angle(psi))
    pose.orientation.x, pose.orientation.y, pose.orientation.z, pose.orientation.w = qx, qy, qz, qw
    twist.linear.x, twist.linear.y, twist.angular.z = nu.tolist()
    return msg


def odometry_velocity(msg: Odometry) -> np.ndarray:
    """nu = [u, v, r] (m/s, m/s, rad/s) of an Odometry, unchecked; shape (3,)."""
    t = msg.twist.twist
    return np.array([t.linear.x, t.linear.y, t.angular.z])


def odometry_to_state(msg: Odometry) -> tuple[np.ndarray, np.ndarray]:
    """(eta, nu) from an Odometry; raises ValueError on non-finite values or a zero quaternion.

    The heading comes back wrapped to (-pi, pi].
    """
    p, q = msg.pose.pose.position, msg.pose.pose.orientation
    t = msg.twist.twist
    values = (p.x, p.y, t.linear.x, t.linear.y, t.angular.z, q.x, q.y, q.z, q.w)
    if not all_finite(values):
        raise ValueError("non-finite value in pose or twist")
    psi = quaternion_to_yaw(q.x, q.y, q.z, q.w)
    return np.array([p.x, p.y, psi]), odometry_velocity(msg)
