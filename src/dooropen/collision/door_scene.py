"""The planning scene of a door: wall, frame, leaf and lever from the description and frames.

The obstacles are built from what the robot knows (the door description and the detected
``doors`` and ``handle_axis`` frames), never from a ``DoorSpec``: the planning world is the
robot's belief, not the ground truth.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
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
_Box = tuple[str, pin.SE3, tuple[float, ...]]  # name, centre in a frame, half extents [m]


def carried(obstacles: Sequence[Obstacle], T_leaf: pin.SE3, T_rest: pin.SE3) -> list[Obstacle]:
    """`obstacles` (poses in one base frame) seen from another: the leaf and its handle
    (`LEAF_OBSTACLE_NAMES`) moved by `T_leaf`, the rest by `T_rest` (the old base frame ->
    the new one, `T_leaf` with the leaf's turn about its hinge too)."""
    out = []
    for o in obstacles:
        T = T_leaf if o.name in LEAF_OBSTACLE_NAMES else T_rest
        out.append(Obstacle(o.name, o.shape, T * o.T_base, o.size))
    return out


def _box_in(name: str, lo: Sequence[float], hi: Sequence[float]) -> _Box:
    """A box spanning [lo, hi] in some frame: its name, centre's pose and half extents."""
    lo_, hi_ = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    return name, pin.SE3(np.eye(3), (lo_ + hi_) / 2), tuple((hi_ - lo_) / 2)


@dataclass(frozen=True)
class _Layout:
    """What of a door's obstacles does not move with the frames: each wall and frame box in
    the doorway frame (that in `doors`), the leaf's box in the leaf frame, the hinge axis."""

    T_doors_doorway: pin.SE3
    frame_boxes: tuple[_Box, ...]
    leaf_box: _Box
    hinge_axis: np.ndarray


@functools.lru_cache(maxsize=8)
def _valid(description: DoorDescription) -> DoorDescription:
    """`description.require_valid()`, once per description (a frozen value)."""
    return description.require_valid()


def _checked(description: DoorDescription) -> None:
    """Raise `InvalidSpecError` if the description is invalid (see `_valid`)."""
    try:
        hash(description)
    except TypeError:  # (a field that is no number or member: invalid, named by the check)
        description.require_valid()
    else:
        _valid(description)


@functools.lru_cache(maxsize=32)
def _layout(
    description: DoorDescription,
    leaf_thickness: float,
    wall_thickness: float,
    frame_width: float,
    wall_half_length: float,
    wall_height: float,
) -> _Layout:
    """The boxes of a door in its own frames (made once per door and sizes: the planning
    world is rebuilt every control period while the base moves)."""
    push = description.push_pull is PushPull.PUSH
    clockwise = description.rot_dir is RotDir.CLOCKWISE
    sx = 1.0 if push else -1.0
    sy = 1.0 if clockwise == push else -1.0  # +1: hinge on the right, leaf toward +y
    hw, h, f = description.width / 2, description.height, frame_width
    t, L = wall_thickness / 2, wall_half_length
    top = max(wall_height, h + f + 0.1)
    tf = t + _FRAME_PROUD
    frame_boxes = (
        _box_in("wall_left", [-t, hw + f, 0.0], [t, L, top]),
        _box_in("wall_right", [-t, -L, 0.0], [t, -hw - f, top]),
        _box_in("wall_top", [-t, -hw - f, h + f], [t, hw + f, top]),
        _box_in("frame_jamb_left", [-tf, hw, 0.0], [tf, hw + f, h + f]),
        _box_in("frame_jamb_right", [-tf, -hw - f, 0.0], [tf, -hw, h + f]),
        _box_in("frame_header", [-tf, -hw, h], [tf, hw, h + f]),
    )
    x0, x1 = (-leaf_thickness, 0.0) if push else (0.0, leaf_thickness)
    y0, y1 = sorted((0.0, sy * description.width))
    axis = np.array([0.0, 0.0, -1.0 if clockwise else 1.0])
    axis.setflags(write=False)
    return _Layout(
        pin.SE3(np.eye(3), np.array([-sx * t, sy * hw, 0.0])),
        frame_boxes,
        _box_in("door_leaf", [x0, y0, 0.0], [x1, y1, h]),
        axis,
    )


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
    _checked(description)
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
    layout = _layout(
        description, leaf_thickness, wall_thickness, frame_width, wall_half_length, wall_height
    )
    # The doorway frame (wall mid-plane, doorway centre, on the floor) in base_footprint.
    T_base_doorway = T_base_doors * layout.T_doors_doorway
    obstacles = [
        Obstacle(name, "box", T_base_doorway * T_centre, size)
        for name, T_centre, size in layout.frame_boxes
    ]
    # The leaf frame: at the hinge, doorway-aligned when closed, turned by door_angle.
    T_doors_leaf = pin.SE3(pin.AngleAxis(door_angle, layout.hinge_axis).matrix(), np.zeros(3))
    T_base_leaf = T_base_doors * T_doors_leaf
    _, T_centre, size = layout.leaf_box
    obstacles.append(Obstacle("door_leaf", "box", T_base_leaf * T_centre, size))
    length = grip_offset + 0.035
    # Capsule z along handle_axis +y: a rotation of -90 deg about x.
    T_axis_capsule = pin.SE3(
        pin.AngleAxis(-math.pi / 2, np.array([1.0, 0.0, 0.0])).matrix(),
        np.array([0.0, length / 2, 0.0]),
    )
    T_base_lever = T_base_leaf * T_doors_handle_axis * T_axis_capsule
    obstacles.append(Obstacle("door_lever", "capsule", T_base_lever, (lever_radius, length / 2)))
    return obstacles
