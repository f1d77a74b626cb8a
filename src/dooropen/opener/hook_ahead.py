"""The edge arm of a pull door sets off for the gap while the handle arm still pulls.

On a pull door (`spring`) the handle arm pulls the leaf ajar (`pull.pull_door`), and only
then did the other arm (the *edge arm*) go to the pre-hook pose beyond the latch edge
(`pull.HOOK_OUT`) and take the edge (`pull.hook_edge`): 1.2-1.5 s of its move with the base,
the leaf and the handle arm standing, before the 0.7-1.0 s line onto the edge.

Here that move is planned before the pull starts, in the world as it will be at the pull's
end (the leaf turned by the pull's angle about the hinge as the handle in the hand put it,
`pull.felt_hinge`; the handle arm where a dry run of the pull's servo puts it), and sent
during the pull at the latest start (the pull's ramp profile, `carry.profile`) for which
every sample of the move still inside the pull is clear, by `takeover.AHEAD_CLEARANCE`, of the
leaf and its handle where the pull will have turned them then and of the handle arm where
the dry run has it then; if none is, the move runs after the pull as before. The leaf is
latched shut until the pull begins and the pre-hook pose lies beyond the leaf's edge (its
arc's radius), so the move does not wait for the gap: only the line onto the edge does.
`hook_from_here` then comes onto the edge from where the arm is, along a line to the grasp at
the angle the pull ended at (first to the pre-hook pose at that angle if the pull ended
elsewhere than planned, its reach ending); if that is blocked, the arm did not get there, or
the swing's dry run would not follow from that grasp, `pull.hook_edge` plans from where the
arm is, its IK seeded from where the arm set off (`take_edge`).
"""

from __future__ import annotations

import logging
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Side
from dooropen.collision import CollisionWorld
from dooropen.opener import edge_grip, handle, pull
from dooropen.opener.carry import RAMP, hinge_odom, rotation_about
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.posture import PostureServo
from dooropen.opener.swing import SWING_ANGLE, DryArm, arm_arrived, swing_reach, track_at
from dooropen.opener.takeover import AHEAD_CLEARANCE, SAMPLE_DT, START_STEP, clear_during
from dooropen.planning import PlanningError, Trajectory, time_parameterize

__all__ = ["HookAhead", "during_pull", "hook_from_here", "plan_during_pull", "take_edge"]

log = logging.getLogger(__name__)

#: Ticks of the dry run of the handle arm's servo along the pull (`_pull_track`).
TRACK_TICKS = 40


class HookAhead:
    """The edge arm's move to the pre-hook pose, sent during the pull at pull time `start`
    [s] (`rolled`: the hand's roll, as `pull.edge_grasp_pose`'s `flip`); `sent`: the
    trajectory and when it was sent [s, sim], once it was."""

    def __init__(
        self, ctx: OpenerContext, side: Side, traj: Trajectory, start: float, rolled: bool
    ) -> None:
        self.ctx, self.side, self.traj, self.start, self.rolled = ctx, side, traj, start, rolled
        self.sent: tuple[Trajectory, float] | None = None
        self.done = False
        #: The edge arm's joints where it sets off from (its group's, `traj`'s first sample).
        cols = [list(traj.names).index(x) for x in ctx.robot.groups[f"{side}_arm"]]
        self.set_off = np.asarray(traj.positions[0, cols], dtype=float).copy()

    def __call__(self, t: float) -> None:
        """`carry.carry_leaf`'s `on_tick`: send the move at its start (a tick late, it is not
        sent: its checks would not hold, and `pull.hook_edge` plans after the pull)."""
        if self.done or t < self.start:
            return
        self.done = True
        ctx = self.ctx
        if t - self.start > ctx.config.drive.control_period + 1e-9:
            log.info("to the leaf's edge during the pull: not sent (late)")
            return
        b = ctx.backend
        b.set_gripper(self.side, edge_grip.HOOK_OPEN, ctx.config.gripper_effort)
        b.set_joint_trajectory(list(self.traj.names), self.traj.times.tolist(), self.traj.positions)
        self.sent = (self.traj, b.time)


