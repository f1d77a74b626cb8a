"""Shared steps before the handle: prepare the arms and drive to the optimal pose.

Each step is a function `(ctx, deadline) -> outcome` (`done`, or raises `CheckError`); the
door strategies put them into their transition tables.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Odometry, Side
from dooropen.collision import CollisionWorld
from dooropen.ik import UnreachableError
from dooropen.kinematics import TOOL_FRAMES, TUCK_RIGHT, RobotModel
from dooropen.messages import PushPull
from dooropen.opener.config import CheckError
from dooropen.opener.context import ARM_LINKS, OpenerContext
from dooropen.planning import JointPath, PlanningError, Trajectory, time_parameterize

__all__ = ["LEFT_IDLE", "MIRROR", "approach", "idle_tuck", "prepare"]

#: Clearance kept between the arm's farthest point (link frames and tool, plus this for the
#: links' size and tracking error) and the wall while the arm moves as the base drives [m].
ARM_WALL_MARGIN = 0.3
#: Plans of the ready motion tried for one that keeps the wall out of the arm's reach.
READY_PLANS = 3
#: An arm still moving reaches at most this farther than where it ends [m]
#: (`within_final_reach`).
REACH_SLACK = 0.01
#: The approach's last stretch (staging line to optimal pose) comes in at most this far
#: across per metre toward the wall (1: 45° off the door's normal) [m/m].
VIA_SLOPE = 1.0

log = logging.getLogger(__name__)

LEFT_IDLE = np.array([0.05, 0.0, 0.0, -1.6, 0.0, -0.4, 0.0])
MIRROR = np.array([-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0])  # left <-> right arm joint values


def idle_tuck(robot: RobotModel, side: Side, folded: bool = False) -> np.ndarray:
    """Joint goal of the idle arm.

    The right arm takes the SRDF's tuck (unless `folded`). The SRDF's left tuck crosses under
    the right arm and puts the left hand under the right shoulder, in the way of a working
    right arm; an idle left arm is instead folded up in front of its own shoulder, within the
    base's width. `folded` folds a right arm the same way (mirrored): a pull door's working
    left arm reaches across the front, where the SRDF's right tuck lies.
    """
    if folded and side == "right":
        return LEFT_IDLE * MIRROR
    if side == "right":
        return np.array([TUCK_RIGHT[n] for n in robot.groups["right_arm"]])
    return LEFT_IDLE.copy()


def working_side(ctx: OpenerContext) -> Side:
    """The arm on the handle's side: the one away from the hinge (or the strategy's
    `ctx.handle_arm`)."""
    if ctx.handle_arm is not None:
        return ctx.handle_arm
    return "left" if ctx.hinge_right() else "right"


#: A ready-pose seed of the left arm with the elbow in and down, below the shoulder: the arm
#: stays inside the doorway's width when the base drives in with the hand on the handle.
ELBOW_IN_SEED = np.array([0.0, -0.1, -0.7, -1.57, 1.0, -0.95, 0.75])


def prepare(
    ctx: OpenerContext,
    deadline: float,
    elbow_in: bool = False,
    ready: np.ndarray | None = None,
    tool: Callable[[OpenerContext], pin.SE3] | None = None,
    early: bool = False,
) -> str:
    """Open the working gripper, look at the handle, tuck the other arm, working arm ready.

    With `elbow_in` the working arm's elbow is in and down (`ELBOW_IN_SEED`) and the other arm
    is folded in front of its own shoulder (the right arm's SRDF tuck puts its fingers at the
    left shoulder, where an elbow-in left arm turns). `ready`: the ready pose as a left arm's
    joint goal (mirrored for the right arm) instead of the tool pose before the handle.
    `tool`: the ready tool pose [base_footprint] instead of that one (the fixed one if no
    motion to it is planned), e.g. the pre-grasp as seen from the optimal pose. `early`: the
    base may pass the staging pose while the arms still move once the rest of their motions
    reaches no farther from the base than where they end (`within_final_reach`;
    `ctx.arm_clear_time`), instead of once they have ended."""
    ctx.side = working_side(ctx)
    other: Side = "right" if ctx.side == "left" else "left"
    ctx.backend.set_gripper(ctx.side, 0.08, ctx.config.gripper_effort)
    ctx.look_at(ctx.T_base("handle_grip").translation)
    ctx.refresh_world()
    # The other arm tucked (a joint goal), then the working arm to its ready pose.
    q = ctx.q_full()
    folded = elbow_in or ctx.description.push_pull is PushPull.PULL
    goal = idle_tuck(ctx.robot, other, folded=folded)
    path_tuck = ctx.planner(f"{other}_arm").plan_to_joints(q, goal)
    cfg = ctx.config
    tuck = time_parameterize(path_tuck, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
    # While driving, the tuck runs first and the ready motion after it (planned from the
    # tucked arm), both collision-checked as planned, one arm moving at a time.
    tuck_driving = cfg.arm_while_driving and wall_clear_of_arm(ctx, tuck)
    if not tuck_driving:
        ctx.check_motion(ctx.run_path(path_tuck, deadline), "tucking the other arm")
    q_tucked = ctx.robot.with_group(q, f"{other}_arm", tuck.positions[-1]) if tuck_driving else None
    s = 1.0 if ctx.side == "left" else -1.0
    x = np.array([1.0, 0.0, 0.0])
    y = np.array([0.0, 0.0, 1.0])
    T_ready = pin.SE3(np.column_stack([x, y, np.cross(x, y)]), np.array([0.45, 0.3 * s, 1.0]))
    seed = ELBOW_IN_SEED if elbow_in else np.array([0.4, 0.1, 0.0, -1.6, 0.0, -0.6, 1.57])
    seed = seed * (1.0 if s > 0 else MIRROR)
    if elbow_in and s < 0:  # the same tool pose seen mirrored is rolled half a turn
        seed[6] += math.pi

    def plan() -> JointPath:
        if ready is None:
            return ctx.plan_pose(T_ready, seed, q_tucked)
        q_from = ctx.q_full() if q_tucked is None else q_tucked
        return ctx.planner().plan_to_joints(q_from, ready * (1.0 if s > 0 else MIRROR))

    if tool is not None:
        T_fixed, T_ready = T_ready, tool(ctx)
        try:
            path = plan()
        except (PlanningError, UnreachableError) as exc:
            log.info("ready pose %s not planned (%s): the fixed one", T_ready.translation, exc)
            T_ready = T_fixed
            path = plan()
    else:
        path = plan()
    for attempt in range(READY_PLANS if cfg.arm_while_driving else 0):
        if attempt:  # another plan may keep the arm closer to the body (planning: no sim time)
            path = plan()
        traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
        if wall_clear_of_arm(ctx, traj):
            # The servos follow the trajectories while `approach` drives to the staging pose;
            # the working arm holds still until the tuck has ended.
            names, goals = list(traj.names), [traj.positions[-1]]
            t0 = 0.0
            if tuck_driving:
                ctx.backend.set_joint_trajectory(
                    list(tuck.names), tuck.times.tolist(), tuck.positions
                )
                t0 = tuck.duration + cfg.settle
                names, goals = [*tuck.names, *names], [tuck.positions[-1], *goals]
            ctx.backend.set_joint_trajectory(
                list(traj.names), (t0 + traj.times).tolist(), traj.positions
            )
            ctx.arm_goal = (tuple(names), np.concatenate(goals))
            ctx.arm_goal_time = ctx.backend.time + t0 + traj.duration
            if early:
                clear = t0 + within_final_reach(ctx, traj)
                if tuck_driving:
                    clear = max(clear, within_final_reach(ctx, tuck))
                ctx.arm_clear_time = ctx.backend.time + clear
                log.info(
                    "the base may pass the staging pose %.2f s before the arm is ready",
                    ctx.arm_goal_time - ctx.arm_clear_time,
                )
            return "done"
        if tuck_driving:  # no ready plan keeps the wall out of reach: one motion at a time
            ctx.check_motion(ctx.run_path(path_tuck, deadline), "tucking the other arm")
            tuck_driving = False
    ctx.check_motion(ctx.run_path(path, deadline), "working arm to its ready pose")
    return "done"


def arm_extents(ctx: OpenerContext, traj: Trajectory) -> np.ndarray:
    """Farthest horizontal distance from base_footprint's origin of an arm's link frames and
    tool (the arm `traj` moves) at each sample of `traj` [m]."""
    groups = [
        g for g in ("left_arm", "right_arm") if tuple(ctx.robot.groups[g]) == tuple(traj.names)
    ]
    if not groups:
        raise ValueError(f"trajectory joints {traj.names} are not an arm's group")
    group = groups[0]
    side = group.removesuffix("_arm")
    q = ctx.q_full()
    links = [f"{side[0]}_{n}_link" for n in ARM_LINKS]
    frames = [*links, *CollisionWorld.GRIPPER_LINKS[side], TOOL_FRAMES[group]]
    robot = ctx.robot
    ids = [robot.frame_id(f) for f in frames]
    base = None if robot.is_world("base_footprint") else robot.frame_id("base_footprint")
    out = np.zeros(len(traj.positions))
    for i, row in enumerate(traj.positions):
        oMf = ctx.configuration(robot.with_group(q, group, row)).data.oMf
        oMb = pin.SE3.Identity() if base is None else oMf[base]  # (as T_base_frame, cheaper)
        out[i] = max(float(np.hypot(*oMb.actInv(oMf[k]).translation[:2])) for k in ids)
    return out


def arm_extent(ctx: OpenerContext, traj: Trajectory) -> float:
    """Farthest horizontal distance from base_footprint's origin of an arm's link frames and
    tool (the arm `traj` moves) over every sample of `traj` [m]."""
    return float(arm_extents(ctx, traj).max())


def within_final_reach(ctx: OpenerContext, traj: Trajectory) -> float:
    """From when on [s, from the trajectory's start] no arm point of `traj` reaches farther
    from the base than where the arm ends (`arm_extents`, `REACH_SLACK`): the base may drive
    on toward the wall meanwhile as it may with the arm where it ends."""
    ext = arm_extents(ctx, traj)
    over = np.flatnonzero(ext > ext[-1] + REACH_SLACK)
    return 0.0 if len(over) == 0 else float(traj.times[min(over[-1] + 1, len(ext) - 1)])


def wall_clear_of_arm(ctx: OpenerContext, traj: Trajectory) -> bool:
    """Whether the arm may follow `traj` while the base drives straight from here to the
    staging pose: the wall (and handle) stay farther from the base than the arm reaches plus
    `ARM_WALL_MARGIN` at both ends of the drive (so all along it), and the door opens away."""
    d = ctx.description
    if d.push_pull is not PushPull.PUSH:
        return False
    grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
    axis = ctx.tree.lookup_transform("doors", "handle_axis").translation
    x_wall = min(-d.wall_thickness, float(grip[0]), float(axis[0]))  # nearest face, in doors
    here = ctx.T_base("doors").inverse().translation
    x_staging = float(grip[0]) - ctx.config.reach - ctx.config.staging
    clearance = x_wall - max(float(here[0]), x_staging)
    reach = arm_extent(ctx, traj)
    ok = clearance > reach + ARM_WALL_MARGIN
    log.info("arm while driving: %s (wall %.2f m, arm %.2f m)", ok, clearance, reach)
    return ok


def wait_for_arm(ctx: OpenerContext, deadline: float) -> None:
    """Wait (on simulation time) for an arm trajectory started by `prepare`, then check it."""
    names, goal = ctx.arm_goal
    if not names:
        return
    ctx.arm_goal = ((), np.zeros(0))
    ctx.wait_trajectory(names, deadline)
    ctx.wait(ctx.config.settle, deadline)
    err = float(np.max(np.abs(ctx.backend.joint_state().positions(list(names)) - goal)))
    if err > 0.05:
        raise CheckError(
            f"working arm to its ready pose: arm did not get there (joint error {err:.3f} rad)"
        )


def approach(ctx: OpenerContext, deadline: float) -> str:
    """Drive to the optimal pose: in front of the doorway's centre, the grip `reach` ahead.

    The base faces the door at a staging pose `staging` metres back, so that no turn sweeps
    the arm near the door; the last stretch is straight (omnidirectional, no turning). With
    `omni_approach` the base drives straight to the staging pose and turns on the way (never
    nearer the wall than the staging pose, so the turn sweeps nothing the thesis' did not).
    """
    if ctx.config.omni_approach:
        return approach_via_staging(ctx, deadline)
    y = ctx.doorway_centre_y() if ctx.approach_y is None else ctx.approach_y
    # Look again where the door can be in view: at the staging pose (facing it) and at the
    # optimal pose (closest: least noise); a look that moves the goal drives once more.
    for back, look in ((ctx.config.staging, True), (0.0, True), (0.0, False)):
        grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
        x_goal = float(grip[0]) - ctx.config.reach - back
        if back == 0.0 and not look:
            T = ctx.T_base("doors")
            here = T.actInv(np.zeros(3))  # the base's origin in doors
            yaw = math.atan2(T.rotation[0, 1], T.rotation[0, 0])  # base heading in doors
            if abs(here[0] - x_goal) < 0.03 and abs(here[1] - y) < 0.03 and abs(yaw) < 0.03:
                break
        if back == 0.0:  # the last stretch nears the wall: the arm is at its ready pose first
            wait_for_arm(ctx, deadline)
        res = ctx.driver.go_to_pose(
            x_goal,
            y,
            0.0,
            frame="doors",
            deadline=deadline - ctx.backend.time,
            omni=ctx.config.omni_approach,
        )
        if not res.reached:
            raise CheckError(
                f"did not reach the optimal pose ({res.reason}, {res.position_error:.3f} m)"
            )
        if look:
            ctx.observe(deadline)
    return at_optimal_pose(ctx, deadline)


def at_optimal_pose(ctx: OpenerContext, deadline: float) -> str:
    """Standing at the optimal pose: the arm ready, the head on the handle, the world fresh."""
    wait_for_arm(ctx, deadline)
    ctx.t_optimal = ctx.backend.time
    ctx.look_at(ctx.T_base("handle_grip").translation)
    ctx.refresh_world()
    return "done"


def arm_ready(ctx: OpenerContext) -> bool:
    """Whether the arm's ready motion started by `prepare` (if any) has ended."""
    names, _ = ctx.arm_goal
    return not names or ctx.backend.trajectory_done(list(names))


def settle_head(
    ctx: OpenerContext, deadline: float, tol: float = 0.01, longest: float = 0.3
) -> None:
    """Point the head at the marker and wait until it is there (encoders within `tol` [rad]
    of the command and still), at most `longest` [s]: on the approach it has followed the
    marker, so usually at once."""
    if ctx.perception is None:
        return
    want = np.array(ctx.look_at(ctx.T_base("ar_code").translation))
    t_end = min(deadline, ctx.backend.time + longest)
    names = ["head_pan_joint", "head_tilt_joint"]
    while ctx.backend.time < t_end:
        js = ctx.backend.joint_state()
        idx = [js.names.index(n) for n in names]
        if np.abs(js.position[idx] - want).max() <= tol and np.abs(js.velocity[idx]).max() <= 0.05:
            return
        ctx.backend.step(10)


def staging_y(ctx: OpenerContext, x_goal: float, y_goal: float) -> float:
    """Where on the staging line (`staging` behind the optimal pose) the base passes [m, doors].

    From a start off to the side, the staging pose may move toward it (the last stretch then
    comes in at up to `VIA_SLOPE` across): the turn still ends by that line and the base is
    never nearer the wall while turning, but it drives no sideways detour. Of a few such
    points the one reached soonest is taken: the base waits on the line for its turn and for
    the arm's ready motion, and from there drives at its cap.
    """
    cfg = ctx.config
    x_via = x_goal - cfg.staging
    T = ctx.T_base("doors")
    here = T.actInv(np.zeros(3))  # the base's origin in doors
    yaw = math.atan2(T.rotation[0, 1], T.rotation[0, 0])  # base heading in doors
    if float(here[0]) >= x_via:
        return y_goal
    off = float(np.clip(float(here[1]) - y_goal, -VIA_SLOPE * cfg.staging, VIA_SLOPE * cfg.staging))
    v, w = cfg.drive.max_lin, cfg.drive.max_ang
    wait = max(abs(yaw) / w, ctx.arm_goal_time - ctx.backend.time)
    best, y_best = math.inf, y_goal
    for share in (0.0, 0.25, 0.5, 0.75, 1.0):
        y_via = y_goal + share * off
        to_via = math.hypot(x_via - float(here[0]), y_via - float(here[1])) / v
        t = max(to_via, wait) + math.hypot(cfg.staging, y_via - y_goal) / v
        if t < best - 1e-9:
            best, y_best = t, y_via
    return y_best


def approach_via_staging(ctx: OpenerContext, deadline: float) -> str:
    """`approach` with fewer stops: straight through the staging pose to the optimal pose.

    The base turns to face the door on the way and by the staging pose at the latest (never
    nearer the wall than the staging pose: the turn sweeps nothing the thesis' turn did not),
    passes it without stopping once the arm is ready, and keeps the head on the marker; it
    looks once as it passes the staging pose and once standing at the optimal pose, where a
    look that moved the goal by more than 3 cm drives once more.
    """
    y = ctx.doorway_centre_y() if ctx.approach_y is None else ctx.approach_y
    cfg = ctx.config
    grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
    x_goal = float(grip[0]) - cfg.reach  # handle_grip is fixed in doors: so is the goal
    y_via = staging_y(ctx, x_goal, y)
    ticks = [0]

    def head_on_marker(_o: Odometry) -> None:
        if ctx.perception is not None and ticks[0] % 10 == 0:  # 5 Hz is enough for the head
            ctx.look_at(ctx.T_base("ar_code").translation)
        ticks[0] += 1

    def glance() -> None:  # a look on the way (the head is already on the marker)
        if ctx.perception is None:
            return
        ctx.publish_odometry()
        ctx.looks += 1
        seen = ctx.perception.look(ctx.tree, ctx.backend.odometry().T_odom_base).visible
        if seen and ctx.desc is not None:
            ctx.refresh_world()

    res = ctx.driver.go_via(
        (x_goal - cfg.staging, y_via),
        (x_goal, y),
        0.0,
        frame="doors",
        deadline=deadline - ctx.backend.time,
        track=True,
        gate=lambda: arm_ready(ctx) or ctx.backend.time >= ctx.arm_clear_time,
        on_via=glance,
        on_tick=head_on_marker,
    )
    if not res.reached:
        raise CheckError(
            f"did not reach the optimal pose ({res.reason}, {res.position_error:.3f} m)"
        )
    settle_head(ctx, deadline)
    glance()
    T = ctx.T_base("doors")
    here = T.actInv(np.zeros(3))  # the base's origin in doors
    yaw = math.atan2(T.rotation[0, 1], T.rotation[0, 0])  # base heading in doors
    if abs(here[0] - x_goal) >= 0.03 or abs(here[1] - y) >= 0.03 or abs(yaw) >= 0.03:
        res = ctx.driver.go_to_pose(
            x_goal, y, 0.0, frame="doors", deadline=deadline - ctx.backend.time, omni=True
        )
        if not res.reached:
            raise CheckError(
                f"did not reach the optimal pose ({res.reason}, {res.position_error:.3f} m)"
            )
    return at_optimal_pose(ctx, deadline)
