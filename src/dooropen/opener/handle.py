"""Shared steps at the handle: pre-grasp, grasp, turn (unlatch) and release.

Each step is a function `(ctx, deadline) -> outcome` (`done`, `retry`, or raises
`CheckError`); the door strategies put them into their transition tables.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pinocchio as pin

from dooropen.collision import CollisionWorld
from dooropen.messages import PushPull
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.fingers import open_to_release, reopen
from dooropen.opener.front_path import clear_of_frame
from dooropen.opener.knob import KNOB_SHORT
from dooropen.opener.knob_approach import approach_knob
from dooropen.opener.touch import (
    BAR_RADIUS,
    OPEN_GAP,
    close_centred,
    grasp_by_touch,
    holds_bar_size,
    straight_onto,
    wait_open,
)
from dooropen.opener.turn import LockedError, LostGripError, turn_by_feel
from dooropen.planning import JointPath, PlanningError, Trajectory

__all__ = [
    "KNOB_CLEAR",
    "OPEN_GAP",
    "PREGRASP_NEAR",
    "grasp",
    "grasp_pose",
    "is_knob",
    "let_go",
    "near_pregrasp",
    "pregrasp",
    "release",
    "release_clear",
    "standoff",
    "turn_handle",
    "wait_open",
]

log = logging.getLogger(__name__)

#: The hand turns the lever back to this short of its rest and lets its spring do the rest
#: [rad]: turned all the way about an axis known to a few millimetres, the hand pressed the
#: lever into its rest stop (7 N·m measured with perception noise).
RELEASE_SHORT = 0.15
#: A knob's grip lies on its axis (a lever's is out along the bar): closer than this [m].
KNOB_GRIP = 0.02
#: After letting go of a knob the hand moves this far along the leaf towards the hinge [m]:
#: it is still in front of the knob (knobs are 40-65 mm across, the open hand 8 cm tall and
#: 5.5 cm wide), and the arm coming forward to push the leaf would strike the knob; from
#: here it passes beside it.
KNOB_CLEAR = 0.10
#: The open hand retracts this far back along its fingers after letting go [m].
RETREAT = 0.12
#: A pull door's lever is pulled along the fingers and held there by the pads' friction
#: alone: a bar held this much thinner than it is (`touch.BAR_RADIUS`) lies at the
#: fingertips, which close round it (a bar 8 mm shallower than a good grasp read 15.5 mm for
#: 22 mm, and slid out of the fingers as soon as the pull began; soak episode 185: a bar
#: 20 mm shallower, 6 mm beyond the fingertips' ends, read 18.6 mm, which 4 mm took for a
#: grasp; a bar on the pads reads 21.9-22.5 mm) [m] ...
SHALLOW_GAP = 0.0025
#: ... so the hand opens, goes this much deeper along the fingers and closes again [m], at
#: most `DEEPER_TRIES` times.
DEEPER_STEP = 0.008
DEEPER_TRIES = 2
#: A first grasp starts its straight approach from where the hand is if that is this near
#: the pre-grasp pose [m, rad] (an arm prepared at the pre-grasp as seen from the optimal
#: pose: `push_hold.prepare_at_pregrasp`, off it by what the last looks moved the handle,
#: 3-19 mm): the approach line onto the handle is then tilted at most 7° off the handle's
#: normal (2.5 cm over `pregrasp_distance`), its end the same, so the open fingers (8 cm)
#: still meet a bar (2.2 cm) or a knob (40-65 mm) squarely, and the hand does not stop
#: for a correction of a centimetre (0.16-0.28 s and a settle from the optimal pose).
PREGRASP_NEAR = 0.025
PREGRASP_NEAR_ANGLE = 0.05
#: Shorter pre-grasp stand-offs [m], tried in turn where the arm has no IK solution for
#: `pregrasp_distance` (upright nor rolled): with the hand level at 0.78-0.86 m the arm
#: reaches no nearer than 0.475-0.495 m ahead of base_footprint (IK on the kinematic model,
#: torso down), and the usual pre-grasp before a handle `reach` (0.68 m) ahead lies at
#: 0.476 m; 0.16 m puts it 2 cm beyond that, 0.12 m 6 cm. The fingers (8 cm open) still
#: start clear of the bar (handle stand-offs are 4-9 cm). Pull doors too since the edge is
#: taken and taken over no lower than the matrix's doors take it (`edge_grip.EDGE_LOW`,
#: `takeover.TAKEOVER_LOW`): a pull door's lever 0.80-0.85 m up, grasped so, had been pulled
#: open and then lost in `entering_gap` or `swinging_door`; 26 of 26 such doors now SUCCESS
#: (every one `INVALID_GOAL` at the pre-grasp before).
SHORTER_STANDOFFS = (0.16, 0.12)


def is_knob(ctx: OpenerContext) -> bool:
    """Whether the handle the frames describe is a knob: its grip point is on its axis."""
    grip = ctx.tree.lookup_transform("handle_axis", "handle_grip").translation
    return float(abs(grip[1])) < KNOB_GRIP


def rest_angle(ctx: OpenerContext) -> float:
    """How far the frames show the lever turned down from level as it rests [rad] (a lever
    with a weak return spring sags under its weight, `DoorGeometry.handle_rest_angle`)."""
    along = ctx.tree.lookup_transform("doors", "handle_axis").rotation[:, 1]
    return math.asin(max(-1.0, min(1.0, -float(along[2]))))


def grasp_pose(ctx: OpenerContext, offset: float) -> pin.SE3:
    """Tool pose on the grip point (offset along the approach axis) in base_footprint.

    The tool's x (finger direction) points into the door, its y (closing direction) is
    vertical (up, or down when `ctx.flip`), so the fingers close on the lever from above and
    below.
    """
    T_bd = ctx.T_base("doors")
    p = ctx.T_base("handle_grip").translation
    x = T_bd.rotation[:, 0]
    y = T_bd.rotation[:, 2]
    if abs(rest_angle(ctx)) > 1e-6:  # a sagging lever: the fingers close across its bar
        up = -ctx.T_base("handle_axis").rotation[:, 2]
        y = up - float(up @ x) * x
        y = y / float(np.linalg.norm(y))
    y = y * (-1.0 if ctx.flip else 1.0)
    R = np.column_stack([x, y, np.cross(x, y)])
    # The lever's bar sits 4 mm inside the pads' centre (tool x from -9 to +18 mm); the
    # shift is what the fingers learnt by touch in earlier attempts.
    return pin.SE3(R, p + ctx.grip_shift + (offset - 0.004) * x)


def standoff(ctx: OpenerContext) -> float:
    """The pre-grasp's distance before the handle [m]: `pregrasp_distance`, or the shorter
    one of `SHORTER_STANDOFFS` the first pre-grasp could reach (`ctx.pregrasp_standoff`)."""
    if ctx.pregrasp_standoff is not None:
        return ctx.pregrasp_standoff
    return ctx.config.pregrasp_distance


def pregrasp(ctx: OpenerContext, deadline: float) -> str:
    """Plan (collision-aware) to `standoff` before the handle; upright or rolled.
    Nothing moves on a first attempt with the hand upright within `PREGRASP_NEAR` of it:
    the approach (`grasp`) sets off from there. A first pre-grasp the arm cannot reach (no
    IK solution upright nor rolled: a low handle) is tried nearer the handle
    (`SHORTER_STANDOFFS`), and the grasps of the episode keep the stand-off that worked."""
    ctx.backend.set_gripper(ctx.side, 0.08, ctx.config.gripper_effort)
    if ctx.grasp_attempts == 0 and near_pregrasp(ctx):
        return "done"
    path = None
    # After a felt attempt the fingers may still touch the lever: they may, on the way back.
    near = ctx.grasp_attempts > 0
    allow = (CollisionWorld.GRIPPER_LINKS[ctx.side], ["door_lever"]) if near else ([], [])
    shorter = SHORTER_STANDOFFS if not near and ctx.pregrasp_standoff is None else ()
    standoffs = (standoff(ctx), *shorter)
    for i, d in enumerate(standoffs):
        for flip in (False, True) if not near else (ctx.flip,):  # wrist upright, or rolled
            ctx.flip = flip
            try:
                with ctx.world.allowed(*allow):
                    path = ctx.plan_pose(grasp_pose(ctx, -d))
                break
            except PlanningError as exc:
                nearer = i + 1 < len(standoffs) and exc.status == "INVALID_GOAL"
                if near or (flip and not nearer):
                    raise
                log.info("pre-grasp %.2f m before the handle failed (%s)", d, exc)
        if path is not None:
            if d != standoff(ctx):
                log.info("pre-grasp %.2f m before the handle: within the arm's reach", d)
                ctx.pregrasp_standoff = d
            break
    assert path is not None
    ctx.check_motion(ctx.run_path(path, deadline), "pre-grasp")
    return "done"


def near_pregrasp(ctx: OpenerContext) -> bool:
    """Whether the hand is within `PREGRASP_NEAR` (and `PREGRASP_NEAR_ANGLE`) of the upright
    pre-grasp pose (`ctx.flip` is then False)."""
    ctx.flip = False
    T = ctx.tool_pose_measured()
    G = grasp_pose(ctx, -standoff(ctx))
    off = float(np.linalg.norm(T.translation - G.translation))
    turn = float(np.linalg.norm(pin.log3(T.rotation.T @ G.rotation)))
    near = off < PREGRASP_NEAR and turn < PREGRASP_NEAR_ANGLE
    log.info(
        "pre-grasp: the hand %.1f mm / %.3f rad from it%s",
        off * 1000,
        turn,
        ": the approach sets off from here" if near else "",
    )
    return near


def grasp(ctx: OpenerContext, deadline: float) -> str:
    """Straight onto the lever, close; `retry` (after backing off) if nothing is held.

    The first attempt trusts the frames; the regrasps feel for the bar (`touch`).
    """
    cfg = ctx.config
    ctx.grasp_attempts += 1
    knob = is_knob(ctx)
    if knob:  # every attempt straight onto the knob (the learnt shift), short of it (the
        # fingers' inner links clear of its face), then by touch (`knob`)
        return approach_knob(ctx, grasp_pose(ctx, -KNOB_SHORT), deadline)
    if ctx.grasp_attempts > 1:
        return grasp_by_touch(ctx, grasp_pose(ctx, 0.0), deadline)
    if not straight_onto(ctx, grasp_pose(ctx, 0.0), deadline):  # met something early
        return "retry"  # the frames are off: the next attempt feels for the bar
    close_centred(ctx, deadline)  # gently, centred on the bar by feel, then the squeeze
    if ctx.description.push_pull is PushPull.PULL:
        _deeper_on_bar(ctx, deadline)
    gs = ctx.backend.gripper_state(ctx.side)
    if not (gs.in_contact and holds_bar_size(gs.gap)):
        ctx.retry_reason = (
            f"grasp: the fingers closed on nothing (gap {gs.gap * 1000:.1f} mm, "
            f"pad forces {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
        )
        ctx.backend.set_gripper(ctx.side, 0.08, cfg.gripper_effort)
        back = grasp_pose(ctx, -standoff(ctx))
        retreat = ctx.planner().cartesian_line(ctx.q_full(), back, check_collisions=False)
        ctx.run_path(retreat.path, deadline, duration=cfg.contact_time)
        return "retry"
    return "done"


def _deeper_on_bar(ctx: OpenerContext, deadline: float) -> None:
    """While the closed fingers hold the bar `SHALLOW_GAP` thinner than a bar is (on the
    fingertips), open, move `DEEPER_STEP` further along the fingers and close again (centred
    by feel), at most `DEEPER_TRIES` times (a thinner bar than assumed ends as it was)."""
    cfg = ctx.config
    for _ in range(DEEPER_TRIES):
        gs = ctx.backend.gripper_state(ctx.side)
        if not gs.in_contact or gs.gap >= 2 * BAR_RADIUS - SHALLOW_GAP:
            return
        log.info(
            "grasp: the bar on the fingertips (gap %.1f mm): %.0f mm deeper",
            gs.gap * 1000,
            DEEPER_STEP * 1000,
        )
        ctx.backend.set_gripper(ctx.side, OPEN_GAP, cfg.gripper_effort)
        wait_open(ctx, deadline)
        T = ctx.tool_pose_measured()
        deeper = pin.SE3(T.rotation, T.translation + DEEPER_STEP * T.rotation[:, 0])
        with ctx.world.allowed(CollisionWorld.GRIPPER_LINKS[ctx.side], ["door_lever"]):
            line = ctx.planner().cartesian_line(ctx.q_full(), deeper)
        if line.fraction < 0.999:
            log.info("grasp: deeper blocked at %.0f%% (%s)", 100 * line.fraction, line.reason)
            close_centred(ctx, deadline)
            return
        ctx.run_path(line.path, deadline, duration=0.5 * cfg.contact_time, tolerance=0.08)
        ctx.grip_shift = ctx.grip_shift + DEEPER_STEP * T.rotation[:, 0]
        close_centred(ctx, deadline)


def turn_handle(ctx: OpenerContext, deadline: float, caught_up: float | None = None) -> str:
    """Turn the held lever by the described unlatch angle, by feel (`turn.turn_by_feel`):
    compliant across the arc, the axis fitted on the way, a locked lever felt and let go.
    `caught_up`: end the turn once the hand is this close to the arc's end [rad] (the next
    step's servo goes on from the joints commanded, `turn.take_over`); None: after
    `turn.SETTLE`."""
    # A knob centred by touch turns about the axis the fingers found.
    centre = ctx.handle_axis_point if is_knob(ctx) else None
    try:
        turn_by_feel(
            ctx,
            ctx.description.handle_rot_angle,
            deadline,
            ctx.config.contact_time,
            centre,
            caught_up=caught_up,
        )
    except LostGripError as exc:  # the lever springs back: open, and grasp it again by touch
        ctx.retry_reason = str(exc)
        ctx.backend.set_gripper(ctx.side, 0.08, ctx.config.gripper_effort)
        ctx.wait(0.3, deadline)
        return "retry"
    except LockedError as exc:
        if centre is not None or ctx.grasp_attempts > 1:
            raise
        # Felt through a grasp placed by the frames alone: where along the bar the hand is,
        # and so the axis the torque is taken about, are as wrong as the frames (a bar held
        # near its axis about an axis 5 cm beyond it reads its spring as `locked`). The hand
        # has let go: once more by touch, which finds the bar's end; locked again is locked.
        ctx.retry_reason = f"{exc}; felt through a grasp by the frames: grasping by touch"
        return "retry"
    ctx.holding("turning the handle")
    ctx.handle_angle = ctx.description.handle_rot_angle
    ctx.refresh_world()
    return "done"


def release(ctx: OpenerContext, deadline: float) -> str:
    """Turn the handle back (about its axis moved with the door) to `RELEASE_SHORT` before
    its rest, open (the lever's spring returns it between the open fingers), retract 0.12 m."""
    line = let_go(ctx, deadline)
    ctx.run_path(
        line, deadline, duration=0.6 * ctx.config.contact_time, tolerance=math.inf, settle=0.0
    )
    if ctx.backend.gripper_state(ctx.side).in_contact:
        raise CheckError("could not let go of the handle")
    reopen(ctx, OPEN_GAP)
    return "done"


def _turn_back_arc(ctx: OpenerContext) -> tuple[JointPath, float]:
    """The held handle's turn back, planned (the hand may touch the lever and the leaf):
    to `RELEASE_SHORT` before its rest (at least half way), about its axis as the hand found
    it while turning (the frames' if it was not fitted) moved with the door; and the angle
    turned back [rad]."""
    p, axis = ctx.hinge_axis()
    R = pin.AngleAxis(ctx.door_angle, axis).matrix()
    T_ax = ctx.T_base("handle_axis")
    c = T_ax.translation if ctx.handle_axis_point is None else ctx.handle_axis_point
    ax_point = p + R @ (c - p)
    ax_dir = R @ T_ax.rotation[:, 0]
    with ctx.world.allowed(ctx.arm_links(), ["door_lever", "door_leaf"]):
        back = max(ctx.handle_angle - RELEASE_SHORT, 0.5 * ctx.handle_angle)
        arc = ctx.planner().cartesian_arc(ctx.q_full(), ax_point, ax_dir, -back)
    return arc.path, back


def send_turn_back(ctx: OpenerContext) -> Trajectory | None:
    """Send the held handle's turn back (`let_go`'s: to `RELEASE_SHORT` before its rest, about
    its axis moved with the door, at the pace it was turned) without waiting; the trajectory
    sent, or None if the handle is not turned. `let_go` then opens the hand at once."""
    if not ctx.handle_angle:
        return None
    ctx.refresh_world()
    path, back = _turn_back_arc(ctx)
    traj = ctx.timed(path, ctx.config.contact_time * back / ctx.handle_angle)
    ctx.backend.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
    ctx.handle_angle = 0.0
    return traj


def let_go(ctx: OpenerContext, deadline: float) -> JointPath:
    """`release` up to the open hand: turn the handle back and open; returns the straight
    line `RETREAT` [m] back along the fingers (planned, not run: the caller runs it, or sends
    it on with what follows, `spring.release_handle_arm`)."""
    touch = ctx.arm_links()
    ctx.refresh_world()
    if ctx.handle_angle:
        path, back = _turn_back_arc(ctx)
        # Back at the pace it was turned (`contact_time` for the whole angle), not slower;
        # nothing waits on where the arm ends (the fingers open at once).
        pace = ctx.config.contact_time * back / ctx.handle_angle
        ctx.run_path(path, deadline, duration=pace, tolerance=math.inf, settle=0.0)
        ctx.handle_angle = 0.0
        ctx.refresh_world()
    gap = open_to_release(ctx, OPEN_GAP)  # in full, unless that meets the perceived frame
    wait_open(ctx, deadline, gap)
    T = ctx.tool_pose_measured()
    to = pin.SE3(T.rotation, T.translation - RETREAT * T.rotation[:, 0])
    with ctx.world.allowed(touch, ["door_lever", "door_leaf"]):
        return ctx.planner().cartesian_line(ctx.q_full(), to).path


def release_clear(ctx: OpenerContext, deadline: float) -> str:
    """`release`, then, for a knob, the open hand `KNOB_CLEAR` along the leaf towards the
    hinge (about the leaf turned to `ctx.door_angle`), out of the knob's way for the arm
    coming forward (`through.arm_forward`) to push the leaf, not the knob."""
    release(ctx, deadline)
    if not is_knob(ctx):
        return "done"
    _, axis = ctx.hinge_axis()
    R = pin.AngleAxis(ctx.door_angle, axis).matrix()
    towards_hinge = R @ ctx.T_base("handle_axis").rotation[:, 1]
    clear_of_frame(ctx)  # (an open hand in the perceived frame: nothing is planned from there)
    reopen(ctx, OPEN_GAP)
    T = ctx.tool_pose_measured()
    side = pin.SE3(T.rotation, T.translation + KNOB_CLEAR * towards_hinge)
    line = ctx.planner().cartesian_line(ctx.q_full(), side)
    if line.fraction < 0.5:
        log.info("clearing the knob: only %.0f%% of the way is free", line.fraction * 100)
    ctx.run_path(line.path, deadline, tolerance=math.inf)
    return "done"
