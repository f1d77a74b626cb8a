"""Feasibility before motion: what the robot can tell from the description and the frames.

Before it answers STARTING, the machine asks three questions of what it knows (the door
description, the door frames the detector published, its own odometry, joints and kinematic
model) and refuses the door with the reason if any answer is no, so that nothing moves:

* **Can the base pass the doorway?** The clear width is the doorway's width minus what the open
  leaf takes of it: the leaf's thickness and the handle (its depth in front of the leaf is in
  the frames) at the angle the base pushes the leaf to. It must exceed the base's width plus a
  margin for the drive's lateral error.
* **Can the arm reach the handle** from the optimal pose, with the grasp the machine uses (IK on
  the kinematic model, wrist upright or rolled)?
* **Is the start pose clear of the wall?** No corner of the base's footprint may lie in the
  wall (or the closed leaf): a robot that starts inside it can only push it.

Layer 2 (robot knowledge): it reads the frame tree and the kinematic model, never the
simulation.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from dooropen.frames import FrameTree
from dooropen.ik import UnreachableError, solve_ik
from dooropen.kinematics import RobotModel
from dooropen.messages import DoorDescription, PushPull, RotDir

__all__ = [
    "BASE_HALF_WIDTH",
    "Feasibility",
    "clear_width",
    "feasibility_problems",
    "frame_problems",
]

log = logging.getLogger(__name__)

#: Half the side of the PR2 base's square footprint [m] (`base_link_collision` in pr2.xml).
BASE_HALF_WIDTH = 0.334
#: The gap between the leaf and the hinge-side jamb [m] (a door's ordinary clearance).
LEAF_GAP = 0.003


@dataclass(frozen=True)
class Feasibility:
    """What the robot assumes of the parts of a door it cannot see in the description.

    Attributes:
        open_angle: The angle the base pushes the leaf to as it drives through [rad] (door
            stops sit at 100-110°; the leaf swings past 90° and its handle out of the way).
        leaf_thickness: Thickness of the leaf [m] (used when the description has none).
        wall_thickness: Thickness of the wall [m] (used when the description has none).
        margin: Clearance required beyond the base's width, for the drive's lateral error and
            perception [m].
        lever_radius: Half the lever bar's thickness [m].
    """

    open_angle: float = 1.9
    leaf_thickness: float = 0.04
    wall_thickness: float = 0.1
    margin: float = 0.04
    lever_radius: float = 0.012


def _hinge_right(d: DoorDescription) -> bool:
    return (d.rot_dir is RotDir.CLOCKWISE) == (d.push_pull is PushPull.PUSH)


def _described(d: DoorDescription, name: str, default: float) -> float:
    v = getattr(d, name, None)
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) and v > 0 else default


def clear_width(
    width: float,
    hinge_right: bool,
    push: bool,
    T_doors_handle: pin.SE3,
    grip_offset: float,
    leaf_thickness: float,
    open_angle: float,
    lever_radius: float = 0.012,
) -> float:
    """Clear width of the doorway with the leaf open at `open_angle` [m].

    Args:
        width: The doorway's width [m].
        hinge_right: The hinge is on the right seen from the robot.
        push: The door opens away from the robot.
        T_doors_handle: `handle_axis` in `doors` (closed door).
        grip_offset: Distance from the handle's axis to its grip point, toward its free end [m].
        leaf_thickness: [m].
        open_angle: Door angle [rad].
        lever_radius: Half the lever bar's thickness [m].
    """
    sy = 1.0 if hinge_right else -1.0  # the leaf extends from its hinge toward +sy
    sx = 1.0 if push else -1.0
    t = leaf_thickness
    x_face = -t if push else t  # robot-side face in the hinge frame
    pts = [np.array([x, sy * y, 0.0]) for x in (0.0, x_face) for y in (LEAF_GAP, width)]
    h = T_doors_handle.translation
    free_end = T_doors_handle * np.array([0.0, grip_offset + 0.04, 0.0])
    for p in (h, free_end):  # the lever's bar, grown by its radius toward the doorway
        pts.append(np.array([p[0] - sx * lever_radius, p[1], 0.0]))
        pts.append(np.array([p[0], p[1], 0.0]))
    R = pin.AngleAxis(open_angle, np.array([0.0, 0.0, -sx * sy])).matrix()
    intrusion = max(0.0, max(float(sy * (R @ p)[1]) for p in pts))
    return width - intrusion


def frame_problems(
    d: DoorDescription, tree: FrameTree, now: float, max_age: float = 2.0
) -> list[str]:
    """Problems of the door frames themselves: stale, from the future, or contradicting the
    description (the handle off the described leaf, the door not upright).

    Args:
        d: A valid door description.
        tree: The frame tree with the door frames connected to `odom_combined`.
        now: The robot's current time [s].
        max_age: Oldest acceptable stamp of a dynamic door frame [s] (static frames, as the
            detector publishes them, never age).
    """
    out: list[str] = []
    for f in ("ar_code", "doors", "handle_axis", "handle_grip"):
        t = tree.latest_common_time("odom_combined", f)
        if t is not None and not now - max_age <= t <= now + 1e-9:
            age = "from the future" if t > now else f"{now - t:.2f} s old"
            out.append(f"frame {f!r} is stale: stamped {t:.2f} s at {now:.2f} s ({age})")
    if out:
        return out
    T_odom_doors = tree.lookup_transform("odom_combined", "doors")
    up = float(T_odom_doors.rotation[2, 2])
    if up < math.cos(math.radians(10)) or abs(float(T_odom_doors.translation[2])) > 0.2:
        out.append(
            "frames contradict the description: `doors` is not upright on the floor "
            f"(z axis {math.degrees(math.acos(min(1.0, max(-1.0, up)))):.0f}° from vertical, "
            f"origin {float(T_odom_doors.translation[2]):.2f} m above the floor)"
        )
    h = tree.lookup_transform("doors", "handle_axis").translation
    sy = 1.0 if _hinge_right(d) else -1.0
    side = "right" if sy > 0 else "left"
    if not (0.0 < sy * h[1] < d.width and 0.0 < h[2] < d.height and -0.4 < h[0] < 0.4):
        out.append(
            f"frames contradict the description: the handle is at ({h[0]:.2f}, {h[1]:.2f}, "
            f"{h[2]:.2f}) m in `doors`, off the leaf of a {side}-hinged door {d.width:.2f} m "
            f"wide and {d.height:.2f} m high"
        )
    g = float(tree.lookup_transform("handle_axis", "handle_grip").translation[1])
    if not 0.0 <= g < d.width:  # a knob is gripped on its axis (0)
        out.append(
            f"frames contradict the description: the grip is {g:.2f} m along the lever "
            f"(must be in [0, {d.width:.2f}) m)"
        )
    return out


def feasibility_problems(
    d: DoorDescription,
    tree: FrameTree,
    robot: RobotModel,
    T_odom_base: pin.SE3,
    q: np.ndarray,
    reach: float,
    assume: Feasibility | None = None,
    pregrasp: float = 0.0,
) -> list[str]:
    """Every reason the robot cannot open this door and drive through, before it moves.

    Args:
        d: A valid door description.
        tree: The frame tree with the door frames (`doors`, `handle_axis`, `handle_grip`).
        robot: The kinematic model.
        T_odom_base: The base's pose in `odom_combined` (odometry).
        q: The robot's joint vector (full, as `RobotModel.joint_vector`).
        reach: Distance along the door normal from the base to the handle's grip at the
            optimal pose [m].
        assume: What to assume of what the description does not say.
        pregrasp: The hand must also reach this far before the grip point (the pre-grasp)
            [m].

    Returns:
        One message per problem (empty if feasible).
    """
    a = assume or Feasibility()
    out: list[str] = []
    right, push = _hinge_right(d), d.push_pull is PushPull.PUSH
    T_doors_handle = tree.lookup_transform("doors", "handle_axis")
    T_axis_grip = tree.lookup_transform("handle_axis", "handle_grip")
    grip_offset = float(T_axis_grip.translation[1])
    thickness = _described(d, "leaf_thickness", a.leaf_thickness)
    wall = _described(d, "wall_thickness", a.wall_thickness)
    # 1. The doorway, with the leaf open as far as the base pushes it or its stop lets it.
    stop = _described(d, "max_open_angle", a.open_angle)
    angle = min(a.open_angle, stop)
    clear = clear_width(
        d.width, right, push, T_doors_handle, grip_offset, thickness, angle, a.lever_radius
    )
    need = 2 * BASE_HALF_WIDTH + a.margin
    if clear < need:
        if angle < a.open_angle:
            wider = f"a door stop at {math.degrees(a.open_angle):.0f}° or more is needed"
        else:
            wider = f"a doorway of at least {d.width + need - clear:.2f} m is needed"
        out.append(
            f"infeasible: the doorway's clear width with the leaf open to "
            f"{math.degrees(angle):.0f}°{' (its stop)' if angle < a.open_angle else ''} is "
            f"{clear:.3f} m, below the base's {2 * BASE_HALF_WIDTH:.3f} m + {a.margin:.2f} m "
            f"margin ({wider})"
        )
    # 2. The handle from the optimal pose.
    T_doors_grip = T_doors_handle * T_axis_grip
    g = T_doors_grip.translation
    centre_y = (1.0 if right else -1.0) * d.width / 2
    group = "left_arm" if right else "right_arm"
    reached = False
    for flip in (1.0, -1.0):  # the wrist upright or rolled half a turn
        x, y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, flip])
        R = np.column_stack([x, y, np.cross(x, y)])
        try:
            for back in (0.0, pregrasp):
                T = pin.SE3(R, np.array([reach - 0.004 - back, g[1] - centre_y, g[2]]))
                solve_ik(robot, group, None, T, q, rng=0, restarts=20)
            reached = True
            break
        except UnreachableError:
            continue
    if not reached:
        out.append(
            f"infeasible: the handle at {g[2]:.2f} m height, {abs(g[1] - centre_y):.2f} m from "
            f"the doorway's centre is out of the {group.replace('_', ' ')}'s reach from the "
            f"optimal pose ({reach:.2f} m before it, pre-grasp {pregrasp:.2f} m back)"
        )
    # 3. The start pose.
    T_doors_base = tree.lookup_transform("doors", "odom_combined") * T_odom_base
    sx = 1.0 if push else -1.0
    face = -wall / 2 - sx * wall / 2  # the wall's robot-side face in `doors`
    corners = [
        T_doors_base * np.array([cx, cy, 0.0])
        for cx in (-BASE_HALF_WIDTH, BASE_HALF_WIDTH)
        for cy in (-BASE_HALF_WIDTH, BASE_HALF_WIDTH)
    ]
    worst = max(float(c[0]) for c in corners)
    if worst > face:
        out.append(
            f"infeasible: the start pose puts the base {worst - face:.3f} m into the wall or "
            f"the closed door (a footprint corner at x = {worst:.3f} m in `doors`, the wall "
            f"begins at {face:.3f} m)"
        )
    return out
