"""Steps of a pull door never let go of: the two hands and the base take turns holding it.

A closer (`DoorSpec.closing_spring`, 1–10 N·m/rad) shuts a pull door as soon as nothing
holds it: the hand cannot let go of the handle to take the leaf's edge, nor let go of the edge
to pass. So every change of contact overlaps the next (Chitta et al. 2010, Gray et al. 2013:
the door rests on the robot while its hand moves). The robot cannot tell from the description
whether there is a closer, so every pull door is opened this way:

1. The base stands on the latch side of the doorway (`approach_latch_side`), and the arm on
   the hinge's side (the *handle arm*) grasps and turns the handle (the shared steps) and
   pulls the leaf until its latch edge is `PULL_GAP` off the jamb (`pull_gap`);
2. the other arm (the *edge arm*) takes the leaf's latch edge through the gap below the
   handle while the handle arm still holds the handle (`hook_edge_other`); then the handle
   arm lets go and waits raised (`release_handle_arm`);
3. the edge arm swings the leaf past 90° with the base (`swing.swing_door`), the base ending
   in front of the edge on the doorway's side of the leaf's plane;
4. the handle arm takes the edge over `OVER_HANDLE` above the handle, its elbow as far back
   as its IK allows (an elbow ahead of the edge is later caught between the leaf, its lever
   and the base); the edge hand lets go and folds (`hand_over_edge`);
5. the base slides onto the doorway's centre line and forward until its front is
   `LAND_BEHIND` past the edge, the hand on the edge holding where it is; the hand turns the
   leaf back until its back face is `LAND_MARGIN` off the base's flank, lets go and slides off
   the edge: a closer lays the leaf onto the flank (where it rests while the base drives
   through, and shuts behind it), without one it stands; the arm folds (`land_leaf`).

Time (issue 10: optimal pose -> 0.5 m past): arm moves overlap base and leaf moves where
a check says they may (Chitta et al. 2010 and Jain & Kemp 2010 move arm and base together):
the swing starts while the handle arm still rises (`swing.clear_of_swing`), the edge arm
folds while the base slides onto the centre line and into the gap, and the base drives
through while the last arm still folds (`pull_through.fold_on_the_way`); each fold is the
quickest of several seeded plans. With the hand on the edge the base drives at up to
`GAP_SPEED`. Measured on `benchmarks/matrix.py --only 'pull*' --n 3 --first 5` (48
episodes, σ 1 cm / 0.02 rad, 2026-12-15): median optimal pose -> 0.5 m past 68.8 -> 56.0 s
(`thesis`), 43.8 -> 32.9 s (`fast`), each episode 0.70–0.85 of its time before; success 39
-> 40 of 48, 0 N on the frame. The base still stands through grasp, turn, pull, hook, the
take-over, the let-down and most of the last fold (the arm wrapped round the leaf's edge
needs ~3.5 s to come within the base), and its 3.8 m of path take 25 s at the thesis'
0.15 m/s: 30 s (`thesis`) and 18 s (`fast`) need the base moving through those steps.

The geometry comes from what the hands felt, not from the perceived frames alone: the hinge
from the arc fitted to the edge hand's path, the leaf's angle from where the hand holding it
is (`_felt_angle`: the frames' heading error cancels).

Measured (2026-12-15, the coverage matrix's own episodes of the 16 pull cells, σ 1 cm /
0.02 rad, widths 0.8–1.2 m, the thesis' start poses, 5 per cell, seeds 0–4 of
`benchmarks/matrix.py`; the `fast` ones rerun with `GAP_SPEED`): with a 5 N·m/rad closer
36 of 40 (every cell 80–100 %; `pull_lever` 0 of 40), without one 39 of 40 (`pull_lever`
34 of 40); frame contact 0 N throughout. What still fails: the pull by the handle losing
the lever (`pulling_door`, 3 of 80), no collision-free IK for the take-over with the arms
3 cm apart (`handing_over`, 2 of 80). The pull stops when the latch edge is `PULL_GAP` off
the jamb: a full 0.34 rad on a wide leaf put the edge out of the edge arm's reach and often
lost the lever at its end (7 of the 8 such failures of a first run pass now).
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Side
from dooropen.collision import CollisionWorld
from dooropen.ik import UnreachableError, solve_ik
from dooropen.kinematics import TOOL_FRAMES, Configuration
from dooropen.opener import approach as approach_steps
from dooropen.opener import handle, pull, pull_through
from dooropen.opener.carry import carry_leaf, hinge_odom, ramp_time, timing
from dooropen.opener.config import CheckError
from dooropen.opener.context import ODOM, OpenerContext
from dooropen.opener.swing import SPEED_SHARE, release_edge
from dooropen.planning import PlanningError, Trajectory, time_parameterize

__all__ = [
    "LATCH_SIDE",
    "WEDGE_HAND_END",
    "approach_latch_side",
    "hand_over_edge",
    "hook_edge_other",
    "land_leaf",
    "prepare_spring",
    "pull_gap",
    "release_handle_arm",
]

log = logging.getLogger(__name__)

#: The base stands this far beyond the handle's grip towards the latch side [m]: the handle
#: arm's shoulder (0.19 m off the base's centre) just beside the handle.
LATCH_SIDE = 0.24
#: The handle arm pulls the leaf until its edge is this far off the jamb [m] ...
PULL_GAP = 0.27
#: ... turning it at least this far [rad] (`pull.MIN_PULL_ANGLE` and a margin).
MIN_SPRING_PULL = 0.26
#: Where the edge hand ends the swing in front of the base [m] (forward, and towards the
#: hinge side): the base in front of the edge, on the doorway's side of the leaf's plane.
WEDGE_HAND_END = (0.55, -0.12)
#: The handle arm takes the edge over this far above the handle's axis [m] (clear of the
#: lever, and of the edge hand below it).
OVER_HANDLE = 0.15
#: The handle arm waits during the swing with its hand here (forward, out to its side, up) [m].
RAISED = (0.35, 0.4, 1.15)
#: Half the base's length and width [m] (the PR2's base is 0.668 m square).
HALF_BASE = 0.334
#: The base's front ends this far past the leaf's edge: a closer lays the edge onto its
#: flank [m].
LAND_BEHIND = 0.05
#: The hand lets the leaf down until its back face at the edge is this far off the base's
#: flank [m] (at most half the room a narrow doorway leaves) ...
LAND_MARGIN = 0.03
#: ... and at least this far (else the doorway is too narrow) [m].
MIN_MARGIN = 0.008
#: The leaf's back face at the edge must be this far off the base's path before the base
#: drives past its edge [m].
CORNER_CLEAR = 0.06
#: The arm taking the edge over keeps this far from the other arm [m].
ARMS_APART = 0.03
#: IK solutions tried for the arm taking the edge over (the first from the arm as it is).
IK_SEEDS = 12
#: Fastest the base drives with the hand holding the edge where it is [m/s]: at 0.35 m/s
#: the base's 3 cm tracking error once stretched the arm between base and leaf (827 N at
#: the wrist); at 0.25 m/s the wrist felt at most 45 N in the 0.8 and 1.2 m doors of both
#: hinge sides (0.15 m/s: 45 N), and the hand gives way across the leaf (`carry.GAINS`).
GAP_SPEED = 0.25
#: The base's way onto the centre line and into the gap is rounded by up to this much at its
#: corner [m] (one move instead of two, each from standstill) ...
CORNER_R = 0.15
#: ... while its front stays this far behind the leaf's edge until it is on the line [m] ...
FRONT_MARGIN = 0.05
#: ... and not at all if less than this would be rounded [m].
MIN_CORNER_R = 0.03
#: Fastest the hand lets the leaf down [rad/s].
LOWER_RATE = 0.3
#: The open hand slides this far off the edge along its fingers [m].
LET_GO_BACK = 0.1
#: A folding arm is clear of the other once its elbow, wrist and tool are this far on its
#: own side of the base's centre plane [m] (the edge arm ends the swing across the front).
OWN_SIDE = 0.05
#: A folded arm is this close to its goal joint by joint [rad] (`ctx.run_path`'s default).
FOLD_TOL = 0.05


def _other(side: Side) -> Side:
    return "right" if side == "left" else "left"


def _start_fold(ctx: OpenerContext, side: Side) -> tuple[tuple[str, ...], np.ndarray, float]:
    """Send arm `side` on its way to the folded pose within the base (the quickest of
    `pull_through.fold_plans`) without waiting; its joint names and goal (for `_folded`),
    and how long [s] until the rest of the move keeps the arm on its own side of the base
    (`own_side_after`)."""
    ctx.refresh_world()
    traj = min(pull_through.fold_plans(ctx, side), key=lambda t: float(t.duration))
    ctx.backend.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
    return traj.names, traj.positions[-1], own_side_after(ctx, side, traj)


def own_side_after(ctx: OpenerContext, side: Side, traj: Trajectory) -> float:
    """How long [s] until the rest of arm `side`'s trajectory keeps its elbow, wrist and
    tool `OWN_SIDE` on its own side of the base's centre plane (clear of the other arm,
    which moves while the base does; the planner saw it only where it was)."""
    s = 1.0 if side == "left" else -1.0
    links = [f"{side[0]}_elbow_flex_link", f"{side[0]}_wrist_roll_link", TOOL_FRAMES[f"{side}_arm"]]
    q = ctx.q_full()
    group = f"{side}_arm"
    for k in range(len(traj.times) - 1, -1, -1):
        conf = ctx.configuration(ctx.robot.with_group(q, group, traj.positions[k]))
        if min(s * float(conf.T_base_frame(f).translation[1]) for f in links) < OWN_SIDE:
            return float(traj.times[min(k + 1, len(traj.times) - 1)])
    return 0.0


def _folded(
    ctx: OpenerContext, names: tuple[str, ...], goal: np.ndarray, deadline: float, what: str
) -> None:
    """Wait for a fold sent by `_start_fold` to end (and settle), and check it got there."""
    b = ctx.backend
    while not b.trajectory_done(list(names)) and b.time < deadline:
        b.step(10)
    ctx.wait(ctx.config.settle, deadline)
    err = float(np.max(np.abs(b.joint_state().positions(list(names)) - goal)))
    if err > FOLD_TOL:
        raise CheckError(f"{what}: arm did not get there (joint error {err:.3f} rad)")


def _raise_arm(ctx: OpenerContext, side: Side) -> None:
    """Send arm `side` up and out to its side (`RAISED`), clear of the edge arm and the
    swing, without waiting: the swing starts as soon as the rest of the move stays clear of
    the leaf it carries (`swing.clear_of_swing`) and checks the arm got there."""
    keep = ctx.side
    ctx.side = side
    try:
        ctx.refresh_world()
        s = 1.0 if side == "left" else -1.0
        T = pin.SE3(np.eye(3), np.array([RAISED[0], s * RAISED[1], RAISED[2]]))
        cfg = ctx.config
        traj = time_parameterize(
            ctx.plan_pose(T), ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc
        )
        ctx.backend.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
        ctx.moving_arm = (traj, ctx.backend.time)
    finally:
        ctx.side = keep


def prepare_spring(ctx: OpenerContext, deadline: float) -> str:
    """`approach.prepare` with the handle arm on the hinge's side."""
    ctx.handle_arm = "right" if ctx.hinge_right() else "left"
    return approach_steps.prepare(ctx, deadline)