def _pull_track(
    ctx: OpenerContext, angle: float, twist: Callable[[float], pin.SE3] | None
) -> list[tuple[float, np.ndarray]]:
    """The handle arm's (share of the pull, joints) along the pull of `angle` [rad]: a dry
    run of the pull's servo (`PostureServo`, as `carry.carry_leaf`) on the kinematic model,
    the hand's grasp carried about the hinge (and `twist`ed, a knob turned back)."""
    b = ctx.backend
    p_o, k_o = hinge_odom(ctx)
    T_bo = b.odometry().T_odom_base.inverse()
    p, k = T_bo.act(p_o), T_bo.rotation @ k_o
    js = b.joint_state()
    dry = DryArm(js.names, js.position)
    idx = [js.names.index(n) for n in ctx.robot.groups[ctx.group]]
    servo = PostureServo(dry, ctx.robot, ctx.side)  # type: ignore[arg-type]
    T0 = servo.measured_pose()
    track = [(0.0, dry.position[idx].copy())]
    for i in range(1, TRACK_TICKS + 1):
        u = i / TRACK_TICKS
        T = rotation_about(p, k, u * angle) * T0
        if twist is not None:
            T = T * twist(u)
        servo.command(T)
        track.append((u, dry.position[idx].copy()))
    return track


def plan_during_pull(
    ctx: OpenerContext,
    angle: float,
    duration: float,
    twist: Callable[[float], pin.SE3] | None,
    below: float = pull.BELOW_HANDLE,
) -> HookAhead | None:
    """Plan the edge arm's move to the pre-hook pose for the end of a pull of `angle` [rad]
    in `duration` [s] (`carry.RAMP`'s profile; `twist` as the pull's) and when in the pull to
    send it (see the module docstring); None if it has no way or no start is clear.

    `ctx.side` is the handle arm (pulling), `ctx.handle_arm` too; the edge arm is the other.
    """
    hold = ctx.side
    edge: Side = "right" if hold == "left" else "left"
    keep_angle = ctx.door_angle
    world = ctx.world
    q0 = ctx.q_full()
    try:
        track = _pull_track(ctx, angle, twist)
        q_end = ctx.robot.with_group(q0, f"{hold}_arm", track[-1][1])
        ctx.side = edge
        ctx.door_angle = angle
        ctx.refresh_world()
        best, why = pull._hook_ways(ctx, below, q_end)
        if best is None:
            log.info("to the leaf's edge during the pull: no way (%s)", why)
            return None
        _, rolled, path, _ = best
        cfg = ctx.config
        traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
        cols = [list(traj.names).index(x) for x in ctx.robot.groups[ctx.group]]
        k = np.unique(np.searchsorted(traj.times, np.arange(0.0, float(traj.duration), SAMPLE_DT)))
        checker = world.group_checker(ctx.group, AHEAD_CLEARANCE)
        start = max(0.0, duration - float(traj.duration))

        def world_at(u: float) -> None:
            ctx.door_angle = u * angle
            ctx.refresh_world()

        def fixed_at(u: float) -> np.ndarray:
            return ctx.robot.with_group(q0, f"{hold}_arm", track_at(track, u))

        while start < duration:
            if clear_during(checker, traj, cols, k, start, duration, RAMP, world_at, fixed_at):
                log.info(
                    "to the leaf's edge during the pull: the arm sets off at %.2f s of %.2f s, "
                    "there in %.2f s",
                    start,
                    duration,
                    traj.duration,
                )
                return HookAhead(ctx, edge, traj, start, rolled)
            start += START_STEP
        log.info("to the leaf's edge during the pull: no start clear of the leaf")
        return None
    finally:
        ctx.side = hold
        ctx.door_angle = keep_angle
        ctx.refresh_world()


