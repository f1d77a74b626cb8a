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
3. the edge arm swings the leaf with the base (`swing.swing_door`) only as far as the
   doorway's width needs (`gap.swing_end`: 84-95°, a wide leaf less), the base ending in
   front of the edge on the doorway's side of the leaf's plane;
4. the handle arm takes the edge over `OVER_HANDLE` above the handle, its elbow as far back
   as its IK allows (an elbow ahead of the edge is later caught between the leaf, its lever
   and the base); the edge hand lets go and folds (`hand_over_edge`);
5. the base slides onto the doorway's centre line and forward until its front is
   `LAND_BEHIND` past the edge, the hand on the edge holding where it is; the hand turns the
   leaf back until its back face is `LAND_MARGIN` off the base's flank, lets go and slides off
   the edge: a closer lays the leaf onto the flank (where it rests while the base drives
   through, and shuts behind it), without one it stands; the arm folds (`gap.land_leaf`).

Time (issue 10: optimal pose -> 0.5 m past): arm moves overlap base and leaf moves where
a check says they may (Chitta et al. 2010 and Jain & Kemp 2010 move arm and base together):
the handle arm turns the handle back while the edge arm comes onto the edge
(`hook_ahead.take_edge`), its retreat from the handle and its raise are one move, and the
swing starts while it still retreats and rises (`swing.clear_of_swing`), the handle arm
sets off for the take-over during the swing (`swing_wide`, `takeover`), the edge arm
folds while the base slides onto the centre line and into the gap (one move, its corner
rounded: `gap.land_leaf`), and the base drives through while the last arm still folds, as
soon as the leaf cannot reach the folding arm before it is clear
(`pull_through.fold_on_the_way`, `pull_through.clear_to_pass`); each fold is the quickest
of several seeded plans. The base's moves with the leaf in hand ramp only as long as its
acceleration needs (`carry.timing`). With the hand on the edge the base drives at up to
`gap.GAP_SPEED`. Measured on `benchmarks/matrix.py --only 'pull/*' --n 2` (32 episodes:
the matrix's own doors 0-1 of each cell, σ 1 cm / 0.02 rad, 2026-12-15, main before these
changes run the same hour; with the swing's base at 0.95 of its cap, since reverted):
median optimal pose -> 0.5 m past 53.0 -> 48.6 s (`thesis`, each episode 0.90-0.93 of its
time before), 32.3 -> 30.1 s (`fast`, 0.89-0.97); the same 31 of 32 succeed, 0 N on the
frame. On episodes 5-6 (`--first 5`), before `pull._wait_closed`: 56.0 -> 49.6 s and
33.4 -> 31.2 s, 27 of 32 either way.
The swing ending at `gap.swing_end` instead of 95° for every width (less swing, less
let-down, the base ending nearer the centre line; `pullbase`, 2026-12-15, the 4 latched
closer-5 pull cells' matrix episode 0 `thesis` and 1 `fast`, same seeds before/after):
50.4-61.6 -> 48.4-60.7 s `thesis` (-0.9 to -2.6 s), 30.4-34.1 -> 28.5-33.1 s `fast` (-1.0 to
-2.8 s), all SUCCESS, 0 N; the base's path in swing + gap 1.94-2.27 -> 1.81-1.99 m.
With that, the leaf let down while the base enters the gap (`gap.land_leaf`) and the
hand ending the swing 0.2 m beside the base (`WEDGE_HAND_END`), on
`benchmarks/matrix.py --only 'pull/*' --n 2` (32 episodes, the same doors and seeds; main
8de8fa1 the same hour, load 8): median optimal pose -> 0.5 m past 50.4 -> 46.7 s (`thesis`,
each episode 0.64-4.86 s faster), 30.4 -> 28.0 s (`fast`, 0.52-4.14 s faster); the same
31 of 32 succeed (the other: `handing_over` no take-over IK, before and after), 0 N.
The base still stands through grasp, turn, pull, hook, the take-over, the let-down and
part of the last fold (the arm wrapped round the leaf's edge), and its ~3.5 m of path take
~24 s at the thesis' 0.15 m/s: 30 s (`thesis`) and 18 s (`fast`) need the base moving
through those steps and a shorter path (the base backs 1.2 m in the swing, then comes
0.6 m back towards the centre line and the gap).
The swing's and the gap's base reference at 0.95 of the cap (`swing.SPEED_SHARE`, 0.85
before: only `thesis`, where the base sets the pace), the swing ending with the base 0.28 m
beside the edge hand (`WEDGE_HAND_END`, 0.2 before: 8 cm nearer the centre line, the path
in swing and gap 0.1-0.15 m shorter) and the fingers sliding off the edge in half the time
(`swing.SLIDE_SHARE`), on `benchmarks/matrix.py --only 'pull/*' --n 2` (2026-12-16, main
84f6483 the same hour, the same doors and seeds): the same 30 of 32 succeed (the same two
failures), 0 N; optimal pose -> 0.5 m past 42.8 -> 39.8 s (`thesis`, each episode 2.5-3.6 s
faster), 24.8 -> 24.3 s (`fast`, 0.04-1.28 s faster).

The base sets off into the gap while the edge arm still folds after the take-over
(`gap_start`: once every later sample of the fold is 3 cm clear of the leaf, the wall and
the other arm as the move carries them relative to the base, the other arm where a dry run
of its servo puts it; before, it stood until the fold kept the arm on its own side, 0.9-1.2
s), on `benchmarks/matrix.py --only 'pull/*/*/*/*' --n 3` (48 episodes, the same doors and
seeds as main ebef4ad, 2026-12-16): the same 48 of 48 succeed, 0 N; median optimal pose ->
0.5 m past 40.36 -> 39.90 s (`thesis`), 24.08 -> 23.57 s (`fast`), 46 of 48 faster by up to
1.26 s (two 0.02-0.06 s slower: the last fold planned from another state). The base still
stands ~2.5-3.7 s for that last fold: the hand-holding arm's elbow is 0.3 m out beside the
leaf after the take-over, and of 12 (or 36) plans the soonest clears the leaf after 2.2 s.

The geometry comes from what the hands felt, not from the perceived frames alone: the hinge
from the arc fitted to the edge hand's path, the leaf's angle from where the hand holding it
is (`gap.felt_angle`: the frames' heading error cancels).

Measured (2026-12-15, the coverage matrix's own episodes of the 16 pull cells, σ 1 cm / 0.02 rad,
widths 0.8–1.2 m, the thesis' start poses, 5 per cell, seeds 0–4 of `benchmarks/matrix.py`; the
`fast` ones rerun with `gap.GAP_SPEED`): with a 5 N·m/rad closer 36 of 40 (every cell 80–100 %;
`pull_lever` 0 of 40), without one 39 of 40 (`pull_lever` 34 of 40); frame contact 0 N throughout.
The pull stops when the latch edge is `PULL_GAP` off the jamb: a full 0.34 rad on a wide leaf put
the edge out of the edge arm's reach and often lost the lever at its end (7 of the 8 such failures
of a first run pass now). The six failures of the matrix's 80 pull episodes on 84f6483
(2026-12-16), each fixed at its cause: a lever taken on the fingertips slid out as the pull began
(`handle.DEEPER_STEP`); a knob held turned by the pads' friction slipped out near the pull's end
(`pull.EASE_FROM`); a wide leaf's pull went on past the arm's reach and wrenched the knob out of
the fingers (`pull.REACH_ENDS`); the edge hand, let go after the take-over, stood within the
planner's clearance of the other arm, so its fold was refused (`INVALID_START`, `FREE_MOVE`); the
frames' heading error put the edge 2.7 cm across from where the fingers closed
(`pull.EDGE_ACROSS`)."""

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
from dooropen.opener import edge_grip, gap, gap_start, handle, pull, pull_through, swing, takeover
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.hook_ahead import during_pull, take_edge
from dooropen.opener.swing import arm_arrived, release_edge
from dooropen.opener.takeover import Links
from dooropen.planning import JointPath, PlanningError, Trajectory, time_parameterize

__all__ = [
    "LATCH_SIDE",
    "WEDGE_HAND_END",
    "approach_latch_side",
    "elbow_back",
    "hand_over_edge",
    "hook_edge_other",
    "prepare_spring",
    "pull_gap",
    "release_handle_arm",
    "swing_wide",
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
#: hinge side): the base in front of the edge, on the doorway's side of the leaf's plane,
#: 0.2 m beside the hand (0.12 before: the base then came 8 cm further back towards the
#: centre line in the gap). 0.45 m forward (the base backing 0.1 m less) left the take-over
#: no collision-free IK in 3 of 4 `fast` doors. 0.28 m beside it (0.2 before) the base ends
#: the swing 8 cm nearer the centre line: its path in swing and gap 0.1-0.15 m shorter;
#: 0.35 m left the take-over's move during the swing not clear (planned after it, the base
#: standing 2 s longer) in 2 of 4 doors.
WEDGE_HAND_END = (0.55, -0.28)
#: The handle arm takes the edge over this far above the handle's axis [m] (clear of the
#: lever, and of the edge hand below it; lower where that has no way: `takeover.heights`).
OVER_HANDLE = 0.15
#: The take-over's pre-hook pose: the fingertips this far beyond the edge along the leaf's
#: plane [m] (`pull.HOOK_OUT`, 0.12, before), and its line onto the edge timed as
#: `hooking_edge`'s (`edge_grip.onto_edge`): the arm comes during the swing to a
#: pose planned 3 cm clear of the leaf as predicted (`takeover`), and the leaf is held by the
#: other hand all the while. The base stood through the line: 0.24-0.34 s less in
#: `handing_over` on four pull doors of the matrix (lever and knob, both profiles).
TAKE_OUT = 0.08
#: The handle arm waits during the swing with its hand here (forward, out to its side, up) [m].
RAISED = (0.35, 0.4, 1.15)
#: The arm taking the edge over keeps this far from the other arm [m].
ARMS_APART = 0.03
#: The arm that came during the swing (`takeover`) comes onto the edge along a line if its
#: tool is at most this much further from the grasp than the pre-hook pose is [m] ...
AHEAD_OFF = 0.05
#: ... and its hand turned at most this much from the grasp's (a line that rolls the hand
#: half a turn put its elbow against the other hand) [rad].
AHEAD_TURN = 0.3
#: IK solutions tried for the arm taking the edge over (the first from the arm as it is).
IK_SEEDS = 12
#: A folding arm is clear of the other once its elbow, wrist and tool are this far on its
#: own side of the base's centre plane [m] (the edge arm ends the swing across the front).
OWN_SIDE = 0.05
#: The edge hand, let go of the leaf after the take-over, may end within the planner's
#: clearance of the arm now on the edge (a fold from there is refused, `INVALID_START`: the
#: take-over came 3 cm off the other arm's wrist). It then moves this far [m] straight away
#: (further back along its fingers, down, out to its own side, or back and down, the first
#: that ends clear) before the fold is planned again.
FREE_MOVE = 0.08


def _other(side: Side) -> Side:
    return "right" if side == "left" else "left"


def _start_fold(ctx: OpenerContext, side: Side, deadline: float) -> tuple[Trajectory, float]:
    """Send arm `side` on its way to the folded pose within the base (of
    `pull_through.fold_plans` the one soonest on its own side of the base) without waiting;
    its trajectory, and how long [s] until the rest of the move keeps the arm on its own side
    of the base (`own_side_after`)."""
    ctx.refresh_world()
    try:
        plans = pull_through.fold_plans(ctx, side)
    except PlanningError as exc:
        if exc.status != "INVALID_START" or not _free_start(ctx, side, deadline):
            raise
        plans = pull_through.fold_plans(ctx, side)
    # The base waits until the arm is on its own side, then the rest of the fold overlaps
    # its move: the plan soonest there (seeds gave 0.8-2.9 s for the same fold), then the
    # quickest.
    own, traj = min(
        ((own_side_after(ctx, side, t), t) for t in plans),
        key=lambda c: (c[0], float(c[1].duration)),
    )
    ctx.backend.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
    return traj, own


def _free_start(ctx: OpenerContext, side: Side, deadline: float) -> bool:
    """Move arm `side`'s open hand `FREE_MOVE` straight away from where it let go of the
    leaf (the first of back along its fingers, down, out to its own side, back and down
    whose line keeps its end clear of everything by the planner's check) and wait for it;
    whether one was clear. The line itself is not checked: the arm starts within the
    clearance, and each way leads off the leaf and away from the other arm."""
    keep = ctx.side
    ctx.side = side
    try:
        ctx.refresh_world()
        q = ctx.q_full()
        T = ctx.tool_pose_measured()
        own = np.array([0.0, 1.0 if side == "left" else -1.0, 0.0])
        back, down = -T.rotation[:, 0], np.array([0.0, 0.0, -1.0])
        checker = ctx.world.group_checker(ctx.group)
        checker.set_fixed(q)
        for way in (back, down, own, (back + down) / math.sqrt(2.0)):
            T_to = pin.SE3(T.rotation, T.translation + FREE_MOVE * way)
            line = ctx.planner().cartesian_line(q, T_to, check_collisions=False)
            if line.fraction < 0.999 or not checker.is_valid(line.path.positions[-1]):
                continue
            log.info("folding: the hand first %.0f mm away %s", 1000 * FREE_MOVE, np.round(way, 2))
            ctx.run_path(line.path, deadline, duration=0.5 * ctx.config.contact_time)
            return True
        log.info("folding: no way off the other arm")
        return False
    finally:
        ctx.side = keep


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


def _raise_arm(ctx: OpenerContext, side: Side, via: JointPath | None = None) -> None:
    """Send arm `side` up and out to its side (`RAISED`), clear of the edge arm and the
    swing, without waiting (`via`: first along this path from where the arm is, the raise
    planned from its end, both sent as one move): the swing starts as soon as the rest of
    the move stays clear of the leaf it carries (`swing.clear_of_swing`) and checks the arm
    got there."""
    keep = ctx.side
    ctx.side = side
    try:
        ctx.refresh_world()
        s = 1.0 if side == "left" else -1.0
        T = pin.SE3(np.eye(3), np.array([RAISED[0], s * RAISED[1], RAISED[2]]))
        cfg = ctx.config
        if via is None:
            path = ctx.plan_pose(T)
        else:
            q0 = ctx.robot.with_group(ctx.q_full(), ctx.group, via.positions[-1])
            up = ctx.plan_pose(T, q=q0)
            path = JointPath(up.names, np.vstack([via.positions, up.positions[1:]]))
        traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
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
    return pull.pull_door(ctx, deadline, angle, during_pull(ctx))  # the edge arm sets off


def hook_edge_other(ctx: OpenerContext, deadline: float) -> str:
    """The edge arm takes the leaf's latch edge (from where it came during the pull,
    `hook_ahead`, else `pull.hook_edge`) while the handle arm holds the handle (turning it
    back: `hook_ahead.take_edge`); the swing's end is `WEDGE_HAND_END`."""
    ctx.side = _other(ctx.handle_arm or ctx.side)
    ctx.hand_end = WEDGE_HAND_END
    ctx.swing_to = gap.swing_stop(ctx.description)
    return take_edge(ctx, deadline)


def release_handle_arm(ctx: OpenerContext, deadline: float) -> str:
    """The handle arm turns the handle back, lets go (`handle.release`) and folds; the leaf
    hangs in the edge hand."""
    edge_arm = ctx.side
    assert ctx.handle_arm is not None
    ctx.side = ctx.handle_arm
    try:
        # The retreat from the handle goes on with the raise as one move: the swing may
        # start during it, once the rest stays clear of the leaf and its lever
        # (`swing.clear_of_swing`; 0.5-0.65 s of the base and the leaf standing before).
        back = handle.let_go(ctx, deadline)
    finally:
        ctx.side = edge_arm
    _raise_arm(ctx, ctx.handle_arm, via=back)
    gs = ctx.backend.gripper_state(edge_arm)
    if not gs.in_contact and abs(gs.gap - ctx.description.leaf_thickness) < pull.EDGE_GAP_TOL:
        # The leaf still between the fingers on one pad only: with the handle let go, the
        # arm's push across the leaf's faces presses it off the other (`edge_grip`).
        log.info("letting go of the handle: the edge on one pad (%.0f/%.0f N)", *gs.finger_forces)
        _, gs = edge_grip.recenter(ctx, deadline, one_pad=True)
    if not gs.in_contact:
        raise CheckError("letting go of the handle: the edge hand lost the leaf")
    return "done"


def swing_wide(ctx: OpenerContext, deadline: float) -> str:
    """`swing.swing_door`, the handle arm setting off for the take-over during it
    (`takeover`: its move planned for the swing's end, sent when it stays clear)."""

    def goal_of(T: pin.SE3, q: np.ndarray) -> np.ndarray:
        return elbow_back(ctx, T, q)

    ahead = takeover.during_swing(ctx, goal_of, -takeover.over_handle(ctx, OVER_HANDLE), TAKE_OUT)
    return swing.swing_door(ctx, deadline, ahead)


def hand_over_edge(ctx: OpenerContext, deadline: float) -> str:
    """The handle arm takes the leaf's edge `OVER_HANDLE` above the handle (lower where that
    has no way: `takeover.heights`) while the edge hand still holds it below; then the edge
    hand lets go and folds. The leaf is held all the while."""
    cfg = ctx.config
    edge_arm = ctx.side
    assert ctx.handle_arm is not None
    hold: Side = ctx.handle_arm
    # The leaf's angle from where the edge hand holds it (the perceived frames' heading
    # error cancels: the grasp is placed by the same frames).
    d = ctx.description
    felt = gap.felt_angle(ctx, d.leaf_thickness / 2, d.width - pull.GAP - pull.EDGE_IN)
    log.info("the leaf felt at %.3f rad (%.3f believed)", felt, ctx.door_angle)
    ctx.door_angle = felt
    ctx.side = hold
    below = -takeover.over_handle(ctx, OVER_HANDLE)  # (`takeover.TAKEOVER_LOW`)
    try:
        ctx.backend.set_gripper(hold, 0.09, cfg.gripper_effort)
        touch = CollisionWorld.GRIPPER_LINKS[hold]
        chosen: tuple[JointPath | None, JointPath, float] | None = _came_ahead(
            ctx, deadline, touch, below
        )
        ctx.refresh_world()
        q = ctx.q_full()
        why = ""
        ways = takeover.ways(ctx, -below, edge_arm) if chosen is None else []
        for below, flip, holding in ways:  # flip: the hand's roll, z up or down
            try:
                T_pre = pull.edge_grasp_pose(ctx, ctx.door_angle, TAKE_OUT, flip, below)
                path = ctx.planner().plan_to_joints(q, elbow_back(ctx, T_pre, q, holding))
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
            chosen = (path, line.path, TAKE_OUT)
            if holding is not None:
                log.info("taking the edge over %.0f mm above the handle (fallback)", -1000 * below)
            break
        if chosen is None:
            raise CheckError(f"taking the edge over: no way ({why})")
        if chosen[0] is not None:
            ctx.check_motion(ctx.run_path(chosen[0], deadline), "taking the edge over")
        # Onto the edge as `hooking_edge` (`edge_grip.onto_edge`: at the arm's speed, to rest).
        edge_grip.onto_edge(ctx, chosen[1], deadline)
        pull.close_on_edge(ctx, deadline, gently=True)  # the leaf held: `pull.CLOSE_GENTLY`
    finally:
        ctx.side = edge_arm
    release_edge(ctx, deadline, gap_start.EDGE_LET_GO)
    # The edge arm folds while the base slides onto the centre line and into the gap
    # (`gap.land_leaf`): the base moves away from the leaf and then along it, the hand on the
    # edge away from the folding arm. The base sets off once the rest of the fold is clear
    # of the leaf and the other arm as the move carries them (`gap_start`), at the latest
    # once it keeps the folding arm on its own side of the base.
    traj, t_own = _start_fold(ctx, edge_arm, deadline)
    sent = ctx.backend.time  # (sent last thing in `_start_fold`)
    ctx.fold_goal = (traj.names, traj.positions[-1])
    ctx.fold_underway = gap_start.FoldUnderway(traj, sent, t_own)
    ctx.side = hold
    if not ctx.backend.gripper_state(hold).in_contact:
        raise CheckError("taking the edge over: the hand lost the leaf")
    return "done"


def _came_ahead(
    ctx: OpenerContext, deadline: float, touch: tuple[str, ...], below: float
) -> tuple[JointPath | None, JointPath, float] | None:
    """If the arm taking the edge over set off during the swing (`takeover`, in
    `ctx.moving_arm`): wait for it, and the line from where it is onto the edge at the
    angle the leaf is felt at (either roll of the hand, the first whose line is clear) and its
    length [m]; None
    if it did not set off, or did not get there, or neither line is clear (then the caller
    plans from where the arm is)."""
    moving, ctx.moving_arm = ctx.moving_arm, None
    if moving is None:
        return None
    try:
        arm_arrived(ctx, moving[0], deadline, "taking the edge over during the swing")
    except CheckError as exc:
        log.info("%s: planned again from here", exc)
        return None
    ctx.refresh_world()
    q = ctx.q_full()
    other = CollisionWorld.GRIPPER_LINKS[_other(ctx.side)]
    with ctx.world.allowed(other, ["door_leaf"]):  # the other hand holds the leaf
        if not ctx.world.group_checker(None, ARMS_APART).is_valid(q):
            log.info("taking the edge over: the arm came during the swing too near the other")
            return None
    here = ctx.tool_pose_measured()
    for flip in (False, True):
        T_grasp = pull.edge_grasp_pose(ctx, ctx.door_angle, 0.0, flip, below)
        far = float(np.linalg.norm(T_grasp.translation - here.translation))
        turn = float(np.linalg.norm(pin.log3(here.rotation.T @ T_grasp.rotation)))
        if far > TAKE_OUT + AHEAD_OFF or turn > AHEAD_TURN:
            continue  # not the pre-hook pose of this roll (or the leaf not where predicted)
        with ctx.world.allowed(touch, ["door_leaf"]):
            line = ctx.planner().cartesian_line(q, T_grasp)
        if line.fraction >= 0.999:
            log.info("taking the edge over: the arm came during the swing (rolled: %s)", flip)
            return None, line.path, far
    log.info("taking the edge over: no line from where the arm came during the swing")
    return None


def elbow_back(ctx: OpenerContext, T: pin.SE3, q: np.ndarray, holding: Links = None) -> np.ndarray:
    """Joint goal of the working arm putting its tool at `T` [base_footprint] with the elbow
    the furthest back (of `IK_SEEDS` IK solutions `ARMS_APART` clear of all but the other
    arm's `holding` links, default its gripper's, on the leaf): the arm later holds the leaf's
    edge beside the base, where an elbow ahead of the edge would be caught by leaf and base."""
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
        other = CollisionWorld.GRIPPER_LINKS[_other(ctx.side)] if holding is None else holding
        with ctx.world.allowed(other, ["door_leaf"]):  # the other arm holds the leaf
            if not ctx.world.group_checker(None, ARMS_APART).is_valid(qg):
                continue
        x = float(Configuration(ctx.robot, qg).T_base_frame(elbow).translation[0])
        if best is None or x < best[0]:
            best = (x, np.asarray(r.q))
    if best is None:
        raise PlanningError("INVALID_GOAL", f"no collision-free IK solution for {ctx.tool}")
    log.info("taking the edge over: the elbow %.2f m ahead of the base", best[0])
    return best[1]