def approach_latch_side(ctx: OpenerContext, deadline: float) -> str:
    """`approach.approach` to the optimal pose moved `LATCH_SIDE` beyond the handle's grip
    towards the latch side (the hinge-side arm's shoulder beside the handle)."""
    grip_y = float(ctx.tree.lookup_transform("doors", "handle_grip").translation[1])
    sy = 1.0 if ctx.hinge_right() else -1.0
    ctx.approach_y = grip_y + sy * LATCH_SIDE
    try:
        return approach_steps.approach(ctx, deadline)
    finally:
        ctx.approach_y = None


def pull_gap(ctx: OpenerContext, deadline: float) -> str:
    """`pull.pull_door` until the latch edge stands `PULL_GAP` off the jamb (a wide leaf
    turns less: its edge stays within the edge arm's reach), at least `MIN_SPRING_PULL`."""
    w = ctx.description.width
    angle = min(pull.PULL_ANGLE, max(MIN_SPRING_PULL, math.asin(min(1.0, PULL_GAP / w))))
    return pull.pull_door(ctx, deadline, angle)


def hook_edge_other(ctx: OpenerContext, deadline: float) -> str:
    """The edge arm takes the leaf's latch edge (`pull.hook_edge`) while the handle arm holds
    the handle; the swing's end is `WEDGE_HAND_END`."""
    ctx.side = _other(ctx.handle_arm or ctx.side)
    ctx.hand_end = WEDGE_HAND_END
    return pull.hook_edge(ctx, deadline)