#: The arm that came during the pull comes onto the edge from where it is if its tool is at
#: most this far from the pre-hook pose at the angle the pull ended at [m] ...
ARRIVED_OFF = 0.12
#: ... and its hand turned at most this much from the grasp's [rad] (`spring.AHEAD_OFF`,
#: `spring.AHEAD_TURN`: the pull ended at another angle than planned, its reach ending) ...
ARRIVED_TURN = 0.3
#: ... and the swing's dry run from the line's end follows this share of the swing.
FOLLOWS = 0.999
#: Further than this from that pre-hook pose [m], it first moves there (planned, clear of the
#: leaf): a pull ended 0.057 rad short of the angle planned for (its reach ending on a 1.11 m
#: leaf, seed 24005) left the arm 70 mm across from it, and the line straight onto the edge
#: from there swept the fingers across the leaf's edge face: the pads closed 22 mm short of
#: the grasp, on the leaf's corner, and the swing lost the leaf. (A straight line to the
#: pre-hook pose took 1.6 s for its 7 cm: the arm's redundancy turned it round.)
ASIDE_FROM = 0.01


def during_pull(
    ctx: OpenerContext,
) -> Callable[[float, float, Callable[[float], pin.SE3] | None], HookAhead | None]:
    """For `pull.pull_door`'s `during`: the edge arm's move planned (`plan_during_pull`) and
    kept in `ctx.hook_ahead` for `hook_from_here`, sent during the pull (or None)."""

    def make(
        angle: float, duration: float, twist: Callable[[float], pin.SE3] | None
    ) -> HookAhead | None:
        ctx.hook_ahead = plan_during_pull(ctx, angle, duration, twist)
        return ctx.hook_ahead

    return make


def take_edge(ctx: OpenerContext, deadline: float, below: float = pull.BELOW_HANDLE) -> str:
    """The edge arm (`ctx.side`) takes the leaf's latch edge: from where it came during the
    pull (`hook_from_here`) or else by `pull.hook_edge` from where it is, the pre-hook pose's
    IK seeded from where the arm set off (as if it had not moved: the grasp `pull.hook_edge`
    would have chosen then; seeded from where it came, the 0.06 rad shorter pull of seed 17004
    put the grasps on an elbow the swing's dry run followed 11-12 % of the way from).

    While the edge arm that set off during the pull still comes, the handle arm (holding the
    leaf alone) turns the handle back (`handle.send_turn_back`, as `releasing` turned it
    once the edge was held: 0.5 s `fast`, 0.7 s `thesis` of a lever's 0.45 rad with the
    base, the leaf and both arms standing); the edge arm's line onto the edge waits for it."""
    ahead, ctx.hook_ahead = ctx.hook_ahead, None
    if ahead is None or ahead.sent is None:
        return pull.hook_edge(ctx, deadline, below)
    keep, back = ctx.side, None
    if ctx.handle_arm is not None and ctx.handle_arm != keep:
        ctx.side = ctx.handle_arm
        try:
            back = handle.send_turn_back(ctx)
        finally:
            ctx.side = keep
    if hook_from_here(ctx, ahead, deadline, below, back):
        return "done"
    return pull.hook_edge(ctx, deadline, below, seed=ahead.set_off)


def _turned_at_end(ctx: OpenerContext, q: np.ndarray, back: Trajectory) -> np.ndarray:
    """The whole-robot configuration `q` with the handle arm where its turn back `back` ends."""
    group = f"{ctx.handle_arm}_arm"
    names = list(back.names)
    cols = [names.index(n) for n in ctx.robot.groups[group]]
    return ctx.robot.with_group(q, group, np.asarray(back.positions[-1, cols], dtype=float))


def _turned_back(ctx: OpenerContext, back: Trajectory | None, deadline: float) -> None:
    """Wait for the handle arm's turn back `back` (`handle.send_turn_back`) to end: the edge
    arm plans and runs its line onto the edge with the handle arm standing."""
    if back is None:
        return
    ctx.wait_trajectory(back.names, deadline)


def hook_from_here(
    ctx: OpenerContext,
    ahead: HookAhead,
    deadline: float,
    below: float = pull.BELOW_HANDLE,
    back: Trajectory | None = None,
) -> bool:
    """The edge arm (`ctx.side`) that set off during the pull (`ahead`, sent): wait for it,
    come onto the edge along a line from where it is to the grasp at the angle the pull
    ended at, at `pull.hook_edge`'s speed, and close on it (`pull.close_on_edge`); whether it
    did (False: it did not get there, the line is not clear, or the swing's dry run does not
    follow all the way from the line's end; nothing moved but the arm's waiting). `back`:
    the handle arm's turn back under way (`take_edge`): the line is planned with the handle
    arm where the turn ends and runs while it turns if it is clear of that arm where it is
    too (else it waits for the turn's end); the turn has ended when this returns."""
    try:
        return _hook_from_here(ctx, ahead, deadline, below, back)
    finally:
        _turned_back(ctx, back, deadline)


