"""The arm that takes a pull door's edge over sets off during the swing (`pull_spring`).

After the edge arm has taken the leaf's latch edge and the handle arm has let go of the
handle, the swing (`swing.swing_door`) carries the leaf wide with the edge arm and the base,
and the handle arm then takes the edge over above the handle (`spring.hand_over_edge`). Its
move to the take-over's pre-hook pose took 2.1 s (`fast`) to 2.5 s (`thesis`) with the base
standing, after a swing of 4-12 s in which it only waited raised.

Here that move is planned before the swing starts, in the world as it will be at the
swing's end (the leaf turned to its end angle about the hinge as the hands felt it, seen from
where the base's reference ends; the edge arm where a dry run of the swing's servo puts it,
`swing.swing_reach`), and sent during the swing so that it ends when the swing does: at
the latest start, not before the handle arm is raised, for which every sample of the move
still inside the swing is clear, by `AHEAD_CLEARANCE`, of the leaf and its lever where the
swing will have turned them then and of the edge arm where the dry run has it then; if none
is, the move runs after the swing as before. `spring.hand_over_edge` then comes onto the
edge from where the arm is, along a line to the grasp at the angle the leaf is felt at (if
that line is blocked, it plans from there as before).

Measured (2026-12-16, `benchmarks/matrix.py --only 'pull/*' --n 2`, the matrix's doors 0-1
of each pull cell, σ 1 cm / 0.02 rad; main d0bf43e against this with
`pull_through.nearest_turns`, the same doors and seeds, run the same hour): the same 30 of 32
succeed (the other two fail on both: `hooking_edge` not held, `handing_over` no take-over
IK), 0 N on the frame; median optimal pose -> 0.5 m past 46.2 -> 43.5 s (`thesis`, each
episode 0.98-4.50 s faster) and 27.6 -> 25.4 s (`fast`, -3.28 to +0.12 s, median -2.13 s);
the base stands 2.4-2.9 s in `handing_over` instead of 4.6-6.0 s.
"""

from __future__ import annotations

import logging
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.collision.checker import GroupChecker
from dooropen.collision.door_scene import carried
from dooropen.collision.obstacles import Obstacle
from dooropen.ik import UnreachableError
from dooropen.opener import pull
from dooropen.opener.carry import profile, rotation_about
from dooropen.opener.context import OpenerContext
from dooropen.opener.swing import SwingPlan, raised, track_at
from dooropen.planning import PlanningError, Trajectory, time_parameterize

__all__ = [
    "AHEAD_CLEARANCE",
    "Ahead",
    "Links",
    "Sender",
    "during_swing",
    "heights",
    "holding_links",
    "over_handle",
    "plan_ahead",
    "ways",
]

log = logging.getLogger(__name__)

#: Where the take-over `spring.OVER_HANDLE` above the handle has no way: as high as the arm
#: takes the edge with the torso down
#: [m above the floor] (the edge at 90°, its tool 0.43 m ahead of the base: IK solutions up
#: to 1.28 m, none at 1.29-1.30 m, which a 1.15 m handle asked for) ...
TAKEOVER_TOP = 1.26
#: ... but at least this far above the handle's axis [m] (the fingers clear of the lever's
#: bar by the planner's clearance; 4 cm above it they were not).
OVER_HANDLE_MIN = 0.06
#: Heights tried between them, this far apart [m].
TAKEOVER_STEP = 0.02
#: The take-over is no lower than this above the floor [m] (`over_handle`; the lowest the
#: doors of the coverage matrix and the soaks, handles from 0.9 m up, take it at): an edge
#: taken over lower leaves the arm too little of the elbow's bend as the base comes up to
#: the leaf into the gap (the elbow at its 2.32 rad stop). Pull doors with handles 0.80 m
#: up, taken over 0.95 m up, lost the leaf in `entering_gap` (4 of 4, pads 0/0 N), and 3 of
#: 5 wider ones taken over 1.00 m up; 1.04-1.10 m up none.
TAKEOVER_LOW = 1.04
#: Links of the arm holding the leaf that the take-over's checks let near it (None: its
#: gripper's, `CollisionWorld.GRIPPER_LINKS`).
Links = list[str] | None

#: The move's samples inside the swing keep this far from the leaf, its lever and the edge
#: arm as predicted [m] (the base tracks its reference to ~2 mm, the hinge refit moves the leaf
#: by ~1 cm).
AHEAD_CLEARANCE = 0.03
#: Later starts are tried in these steps [s] ...
START_STEP = 0.1
#: ... and the move is checked at samples this far apart [s].
SAMPLE_DT = 0.05


class Ahead:
    """A take-over move to send during the swing: `traj` at swing time `start` [s]."""

    def __init__(self, traj: Trajectory, start: float) -> None:
        self.traj, self.start = traj, start