def release_handle_arm(ctx: OpenerContext, deadline: float) -> str:
    """The handle arm turns the handle back, lets go (`handle.release`) and folds; the leaf
    hangs in the edge hand."""
    edge_arm = ctx.side
    assert ctx.handle_arm is not None
    ctx.side = ctx.handle_arm
    try:
        handle.release(ctx, deadline)
    finally:
        ctx.side = edge_arm
    _raise_arm(ctx, ctx.handle_arm)
    if not ctx.backend.gripper_state(edge_arm).in_contact:
        raise CheckError("letting go of the handle: the edge hand lost the leaf")
    return "done"


def hand_over_edge(ctx: OpenerContext, deadline: float) -> str:
    """The handle arm takes the leaf's edge `OVER_HANDLE` above the handle while the edge
    hand still holds it below; then the edge hand lets go and folds. The leaf is held all
    the while."""
    cfg = ctx.config
    edge_arm = ctx.side
    assert ctx.handle_arm is not None
    hold: Side = ctx.handle_arm
    # The leaf's angle from where the edge hand holds it (the perceived frames' heading
    # error cancels: the grasp is placed by the same frames).
    d = ctx.description
    felt = _felt_angle(ctx, d.leaf_thickness / 2, d.width - pull.GAP - pull.EDGE_IN)
    log.info("the leaf felt at %.3f rad (%.3f believed)", felt, ctx.door_angle)
    ctx.door_angle = felt
    ctx.side = hold
    below = -OVER_HANDLE
    try:
        ctx.backend.set_gripper(hold, 0.09, cfg.gripper_effort)
        ctx.refresh_world()
        touch = CollisionWorld.GRIPPER_LINKS[hold]
        q = ctx.q_full()
        why, chosen = "", None
        for flip in (False, True):  # the hand's roll: z up, or down
            try:
                T_pre = pull.edge_grasp_pose(ctx, ctx.door_angle, pull.HOOK_OUT, flip, below)
                path = ctx.planner().plan_to_joints(q, _elbow_back(ctx, T_pre, q))
            except (PlanningError, UnreachableError) as exc:
                why = str(exc)
                continue
            q_pre = ctx.robot.with_group(q, ctx.group, path.positions[-1])
            T_grasp = pull.edge_grasp_pose(ctx, ctx.door_angle, 0.0, flip, below)
            with ctx.world.allowed(touch, ["door_leaf"]):
                line = ctx.planner().cartesian_line(q_pre, T_grasp)
            if line.fraction < 0.999:
                why = f"onto the leaf's edge: blocked at {line.fraction:.0%} ({line.reason})"
                continue
            chosen = (path, line.path)
            break
        if chosen is None:
            raise CheckError(f"taking the edge over: no way ({why})")
        ctx.check_motion(ctx.run_path(chosen[0], deadline), "taking the edge over")
        ctx.run_path(chosen[1], deadline, duration=cfg.contact_time, tolerance=math.inf)
        pull.close_on_edge(ctx, deadline)
    finally:
        ctx.side = edge_arm
    release_edge(ctx, deadline, 0.1)
    # The edge arm folds while the base slides onto the centre line and into the gap
    # (`land_leaf`): the base moves away from the leaf and then along it, the hand on the
    # edge away from the folding arm.
    names, goal, t_own = _start_fold(ctx, edge_arm)
    ctx.fold_goal = (names, goal)
    ctx.wait(t_own, deadline)  # a folding arm that crosses in front of the other: not yet
    ctx.side = hold
    if not ctx.backend.gripper_state(hold).in_contact:
        raise CheckError("taking the edge over: the hand lost the leaf")
    return "done"


