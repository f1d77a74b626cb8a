"""The planning scene of a door: wall, frame, leaf and lever from the description and frames.

The obstacles are built from what the robot knows (the door description and the detected
``doors`` and ``handle_axis`` frames), never from a ``DoorSpec``: the planning world is the
robot's belief, not the ground truth.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Final

import numpy as np
import pinocchio as pin

from dooropen.collision.obstacles import Obstacle
from dooropen.exceptions import InvalidSpecError
from dooropen.messages import DoorDescription, PushPull, RotDir

__all__ = [
    "DOOR_OBSTACLE_NAMES",
    "FRAME_OBSTACLE_NAMES",
    "LEAF_OBSTACLE_NAMES",
    "carried",
    "door_obstacles",
]

#: The wall and frame among the obstacles :func:`door_obstacles` returns (fixed; the robot
#: must never push them above 50 N).
FRAME_OBSTACLE_NAMES: Final = (
    "wall_left",
    "wall_right",
    "wall_top",
    "frame_jamb_left",
    "frame_jamb_right",
    "frame_header",
)
#: The leaf and its handle among them (they turn with the door; the robot may push them).
LEAF_OBSTACLE_NAMES: Final = ("door_leaf", "door_lever")
#: Names of the obstacles :func:`door_obstacles` returns.
DOOR_OBSTACLE_NAMES: Final = (*FRAME_OBSTACLE_NAMES, *LEAF_OBSTACLE_NAMES)
_FRAME_PROUD = 0.005  # the door frame stands out of each wall face [m] (as in the scene)


def carried(obstacles: Sequence[Obstacle], T_leaf: pin.SE3, T_rest: pin.SE3) -> list[Obstacle]:
    """`obstacles` (poses in one base frame) seen from another: the leaf and its handle
    (`LEAF_OBSTACLE_NAMES`) moved by `T_leaf`, the rest by `T_rest` (the old base frame ->
    the new one, `T_leaf` with the leaf's turn about its hinge too)."""
    out = []
    for o in obstacles:
        T = T_leaf if o.name in LEAF_OBSTACLE_NAMES else T_rest
        out.append(Obstacle(o.name, o.shape, T * o.T_base, o.size))
    return out


def _box(name: str, T_base_frame: pin.SE3, lo: Sequence[float], hi: Sequence[float]) -> Obstacle:
    """A box spanning [lo, hi] (corners in a frame whose pose in base_footprint is given)."""
    lo_, hi_ = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    centre = T_base_frame * pin.SE3(np.eye(3), (lo_ + hi_) / 2)
    return Obstacle(name, "box", centre, tuple((hi_ - lo_) / 2))


def door_obstacles(
    T_base_doors: pin.SE3,
    description: DoorDescription,
    T_doors_handle_axis: pin.SE3,
    grip_offset: float,
    door_angle: float = 0.0,
    *,
    leaf_thickness: float | None = None,
    wall_thickness: float | None = None,
    frame_width: float | None = None,
    wall_half_length: float = 2.5,
    lever_radius: float = 0.011,
    wall_height: float = 2.6,
) -> list[Obstacle]:
    """Return the door's obstacles in ``base_footprint``, from the description and the frames.

    The ``doors`` frame is the bottom of the hinge axis with doorway-aligned axes (x through
    the doorway away from the robot, y left, z up). The hinge is on the right (at -y of the
    doorway, the leaf extending toward +y) for CLOCKWISE + PUSH and COUNTERCLOCKWISE + PULL, on
    the left otherwise. The closed leaf is flush with the wall face on its opening side and
    hinges on its outer corner there, so the wall's mid-plane lies ``wall_thickness / 2`` behind
    the hinge (toward the robot for a push door) and the doorway's centre ``width / 2`` from it
    along the leaf. The leaf spans the whole clear width (the 3 mm gaps of the real door are
    left out: conservative).

    Args:
        T_base_doors: Pose of ``doors`` in ``base_footprint``.
        description: The door description (width, height, rotation direction, push/pull).
        T_doors_handle_axis: ``handle_axis`` in ``doors`` with the door closed (as detected);
            turn it about its x first to model a turned handle.
        grip_offset: Distance from ``handle_axis`` to ``handle_grip`` along its y [m]; the
            lever is a capsule from ``handle_axis`` along its +y, ``grip_offset + 0.035`` long.
        door_angle: Opening angle of the leaf [rad], positive opening; it moves the leaf and
            the lever about the hinge axis.
        leaf_thickness: Thickness of the leaf [m]; default the description's.
        wall_thickness: Thickness of the wall and door frame [m]; default the description's.
        frame_width: Width of the jambs and header [m]; default the description's.
        wall_half_length: Half length of the wall along the doorway's y [m].
        lever_radius: Radius of the lever capsule [m].
        wall_height: Height of the wall [m] (raised to clear the header if needed).

    Returns:
        The obstacles named as in :data:`DOOR_OBSTACLE_NAMES`, in that order.

    Raises:
        InvalidSpecError: If the description is invalid or a size is not positive.
    """
    description.require_valid()
    if leaf_thickness is None:
        leaf_thickness = description.leaf_thickness
    if wall_thickness is None:
        wall_thickness = description.wall_thickness
    if frame_width is None:
        frame_width = description.frame_width
    sizes = {
        "grip_offset": grip_offset,
        "leaf_thickness": leaf_thickness,
        "wall_thickness": wall_thickness,
        "frame_width": frame_width,
        "wall_half_length": wall_half_length,
        "lever_radius": lever_radius,
        "wall_height": wall_height,
    }
    bad = [f"{k} must be finite and > 0 m, got {v!r}" for k, v in sizes.items() if not v > 0]
    if not math.isfinite(door_angle):
        bad.append(f"door_angle must be finite, got {door_angle!r}")
    if bad:
        raise InvalidSpecError(bad)
    push = description.push_pull is PushPull.PUSH
    clockwise = description.rot_dir is RotDir.CLOCKWISE
    sx = 1.0 if push else -1.0
    sy = 1.0 if clockwise == push else -1.0  # +1: hinge on the right, leaf toward +y
    hw, h, f = description.width / 2, description.height, frame_width
    t, L = wall_thickness / 2, wall_half_length
    top = max(wall_height, h + f + 0.1)
    # The doorway frame (wall mid-plane, doorway centre, on the floor) in doors.
    T_base_doorway = T_base_doors * pin.SE3(np.eye(3), np.array([-sx * t, sy * hw, 0.0]))
    tf = t + _FRAME_PROUD
    obstacles = [
        _box("wall_left", T_base_doorway, [-t, hw + f, 0.0], [t, L, top]),
        _box("wall_right", T_base_doorway, [-t, -L, 0.0], [t, -hw - f, top]),
        _box("wall_top", T_base_doorway, [-t, -hw - f, h + f], [t, hw + f, top]),
        _box("frame_jamb_left", T_base_doorway, [-tf, hw, 0.0], [tf, hw + f, h + f]),
        _box("frame_jamb_right", T_base_doorway, [-tf, -hw - f, 0.0], [tf, -hw, h + f]),
        _box("frame_header", T_base_doorway, [-tf, -hw, h], [tf, hw, h + f]),
    ]
    # The leaf frame: at the hinge, doorway-aligned when closed, turned by door_angle.
    axis = np.array([0.0, 0.0, -1.0 if clockwise else 1.0])
    T_doors_leaf = pin.SE3(pin.AngleAxis(door_angle, axis).matrix(), np.zeros(3))
    T_base_leaf = T_base_doors * T_doors_leaf
    x0, x1 = (-leaf_thickness, 0.0) if push else (0.0, leaf_thickness)
    y0, y1 = sorted((0.0, sy * description.width))
    obstacles.append(_box("door_leaf", T_base_leaf, [x0, y0, 0.0], [x1, y1, h]))
    length = grip_offset + 0.035
    # Capsule z along handle_axis +y: a rotation of -90 deg about x.
    T_axis_capsule = pin.SE3(
        pin.AngleAxis(-math.pi / 2, np.array([1.0, 0.0, 0.0])).matrix(),
        np.array([0.0, length / 2, 0.0]),
    )
    T_base_lever = T_base_leaf * T_doors_handle_axis * T_axis_capsule
    obstacles.append(Obstacle("door_lever", "capsule", T_base_lever, (lever_radius, length / 2)))
    return obstacles
