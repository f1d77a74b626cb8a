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
* **Does a push door's leaf at its stop leave the base's way free?** The base drives on the
  doorway's centre line and stalls against a leaf that reaches into its footprint at the stop
  (the base cannot push it farther): a leaf stopped short of 90° slants across the way ahead
  (a 1.2 m doorway stopped at 74°: 7 mm into it 0.83 m past the doorway), a thick one stands
  in it by the hinge (a 0.8 m doorway, an 8 cm leaf at 109°: 9 mm). Only what lies before
  the base's front when it is through counts, the leaf's faces only (the handle is above the
  base), and no margin: a 0.75 m doorway's 4 cm leaf passes its corner with 4 mm to spare,
  and it does (clear width is the check with margin).
* **Can the approach get there in time?** The base drives from the start pose to the
  optimal pose at most at its speed cap: a start farther than the approach's deadline lets
  it drive is refused, not driven until the deadline passes.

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
    "corridor_intrusion",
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
        through_past: The base is through once it is this far past the `doors` frame
            (`OpenerConfig.through_past`) [m]: its front then is `BASE_HALF_WIDTH` farther.
    """

    open_angle: float = 1.9
    leaf_thickness: float = 0.04
    wall_thickness: float = 0.1
    margin: float = 0.04
    lever_radius: float = 0.012
    through_past: float = 0.5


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


def corridor_intrusion(
    width: float, hinge_right: bool, leaf_thickness: float, open_angle: float, depth: float
) -> float:
    """How far a push door's leaf open at `open_angle` reaches from the hinge into the
    doorway (toward its centre), counting only its parts at most `depth` past the `doors`
    frame [m]: a leaf stopped short of 90° slants across the way ahead of the base, and
    only what lies before the base's front matters. The leaf only, which stands from the
    floor up: the handle is 0.8-1.2 m up, above the base (beside the arms and torso, which
    a 0.9 m doorway's knob at 85° passed 4 cm inside the base's width: SUCCESS).

    Args:
        width: The doorway's width [m].
        hinge_right: The hinge is on the right seen from the robot.
        leaf_thickness: [m].
        open_angle: Door angle [rad].
        depth: Farthest distance past the `doors` frame that counts [m].
    """
    sy = 1.0 if hinge_right else -1.0
    # Both faces of the leaf every 5 mm along it (the robot-side face at x = -t).
    ys = np.linspace(LEAF_GAP, width, max(2, int(width / 0.005) + 1))
    pts = np.array([[x, sy * y, 0.0] for x in (0.0, -leaf_thickness) for y in ys])
    R = pin.AngleAxis(open_angle, np.array([0.0, 0.0, -sy])).matrix()
    rotated = pts @ R.T
    reach = sy * rotated[rotated[:, 0] <= depth, 1]
    return max(0.0, float(reach.max())) if len(reach) else 0.0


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
    drive: tuple[float, float] | None = None,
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
        drive: The base's speed cap [m/s] and the approach's deadline [s]: the optimal pose
            must be near enough to be driven to in time (None: not checked).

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
    elif push and stop <= a.open_angle:  # the leaf stands at its stop beside the base's way
        front = a.through_past + BASE_HALF_WIDTH
        into = corridor_intrusion(d.width, right, thickness, stop, front)
        room = d.width / 2 - BASE_HALF_WIDTH
        if into > room:
            out.append(
                f"infeasible: the leaf at its stop ({math.degrees(stop):.0f}°) reaches "
                f"{into:.3f} m from the hinge into the base's way within {front:.2f} m beyond "
                f"the wall, where the base, on the doorway's centre line, leaves "
                f"{room:.3f} m beside it (a wider doorway, a thinner leaf or a door stop "
                f"nearer 90° is needed)"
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
    # 4. The way to the optimal pose, at the base's speed cap within the approach's deadline.
    if drive is not None:
        speed, deadline = drive
        here = T_doors_base.translation
        far = math.hypot(float(g[0]) - reach - float(here[0]), centre_y - float(here[1]))
        if far > speed * deadline:
            out.append(
                f"infeasible: the start pose is {far:.1f} m from the optimal pose before the "
                f"door: at the base's {speed:.2f} m/s cap that takes at least "
                f"{far / speed:.0f} s, beyond the approach's {deadline:.0f} s deadline "
                f"(start within {speed * deadline:.1f} m of it)"
            )
    return out