def _elbow_back(ctx: OpenerContext, T: pin.SE3, q: np.ndarray) -> np.ndarray:
    """Joint goal of the working arm putting its tool at `T` [base_footprint] with the elbow
    the furthest back (of `IK_SEEDS` IK solutions `ARMS_APART` clear of everything): the
    arm later holds the leaf's edge beside the base, where an elbow ahead of the edge would
    be caught between the leaf (or its lever) and the base."""
    best: tuple[float, np.ndarray] | None = None
    idx = ctx.robot.group_indices(ctx.group)
    lo, hi = ctx.robot.limits(ctx.group)
    lo, hi = np.maximum(lo, -math.pi), np.minimum(hi, math.pi)
    elbow = f"{ctx.side[0]}_elbow_flex_link"
    for k in range(IK_SEEDS):
        seed = q[idx] if k == 0 else ctx.rng.uniform(lo, hi)
        r = solve_ik(
            ctx.robot,
            ctx.group,
            None,
            T,
            ctx.robot.with_group(q, ctx.group, seed),
            rng=ctx.rng,
            restarts=5,
            raise_on_failure=False,
        )
        if not r.success:
            continue
        qg = ctx.robot.with_group(q, ctx.group, np.asarray(r.q))
        other = CollisionWorld.GRIPPER_LINKS[_other(ctx.side)]
        with ctx.world.allowed(other, ["door_leaf"]):  # the other hand holds the leaf
            if not ctx.world.group_checker(None, ARMS_APART).is_valid(qg):
                continue
        x = float(Configuration(ctx.robot, qg).T_base_frame(elbow).translation[0])
        if best is None or x < best[0]:
            best = (x, np.asarray(r.q))
    if best is None:
        raise PlanningError("INVALID_GOAL", f"no collision-free IK solution for {ctx.tool}")
    log.info("taking the edge over: the elbow %.2f m ahead of the base", best[0])
    return best[1]