def _hook_from_here(
    ctx: OpenerContext,
    ahead: HookAhead,
    deadline: float,
    below: float,
    back: Trajectory | None,
) -> bool:
    """`hook_from_here`, the handle arm's turn back `back` (or None) perhaps still under way."""
    assert ahead.sent is not None
    try:
        arm_arrived(ctx, ahead.sent[0], deadline, "to the leaf's edge during the pull")
    except CheckError as exc:
        log.info("%s: planned again from here", exc)
        return False
    ctx.refresh_world()
    q_now = ctx.q_full()
    q = q_now if back is None else _turned_at_end(ctx, q_now, back)
    here = ctx.tool_pose_measured()
    T_pre = pull.edge_grasp_pose(ctx, ctx.door_angle, pull.HOOK_OUT, ahead.rolled, below)
    T_grasp = pull.edge_grasp_pose(ctx, ctx.door_angle, 0.0, ahead.rolled, below)
    off = float(np.linalg.norm(T_pre.translation - here.translation))
    turn = float(np.linalg.norm(pin.log3(here.rotation.T @ T_grasp.rotation)))
    if off > ARRIVED_OFF or turn > ARRIVED_TURN:
        log.info(
            "to the leaf's edge: the arm came during the pull %.0f mm / %.2f rad off the "
            "pre-hook pose: planned again from here",
            1000 * off,
            turn,
        )
        return False
    planner = ctx.planner()
    aside = None
    if off > ASIDE_FROM:
        _turned_back(ctx, back, deadline)  # (planned and run with the handle arm standing)
        back = None
        q = ctx.q_full()
        try:
            aside = ctx.plan_pose(T_pre)  # IK seeded from where the arm is
        except PlanningError as exc:
            log.info("to the leaf's edge: no way to the pre-hook pose from here (%s)", exc)
            return False
        q = ctx.robot.with_group(q, ctx.group, aside.positions[-1])
    touch = CollisionWorld.GRIPPER_LINKS[ctx.side]
    with ctx.world.allowed(touch, ["door_leaf"]):
        line = planner.cartesian_line(q, T_grasp)
        if back is not None and line.fraction >= 0.999:
            checker = ctx.world.group_checker(ctx.group)
            checker.set_fixed(q_now)  # the handle arm where it is, still turning
            if not all(checker.is_valid(p) for p in line.path.positions):
                log.info("to the leaf's edge: the line waits for the handle's turn back")
                _turned_back(ctx, back, deadline)
                back = None
                q = ctx.q_full()
                line = planner.cartesian_line(q, T_grasp)
    if line.fraction < 0.999:
        log.info(
            "to the leaf's edge: the line from where the arm came blocked at %.0f%% (%s)",
            100 * line.fraction,
            line.reason,
        )
        return False
    q_grasp = ctx.robot.with_group(q, ctx.group, line.path.positions[-1])
    reach = swing_reach(ctx, T_grasp, SWING_ANGLE - ctx.door_angle, q_grasp)
    if reach < FOLLOWS:
        log.info("to the leaf's edge: the swing's dry run follows %.0f %% from there", 100 * reach)
        return False
    log.info(
        "to the leaf's edge: the arm came during the pull (rolled: %s), %.0f mm from the "
        "pre-hook pose",
        ahead.rolled,
        1000 * off,
    )
    ctx.flip = ahead.rolled
    if aside is not None:
        ctx.check_motion(ctx.run_path(aside, deadline), "to the leaf's edge")
        here = ctx.tool_pose_measured()
    edge_grip.onto_edge(ctx, line.path, deadline)  # as `pull.hook_edge`'s
    pull.close_on_edge(ctx, deadline, gently=True)
    return True
