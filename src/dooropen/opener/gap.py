"""A pull door's leaf held by its edge: the base into the gap beside it, the leaf let down.

The last contact change of `pull_spring` (`spring` has the steps before it). The hinge-side
hand holds the leaf's latch edge, the leaf swung to `swing_end`, the base in front of the edge.
The base slides onto the doorway's centre line and forward until its front is `LAND_BEHIND`
past the edge, in one move with the corner rounded (`_rounded`) where its front stays behind
the edge until it is on the line; on the way the hand turns the leaf back until its back face
is `LAND_MARGIN` off the base's flank (`carry.carry_leaf`, the base at up to `GAP_SPEED`, the
leaf's turn and the base's way on one profile: the base's front is behind the edge until the
base is on the line, beside which the leaf ends; a let-down after the move cost 0.7-1.0 s
standing). Then the hand lets go and slides off the edge: a closer
lays the leaf onto the flank (where it rests while the base drives through), without one it
stands; the arm folds on the way (`pull_through.fold_on_the_way`).

The swing need only open the leaf until its back face at the edge clears the base's path on
the centre line (`swing_end`, the same geometry); a leaf felt short of that is opened a
little further before the base moves (`MAX_MORE`).

The geometry comes from what the hands felt, not from the perceived frames alone: the hinge
from the arc fitted to the hand's path, the leaf's angle from where the hand holding it is
(`felt_angle`: the frames' heading error cancels).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.backend.base import GripperState
from dooropen.messages import DoorDescription
from dooropen.opener import pull, pull_through
from dooropen.opener.carry import carry_leaf, hinge_odom, ramp_time, rotation_about, timing
from dooropen.opener.config import CheckError
from dooropen.opener.context import ODOM, OpenerContext
from dooropen.opener.gap_start import GapMove, earliest_start
from dooropen.opener.swing import SPEED_SHARE, SWING_ANGLE, release_edge

__all__ = [
    "GAP_SPEED",
    "edge_held",
    "felt_angle",
    "folded",
    "land_leaf",
    "leaf_frame",
    "pass_angle",
    "swing_end",
    "swing_stop",
]

log = logging.getLogger(__name__)

HALF_BASE = pull_through.HALF_BASE  # half the base's length and width [m]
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
#: The swing ends the leaf where its back face at the edge is this much more than
#: `CORNER_CLEAR` off the base's path on the centre line [m] (perception and the hand's grip
#: move the felt angle by ~0.01 rad, ~1 cm at the edge) ...
SWING_MARGIN = 0.06
#: ... and not nearer the doorway than this [rad]: the take-over (`spring.hand_over_edge`)
#: was measured from ~1.4 rad on.
MIN_SWING_END = 1.4
#: A leaf felt short of that by up to this much is opened further by the hand on its edge
#: before the base moves [rad].
MAX_MORE = 0.2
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
#: The base's ramps into the gap last at least this long [s] (`carry.RAMP_S`, 0.6, before:
#: the `thesis` base reaches its 0.14 m/s in 0.28 s at `carry.ACC_SHARE` of its cap; the
#: `fast` one's 0.25 m/s takes 0.61 s either way).
GAP_RAMP_S = 0.3
#: Fastest the hand lets the leaf down [rad/s].
LOWER_RATE = 0.3
#: The open hand slides this far off the edge along its fingers [m] before the last fold
#: (`pull_through.fold_on_the_way`): the fold then starts with the fingers past where the
#: leaf's edge comes along the flank as the base drives on, and the base drives on sooner
#: (0.1 m before; 0.18 m on the coverage matrix's 160 pull episodes, paired: the same 80/80
#: and soak 198/198, 0 N, median optimal pose -> 0.5 m past 37.76 -> 37.33 s `thesis`,
#: 22.54 -> 21.80 s `fast`; the default pull door `fast` drove on 1.9 s into a 4.6 s fold,
#: 2.7 s into 4.8 s before; 0.25 m: no sooner).
LET_GO_BACK = 0.18
#: A folded arm is this close to its goal joint by joint [rad] (`ctx.run_path`'s default).
FOLD_TOL = 0.05
#: An arm whose fold ended before it is waited for stands still once every joint is slower
#: than this [rad/s]: it is not given `OpenerConfig.settle` again.
STILL = 0.02


def edge_held(leaf_thickness: float) -> Callable[[GripperState], bool]:
    """Whether a hand closed on the leaf's edge still holds it (`carry.carry_leaf`'s
    `held`): the fingers, squeezed towards `pull.SQUEEZE_GAP`, still stand the leaf's
    thickness apart (within `pull.EDGE_GAP_TOL`; had the leaf left them they would close
    on nothing within a tick) and at least one pad presses on it.

    Not both pads: the hand that took the edge over holds it with 20-30 N a pad, and as the
    base sets off the pads chatter across the leaf (one at 0 N while the other reads
    30-40 N, alternating every few hundredths of a second, the gap a steady 40 mm: one-
    process soak episode 169, `soak_jobs(200, 11)[169]`, whose 0.2 s check fell on a 34/0 N
    reading and failed with the leaf still between the fingers; the same episode with the
    base setting off 0.5 s later read 28/29 N there and succeeded).

    Args:
        leaf_thickness: Thickness of the leaf [m].
    """

    def held(gs: GripperState) -> bool:
        return pull.pad_holds(gs, leaf_thickness, pull.EDGE_GAP_TOL)

    return held


def folded(
    ctx: OpenerContext, names: tuple[str, ...], goal: np.ndarray, deadline: float, what: str
) -> None:
    """Wait for a fold sent by `spring._start_fold` to end (and settle, unless it had ended
    and the arm stands still: its joints slower than `STILL`), and check it got there."""
    b = ctx.backend
    ended = b.trajectory_done(list(names))
    ctx.wait_trajectory(names, deadline)
    js = b.joint_state()
    speed = max(abs(float(js.velocity[js.names.index(n)])) for n in names)
    if not ended or speed > STILL:
        ctx.wait(ctx.config.settle, deadline)
    err = float(np.max(np.abs(b.joint_state().positions(list(names)) - goal)))
    if err > FOLD_TOL:
        raise CheckError(f"{what}: arm did not get there (joint error {err:.3f} rad)")


def _fold_underway(ctx: OpenerContext, deadline: float, move: GapMove | None = None) -> None:
    """Before the hand on the edge moves relative to the base, wait for an arm folding since
    `spring.hand_over_edge` (`ctx.fold_underway`): until the base may set off on `move`
    (`gap_start.earliest_start`), or with no move given until the rest of the fold keeps
    the arm on its own side of the base."""
    fold, ctx.fold_underway = ctx.fold_underway, None
    if fold is None:
        return
    at = fold.latest
    if move is not None:
        assert ctx.handle_arm is not None
        other = "left" if ctx.handle_arm == "right" else "right"
        at = earliest_start(ctx, fold, move, other, ctx.handle_arm)
    ctx.wait(fold.sent + at - ctx.backend.time, deadline)


def felt_angle(ctx: OpenerContext, a: float, b: float) -> float:
    """The leaf's angle [rad] from where the working hand touches it: at `a` [m] across the
    leaf (from its front face towards the back) and `b` [m] along it from the hinge (with
    the leaf shut), about the hinge the hand felt, in `doors`' heading."""
    sy = 1.0 if ctx.hinge_right() else -1.0
    T_oL = leaf_frame(ctx)
    hand = T_oL.actInv((ctx.backend.odometry().T_odom_base * ctx.tool_pose_measured()).translation)
    return math.atan2(-hand[0], sy * hand[1]) + math.atan2(a, b)