def _felt_angle(ctx: OpenerContext, a: float, b: float) -> float:
    """The leaf's angle [rad] from where the working hand touches it: at `a` [m] across the
    leaf (from its front face towards the back) and `b` [m] along it from the hinge (with
    the leaf shut), about the hinge the hand felt, in `doors`' heading."""
    sy = 1.0 if ctx.hinge_right() else -1.0
    T_oL = _leaf_frame(ctx)
    hand = T_oL.actInv((ctx.backend.odometry().T_odom_base * ctx.tool_pose_measured()).translation)
    return math.atan2(-hand[0], sy * hand[1]) + math.atan2(a, b)


def _leaf_frame(ctx: OpenerContext) -> pin.SE3:
    """`doors` turned as perceived but placed at the hinge the hand felt, in odom (the leaf's
    geometry below is in this frame)."""
    T_od = ctx.tree.lookup_transform(ODOM, "doors")
    p, _ = hinge_odom(ctx)
    return pin.SE3(T_od.rotation, np.array([p[0], p[1], T_od.translation[2]]))


def _angle_at(s: float, t: float, y: float) -> float:
    """The leaf angle (past 0, below pi) at which the back face's latch-edge corner (`s` [m]
    along the leaf, `t` [m] thick) is `y` [m] from the hinge's plane towards the doorway."""
    r, phi = math.hypot(s, t), math.atan2(t, s)
    return phi + math.acos(max(-1.0, min(1.0, y / r)))