class Sender:
    """Sends the take-over move `ahead` at its start during the swing (a `swing.DuringSwing`);
    a tick late, or the other arm not raised then, it is not sent (its checks would not hold)
    and the move runs after the swing."""

    def __init__(self, ctx: OpenerContext, ahead: Ahead, raising: tuple[Trajectory, float]):
        self.ctx, self.ahead, self.raising = ctx, ahead, raising
        self.sent: tuple[Trajectory, float] | None = None
        self.done = False

    def __call__(self, t: float) -> None:
        ctx, ahead = self.ctx, self.ahead
        if self.done or t < ahead.start:
            return
        self.done = True
        if t - ahead.start > ctx.config.drive.control_period + 1e-9 or not raised(
            ctx, self.raising
        ):
            log.info("taking the edge over during the swing: not sent (late or not raised)")
            return
        b = ctx.backend
        assert ctx.handle_arm is not None
        b.set_gripper(ctx.handle_arm, 0.09, ctx.config.gripper_effort)
        b.set_joint_trajectory(
            list(ahead.traj.names), ahead.traj.times.tolist(), ahead.traj.positions
        )
        self.sent = (ahead.traj, b.time)


def during_swing(
    ctx: OpenerContext,
    goal_of: Callable[[pin.SE3, np.ndarray], np.ndarray],
    below: float,
    out: float = pull.HOOK_OUT,
) -> Callable[[SwingPlan], Sender | None]:
    """For `swing.swing_door`'s `during`: the take-over move planned (`plan_ahead`) to the
    pre-hook pose `out` [m] beyond the edge `below` [m] below the handle's axis (negative:
    above), its joint goal for a tool pose and a whole-robot configuration from `goal_of`,
    sent during the swing; None if no start is clear."""

    def make(sp: SwingPlan) -> Sender | None:
        traj, t_sent = sp.moving
        rest = float(traj.duration) - (ctx.backend.time - t_sent)
        after = max(0.0, rest) + ctx.config.settle
        ahead = plan_ahead(ctx, sp, traj.positions[-1], after, goal_of, below, out)
        return None if ahead is None else Sender(ctx, ahead, sp.moving)

    return make


def plan_ahead(
    ctx: OpenerContext,
    sp: SwingPlan,
    q_hold: np.ndarray,
    after: float,
    goal_of: Callable[[pin.SE3, np.ndarray], np.ndarray],
    below: float,
    out: float = pull.HOOK_OUT,
) -> Ahead | None:
    """Plan the handle arm's move to the take-over's pre-hook pose for the swing's end and
    when in the swing to send it (see the module docstring); None if no start is clear.

    Args:
        ctx: The context (`ctx.side` the edge arm, `ctx.handle_arm` the other).
        sp: The swing about to start.
        q_hold: The handle arm's joints when the move may start (raised).
        after: Swing time before which the move may not start [s] (the arm still rises).
        goal_of: The handle arm's joint goal for a tool pose [base_footprint] and a
            whole-robot configuration (`spring.elbow_back`).
        below: The grasp this far below the handle's axis [m] (negative: above it).
        out: The pre-hook pose this far beyond the edge along the leaf's plane [m].
    """
    assert ctx.handle_arm is not None
    plan, hinge, sweep, duration, ramp = sp.plan, sp.hinge, sp.sweep, sp.duration, sp.ramp
    track = list(sp.track)
    edge_arm, hold = ctx.side, ctx.handle_arm
    b, world = ctx.backend, ctx.world
    o = b.odometry()
    T_ob0 = o.T_odom_base
    n = len(plan)

    def T_rel(u: float, leaf: bool) -> pin.SE3:  # base at the start -> base at share u
        xy = plan[min(n - 1, round(u * (n - 1)))]
        T_ob = pin.SE3(T_ob0.rotation, np.array([xy[0], xy[1], T_ob0.translation[2]]))
        turn = rotation_about(*hinge, u * sweep) if leaf else pin.SE3.Identity()
        return T_ob.inverse() * turn * T_ob0

    ctx.refresh_world()
    nominal = world.obstacles

    def world_at(u: float) -> list[Obstacle]:
        return carried(nominal, T_rel(u, True), T_rel(u, False))

    q0 = ctx.q_full()
    q_end = ctx.robot.with_group(q0, f"{edge_arm}_arm", track_at(track, 1.0))
    q_start = ctx.robot.with_group(q_end, f"{hold}_arm", q_hold)
    a_end = ctx.door_angle + sweep
    cfg = ctx.config
    ctx.side = hold
    try:
        world.set_obstacles(world_at(1.0))
        traj: Trajectory | None = None
        why = ""
        for flip in (False, True):  # the hand's roll as `spring.hand_over_edge` tries them
            T_pre = T_rel(1.0, False) * pull.edge_grasp_pose(ctx, a_end, out, flip, below)
            try:
                goal = goal_of(T_pre, q_start)
                path = ctx.planner().plan_to_joints(q_start, goal)
            except (PlanningError, UnreachableError) as exc:
                why = str(exc)
                continue
            traj = time_parameterize(
                path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc
            )
            break
        if traj is None:
            log.info("taking the edge over during the swing: no way (%s)", why)
            return None
        cols = [list(traj.names).index(x) for x in ctx.robot.groups[ctx.group]]
        k = np.unique(np.searchsorted(traj.times, np.arange(0.0, float(traj.duration), SAMPLE_DT)))
        checker = world.group_checker(ctx.group, AHEAD_CLEARANCE)
        start = max(after, duration - float(traj.duration))
        other = "left_arm" if ctx.group == "right_arm" else "right_arm"

        def set_world(u: float) -> None:
            world.set_obstacles(world_at(u))

        def fixed_at(u: float) -> np.ndarray:
            return ctx.robot.with_group(q_start, other, track_at(track, u))

        while start < duration:
            if clear_during(checker, traj, cols, k, start, duration, ramp, set_world, fixed_at):
                log.info(
                    "taking the edge over during the swing: the arm sets off at %.2f s of "
                    "%.2f s, there in %.2f s",
                    start,
                    duration,
                    traj.duration,
                )
                return Ahead(traj, start)
            start += START_STEP
        log.info("taking the edge over during the swing: no start clear of the leaf")
        return None
    finally:
        ctx.side = edge_arm
        ctx.refresh_world()


