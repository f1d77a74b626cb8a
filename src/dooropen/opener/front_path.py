"""The arm's path to the front: clear of the wall and door frame, and of the hinge.

The arm comes to the front (`through.front_goal`) from wherever the last step left it: the
leaf's ready pose, or a handle just let go of beside the latch-side jamb. Its path keeps the
first of `FRAME_CLEARANCES` it can from the wall and frame; a hand that starts nearer, or whose
straight move passes nearer, first backs off toward the robot and the doorway's centre line
(`BACK_OFF`). The base drives on meanwhile once the rest of the move is clear
(`through.clear_to_drive`), and not while the hand is still to pass near the hinge
(`hand_near_hinge_until`): whatever the hand meets of the leaf it pushes at the base's speed,
and a leaf pushed `r` from its hinge at the base's `v` turns at about `v / r`: near the hinge
it must turn fast, and its inertia pushes back on the hand.

From a lever let go of beside the latch-side jamb of a 0.77 m doorway, the straight move passed
within 4 cm of the jamb (the forearm), so OMPL's path was taken: 3.4 s long, it swung the hand
across the doorway's centre line to 0.25-0.29 m from the hinge before bringing it back; the
base, driving on at 0.44 m/s meanwhile, pushed the leaf there to 1.7 rad/s, and the leaf pressed
the fingertips with 203 N: the shoulder pan, 0.15 rad behind at its effort limit, ended the
episode (`the arm is blocked while driving through`: soak episodes 39 and 101). Backed off 7 cm
first, the straight move keeps 4 cm: 2.3-2.7 s, the hand at least 0.46 m from the hinge, and
the same doors through 0.2-1.2 s sooner.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

from dooropen.collision.door_scene import FRAME_OBSTACLE_NAMES, LEAF_OBSTACLE_NAMES
from dooropen.collision.obstacles import Obstacle
from dooropen.control import CartesianServo
from dooropen.messages import PushPull
from dooropen.opener.context import OpenerContext
from dooropen.planning import JointPath, PlanningError, Trajectory

log = logging.getLogger(__name__)

__all__ = [
    "BACK_OFF",
    "CENTRE_STEP",
    "CENTRE_STEPS",
    "FINGER_TIPS",
    "FRAME_CLEARANCES",
    "FRAME_OBSTACLES",
    "LEAF_OBSTACLES",
    "LINE_STEP",
    "MIN_PUSH_RADIUS",
    "clear_of_frame",
    "hand_near_hinge_until",
    "hinge_radii",
    "line_clear",
    "plan_clear_of_frame",
    "start_clear",
    "stop_rolling",
]

#: Clearances [m] from the wall and the door frame the arm's path to the front keeps, tried
#: in turn (a start already nearer than one needs the next): the frame is known to 1-2 cm
#: (perception) and the arm lags its trajectory, so the planner's 1 cm let the forearm hit
#: the latch-side jamb as it came forward from the handle (231 N).
FRAME_CLEARANCES = (0.04, 0.02, 0.0)
#: How far a hand near the frame moves back toward the robot and toward the doorway's
#: centre line before it comes forward [m].
BACK_OFF = (0.04, 0.06)
#: An open hand the planning world puts in the frame moves this far toward the doorway's
#: centre line at a time [m] ...
CENTRE_STEP = 0.02
#: ... at most this many times (`clear_of_frame`).
CENTRE_STEPS = 4
#: The straight move is checked this far apart in joint space (max-norm) [rad].
LINE_STEP = 0.02
#: The planning world's wall and frame obstacles.
FRAME_OBSTACLES = FRAME_OBSTACLE_NAMES
#: The obstacles the arm may push (the leaf, by the lever too).
LEAF_OBSTACLES = LEAF_OBSTACLE_NAMES
#: The hand is kept this far from the hinge axis (horizontally) while the base may drive on
#: [m] (the leaf pushed there at the base's 0.5 m/s turns at 1.4 rad/s): a hand in front of
#: the base (`through.front_goal`) is at least 0.47 m from the hinge of the narrowest doorway
#: (0.75 m), a handle 0.63 m.
MIN_PUSH_RADIUS = 0.35
#: The hand's fingertip links (the side's prefix first).
FINGER_TIPS = ("gripper_l_finger_tip_link", "gripper_r_finger_tip_link")


def plan_clear_of_frame(
    ctx: OpenerContext,
    goal: np.ndarray,
    deadline: float,
    touch: Sequence[str] = LEAF_OBSTACLES,
) -> JointPath:
    """A path of the working arm to the joint `goal` that keeps the first of
    `FRAME_CLEARANCES` it can from the wall and frame (the obstacles in `touch` may be
    touched: the leaf and lever).

    A hand that starts nearer to the frame than the first clearance (just let go of a knob
    beside the jamb), or whose straight joint-space move to `goal` passes nearer
    (`line_clear`: a lever let go of beside the jamb of a narrow doorway), first moves away
    from it (`BACK_OFF`, once; the straight move is not checked while the base still rolls
    on). A base still rolling on after a hold stops before an arm that starts that near
    backs off (`stop_rolling`): it carried the arm into the jamb while it did (a lever
    0.84-0.86 m up, `thesis`: the upper arm, its elbow out to the low handle, 2 cm from the
    latch-side jamb, met it with 1.5-1.7 kN 0.24 s into the back-off)."""
    world = ctx.world
    nominal = world.obstacles
    backed = False
    try:
        for k, clearance in enumerate(FRAME_CLEARANCES):
            world.set_obstacles([_grown(o, clearance) for o in nominal])
            if not backed and clearance > 0 and _near_frame(ctx, goal, touch, first=k == 0):
                world.set_obstacles(nominal)
                stop_rolling(ctx, deadline)
                _back_off(ctx, deadline)
                backed = True
                world.set_obstacles([_grown(o, clearance) for o in nominal])
            try:
                with world.allowed(ctx.arm_links(), list(touch)):
                    path = ctx.planner().plan_to_joints(ctx.q_full(), goal)
                log.debug("arm to the front: %.2f m clear of the frame", clearance)
                return path
            except PlanningError as exc:
                log.debug("arm to the front %.2f m clear of the frame: %s", clearance, exc)
                if k == len(FRAME_CLEARANCES) - 1:
                    raise
    finally:
        world.set_obstacles(nominal)
    raise AssertionError("unreachable")  # pragma: no cover


def _near_frame(ctx: OpenerContext, goal: np.ndarray, touch: Sequence[str], first: bool) -> bool:
    """Whether the hand should back off before the move to `goal` at the world's clearance:
    its start is not clear, or (at the `first` clearance, the base standing) the straight
    move is not."""
    if not start_clear(ctx):
        return True
    return first and ctx.rolling is None and not line_clear(ctx, goal, touch)


def line_clear(
    ctx: OpenerContext,
    goal: np.ndarray,
    touch: Sequence[str] = LEAF_OBSTACLES,
    q: np.ndarray | None = None,
) -> bool:
    """Whether the working arm's straight joint-space move from where it is (or from the full
    joint vector `q`) to `goal` is clear of the planning world as set (the obstacles in
    `touch` allowed), checked every `LINE_STEP` [rad] (max-norm) (the planner takes that
    move if it is clear)."""
    q = ctx.q_full() if q is None else q
    start = q[ctx.robot.group_indices(ctx.group)]
    checker = ctx.world.group_checker(ctx.group)
    checker.set_fixed(q)
    n = max(2, math.ceil(float(np.abs(goal - start).max()) / LINE_STEP) + 1)
    with ctx.world.allowed(ctx.arm_links(), list(touch)):
        return all(checker.is_valid(start + s * (goal - start)) for s in np.linspace(0, 1, n))


def start_clear(ctx: OpenerContext) -> bool:
    """Whether the arm is clear of the planning world now (the leaf and lever allowed)."""
    with ctx.world.allowed(ctx.arm_links(), list(LEAF_OBSTACLES)):
        checker, q = ctx.world.group_checker(ctx.group), ctx.q_full()
        checker.set_fixed(q)
        return bool(checker.is_valid(q[ctx.robot.group_indices(ctx.group)]))


def clear_of_frame(ctx: OpenerContext, each: Callable[[], None] | None = None) -> None:
    """Move the open hand toward the doorway's centre line (`CENTRE_STEP` at a time, at most
    `CENTRE_STEPS`) while the planning world puts the arm in the door frame.

    The hand is where the handle was, so the real frame is not there: the perceived one is
    off by centimetres (σ 3-5 cm), and the arm's way to the front could not be planned from
    a start in it. Toward the centre line is away from the latch-side jamb and the wall.

    Args:
        ctx: The opener's context.
        each: Run before every command (the base rolling on under the arm), or None.
    """
    b = ctx.backend
    servo = CartesianServo(b, ctx.robot, ctx.side)
    for _ in range(CENTRE_STEPS):
        if start_clear(ctx):
            return
        servo.sync()
        T_bd = ctx.T_base("doors")
        T = servo.measured_pose()
        y_hand = float(T_bd.actInv(T.translation)[1])
        toward = float(np.sign(ctx.doorway_centre_y() - y_hand))
        T_ob = b.odometry().T_odom_base
        R_o, p_o = T_ob.rotation @ T.rotation, T_ob.act(T.translation)
        step = T_ob.rotation @ T_bd.rotation @ np.array([0.0, toward * CENTRE_STEP, 0.0])
        log.info("letting go: the arm is in the perceived frame; the hand 2 cm toward the centre")
        for a in np.linspace(0.0, 1.0, 6)[1:]:
            if each is not None:
                each()
            servo.command(b.odometry().T_odom_base.inverse() * pin.SE3(R_o, p_o + a * step))
            b.step(10)  # a command every 20 ms
        ctx.refresh_world()


def stop_rolling(ctx: OpenerContext, deadline: float) -> None:
    """Brake a base still rolling on after a hold (`ctx.rolling`) to standstill, one
    rate-limited command a control period (0.15 m/s stops within 0.15 s, 1.1 cm at the
    `thesis` deceleration), and forget it: the base drives on from standstill."""
    if ctx.rolling is None:
        return
    period = max(1, round(ctx.config.drive.control_period / ctx.backend.timestep))
    while not ctx.rolling.brake() and ctx.backend.time < deadline:
        ctx.backend.step(period)
    log.info("arm to the front: the base stopped rolling on before the hand backs off")
    ctx.rolling = None


def _back_off(ctx: OpenerContext, deadline: float) -> None:
    """Move the hand away from the latch-side jamb: toward the doorway's centre line and
    back toward the robot (`BACK_OFF`, as far as the nominal planning world lets it)."""
    T_bd = ctx.T_base("doors")
    T = ctx.tool_pose_measured()
    y_hand = float(T_bd.actInv(T.translation)[1])
    toward = float(np.sign(ctx.doorway_centre_y() - y_hand))
    away = T_bd.rotation @ np.array([-BACK_OFF[0], toward * BACK_OFF[1], 0.0])
    goal = pin.SE3(T.rotation, T.translation + away)
    with ctx.world.allowed(ctx.arm_links(), list(LEAF_OBSTACLES)):
        line = ctx.planner().cartesian_line(ctx.q_full(), goal)
    log.debug("arm to the front: backing off %.0f%% (%s)", 100 * line.fraction, line.reason)
    if line.fraction > 0:
        ctx.run_path(line.path, deadline, tolerance=math.inf)


def _grown(o: Obstacle, by: float) -> Obstacle:
    """A wall or frame box grown by `by` [m] on every side; other obstacles as they are."""
    if by <= 0 or o.name not in FRAME_OBSTACLES or o.shape != "box":
        return o
    return Obstacle(o.name, o.shape, o.T_base, tuple(s + by for s in o.size))


def hinge_radii(ctx: OpenerContext, traj: Trajectory) -> np.ndarray:
    """The least horizontal distance [m] of the working hand (its tool frame and fingertips)
    from the hinge axis as perceived (`OpenerContext.hinge_axis`) at each sample of `traj`."""
    point, axis = ctx.hinge_axis()
    k = axis / np.linalg.norm(axis)
    cols = [list(traj.names).index(n) for n in ctx.robot.groups[ctx.group]]
    q = ctx.q_full()
    frames = [ctx.tool, *(f"{ctx.side[0]}_{n}" for n in FINGER_TIPS)]
    out = np.empty(len(traj.times))
    for i, row in enumerate(traj.positions[:, cols]):
        conf = ctx.configuration(ctx.robot.with_group(q, ctx.group, row))
        d = [conf.T_base_frame(f).translation - point for f in frames]
        out[i] = min(float(np.linalg.norm(v - (v @ k) * k)) for v in d)
    return out


def hand_near_hinge_until(ctx: OpenerContext, traj: Trajectory, lag: float) -> float:
    """When the rest of the arm's move keeps the hand `MIN_PUSH_RADIUS` from the hinge [s
    after the trajectory starts]: after its last sample nearer, plus the arm's `lag` [s]
    behind its trajectory; 0 if none is (or the door is pulled: the hand is not pushing it)
    and the whole move if its end is nearer."""
    if ctx.description.push_pull is not PushPull.PUSH:
        return 0.0
    near = np.flatnonzero(hinge_radii(ctx, traj) < MIN_PUSH_RADIUS)
    if not len(near):
        return 0.0
    k = int(near[-1])
    if k == len(traj.times) - 1:
        return float(traj.duration)
    return min(float(traj.times[k + 1]) + lag, float(traj.duration))