def _base_to(
    ctx: OpenerContext,
    T_oL: pin.SE3,
    xy: tuple[float, float],
    deadline: float,
    what: str,
) -> None:
    """Drive the base to `xy` in the leaf frame (heading kept) while the hand holds the edge
    where it is (`carry.carry_leaf` without turning the leaf)."""
    T_ob = ctx.backend.odometry().T_odom_base
    goal_b = T_ob.inverse().act(T_oL.act(np.array([xy[0], xy[1], 0.0])))
    dist = float(np.linalg.norm(goal_b[:2]))
    if dist < 0.01:
        return
    rel_end = ctx.tool_pose_measured().translation[:2] - goal_b[:2]
    v = min(SPEED_SHARE * ctx.config.drive.max_lin, GAP_SPEED)
    duration, ramp = timing(((dist, v),), ramp_time(v, ctx.config.drive.max_lin_acc), 1.0)
    log.info("%s: the base %.2f m in %.1f s, the hand on the edge", what, dist, duration)
    carry_leaf(ctx, 0.0, duration, deadline, what, rel_end, ramp=ramp)


def _rounded(
    p0: tuple[float, float], p1: tuple[float, float], p2: tuple[float, float], r: float
) -> np.ndarray:
    """The polyline p0 -> p1 -> p2 with its corner at p1 rounded: a quadratic Bézier from `r`
    [m] before the corner to `r` after it (tangent to both legs)."""
    a, c, b = np.array(p0), np.array(p1), np.array(p2)
    u0 = (a - c) / max(float(np.linalg.norm(a - c)), 1e-9)
    u1 = (b - c) / max(float(np.linalg.norm(b - c)), 1e-9)
    s0, s1 = c + r * u0, c + r * u1
    tau = np.linspace(0.0, 1.0, 12)[:, None]
    curve = (1 - tau) ** 2 * s0 + 2 * tau * (1 - tau) * c + tau**2 * s1
    return np.vstack([a, curve, b])


def _base_along(
    ctx: OpenerContext, T_oL: pin.SE3, pts: np.ndarray, deadline: float, what: str
) -> None:
    """Drive the base along the polyline `pts` (n, 2) in the leaf frame (from where it is,
    heading kept) while the hand holds the edge where it is (`carry.carry_leaf` without
    turning the leaf), at up to `GAP_SPEED`."""
    T_bo = ctx.backend.odometry().T_odom_base.inverse()
    path = np.array([T_bo.act(T_oL.act(np.array([x, y, 0.0])))[:2] for x, y in pts])
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    length = float(cum[-1])
    if length < 0.01:
        return
    hand = ctx.tool_pose_measured().translation[:2].copy()

    def rel_at(u: float) -> np.ndarray:
        d = min(max(u, 0.0), 1.0) * length
        base = np.array([np.interp(d, cum, path[:, 0]), np.interp(d, cum, path[:, 1])])
        return hand - base

    v = min(SPEED_SHARE * ctx.config.drive.max_lin, GAP_SPEED)
    duration, ramp = timing(((length, v),), ramp_time(v, ctx.config.drive.max_lin_acc), 1.0)
    log.info("%s: the base %.2f m in %.1f s, the hand on the edge", what, length, duration)
    carry_leaf(ctx, 0.0, duration, deadline, what, rel_at(1.0), ramp=ramp, rel_at=rel_at)


