"""The vessel in Foxglove's own types: frame transforms and a scene of hull and thrust arrows.

Frames (docs/usage.md, "Live view"):

- ``world``: the 3D panel's z-up root, east-north-up (ENU);
- ``world_ned``: the plant's earth frame (x north, y east, z down), fixed in
  ``world`` by the rotation that swaps x and y and turns z over (180 deg
  about the axis (1, 1, 0)/sqrt 2), as MAVROS pairs ``map`` and ``map_ned``;
- ``base_link_frd``: the body (x forward, y starboard, z down) at the pose
  eta = [x, y, psi] of /odom, heading a rotation by psi about z-down;
- ``thruster/<name>``: each thruster's position (L_x, L_y) in the body.

Seen from above in ``world`` the ship is north up, east right, not mirrored:
every transform is a proper rotation.
"""

from __future__ import annotations

import math

import numpy as np
from foxglove.messages import (
    ArrowPrimitive,
    Color,
    FrameTransform,
    FrameTransforms,
    LinePrimitive,
    LinePrimitiveLineType,
    Point3,
    Pose,
    Quaternion,
    SceneEntity,
    SceneUpdate,
    Timestamp,
    Vector3,
)

from marine_common.drawing import ARROW_M_PER_N, hull_outline
from marine_common.frames import BODY_FRAME, WORLD_FRAME, yaw_to_quaternion

ROOT_FRAME = "world"
_HALF_SQRT2 = math.sqrt(0.5)
# world_ned in world: x_ned = north = y_enu, y_ned = east = x_enu, z_ned = -z_enu.
NED_IN_ENU = (_HALF_SQRT2, _HALF_SQRT2, 0.0, 0.0)  # quaternion (x, y, z, w)
HULL_COLOR = Color(r=0.85, g=0.85, b=0.9, a=1.0)
THRUST_COLOR = Color(r=1.0, g=0.45, b=0.1, a=1.0)
ARROW_LIFT_M = -0.05  # arrows drawn 5 cm above the hull's lines (z is down in the body)
LEAST_DRAWN_N = 1e-3  # a smaller force gets no arrow


def stamp(ns: int) -> Timestamp:
    return Timestamp(ns // 1_000_000_000, ns % 1_000_000_000)


def thruster_frame(name: str) -> str:
    return f"thruster/{name}"


def _transform(
    ns: int, parent: str, child: str, xyz: tuple[float, float, float], q: tuple[float, ...]
) -> FrameTransform:
    return FrameTransform(
        timestamp=stamp(ns),
        parent_frame_id=parent,
        child_frame_id=child,
        translation=Vector3(x=xyz[0], y=xyz[1], z=xyz[2]),
        rotation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]),
    )


class VesselScene:
    """Transforms and scene of one vessel: thruster names (h,) and positions (h, 2) [L_x, L_y] (m)."""

    def __init__(self, names: tuple[str, ...], positions_m: np.ndarray) -> None:
        self.names = tuple(names)
        self.positions_m = np.asarray(positions_m, dtype=float).reshape(len(self.names), 2)
        self._hull = [Point3(x=float(x), y=float(y), z=0.0) for x, y in hull_outline()[:-1]]

    def static_transforms(self, ns: int = 0) -> FrameTransforms:
        """world -> world_ned and base_link_frd -> each thruster: fixed, sent once and to every late joiner."""
        transforms = [_transform(ns, ROOT_FRAME, WORLD_FRAME, (0.0, 0.0, 0.0), NED_IN_ENU)]
        for name, (lx, ly) in zip(self.names, self.positions_m, strict=True):
            transforms.append(_transform(ns, BODY_FRAME, thruster_frame(name), (lx, ly, 0.0), (0.0, 0.0, 0.0, 1.0)))
        return FrameTransforms(transforms=transforms)

    def pose_transform(self, ns: int, eta: tuple[float, float, float]) -> FrameTransforms:
        """world_ned -> base_link_frd at the pose eta = [x north (m), y east (m), psi (rad)]."""
        return FrameTransforms(
            transforms=[_transform(ns, WORLD_FRAME, BODY_FRAME, (eta[0], eta[1], 0.0), yaw_to_quaternion(eta[2]))]
        )

    def scene(self, ns: int, forces_n: np.ndarray | None) -> SceneUpdate:
        """The hull outline and one arrow per thruster along its force (h, 2) [u_x, u_y] (N) in the body,
        ``ARROW_M_PER_N`` long per newton; no arrows before the first setpoints."""
        arrows = []
        if forces_n is not None:
            for (lx, ly), (fx, fy) in zip(self.positions_m, np.asarray(forces_n, dtype=float), strict=True):
                magnitude = math.hypot(fx, fy)
                if not math.isfinite(magnitude) or magnitude < LEAST_DRAWN_N:
                    continue
                length = ARROW_M_PER_N * magnitude
                q = yaw_to_quaternion(math.atan2(fy, fx))  # a direction in the body's x-y plane, about z-down
                arrows.append(
                    ArrowPrimitive(
                        pose=Pose(
                            position=Vector3(x=float(lx), y=float(ly), z=ARROW_LIFT_M),
                            orientation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]),
                        ),
                        shaft_length=0.75 * length,
                        shaft_diameter=0.02,
                        head_length=0.25 * length,
                        head_diameter=0.05,
                        color=THRUST_COLOR,
                    )
                )
        hull = LinePrimitive(type=LinePrimitiveLineType.LineLoop, thickness=0.02, points=self._hull, color=HULL_COLOR)
        entity = SceneEntity(
            timestamp=stamp(ns), frame_id=BODY_FRAME, id="vessel", frame_locked=True, lines=[hull], arrows=arrows
        )
        return SceneUpdate(entities=[entity])