def clear_during(
    checker: GroupChecker,
    traj: Trajectory,
    cols: list[int],
    k: np.ndarray,
    start: float,
    duration: float,
    ramp: float,
    world_at: Callable[[float], None],
    fixed_at: Callable[[float], np.ndarray],
) -> bool:
    """Whether the move `traj`'s samples `k` (its group's columns `cols`), sent at time `start`
    [s] of a motion of `duration` [s] on `carry.profile` (`ramp`), are clear of the world as
    `world_at(u)` sets it and of the robot's other joints at `fixed_at(u)` (whole-robot
    configuration) at each sample's share u of that motion; the samples after it are not
    checked (they were planned in its end world): the take-over during the swing, the edge
    arm setting off during the pull (`hook_ahead`)."""
    for i in k:
        t = start + float(traj.times[i])
        if t >= duration:
            break
        u = profile(t / duration, ramp)
        world_at(u)
        checker.set_fixed(fixed_at(u))
        if not checker.is_valid(traj.positions[i, cols]):
            return False
    return True


def holding_links(ctx: OpenerContext, side: str) -> list[str]:
    """The collision links of arm `side` (the arm holding the leaf while the other takes it
    over): allowed against the leaf in the take-over's fallback checks. Its hand holds the
    leaf and its forearm may lie within the checks' clearance of it (a leaf held 0.95 m up put
    the forearm within 3 cm: every IK solution of the other arm was refused), which no pose of
    the other arm changes."""
    return [link for link in ctx.world.links if link.startswith(f"{side[0]}_")]


def over_handle(ctx: OpenerContext, over: float) -> float:
    """How far above the handle's axis the take-over grasps the edge [m]: `over`, or more
    where that is below `TAKEOVER_LOW` above the floor (the frames' grip height)."""
    grip_z = float(ctx.tree.lookup_transform("doors", "handle_grip").translation[2])
    return max(over, TAKEOVER_LOW - grip_z)


def heights(ctx: OpenerContext, over: float) -> list[float]:
    """Where the take-over may grasp the edge, as `pull.edge_grasp_pose`'s `below` [m]
    (negative: above the handle's axis): `over` above the handle (`spring.OVER_HANDLE`), then lower,
    `TAKEOVER_STEP` apart, from no higher than `TAKEOVER_TOP` (the arm's reach) down to
    `OVER_HANDLE_MIN` above it (a handle higher than that leaves only the first)."""
    grip_z = float(ctx.tree.lookup_transform("doors", "handle_grip").translation[2])
    out = [-over]
    low = min(over - TAKEOVER_STEP, TAKEOVER_TOP - grip_z)
    while low >= OVER_HANDLE_MIN - 1e-9:
        out.append(-low)
        low -= TAKEOVER_STEP
    return out


def ways(ctx: OpenerContext, over: float, holding: str) -> list[tuple[float, bool, Links]]:
    """The take-over's tries after the swing, in order, as (`below` [m] of
    `pull.edge_grasp_pose`, the hand rolled half a turn, the links of the arm `holding` the
    leaf let near it, or None for its gripper's only): `over` above the handle either roll,
    then, if neither has a way, `heights` with the holding arm's links let near the leaf."""
    near = holding_links(ctx, holding)
    out: list[tuple[float, bool, Links]] = [(-over, f, None) for f in (False, True)]
    return out + [(b, f, near) for b in heights(ctx, over) for f in (False, True)]
