"""Shared steps after a pull door is swung wide: let go of the edge, and drive past the leaf.

The leaf stands beyond 90° on the hinge side of the doorway, so the base, its arms folded
within its width, passes beside the leaf's back face: first back, then sideways onto the
doorway's centre line (still in front of the leaf's edge) while the arm folds, then straight
through.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Side
from dooropen.collision.door_scene import LEAF_OBSTACLE_NAMES
from dooropen.collision.obstacles import Obstacle
from dooropen.opener.approach import idle_tuck
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.fold_refine import refine, segment_memo
from dooropen.opener.swing import release_edge
from dooropen.opener.through import (
    ARM_LAG_S,
    FRAME_OBSTACLES,
    SWEEP_CLEARANCE,
    SWEEP_STEP,
    arm_blocked,
    base_reach,
    drive_through,
    grown_obstacle,
    sweep_levels,
    swept_frame,
)
from dooropen.planning import (
    ArmPlanner,
    JointPath,
    PlanningError,
    Trajectory,
    round_corners,
    time_parameterize,
)

__all__ = [
    "clear_to_pass",
    "fold_on_the_way",
    "fold_plans",
    "fold_routes",
    "let_go",
    "pass_leaf",
]

log = logging.getLogger(__name__)

#: How far the hand backs off the edge along its fingers after opening [m].
BACK_OFF = 0.12
#: Half the base's length [m] (the PR2's base is 0.668 m square).
HALF_BASE = 0.334
#: Clearance of the base's front from the leaf's edge while it slides sideways in front of
#: it: the folded arms reach about 0.1 m past the base's front [m].
CLEAR_EDGE = 0.35
#: The folded arm is this close to its goal joint by joint [rad].
FOLDED_TOL = 0.1


def clear_x(ctx: OpenerContext) -> float:
    """Where the base's centre is `CLEAR_EDGE` clear of the leaf's edge (x in `doors`) [m]."""
    edge_x = -ctx.description.width * math.sin(min(ctx.door_angle, math.pi / 2))
    return edge_x - HALF_BASE - CLEAR_EDGE


def let_go(ctx: OpenerContext, deadline: float) -> str:
    """Open the hand and slide the fingers off the edge, back away from it to `CLEAR_EDGE`,
    then fold the working arm within the base while the base slides onto the doorway's centre
    line in front of the edge, without turning.

    The fold is planned where the base stands (clear of the leaf there); the base then only
    slides along the leaf's edge away from it, so the folding arm stays clear of it. The arm
    must be folded before the base drives on.
    """
    b = ctx.backend
    release_edge(ctx, deadline, BACK_OFF)
    # Back away from the edge first (not turning): the folded arm would reach the leaf here.
    here = ctx.T_base("doors").inverse().translation
    back = float(here[0]) - clear_x(ctx)
    if back > 0.01:
        ctx.driver.drive(-back, 0.0, deadline=deadline - b.time)
    ctx.refresh_world()
    side: Side = ctx.side
    path = ctx.planner().plan_to_joints(ctx.q_full(), idle_tuck(ctx.robot, side, folded=True))
    cfg = ctx.config
    traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
    names = list(traj.names)
    b.set_joint_trajectory(names, traj.times.tolist(), traj.positions)
    here = ctx.T_base("doors").inverse().translation  # the base in doors
    x = min(float(here[0]), clear_x(ctx))
    # Omnidirectional, without turning: a turn would sweep the arm into the leaf.
    goal = ctx.T_base("doors").act(np.array([x, ctx.doorway_centre_y(), 0.0]))
    t0 = b.time
    res = ctx.driver.drive(float(goal[0]), float(goal[1]), deadline=deadline - b.time)
    t_drive = b.time
    ctx.wait_trajectory(names, deadline)
    log.info(
        "let go: the arm folds in %.1f s, the base slid %.2f m in %.1f s (waited %.1f s more)",
        traj.duration,
        math.hypot(float(goal[0]), float(goal[1])),
        t_drive - t0,
        b.time - t_drive,
    )
    err = float(np.max(np.abs(b.joint_state().positions(names) - traj.positions[-1])))
    if err > FOLDED_TOL:
        raise CheckError(f"folding the working arm: {err:.2f} rad from the folded pose")
    if not res.reached:
        raise CheckError(f"onto the doorway's centre line: {res.reason}")
    return "done"


def pass_leaf(ctx: OpenerContext, deadline: float) -> str:
    """Drive through past the leaf's back face, the arms folded within the base (or the last
    still folding, `fold_on_the_way`), turning to the target on the way: a facing turn from
    a standstill kept the base standing 0.1-0.45 s more with the arm already clear."""
    return drive_through(ctx, deadline, face_first=False)


#: How far back along the base the leaf is swept for the check that the base may drive on
#: while the arm still folds [m]: the leaf's edge passes the arm's whole reach beside the base.
LEAF_SWEEP = 1.0
#: Step of that sweep [m] (the leaf is checked at each shift).
LEAF_STEP = 0.04
#: The leaf and lever are grown by this [m] for that check (0: the leaf rests on the base's
#: flank, beside the folded arm; the copies, `through.SWEEP_STEP` apart, overlap along it).
LEAF_GROW = 0.0
#: The planning world's leaf and lever (`fold_on_the_way` adds copies of them).
LEAF_PARTS = LEAF_OBSTACLE_NAMES
#: A folding arm is held by something when a shoulder or elbow joint is this far behind
#: at its effort limit [rad]: a fold at the `fast` profile's full joint speeds lags up to
#: 0.16 rad where the 30 N·m shoulder lift saturates, free of any contact (moves to the
#: front: 0.12 rad, `through.BLOCKED_LAG`).
FOLD_LAG = 0.25
#: Paths planned for a fold, each from other seeds; the quickest is taken.
FOLD_PLANS = 12
#: ... for the last fold, beside the leaf, with the base waiting until the fold is within
#: its flank (`fold_on_the_way`; the sampling planner's routes brought the arm in after
#: 2.7-5.0 s, seeds apart).
PASS_FOLD_PLANS = 36
#: `clear_to_pass` gives up on a route only where a sample falls this much more short than
#: the start's own test tolerates (1e-9 m): rounding never turns a start it would find into
#: `math.inf` [m].
BEAT_TOL = 2e-9
#: Where the last this many routes checked in full waited (`clear_to_pass`'s `hint`).
HINTS = 8
#: The arm waits this long after the hand let go before it folds [s]: a closer lays the leaf
#: onto the flank (the fold is planned round the leaf where it rests).
LAND_WAIT = 0.0


def fold_on_the_way(ctx: OpenerContext, deadline: float, angles: tuple[float, ...]) -> None:
    """Fold the working arm within the base and let the base drive on while it still folds.

    The fold is planned where the base stands, round the leaf at each of `angles` [rad]
    (where it may rest: on the base's flank with a closer, where the hand left it without
    one; the robot cannot tell which); the base may start once the rest of the fold stays
    clear of the leaf and of the wall and frame however far the base drives on
    (`clear_to_pass`; the base drives straight along its x, so relative to it the leaf and
    the frame slide back). Of `PASS_FOLD_PLANS` routes the one the base may soonest drive
    on with is taken, then bent locally towards a sooner start (`fold_refine.refine`, checked
    as the seeds' routes are). `drive_through` then watches the arm (`through.arm_blocked`)
    and checks that it got there (`ctx.arm_goal`).
    """
    b = ctx.backend
    ctx.wait(LAND_WAIT, deadline)
    leaves: list[Obstacle] = []
    for k, a in enumerate(angles):
        ctx.door_angle = a
        ctx.refresh_world()
        leaves += [
            Obstacle(f"{o.name}_at{k}", o.shape, o.T_base, o.size)
            for o in ctx.world.obstacles
            if o.name in LEAF_PARTS
        ]
    others = [o for o in ctx.world.obstacles if o.name not in LEAF_PARTS]
    ctx.world.set_obstacles(others + leaves)
    try:
        # The route soonest clear (the quickest of those), each checked only as far as it
        # may still beat the best so far (`clear_to_pass`'s `beat`: the same choice).
        best: tuple[tuple[float, float], JointPath, Trajectory] | None = None
        for path, t in fold_routes(ctx, plans=PASS_FOLD_PLANS):
            beat = math.inf if best is None else best[0][0]
            key = (clear_to_pass(ctx, t, beat=beat), float(t.duration))
            if best is None or key < best[0]:
                best = (key, path, t)
        assert best is not None
        key, path, traj = best
        # The chosen route bent locally towards a sooner start (`fold_refine`).
        planner, q = ctx.planner(), ctx.q_full()
        cfg = ctx.config
        segment_ok = segment_memo(lambda a, b: planner.segment_valid(q, a, b))
        waited: list[float] = []  # where the routes checked in full waited last [s]

        def start_of(t: Trajectory, beat: float, why: list[float]) -> float:
            out = clear_to_pass(ctx, t, beat=beat, binding=why, hint=waited[-HINTS:])
            waited.extend(w for w in why if w not in waited)
            return out

        key, _, traj = refine(
            path,
            traj,
            key,
            segment_ok,
            lambda p: _timed(ctx, planner, q, p, segment_ok),
            start_of,
            cfg.arm_speed * ctx.robot.velocity_limits(ctx.group),
            ctx.robot.limits(ctx.group),
        )
        t_clear = key[0]
    finally:
        ctx.refresh_world()
    b.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
    t0 = b.time
    log.info("folding the arm in %.1f s: the base drives on after %.1f s", traj.duration, t_clear)
    # Standing, the arm may brush the leaf it just let go of (it gives way); once the base
    # drives, `drive_through` watches for an arm held by something.
    ctx.wait(t_clear, deadline)
    ctx.arm_goal = (traj.names, traj.positions[-1])
    ctx.arm_watch = arm_blocked(ctx, traj.names, traj.times, traj.positions, t0, FOLD_LAG)


def fold_plans(
    ctx: OpenerContext, side: Side | None = None, plans: int = FOLD_PLANS
) -> list[Trajectory]:
    """Timed paths of arm `side` (default the working arm) to its folded pose within the base,
    planned in the current world with `FOLD_PLANS` planner seeds (a sampling planner's path
    round the leaf may wind: seeds gave 4.5–10.8 s for the same fold); at least one. Each is
    timed with its corners rounded where the planner's check allows
    (`planning.corners.round_corners`: stopping at each corner, 5–8 waypoints, cost the
    folds of the matrix's pull doors 0.4–1.3 s). Measured on `benchmarks/matrix.py --only
    'pull/*' --n 2` (32 episodes, the same doors and seeds, paired against 85f04e7 in the
    same hour, 2026-12-16, load ~8): the same 30 of 32 succeed (the same two failures), 0 N
    on the frame; 29 of the 30 faster by 0.02–1.02 s (one 0.04 s slower); medians optimal
    pose -> 0.5 m past 43.5 -> 42.9 s (`thesis`), 25.4 -> 24.9 s (`fast`).

    Raises:
        PlanningError: No seed found a path.
    """
    return [t for _, t in fold_routes(ctx, side, plans)]


def fold_routes(
    ctx: OpenerContext, side: Side | None = None, plans: int = FOLD_PLANS
) -> list[tuple[JointPath, Trajectory]]:
    """`fold_plans`' routes as planned (before their corners are rounded) with their timed
    paths.

    Raises:
        PlanningError: No seed found a path.
    """
    keep = ctx.side
    ctx.side = side or keep
    try:
        goal = nearest_turns(ctx, idle_tuck(ctx.robot, ctx.side, folded=True))
        out: list[tuple[JointPath, Trajectory]] = []
        error: PlanningError | None = None
        for k in range(plans):
            planner = ctx.planner()
            planner.seed += k
            try:
                path = planner.plan_to_joints(ctx.q_full(), goal)
            except PlanningError as exc:
                error = exc
                continue
            out.append((path, _timed(ctx, planner, ctx.q_full(), path)))
            if len(path.positions) == 2:  # the direct move: nothing is quicker
                break
        if not out:
            assert error is not None
            raise error
        return out
    finally:
        ctx.side = keep


def _timed(
    ctx: OpenerContext,
    planner: ArmPlanner,
    q: np.ndarray,
    path: JointPath,
    segment_ok: Callable[[np.ndarray, np.ndarray], bool] | None = None,
) -> Trajectory:
    """`path` timed at the arm's caps with its corners rounded where `planner`'s motion
    check (the rest of the robot at `q`; or `segment_ok`, the same check memoised) allows."""
    cfg = ctx.config
    path, caps = round_corners(
        path,
        ctx.robot,
        segment_ok or (lambda a, b: planner.segment_valid(q, a, b)),
        vel_scale=cfg.arm_speed,
        acc=cfg.arm_acc,
    )
    return time_parameterize(
        path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc, seg_speed=caps
    )


def _hinted(times: np.ndarray, least: np.ndarray, hint: Sequence[float]) -> np.ndarray:
    """Indices of the samples at and beside each `hint` time [s] that must be clear of
    something for a start by the beat (a finite `least`)."""
    near: set[int] = set()
    for h in hint:
        k = int(np.searchsorted(times, h))
        near.update(j for j in range(k - 1, k + 2) if 0 <= j < len(times))
    return np.array(sorted(j for j in near if least[j] > -math.inf), dtype=int)


def nearest_turns(ctx: OpenerContext, goal: np.ndarray) -> np.ndarray:
    """`goal` (the working group's joint values) with its continuous joints (forearm and
    wrist roll) turned by whole turns to within pi of where they are: the same pose, and the
    planner turns them by `goal - start` (a hand that took the edge rolled had its forearm
    4.3 rad from the fold's literal goal, 2.0 rad from the same pose a turn away)."""
    cont = ctx.robot.continuous(ctx.group)
    now = ctx.q_full()[ctx.robot.group_indices(ctx.group)]
    out = np.array(goal, dtype=float)
    out[cont] = now[cont] + np.remainder(out[cont] - now[cont] + math.pi, 2 * math.pi) - math.pi
    return out


def clear_to_pass(
    ctx: OpenerContext,
    traj: Trajectory,
    beat: float = math.inf,
    binding: list[float] | None = None,
    hint: Sequence[float] = (),
) -> float:
    """When the base may drive on [s after the arm's trajectory starts]: once every later
    sample of the arm's move stays clear of the world shifted back along the base as far as
    the base can have driven by the time the arm is there (`through.base_reach` from rest,
    the arm lagging its samples by up to `through.ARM_LAG_S`; the leaf and its lever, and
    their copies, grown by `LEAF_GROW`, the wall and frame by `through.SWEEP_CLEARANCE`,
    shifted in `through.SWEEP_STEP` levels). A sample the base can reach with more than
    `LEAF_SWEEP` of driving must be clear of the leaf shifted back by all of `LEAF_SWEEP`
    (its edge then is past the arm's reach beside the base) and of the wall and frame swept
    toward the robot (`through.swept_frame`), as the arm's end pose must; the whole move if
    its end is not clear.

    Sweeping the leaf the whole way for every sample (the arm's whole fold clear of it before
    the base moves) kept the base standing for 3.9 s of a 6.5 s fold (`fast`): the base
    covers only centimetres before the arm, folding, is within the flank. A start at less
    acceleration is not sooner by enough: the samples before the arm is within the flank are
    clear of hardly any shift (the default pull door `fast`: 1.90 s at the full 0.8 m/s²,
    1.76 s at 0.4, 1.58 s at 0.2, for 0.31 and 0.94 s more ramp).

    `beat` [s]: the caller wants only a time up to it (the best of other routes): as soon as
    a sample is found clear of less than the base can have covered by `beat` while the arm
    is there, no start up to `beat` can be clear and `math.inf` is returned (what else is
    returned is what it would be without `beat`). `binding`, if given, gets the trajectory
    time [s] of the sample the base waited for last (the one furthest short of its sweep a
    control period before the start returned; nothing if the base need not wait; with
    `math.inf` for the beat, the times of the samples found short). `hint`
    [s]: times whose nearest samples are swept first, alone, when there is a `beat` (a
    sample found short there is found short by the whole sweep too: the same answer);
    `fold_refine` passes where the routes before it waited, since a route bent elsewhere
    still waits there (a whole sweep of a route that cannot beat the best tests every
    sample level by level until one falls short: about 65 ms, most of refining's CPU). The sweep
    is most of a pull door's planning: choosing among `PASS_FOLD_PLANS` routes took half of
    a `fast` pull episode's CPU time (6.6 of 13.3 s, the default pull door).
    """
    world = ctx.world
    nominal = world.obstacles
    cols = [list(traj.names).index(n) for n in ctx.robot.groups[ctx.group]]
    times, rows, duration = traj.times, traj.positions[:, cols], float(traj.duration)
    drive = ctx.config.drive
    far: list[Obstacle] = []
    grown: list[Obstacle] = []
    for o in nominal:
        if o.name in FRAME_OBSTACLES:
            far.append(swept_frame(o))
            grown.append(grown_obstacle(o, SWEEP_CLEARANCE))
        elif o.name.startswith(LEAF_PARTS):
            for k in range(round(LEAF_SWEEP / LEAF_STEP) + 1):
                T = pin.SE3(np.eye(3), np.array([-k * LEAF_STEP, 0.0, 0.0])) * o.T_base
                far.append(Obstacle(f"{o.name}_{k}", o.shape, T, grown_obstacle(o, LEAF_GROW).size))
            grown.append(grown_obstacle(o, LEAF_GROW))
        else:
            far.append(o)
            grown.append(o)
    most = float(base_reach(duration + ARM_LAG_S, drive.max_lin, drive.max_lin_acc))
    levels = SWEEP_STEP * np.arange(math.ceil(min(most, LEAF_SWEEP) / SWEEP_STEP) + 1)
    # clear[k]: the longest shift sample k is clear of at every level (-1: not even standing).
    clear = np.full(len(times), -1.0)
    try:
        checker = world.group_checker(ctx.group)
        checker.set_fixed(ctx.q_full())
        world.set_obstacles(far)
        if not checker.is_valid(rows[-1]):
            return duration  # the base drives on past where the arm ends: after it
        least = None
        if beat < math.inf:  # what a sample must be clear of for a start by `beat` [m]
            reach = base_reach(times + ARM_LAG_S - beat, drive.max_lin, drive.max_lin_acc)
            least = np.where(times + ARM_LAG_S > beat, reach - BEAT_TOL, -math.inf)
        # (samples, levels, clear): the hinted samples alone first, on the levels where they
        # may fall short (into a copy of `clear`), then every sample.
        sweeps: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = [
            (np.arange(len(times)), levels, clear)
        ]
        if least is not None and len(first := _hinted(times, least, hint)):
            lmax = float(least[first].max())
            some = levels[np.concatenate([[True], levels[:-1] < lmax])]
            sweeps.insert(0, (first, some, clear.copy()))
        missed: list[int] = []  # samples found short of their `least`
        for samples, lv, into in sweeps:
            found = sweep_levels(world, checker, grown, rows, samples, lv, into, least, missed)
            if found is None:  # a sample short of what a start by `beat` needs
                if binding is not None:
                    binding.extend(float(times[k]) for k in missed)
                return math.inf
            part = found
        if len(part) and most > LEAF_SWEEP:  # clear of every level: and of the whole way?
            world.set_obstacles(far)
            clear[[k for k in part if checker.is_valid(rows[k])]] = math.inf
    finally:
        world.set_obstacles(nominal)
    t, short = 0.0, np.zeros(len(times))
    while t < duration:
        need = base_reach(times + ARM_LAG_S - t, drive.max_lin, drive.max_lin_acc)
        later = times + ARM_LAG_S > t
        if np.all(~later | (need <= clear + 1e-9)):
            break
        short = np.where(later, need - clear, 0.0)
        t += drive.control_period
    if binding is not None and short.max() > 0:  # the sample that held the base last
        binding.append(float(times[int(np.argmax(short))]))
    return min(t, duration)