def leaf_frame(ctx: OpenerContext) -> pin.SE3:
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
    ramp_s = ramp_time(v, ctx.config.drive.max_lin_acc, GAP_RAMP_S)
    duration, ramp = timing(((dist, v),), ramp_s, 1.0)
    log.info("%s: the base %.2f m in %.1f s, the hand on the edge", what, dist, duration)
    held = edge_held(ctx.description.leaf_thickness)
    carry_leaf(ctx, 0.0, duration, deadline, what, rel_end, ramp=ramp, held=held)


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
    ctx: OpenerContext,
    T_oL: pin.SE3,
    pts: np.ndarray,
    deadline: float,
    what: str,
    sweep: float = 0.0,
) -> float:
    """Drive the base along the polyline `pts` (n, 2) in the leaf frame (from where it is,
    heading kept) while the hand on the edge turns the leaf by `sweep` [rad] (0: holds it
    where it is; `carry.carry_leaf`, the leaf's turn and the base's way on one profile), the
    base at up to `GAP_SPEED`, the leaf at up to `LOWER_RATE`; the angle the leaf turned."""
    T_bo = ctx.backend.odometry().T_odom_base.inverse()
    path = np.array([T_bo.act(T_oL.act(np.array([x, y, 0.0])))[:2] for x, y in pts])
    seg = np.linalg.norm(np.diff(path, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    length = float(cum[-1])
    if length < 0.01 and abs(sweep) < 0.01:
        return 0.0
    hand = ctx.tool_pose_measured().translation.copy()
    p_o, k_o = hinge_odom(ctx)
    turn = (T_bo.act(p_o), T_bo.rotation @ k_o)  # the hinge in the base frame at the start

    def rel_at(u: float) -> np.ndarray:  # the hand (turned with the leaf) less the base
        d = min(max(u, 0.0), 1.0) * length
        base = np.array([np.interp(d, cum, path[:, 0]), np.interp(d, cum, path[:, 1])])
        return rotation_about(*turn, u * sweep).act(hand)[:2] - base

    v = min(SPEED_SHARE * ctx.config.drive.max_lin, GAP_SPEED)
    spans = ((length, v), (sweep, LOWER_RATE))
    least = ctx.config.contact_time if sweep else 0.0
    duration, ramp = timing(spans, ramp_time(v, ctx.config.drive.max_lin_acc, GAP_RAMP_S), least)
    _fold_underway(ctx, deadline, GapMove(path, turn, sweep, duration, ramp))
    log.info(
        "%s: the base %.2f m in %.1f s, the hand on the edge turning it %.2f rad",
        what,
        length,
        duration,
        sweep,
    )
    held = edge_held(ctx.description.leaf_thickness)
    rel_end = rel_at(1.0)
    return carry_leaf(
        ctx, sweep, duration, deadline, what, rel_end, ramp=ramp, rel_at=rel_at, held=held
    )


def swing_end(width: float, leaf_thickness: float) -> float:
    """The leaf's angle [rad] at which `swing.swing_door` may stop for this doorway: its back
    face at the latch edge `CORNER_CLEAR` + `SWING_MARGIN` off the base's path on the centre
    line, the least `land_leaf` accepts before the base drives past the edge (a wide leaf
    need not swing as far: less swing, less let-down, and the base ends the swing nearer the
    centre line); at least `MIN_SWING_END`, at most `swing.SWING_ANGLE`.

    Args:
        width: Clear width of the doorway [m].
        leaf_thickness: Thickness of the leaf [m].
    """
    s = width - pull.GAP
    flank = width / 2 - HALF_BASE
    a = _angle_at(s, leaf_thickness, flank - CORNER_CLEAR - SWING_MARGIN)
    return min(SWING_ANGLE, max(MIN_SWING_END, a))


#: The swing ends this far [rad] short of the leaf's stop where the stop comes first (the leaf
#: pulled against its stop would be pulled out of the hand).
STOP_SHY = 0.03


def swing_stop(d: DoorDescription) -> float:
    """Where the swing ends [rad]: `swing_end`, or `STOP_SHY` short of the described stop
    (`DoorDescription.max_open_angle`) if that comes first (`kinds.unsupported` refused a stop
    short of `pass_angle`)."""
    return min(swing_end(d.width, d.leaf_thickness), d.max_open_angle - STOP_SHY)


def pass_angle(width: float, leaf_thickness: float) -> float:
    """The least leaf angle [rad] at which the base on the centre line passes the latch edge:
    its back face there `CORNER_CLEAR` off the base's path (`swing_end` less its
    `SWING_MARGIN`), and at least `MIN_SWING_END`, from where the take-over was measured. A
    pull door whose stop is nearer than this cannot be passed (`kinds.unsupported`).

    Args:
        width: Clear width of the doorway [m].
        leaf_thickness: Thickness of the leaf [m].
    """
    flank = width / 2 - HALF_BASE
    return max(MIN_SWING_END, _angle_at(width - pull.GAP, leaf_thickness, flank - CORNER_CLEAR))


def leaf_room(width: float, leaf_thickness: float) -> float:
    """Room left for the leaf between the base's flank and the hinge's plane when the base is
    on the doorway's centre line [m] (the leaf lands in it; `MIN_MARGIN` either side needed).

    Args:
        width: Clear width of the doorway [m].
        leaf_thickness: Thickness of the leaf [m].
    """
    return width / 2 - HALF_BASE - leaf_thickness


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
    margin = min(LAND_MARGIN, leaf_room(d.width, t) / 2)
    if margin < MIN_MARGIN:  # kinds.unsupported refuses these before anything moves
        raise CheckError(
            f"entering the gap: a {d.width:.2f} m doorway leaves no room for the leaf beside "
            f"the base ({100 * leaf_room(d.width, t):.1f} cm)"
        )
    T_oL = leaf_frame(ctx)
    angle = felt_angle(ctx, t / 2, s - pull.EDGE_IN)
    edge_y = sy * (s * math.cos(angle) + t * math.sin(angle))
    if flank - sy * edge_y < CORNER_CLEAR:  # short of `swing_end` (the felt angle's error)
        more = _angle_at(s, t, flank - CORNER_CLEAR - SWING_MARGIN / 2) - angle
        if more <= MAX_MORE:
            _fold_underway(ctx, deadline)
            log.info("entering the gap: the leaf felt at %.2f rad, opened %.2f more", angle, more)
            duration, ramp = timing(((more, LOWER_RATE),), least=ctx.config.contact_time)
            what = "opening the leaf further"
            carry_leaf(ctx, more, duration, deadline, what, ramp=ramp, held=edge_held(t))
            angle = felt_angle(ctx, t / 2, s - pull.EDGE_IN)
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
    sweep = a_hold - angle
    if r >= MIN_CORNER_R:  # the leaf let down on the way: the base's front stays behind
        moved = _base_along(  # its edge until it is on the line, beside which it ends
            ctx,
            T_oL,
            _rounded((float(here[0]), float(here[1])), corner, (x_goal, y_line), r),
            deadline,
            "onto the centre line and into the gap",
            sweep,
        )
    else:
        _fold_underway(ctx, deadline)
        _base_to(ctx, T_oL, corner, deadline, "onto the centre line")
        _base_to(ctx, T_oL, (x_goal, y_line), deadline, "into the gap")
    if ctx.fold_goal is not None:  # the edge arm folding since `hand_over_edge`, on the
        names, goal = ctx.fold_goal  # side away from the leaf, the wall far ahead
        ctx.fold_goal = None
        folded(ctx, names, goal, deadline, "folding the edge arm")
    ctx.fold_underway = None  # (done by now, if the base did not move)
    if r < MIN_CORNER_R:
        duration, ramp = timing(((sweep, LOWER_RATE),), least=ctx.config.contact_time)
        what = "letting the leaf down"
        moved = carry_leaf(ctx, sweep, duration, deadline, what, ramp=ramp, held=edge_held(t))
    ctx.door_angle = angle + moved
    release_edge(ctx, deadline, LET_GO_BACK)
    # Planned round the leaf where it rests on the base and where it stands without a
    # closer (`LAND_MARGIN` further out); the base drives on as soon as the rest of the fold
    # stays clear of both.
    pull_through.fold_on_the_way(ctx, deadline, (ctx.door_angle, a_land))
    ctx.door_angle = a_land
    return "done"
