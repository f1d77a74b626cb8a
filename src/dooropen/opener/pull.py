"""Shared steps of pull doors: pull the leaf ajar by the handle, take its edge in the hand.

A pull door opens towards the robot, and an arm alone cannot pull a 0.8–1.2 m leaf far: the
hand on the handle runs into the robot's own shoulder after about 0.3 rad. So the leaf is
opened in two phases (Jain & Kemp 2010; Chitta et al. 2010 switch contacts the same way):

1. `pull_door`: the hand holding the turned handle pulls the leaf ajar along the hinge arc
   (as far as the arm reaches, `pull_reach`; the door angle measured from the hand's path);
2. `hook_edge`: the hand lets go of the handle (`handle.release`), reaches through the gap
   beside the leaf's latch edge and takes the edge between its fingers, the fingers along the
   leaf towards the hinge and closing across its faces, below the handle and the bolt. From
   then on the leaf cannot swing away from (or back against) the hand; `swing.swing_door`
   carries it wide open with the base.

The edge is held once the fingers' gap is within `EDGE_GAP_TOL` of the leaf's thickness; an
uneven squeeze (the arm pushing the leaf across its faces) is evened out by `edge_grip.recenter`.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.backend.base import GripperState
from dooropen.collision import CollisionWorld
from dooropen.control import CartesianServo
from dooropen.messages import RotDir
from dooropen.opener import edge_grip, handle
from dooropen.opener.carry import carry_leaf, hinge_odom, rotation_about
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.pull_reach import pull_time, within_reach
from dooropen.opener.swing import SWING_ANGLE, swing_reach
from dooropen.planning import JointPath, PlanningError, time_parameterize

__all__ = [
    "EDGE_IN",
    "PULL_ANGLE",
    "close_on_edge",
    "edge_grasp_pose",
    "hinge_in_doors",
    "hook_edge",
    "knob_held",
    "leaf_tool_pose",
    "pad_holds",
    "pull_door",
    "release_handle",
]

log = logging.getLogger(__name__)

#: How far the hand pulls the leaf by its handle before switching to the edge [rad].
PULL_ANGLE = 0.34
#: Fastest the hand pulls the leaf [rad/s].
PULL_RATE = 0.45
#: Shortest pull accepted: the gap beside the latch edge must take the fingers [rad] ...
MIN_PULL_ANGLE = 0.22
#: ... or the gap that angle leaves beside an 0.8 m leaf [m], whichever is the smaller angle.
MIN_GAP = 0.8 * math.sin(MIN_PULL_ANGLE)
#: The pull stops where the arm's servo is this far from the hand's goal [m] (its reach
#: ends: a 1.19 m knob door's arm fell 4-64 mm behind at 0.18-0.21 rad and the knob slipped
#: out; a last resort: the pull is first shortened to where a dry run follows, `pull_reach`).
REACH_ENDS = 0.01
#: The pads' centre this far in from the leaf's latch edge [m].
EDGE_IN = 0.016
#: The hand takes the edge this far below the handle's axis (clear of the bolt and rose) [m].
BELOW_HANDLE = 0.2
#: The pre-hook pose: the fingertips this far beyond the edge, along the leaf's plane [m].
HOOK_OUT = 0.12
#: After letting go of the handle the hand moves this far back along its fingers [m] ...
CLEAR_BACK = 0.08
#: ... and this far outwards along the leaf, beyond its edge [m].
CLEAR_OUT = 0.12
#: Corrections of the edge grasp by feel, and their step along the fingers [m].
EDGE_TRIES = 3
EDGE_STEP = 0.012
#: A correction across the fingers when one pad alone met a face [m] (the 9 cm opening
#: takes a 4 cm leaf 2.5 cm off-centre; a leaf 2.7 cm off, from the frames' heading error at
#: the edge, met one pad while the other finger closed past it, three times deeper).
EDGE_ACROSS = 0.02
#: A pad touches above this force [N].
PAD_TOUCH = 2.0
#: The edge is held on the pads once the fingers' gap is this close to the leaf's thickness
#: [m] (held well: within 2 mm; 15 mm accepted the fingertips closing round the edge's
#: corner, 26 mm for a 40 mm leaf, which the swing then lost).
EDGE_GAP_TOL = 0.008
#: The closing fingers have stopped once their gap changed by less than this [m] per
#: 10 physics steps for `CLOSE_STILL_S` [s], at least `CLOSE_LEAST_S` [s] after the command
#: and at most `CLOSE_LONGEST_S` [s] (a fixed 0.4 s before; they close on a leaf in ~0.1 s).
CLOSE_STILL_GAP = 0.0002
CLOSE_STILL_S = 0.1
CLOSE_LEAST_S = 0.15
CLOSE_LONGEST_S = 0.4
#: Sooner once both pads press with `CLOSE_PRESSED` of the squeeze commanded, the gap still
#: for `CLOSE_PRESSED_S` [s]: the force servo at its goal (gentle: 12-16 N of 15 N 60-80 ms in;
#: squeeze: 61-63 N of 60 N in 20 ms, the gap still to 0.05 mm; stillness waited 0.16-0.2 s).
CLOSE_PRESSED = 0.8
CLOSE_PRESSED_S = 0.04
#: The gap commanded to squeeze the leaf (below any leaf's thickness) [m].
SQUEEZE_GAP = -0.01
#: The hand placed on the leaf's edge by the frames alone (`hook_edge`) first closes with
#: this squeeze per finger [N] (`_close_gently`), the full squeeze once the fingers have
#: stopped. Closed at once with the full squeeze (60 N), one finger struck the leaf the
#: other hand still held: with the leaf 17 mm off-centre across the fingers (the frames'
#: drift), the near pad met its face and the tendon drove the free finger into the other
#: face at 676 N on the wrist; with the fingertips 10 mm past the edge, the nearer one swept
#: onto the edge's corner at 1288 N (soak episodes; a safety stop above 600 N). At 15 N:
#: 48 N and 129 N at most. The take-over at the swing's end (`spring.hand_over_edge`, the
#: leaf held by the edge hand) closes so too: at once, its close was the largest leaf contact
#: of 10 of the coverage matrix's 80 pull episodes (700-820 N, 2.1 kN in a soak episode),
#: gently at most 345-355 N there. The corrections (placed by feel) close at once.
CLOSE_GENTLY = 15.0
#: The lever's bar sits this far beyond the tool frame along the fingers [m] (`handle.grasp_pose`).
BAR_DEPTH = 0.004
GAP = 0.003  # the leaf's gap to the jamb (the description has no such field) [m]
#: A knob is held turned by the pads' friction alone (about 1.4 N·m of its spring at 20 mm:
#: some 70 N of the pads' grip), and the pull along the fingers needs that grip too: a
#: knob held turned 0.6 rad crept back in the fingers while pulled and slipped out of them
#: at 0.24 rad of a 0.27 rad pull. Once the leaf has turned `EASE_FROM` [rad] (the bolt out
#: of the strike), the hand turns the knob back as `handle.release` would, by
#: `EASE_TO` [rad] of the leaf's turn, while the pull goes on.
EASE_FROM = 0.05
EASE_TO = 0.15
#: A knob pulled is still held while the fingers stand this close to the gap they closed to
#: on it [m] and a pad presses (`knob_held`): turned back while pulled, a knob centred
#: between the pads (the ground truth) read one pad 0 N at one of the pull's checks (fresh
#: soak episode 86: pads 66/58, 71/0, 65/56 N 0.2 s apart, the gap 40.0, 39.5, 39.9 mm) and
#: the door, held, was given up. A knob slipping out of the pads closes them on its round
#: side: the gap falls by millimetres.
KNOB_GAP_TOL = 0.002


def hinge_in_doors(ctx: OpenerContext) -> tuple[np.ndarray, float]:
    """The hinge axis in `doors` (positive opens), and the side `sy` towards which the leaf
    runs from its hinge (+1: towards +y, a hinge on the right)."""
    sign = -1.0 if ctx.description.rot_dir is RotDir.CLOCKWISE else 1.0
    return np.array([0.0, 0.0, sign]), (1.0 if ctx.hinge_right() else -1.0)


def felt_hinge(ctx: OpenerContext) -> None:
    """Where the hinge is, as the hand holding the handle found it: the door frames shifted so
    that their (turned) grip point is where the fingers hold the bar (`ctx.hinge_estimate`).

    The leaf's parts keep their places relative to each other (the detector's error moves all
    the door frames together), so the hinge and the latch edge move with the handle.
    """
    T_ba = ctx.T_base("handle_axis")
    g = ctx.T_base("handle_grip").translation
    c = T_ba.translation if ctx.handle_axis_point is None else ctx.handle_axis_point
    # A knob's grip point lies on its axis: turning it moves nothing, and `g - c` is the
    # frames' error alone (turned with the knob, it put soak episode 102's hinge 48 mm off).
    turn = 0.0 if handle.is_knob(ctx) else ctx.handle_angle
    R_turn = pin.AngleAxis(turn, T_ba.rotation[:, 0]).matrix()
    g_turned = c + R_turn @ (g - c)
    T = ctx.tool_pose_measured()
    bar = T.translation + BAR_DEPTH * T.rotation[:, 0]
    shift = bar - g_turned
    shift[2] = 0.0
    T_ob = ctx.backend.odometry().T_odom_base
    p, k = hinge_odom(ctx)
    ctx.hinge_estimate = (p + T_ob.rotation @ shift, k)
    log.info(
        "hinge from the handle in the hand: %.1f mm off the frames'", 1000 * np.linalg.norm(shift)
    )


def pull_door(
    ctx: OpenerContext, deadline: float, angle: float = PULL_ANGLE, during: Callable | None = None
) -> str:
    """Pull the leaf ajar by `angle` [rad] along the hinge arc with the handle held turned,
    the hand compliant across the arc and the hinge fitted to its path (`carry.carry_leaf`);
    at least `MIN_PULL_ANGLE` (the bolt far past the strike, the fingers fit the gap).
    `during(angle, duration, twist)`, called once the hinge is felt: the `carry_leaf` `on_tick`
    of the pull or None (the other arm setting off for the edge: `hook_ahead`)."""
    felt_hinge(ctx)
    # At least the angle giving the gap an 0.8 m leaf has at `MIN_PULL_ANGLE`; less than
    # `angle` where a dry run of the pull says the arm's reach ends (`pull_reach`).
    least = min(MIN_PULL_ANGLE, math.asin(min(1.0, MIN_GAP / ctx.description.width)))
    angle = within_reach(ctx, angle, least, PULL_RATE, lambda a: _knob_ease(ctx, a)[0])
    duration = pull_time(ctx, angle, PULL_RATE)
    twist, eased = _knob_ease(ctx, angle)
    on_tick = None if during is None else during(angle, duration, twist)
    held = knob_held(ctx.backend.gripper_state(ctx.side).gap) if handle.is_knob(ctx) else None
    if eased:
        log.info("pulling the door: the knob turned back %.2f rad on the way", eased)
    ctx.door_angle = carry_leaf(
        ctx,
        angle,
        duration,
        deadline,
        "pulling the door",
        twist=twist,
        reach_ends=REACH_ENDS,
        held=held,
        on_tick=on_tick,
    )
    ctx.handle_angle -= eased
    ctx.refresh_world()
    ctx.holding("pulling the door")
    if ctx.door_angle < least:
        raise CheckError(f"pulling the door: opened only {ctx.door_angle:.2f} rad (still latched?)")
    log.info("pulled the door to %.3f rad", ctx.door_angle)
    return "done"


def knob_held(gap: float) -> Callable[[GripperState], bool]:
    """Whether the gripper says a knob the fingers closed on to `gap` [m] is still held: both
    pads touch, or the fingers within `KNOB_GAP_TOL` of that gap and a pad presses."""

    def held(gs: GripperState) -> bool:
        return gs.in_contact or pad_holds(gs, gap, KNOB_GAP_TOL)

    return held


def pad_holds(gs: GripperState, width: float, tol: float) -> bool:
    """Whether the fingers stand within `tol` [m] of `width` [m] apart (what they hold is
    still between them: had it left, they would close on nothing within a tick) and at least
    one pad presses above `PAD_TOUCH` (`gap.edge_held`, `knob_held`)."""
    return abs(gs.gap - width) < tol and max(gs.finger_forces) > PAD_TOUCH


def _knob_ease(ctx: OpenerContext, angle: float) -> tuple[Callable[[float], pin.SE3] | None, float]:
    """For a held, turned knob and a pull of `angle` [rad]: the hand's twist at share u (the
    `carry.carry_leaf` `twist`: the knob turned back about its axis as the hand found it,
    smoothly between the leaf at `EASE_FROM` and `EASE_TO`) and how far it turns it back [rad]
    (`handle.release`'s turn back); (None, 0) for a lever or an unturned knob."""
    if not handle.is_knob(ctx) or ctx.handle_angle <= 0.0 or ctx.handle_axis_point is None:
        return None, 0.0
    if angle <= EASE_TO:
        return None, 0.0
    back = max(ctx.handle_angle - handle.RELEASE_SHORT, 0.5 * ctx.handle_angle)
    T_bh = ctx.tool_pose_measured()
    axis = T_bh.rotation.T @ ctx.T_base("handle_axis").rotation[:, 0]
    c = T_bh.actInv(ctx.handle_axis_point)
    u0, u1 = EASE_FROM / angle, EASE_TO / angle

    def twist(u: float) -> pin.SE3:
        s = min(max((u - u0) / (u1 - u0), 0.0), 1.0)
        return rotation_about(c, axis, -back * 0.5 * (1.0 - math.cos(math.pi * s)))

    return twist, back


def release_handle(ctx: OpenerContext, deadline: float) -> str:
    """Turn the handle back and let go (`handle.release`), then take the hand `CLEAR_BACK`
    further back and `CLEAR_OUT` outwards beyond the latch edge (along the leaf), clear of
    the lever, where the reach for the edge starts."""
    handle.release(ctx, deadline)
    T_bd = ctx.T_base("doors")
    k, sy = hinge_in_doors(ctx)
    out = T_bd.rotation @ pin.AngleAxis(ctx.door_angle, k).matrix() @ np.array([0.0, sy, 0.0])
    servo = CartesianServo(ctx.backend, ctx.robot, ctx.side)
    servo.sync()
    T = servo.measured_pose()
    p_to = T.translation - CLEAR_BACK * T.rotation[:, 0] + CLEAR_OUT * out
    n = 30
    for a in np.linspace(0.0, 1.0, n + 1)[1:]:
        servo.command(pin.SE3(T.rotation, (1 - a) * T.translation + a * p_to))
        ctx.backend.step(max(1, round(0.8 * ctx.config.contact_time / n / ctx.backend.timestep)))
    ctx.wait(ctx.config.settle, deadline)
    return "done"


def edge_grasp_pose(
    ctx: OpenerContext,
    angle: float,
    out: float = 0.0,
    flip: bool = False,
    below: float = BELOW_HANDLE,
) -> pin.SE3:
    """Tool pose taking the latch edge at door angle `angle` [rad], in base_footprint.

    The tool's x (the fingers) runs along the leaf towards the hinge, its y (closing) across
    the leaf's faces towards the back face, so z is up for a hinge on the right and down for
    one on the left (the two arms mirror each other; `flip` rolls it half a turn). The pads'
    centre is `EDGE_IN` in from the edge (only the fingertips reach over the leaf: the
    proximal fingers are closer together than a leaf is thick) at mid-thickness,
    `below` [m] below the handle's axis (negative: above it), no lower than `edge_grip.EDGE_LOW`
    above the floor; `out` moves it beyond the edge [m].
    """
    d = ctx.description
    _, sy = hinge_in_doors(ctx)
    grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
    s = d.width - GAP - EDGE_IN + out  # along the leaf from the hinge [m]
    p = np.array([d.leaf_thickness / 2, sy * s, edge_grip.edge_height(float(grip[2]), below)])
    x = np.array([0.0, -sy, 0.0])
    y = np.array([1.0, 0.0, 0.0]) * (-1.0 if flip else 1.0)
    return leaf_tool_pose(ctx, p, x, y, angle)


def leaf_tool_pose(
    ctx: OpenerContext, p: np.ndarray, x: np.ndarray, y: np.ndarray, angle: float
) -> pin.SE3:
    """Tool pose in base_footprint of a pose on the leaf: position `p` [m] and tool axes `x`,
    `y` in `doors` with the door shut, turned with the leaf to `angle` [rad] about the hinge
    as the hand felt it (the frames' hinge if it has not)."""
    k, _ = hinge_in_doors(ctx)
    R_leaf = pin.AngleAxis(angle, k).matrix()
    R = R_leaf @ np.column_stack([x, y, np.cross(x, y)])
    T_bd = ctx.T_base("doors")
    T = T_bd * pin.SE3(R, R_leaf @ p)
    p_o = hinge_odom(ctx)[0]
    shift = ctx.backend.odometry().T_odom_base.inverse().act(p_o) - T_bd.translation
    shift[2] = 0.0
    return pin.SE3(T.rotation, T.translation + shift)


def _hook_ways(
    ctx: OpenerContext, below: float, q: np.ndarray | None = None, seed: np.ndarray | None = None
) -> tuple[tuple[float, bool, JointPath, JointPath] | None, str]:
    """The way of the working arm to the leaf's edge at `ctx.door_angle` in the current world:
    both rolls of the hand (z up or down) are planned; the one whose arm can follow the most
    of the swing from there (a dry run of the swing's servo: which one depends on the leaf's
    width and the arm's redundancy), of two that follow all of it the quicker to get there.
    Returns (share of the swing followed, rolled, path to the pre-hook pose, line onto the
    edge), or None and why not. `q`: plan from this configuration (default: as it is); `seed`:
    the arm's joints to seed the pre-hook pose's IK from (default: `q`'s)."""
    sweep = SWING_ANGLE - ctx.door_angle
    touch = CollisionWorld.GRIPPER_LINKS[ctx.side]
    q = ctx.q_full() if q is None else q
    cfg = ctx.config
    best: tuple[float, float, bool, JointPath, JointPath] | None = None
    why = ""
    for flip in (False, True):
        try:
            T_pre = edge_grasp_pose(ctx, ctx.door_angle, HOOK_OUT, flip, below)
            path = ctx.plan_pose(T_pre, seed=seed, q=q)
        except PlanningError as exc:
            why = str(exc)
            continue
        q_pre = ctx.robot.with_group(q, ctx.group, path.positions[-1])
        T_grasp = edge_grasp_pose(ctx, ctx.door_angle, 0.0, flip, below)
        with ctx.world.allowed(touch, ["door_leaf"]):
            line = ctx.planner().cartesian_line(q_pre, T_grasp)
        if line.fraction < 0.999:
            why = f"onto the leaf's edge: blocked at {line.fraction:.0%} ({line.reason})"
            continue
        q_grasp = ctx.robot.with_group(q, ctx.group, line.path.positions[-1])
        reach = swing_reach(ctx, T_grasp, sweep, q_grasp)
        t = float(
            time_parameterize(
                path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc
            ).duration
        )
        log.info(
            "edge grasp (rolled: %s): the swing's dry run follows %.0f %%, there in %.2f s",
            flip,
            100 * reach,
            t,
        )
        if best is None or (reach, -t) > (best[0], -best[1]):
            best = (reach, t, flip, path, line.path)
    if best is None:
        return None, why
    return (best[0], best[2], best[3], best[4]), why


def hook_edge(
    ctx: OpenerContext, deadline: float, below: float = BELOW_HANDLE, seed: np.ndarray | None = None
) -> str:
    """Reach through the gap beside the latch edge and take the edge between the fingers,
    `below` [m] below the handle's axis (negative: above it; `seed` as `_hook_ways`')."""
    cfg = ctx.config
    b = ctx.backend
    b.set_gripper(ctx.side, edge_grip.HOOK_OPEN, cfg.gripper_effort)
    ctx.refresh_world()
    best, why = _hook_ways(ctx, below, seed=seed)
    if best is None:
        raise CheckError(f"to the leaf's edge: no way ({why})")
    _, ctx.flip, path, line_path = best
    ctx.check_motion(ctx.run_path(path, deadline), "to the leaf's edge")
    edge_grip.onto_edge(ctx, line_path, deadline)
    close_on_edge(ctx, deadline, gently=True)
    return "done"


def _wait_closed(
    ctx: OpenerContext, deadline: float, since: float | None = None, effort: float | None = None
) -> GripperState:
    """Wait (on simulation time) until the closing fingers have stopped (the gap still for
    `CLOSE_STILL_S`, at least `CLOSE_LEAST_S` after the command, sent at `since` [s] or now),
    at most `CLOSE_LONGEST_S` after it: the fingers' own sense, not a fixed wait; with the
    squeeze commanded (`effort` [N] per finger) as soon as both pads press with
    `CLOSE_PRESSED` of it, the gap still for `CLOSE_PRESSED_S`. Returns the gripper's state
    then."""
    b = ctx.backend
    t0 = b.time if since is None else since
    t_end = min(deadline, t0 + CLOSE_LONGEST_S)
    gs = b.gripper_state(ctx.side)
    still_since = b.time
    while b.time < t_end:
        last = gs.gap
        b.step(10)
        gs = b.gripper_state(ctx.side)
        if abs(gs.gap - last) > CLOSE_STILL_GAP:
            still_since = b.time
            continue
        still = b.time - still_since
        pressed = effort is not None and min(gs.finger_forces) >= CLOSE_PRESSED * effort
        if (b.time - t0 >= CLOSE_LEAST_S and still >= CLOSE_STILL_S) or (
            pressed and still >= CLOSE_PRESSED_S - 1e-9
        ):
            break
    return gs


def _close_gently(ctx: OpenerContext, deadline: float) -> GripperState:
    """Close the working hand on the leaf gently (`CLOSE_GENTLY`) until the fingers have
    stopped or pressed (`_wait_closed`), then squeeze (`gripper_effort`) and let the squeeze
    settle (still, or pressed; not with a fingertip on the edge face). Returns its state."""
    b, t0 = ctx.backend, ctx.backend.time
    b.set_gripper(ctx.side, SQUEEZE_GAP, CLOSE_GENTLY)
    gs = _wait_closed(ctx, deadline, t0, CLOSE_GENTLY)
    if edge_grip.on_edge_face(gs):
        return gs
    effort = ctx.config.gripper_effort
    b.set_gripper(ctx.side, SQUEEZE_GAP, effort)
    return _wait_closed(ctx, deadline, b.time - CLOSE_LEAST_S, effort)  # the least wait served


def _held(gs: GripperState, thick: float) -> bool:
    """Whether the closed fingers hold a leaf `thick` [m] thick on both pads."""
    return (
        gs.in_contact and min(gs.finger_forces) > PAD_TOUCH and abs(gs.gap - thick) < EDGE_GAP_TOL
    )


def close_on_edge(ctx: OpenerContext, deadline: float, gently: bool = False) -> None:
    """Close the working hand on the leaf's edge (`gently`: the first time with
    `CLOSE_GENTLY`, the hand placed by the frames alone) and feel where the edge is: nothing
    between the fingers, the edge is deeper than believed (go on along the fingers); the leaf
    between the fingers but not on the pads, it reaches past them onto the proximal links,
    or its corners wedge between them (`edge_grip.on_links`): back off; the fingertips
    closed round the edge's corner (the gap `EDGE_GAP_TOL` short of the leaf's thickness),
    deeper; one pad on a face or a fingertip on the edge face (`edge_grip.on_edge_face`),
    across and deeper. Bounded (`EDGE_TRIES`).

    Raises:
        CheckError: The edge is not held on the pads after the corrections.
    """
    cfg = ctx.config
    thick = ctx.description.leaf_thickness
    servo = CartesianServo(ctx.backend, ctx.robot, ctx.side)
    shallow = False  # the last correction went deeper from an edge beyond the fingertips
    for attempt in range(EDGE_TRIES + 1):
        if gently:
            gs = _close_gently(ctx, deadline)
            gently = False
        else:
            ctx.backend.set_gripper(ctx.side, SQUEEZE_GAP, cfg.gripper_effort)
            gs = _wait_closed(ctx, deadline)
        held = _held(gs, thick)
        if held and not shallow and not edge_grip.pads_even(gs.finger_forces):
            # The arm pushes the leaf across its faces: re-centre the closed hand.
            _, gs = edge_grip.recenter(ctx, deadline)
            held = _held(gs, thick)
        links = held and edge_grip.on_links(gs, thick, cfg.gripper_effort)
        if held and not shallow and not links:
            return
        if attempt == EDGE_TRIES:
            if held:
                return
            break
        felt = [f > PAD_TOUCH for f in gs.finger_forces]
        across, back = 0.0, 0.0
        if edge_grip.on_edge_face(gs):  # off the face, across, deeper; closed gently again
            back, gently, how = edge_grip.ON_FACE_BACK, True, "a fingertip on the edge face"
            step, across = 2 * EDGE_STEP, edge_grip.face_across(gs, thick)
        elif links:  # closed gently again: at once, a fingertip struck the face at 623 N
            step, gently, how = -EDGE_STEP, True, "the edge on the proximal links: back"
        elif held:
            # Held, but the edge was beyond the fingertips one step shallower: it is on the
            # tips' ends, not the pads; a half step more puts the pads on the leaf.
            step, how, shallow = EDGE_STEP / 2, "held on the fingertips: deeper", False
        elif gs.gap < thick - EDGE_GAP_TOL and felt[0] != felt[1]:
            # One pad on a face, the other finger closed past the leaf: the leaf is off
            # across the fingers towards the pad that felt it (the left finger on +y).
            # The fingers, coming in beside it, were stopped at the edge: deeper too.
            step, across = 2 * EDGE_STEP, EDGE_ACROSS if felt[0] else -EDGE_ACROSS
            how = "one pad on a face: across and deeper"
        elif gs.gap < thick - EDGE_GAP_TOL:
            step, how, shallow = EDGE_STEP, "nothing between the fingers: deeper", True
        else:
            step, how = -EDGE_STEP, "the leaf past the pads: back"
        log.info("taking the leaf's edge: %s by %.0f mm", how, 1000 * abs(across or step))
        ctx.backend.set_gripper(ctx.side, edge_grip.HOOK_OPEN, cfg.gripper_effort)
        handle.wait_open(ctx, deadline, edge_grip.HOOK_OPEN)  # not a fixed wait: ~0.05 s
        servo.sync()
        edge_grip.move_by(ctx, servo, step, across, back)
    raise CheckError(
        f"taking the leaf's edge: not held after {EDGE_TRIES} corrections (gap "
        f"{gs.gap * 1000:.0f} mm for a {thick * 1000:.0f} mm leaf, pads "
        f"{gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
    )