def land_leaf(ctx: OpenerContext, deadline: float) -> str:
    """Bring the base into the leaf's gap with the hinge-side hand on the edge, let the leaf
    down beside the base's flank, let go.

    All from what the hand felt: the hinge (fitted to the hand's arc) and where the hand
    holds the edge now give the leaf's angle. The base slides onto the doorway's centre line
    (the hinge `width / 2` beside it), then forward until its front is `LAND_BEHIND` past the
    edge; the hand turns the leaf back until its back face at the edge is `LAND_MARGIN` off
    the base's flank; the hand lets go and slides off the edge (a closer lays the leaf onto
    the flank, where it rests while the base drives through), and the arm folds.
    """
    d = ctx.description
    t, s = d.leaf_thickness, d.width - pull.GAP
    sy = 1.0 if ctx.hinge_right() else -1.0
    flank = d.width / 2 - HALF_BASE  # the base's flank from the hinge's plane on the line
    margin = min(LAND_MARGIN, (flank - t) / 2)
    if margin < MIN_MARGIN:
        raise CheckError(
            f"entering the gap: a {d.width:.2f} m doorway leaves no room for the leaf beside "
            f"the base ({100 * (flank - t):.1f} cm)"
        )
    T_oL = _leaf_frame(ctx)
    angle = _felt_angle(ctx, t / 2, s - pull.EDGE_IN)
    edge_y = sy * (s * math.cos(angle) + t * math.sin(angle))
    if flank - sy * edge_y < CORNER_CLEAR:
        raise CheckError(
            f"entering the gap: the leaf at {angle:.2f} rad is only "
            f"{100 * (flank - sy * edge_y):.0f} cm off the base's path"
        )
    a_hold = _angle_at(s, t, flank - margin)
    a_land = _angle_at(s, t, flank)
    here = T_oL.actInv(ctx.backend.odometry().T_odom_base.translation)
    y_line = sy * d.width / 2
    x_goal = -s * math.sin(a_hold) + LAND_BEHIND - HALF_BASE
    log.info(
        "entering the gap: the leaf felt at %.2f rad, held at %.2f, lands at %.2f",
        angle,
        a_hold,
        a_land,
    )
    # Onto the centre line and into the gap in one move, the corner rounded where the base's
    # front stays behind the leaf's edge until the base is on the line.
    edge_x = min(-s * math.sin(angle), -s * math.sin(angle) + t * math.cos(angle))
    corner = (float(here[0]), y_line)
    r = min(CORNER_R, edge_x - (float(here[0]) + HALF_BASE) - FRONT_MARGIN)
    r = min(r, abs(float(here[1]) - y_line), abs(x_goal - corner[0]))
    if r >= MIN_CORNER_R:
        _base_along(
            ctx,
            T_oL,
            _rounded((float(here[0]), float(here[1])), corner, (x_goal, y_line), r),
            deadline,
            "onto the centre line and into the gap",
        )
    else:
        _base_to(ctx, T_oL, corner, deadline, "onto the centre line")
        _base_to(ctx, T_oL, (x_goal, y_line), deadline, "into the gap")
    if ctx.fold_goal is not None:  # the edge arm folding since `hand_over_edge`, on the
        names, goal = ctx.fold_goal  # side away from the leaf, the wall far ahead
        ctx.fold_goal = None
        _folded(ctx, names, goal, deadline, "folding the edge arm")
    sweep = a_hold - angle
    duration, ramp = timing(((sweep, LOWER_RATE),), least=ctx.config.contact_time)
    moved = carry_leaf(ctx, sweep, duration, deadline, "letting the leaf down", ramp=ramp)
    ctx.door_angle = angle + moved
    release_edge(ctx, deadline, LET_GO_BACK)
    # Planned round the leaf where it rests on the base and where it stands without a
    # closer (`LAND_MARGIN` further out); the base drives on as soon as the rest of the fold
    # stays clear of both.
    pull_through.fold_on_the_way(ctx, deadline, (ctx.door_angle, a_land))
    ctx.door_angle = a_land
    return "done"
