"""Grasp by touch: find the lever's bar with the fingers and the wrist, centre on it, verify.

The first grasp trusts the frames (fast: the clean case loses no time). When it closes on
nothing, the regrasps feel their way (Willow Garage's pr2_doors and Jain & Kemp close the loop
the same way):

1. from 6 cm before the believed grip, fingers open, a guarded approach along the fingers
   (3 cm/s) until the wrist feels contact (the fingertips on the door's face, the bar on a
   fingertip) or 6 cm past the believed grip;
2. close gently (20 N) and read the gap and the pads: a bar's thickness between the fingers
   and both pads pressed — found; stopped on something, but not a bar on both pads (the
   fingertips on the leaf's face read it as a touch) — draw back off the face and close
   again, and if nothing is on the pads, the bar lies deeper: take it the frames' standoff
   in front of the face (`_onto_bar_from_face`); a bar between the fingers but not on the
   pads (deeper, on the fingers' inner links) — slide back, squeezing gently, until the
   pads feel it; one pad only — the bar is `gap/2 - BAR_RADIUS` off-centre towards it:
   open, centre, close;
   both pads on something round and wider than a bar — the rose round the lever's axis (the
   frames off along the bar): take the axis where the hand is, and retry;
   nothing between the fingers — shift `SEARCH_STEP` towards the finger that felt the bar
   (its pad, or the force across the fingers while closing), else alternately, and retry;
3. close gently and let the hand follow the force across the fingers (`centre_on_bar`),
   slide the lightly closed fingers along the bar to its free end and take it `END_INSET`
   in from there (`find_bar_end`: the frames are as wrong along the bar as across it);
4. squeeze and verify (both pads, a gap of a bar's thickness).

What was learnt (`ctx.grip_shift`) carries over to the next attempt. Every regrasp is counted
by the machine (`max_retries`) and says why it was needed.
"""

from __future__ import annotations

import logging

import pinocchio as pin

from dooropen.collision import CollisionWorld
from dooropen.control import CartesianServo, GuardedMove, GuardLimits, HandForce
from dooropen.control.moves import guarded_approach
from dooropen.messages import PushPull
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext

__all__ = [
    "BAR_RADIUS",
    "HELD_GAP",
    "OPEN_GAP",
    "centre_on_bar",
    "close_fingers",
    "grasp_by_touch",
    "holds_bar_size",
    "wait_open",
]

log = logging.getLogger(__name__)

#: Radius assumed for a lever's bar [m] (lever handles are 16-25 mm thick).
BAR_RADIUS = 0.011
#: Where the feeling starts: this far before the believed grip [m].
START_BACK = 0.06
#: How far past the believed grip the fingers feel for the bar [m].
REACH_PAST = 0.06
#: A pad touches above this force [N].
PAD_TOUCH = 2.0
#: Fingers closed to a gap strictly between these hold something a lever's size [m] (a bar
#: 16-25 mm; wider, a finger stopped on the bar's side; narrower, nothing between them).
HELD_GAP = (0.008, 0.045)
#: Once the guarded approach has stopped on something and the fingers closed on something
#: not on both pads, the hand draws back this far along the fingers and closes again [m]:
#: stopped by the fingertips on the leaf's face, the bar lies on the fingers' inner links,
#: and the fingertips, still on the face, press on it as the fingers close: the pads read
#: the face, not the bar (soak episode 15: a grasp "verified" by the face, 42 mm deeper
#: than the pads, lost as soon as the leaf moved).
FACE_CLEAR = 0.012
#: Both pads on something this much thicker or thinner than a bar are not on the bar [m]
#: (soak episode 155: 43 mm, the fingertips on the rose round the lever's axis).
BAR_GAP_TOL = 0.008
#: The fingertips' ends lie this far beyond the tool frame along the fingers [m] (the pads'
#: contacts with the leaf's face at 17.3-17.5 mm, measured).
TIP_REACH = 0.0175
#: The bar sits this far beyond the tool frame along the fingers in a good grasp [m]
#: (`handle.grasp_pose`).
BAR_AHEAD = 0.004
#: Vertical step of the search when the bar is not between the fingers [m].
SEARCH_STEP = 0.03
TOUCH = GuardLimits(speed=0.03, contact_force=5.0, max_force=80.0, max_travel=0.2)
#: Closing: fast down to this gap [m], then at this speed of the gap [m/s].
SLOW_FROM = 0.05
CLOSE_SPEED = 0.12
#: Feeling along the bar: squeeze [N], speed [m/s], longest slide [m]; the fingers let the
#: bar go this far past its end (their links are 5 cm wide along the bar: 2-3 cm measured)
#: [m]; the grip is taken this far in from the free end [m] (where a lever is held).
#: The slide goes as far as the longest lever is long (0.2 m): 8 cm left a hand that held
#: the bar near its axis there (the frames 5-8 cm off along the bar, soak episodes 26, 155).
SLIDE_EFFORT = 8.0
SLIDE_SPEED = 0.05
SLIDE_MAX = 0.2
SLIDE_CLOSES = 0.005  # the fingers closed this much more: the bar has left them [m]
LEAVE_PAST = 0.022
END_INSET = 0.045
#: The gripper's opening when letting go [m] ...
OPEN_GAP = 0.08
#: ... is there once the fingertips report this much of it, not both touching, and the gap
#: changed by less than `OPEN_STILL` [m] in the last 20 ms ...
OPEN_SHARE = 0.95
OPEN_STILL = 0.001
#: ... or after this long [s] at most (the fingers open in about 0.04 s).
OPEN_LONGEST = 0.25
#: The fingers first close this gently [N]; the squeeze follows once the hand is centred.
GENTLE = 20.0
#: Centring: the hand follows the force across the fingers at 1/`CENTRE_DAMPING` m/s per N
#: [N·s/m], until it is below `CENTRE_DONE` [N], at most `CENTRE_TRAVEL` [m] / `CENTRE_TIME` [s].
CENTRE_DAMPING = 600.0
CENTRE_DONE = 2.5
CENTRE_TRAVEL = 0.03
CENTRE_TIME = 0.5


def holds_bar_size(gap: float) -> bool:
    """Whether fingers closed to `gap` [m] hold something a lever's size (`HELD_GAP`)."""
    return HELD_GAP[0] < gap < HELD_GAP[1]


def _servo_line(
    servo: CartesianServo, T_goal: pin.SE3, duration: float, deadline: float, every: int = 5
) -> None:
    """Move the hand straight to `T_goal` in `duration` [s] through the Cartesian servo."""
    b = servo.backend
    T0 = servo.commanded_pose()
    t0 = b.time
    while b.time < min(t0 + duration, deadline):
        a = min(1.0, (b.time - t0) / duration)
        p = (1 - a) * T0.translation + a * T_goal.translation
        servo.command(pin.SE3(T_goal.rotation, p))
        b.step(every)
    servo.command(T_goal)
    ctx_settle = min(deadline, b.time + 0.1)
    while b.time < ctx_settle:
        b.step(every)


def close_fingers(
    ctx: OpenerContext,
    effort: float,
    deadline: float,
    longest: float = 0.35,
    slow_from: float = SLOW_FROM,
) -> tuple[float, float, float]:
    """Close the fingers with `effort` [N] until they stop (the gap still for 20 ms) or
    `longest` [s]; return (gap [m], left pad [N], right pad [N]).

    The fingers close quickly to `slow_from` [m], then at `CLOSE_SPEED`: a finger that meets
    the bar off-centre strikes it gently (the lever's rest stop takes the blow).
    """
    b = ctx.backend
    t_end = min(deadline, b.time + longest)
    gap = b.gripper_state(ctx.side).gap
    target = min(gap, slow_from)
    b.set_gripper(ctx.side, target, effort)
    while b.time < t_end and gap > slow_from + 0.003:
        b.step(5)
        gap = b.gripper_state(ctx.side).gap
    last, still = gap, 0
    while b.time < t_end and still < 4:
        target = max(-0.01, target - CLOSE_SPEED * 5 * b.timestep)
        b.set_gripper(ctx.side, target, effort)
        b.step(5)
        gap = b.gripper_state(ctx.side).gap
        still = still + 1 if abs(gap - last) < 1e-4 and target < gap - 0.002 else 0
        last = gap
    b.set_gripper(ctx.side, -0.01, effort)
    gs = b.gripper_state(ctx.side)
    return gs.gap, gs.finger_forces[0], gs.finger_forces[1]


def close_centred(ctx: OpenerContext, deadline: float) -> tuple[float, float, float]:
    """Close gently, centre the hand on what the fingers hold (`centre_on_bar`), squeeze.

    Returns:
        (gap [m], left pad [N], right pad [N]) after the squeeze.
    """
    servo, hand = hold_arm(ctx, deadline)
    close_fingers(ctx, GENTLE, deadline)
    shift = centre_on_bar(ctx, servo, hand, deadline)
    ctx.grip_shift = ctx.grip_shift + shift * servo.commanded_pose().rotation[:, 1]
    return close_fingers(ctx, ctx.config.gripper_effort, deadline, longest=0.25)


def centre_on_bar(
    ctx: OpenerContext, servo: CartesianServo, hand: HandForce, deadline: float
) -> float:
    """Let the hand follow the force across the fingers until the bar sits between them.

    The PR2's fingers close symmetrically about the palm: a bar off the palm's centre is
    pushed by the nearer finger until the other meets it, which for a lever at its rest stop
    means pressing it into the stop (the stop then carries the whole squeeze, several N·m on
    the lever). The wrist feels that push across the fingers; the hand moves along it
    (admittance without stiffness) until it fades, so the bar ends centred and the lever free.
    `hand` must have been zeroed with the fingers touching nothing; `servo` holds the arm.

    Returns:
        How far the hand moved across the fingers [m] (signed, along the tool's y).
    """
    b = ctx.backend
    T0 = servo.commanded_pose()
    y = T0.rotation[:, 1]
    off, calm, every = 0.0, 0, 5
    t_end = min(deadline, b.time + CENTRE_TIME)
    while b.time < t_end:
        f = float(hand.force() @ y)
        calm = calm + 1 if abs(f) < CENTRE_DONE else 0
        if calm >= 5:
            break
        off = max(-CENTRE_TRAVEL, min(CENTRE_TRAVEL, off + f / CENTRE_DAMPING * every * b.timestep))
        servo.command(pin.SE3(T0.rotation, T0.translation + off * y))
        b.step(every)
    log.info("centred on the bar: moved %.1f mm across the fingers", off * 1000)
    return off


def find_bar_end(ctx: OpenerContext, servo: CartesianServo, deadline: float) -> float | None:
    """Slide the lightly closed fingers along the bar toward its free end until they close on
    nothing, then open and take the bar `END_INSET` in from that end.

    The frames place the grip along the bar no better than along any other direction, and
    nothing across the fingers tells where along the bar they are: a hand on the last
    centimetre of the bar loses it as soon as the lever turns. Call with both pads on the bar.

    Returns:
        How far the hand moved along the bar [m] (negative: back toward the axis), or None if
        the pads kept the bar for `SLIDE_MAX` (the hand goes back to where it was).
    """
    b = ctx.backend
    along = ctx.T_base("handle_axis").rotation[:, 1]  # from the axis toward the free end
    T0 = servo.commanded_pose()
    gap0 = b.gripper_state(ctx.side).gap
    b.set_gripper(ctx.side, -0.01, SLIDE_EFFORT)
    ctx.wait(0.06, deadline)
    n = int(SLIDE_MAX / (SLIDE_SPEED * 10 * b.timestep))
    lost, end = 0, None
    for k in range(1, n + 1):
        s = SLIDE_MAX * k / n
        servo.command(pin.SE3(T0.rotation, T0.translation + s * along))
        b.step(10)
        gs = b.gripper_state(ctx.side)
        off = gs.gap < gap0 - SLIDE_CLOSES  # nothing left between the fingers
        lost = lost + 1 if off else 0
        log.debug("slide %.3f: pads %.1f/%.1f gap %.4f", s, *gs.finger_forces, gs.gap)
        if lost >= 3:
            end = float((servo.measured_pose().translation - T0.translation) @ along)
            break
    b.set_gripper(ctx.side, 0.06, ctx.config.gripper_effort)
    ctx.wait(0.15, deadline)
    target = 0.0 if end is None else end - LEAVE_PAST - END_INSET
    _servo_line(servo, pin.SE3(T0.rotation, T0.translation + target * along), 0.5, deadline)
    if end is None:
        log.info("grasp by touch: the bar runs on past %.0f cm; back where it was", SLIDE_MAX * 100)
        return None
    ctx.grip_shift = ctx.grip_shift + target * along
    log.info(
        "grasp by touch: the bar ends %.1f cm along; gripping %.1f cm in from it",
        (end - LEAVE_PAST) * 100,
        END_INSET * 100,
    )
    return target


def straight_onto(ctx: OpenerContext, T_grip: pin.SE3, deadline: float) -> bool:
    """Move the tool in a straight line to `T_grip` (the fingers may touch the handle in the
    planning world), at the approach's contact pace.

    Returns:
        True if it got there; False if the hand met something early (the frames are off:
        `ctx.retry_reason` says so).

    Raises:
        CheckError: The line is blocked in the planning world.
    """
    with ctx.world.allowed(CollisionWorld.GRIPPER_LINKS[ctx.side], ["door_lever"]):
        line = ctx.planner().cartesian_line(ctx.q_full(), T_grip)
    if line.fraction < 0.999:
        raise CheckError(f"approach to the handle blocked at {line.fraction:.0%} ({line.reason})")
    res = ctx.run_path(line.path, deadline, duration=ctx.config.contact_time, tolerance=0.08)
    if not res.reached:
        ctx.retry_reason = f"grasp: the approach was stopped short ({res.reason})"
        return False
    return True


def wait_open(ctx: OpenerContext, deadline: float, gap: float = OPEN_GAP) -> None:
    """Wait (on simulation time) until the working gripper has opened (`OPEN_SHARE` of
    `gap` [m], the pads not both touching, the gap still), at most `OPEN_LONGEST` [s]:
    the fingers' own sense, not a fixed wait."""
    t_end = min(deadline, ctx.backend.time + OPEN_LONGEST)
    last = ctx.backend.gripper_state(ctx.side).gap
    while ctx.backend.time < t_end:
        ctx.backend.step(10)
        gs = ctx.backend.gripper_state(ctx.side)
        still = abs(gs.gap - last) < OPEN_STILL
        if not gs.in_contact and gs.gap >= OPEN_SHARE * gap and still:
            return
        last = gs.gap


def hold_arm(ctx: OpenerContext, deadline: float) -> tuple[CartesianServo, HandForce]:
    """Take the arm over with the Cartesian servo where it is and zero the wrist (the fingers
    touching nothing)."""
    servo = CartesianServo(ctx.backend, ctx.robot, ctx.side)
    hand = HandForce(ctx.backend, ctx.robot, ctx.side)
    servo.sync()
    servo.command(servo.measured_pose())
    ctx.wait(0.06, deadline)
    hand.zero()
    return servo, hand


def _back_off(ctx: OpenerContext, servo: CartesianServo, deadline: float) -> None:
    ctx.backend.set_gripper(ctx.side, 0.08, ctx.config.gripper_effort)
    ctx.wait(0.2, deadline)
    T = servo.measured_pose()
    back = pin.SE3(T.rotation, T.translation - 0.08 * T.rotation[:, 0])
    _servo_line(servo, back, 0.6, deadline)


def _retract_until_felt(
    ctx: OpenerContext, servo: CartesianServo, deadline: float, distance: float = 0.06
) -> tuple[float, float, float]:
    """Slide back along the fingers, squeezing gently, until both pads feel the bar."""
    b = ctx.backend
    T = servo.measured_pose()
    steps = int(distance / (TOUCH.speed * 10 * b.timestep))
    for n in range(1, steps + 1):
        servo.command(pin.SE3(T.rotation, T.translation - distance * n / steps * T.rotation[:, 0]))
        b.step(10)
        l_pad, r_pad = b.gripper_state(ctx.side).finger_forces
        if l_pad > PAD_TOUCH and r_pad > PAD_TOUCH:
            break
    gs = b.gripper_state(ctx.side)
    return gs.gap, gs.finger_forces[0], gs.finger_forces[1]


def bar_standoff(ctx: OpenerContext) -> float:
    """How far the lever's bar (the frames' grip point) stands in front of the leaf's face
    on the robot's side [m], from the door frames (their error moves both together)."""
    grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
    face = -ctx.description.leaf_thickness if ctx.description.push_pull is PushPull.PUSH else 0.0
    return face - float(grip[0])


def _off_the_face(
    ctx: OpenerContext, servo: CartesianServo, T_stop: pin.SE3, deadline: float
) -> tuple[float, float, float]:
    """Open, draw the hand `FACE_CLEAR` back from where the guarded approach stopped at
    `T_stop`, close gently again.

    Returns:
        (gap [m], left pad [N], right pad [N]) after the close.
    """
    ctx.backend.set_gripper(ctx.side, OPEN_GAP, ctx.config.gripper_effort)
    wait_open(ctx, deadline)
    back = T_stop.translation - FACE_CLEAR * T_stop.rotation[:, 0]
    _servo_line(servo, pin.SE3(T_stop.rotation, back), FACE_CLEAR / TOUCH.speed, deadline)
    return close_fingers(ctx, GENTLE, deadline)


def _onto_bar_from_face(
    ctx: OpenerContext, servo: CartesianServo, T_stop: pin.SE3, deadline: float
) -> tuple[float, float, float]:
    """The fingertips stopped on the leaf's face at `T_stop` and the bar lies deeper than the
    pads: open, draw the hand back until the bar is where a grasp holds it (`bar_standoff`
    in front of the face), close gently. Sliding back with the fingers closed on the bar
    (`_retract_until_felt`) drags an unlatched leaf open with it (soak episode 15: 6 cm, 0.07
    rad, which nothing measured: the edge was then sought 5 cm off).

    Returns:
        (gap [m], left pad [N], right pad [N]) after the close.
    """
    x = T_stop.rotation[:, 0]
    ctx.backend.set_gripper(ctx.side, OPEN_GAP, ctx.config.gripper_effort)
    wait_open(ctx, deadline)
    depth = TIP_REACH - bar_standoff(ctx) - BAR_AHEAD  # the tool's goal from T_stop [m]
    T_to = pin.SE3(T_stop.rotation, T_stop.translation + depth * x)
    here = servo.measured_pose().translation
    far = float(abs((T_to.translation - here) @ x))
    _servo_line(servo, T_to, max(0.2, far / TOUCH.speed), deadline)
    log.info("grasp by touch: the face felt; the bar %.0f mm in front of it", -1000 * depth)
    return close_fingers(ctx, GENTLE, deadline)


def grasp_by_touch(ctx: OpenerContext, T_believed: pin.SE3, deadline: float) -> str:
    """Feel for the bar around `T_believed` (the grasp pose from the frames).

    Returns:
        `done` when the bar is held, else `retry` (with `ctx.retry_reason` and the shift
        learnt in `ctx.grip_shift`).
    """
    cfg = ctx.config
    b = ctx.backend
    servo = CartesianServo(b, ctx.robot, ctx.side)
    hand = HandForce(b, ctx.robot, ctx.side)
    R = T_believed.rotation
    x, y = R[:, 0], R[:, 1]  # into the door; the closing direction (the left finger at +y)
    b.set_gripper(ctx.side, 0.08, cfg.gripper_effort)
    servo.sync()
    _servo_line(servo, pin.SE3(R, T_believed.translation - START_BACK * x), 0.8, deadline)
    hand.zero()
    T0 = servo.measured_pose()
    # Advance until something is felt: the face (the bar between the fingers), the bar on a
    # fingertip, or `REACH_PAST` beyond the believed grip.
    limits = GuardLimits(
        speed=TOUCH.speed,
        contact_force=TOUCH.contact_force,
        max_force=TOUCH.max_force,
        max_travel=START_BACK + REACH_PAST,
    )
    step = guarded_approach(
        servo, hand, GuardedMove(T0.translation, x, limits, b.time), R, deadline
    )
    tip_pads = b.gripper_state(ctx.side).finger_forces
    stopped = step.state in ("contact", "overload")
    T_stop = servo.measured_pose()
    gap, l_pad, r_pad = close_fingers(ctx, 20.0, deadline)
    push = float(hand.force() @ y)  # the bar pushes back on the finger that closed on it
    if not holds_bar_size(gap):  # the bar is not between the pads at this height
        if step.state in ("contact", "overload") and max(tip_pads) > PAD_TOUCH:
            sign = 1.0 if tip_pads[0] >= tip_pads[1] else -1.0  # towards the finger that felt
            how = f"a fingertip met it {step.travelled * 100:.1f} cm in"
        elif gap >= HELD_GAP[1] and min(l_pad, r_pad) > PAD_TOUCH:
            # Both pads on something round and wider than a bar (a finger on the bar's side
            # presses one): the rose round the lever's axis. The frames are off along the bar;
            # the axis is where the hand is.
            T_axis = ctx.T_base("handle_axis")
            u = T_axis.rotation[:, 1]  # along the lever to its free end
            off = float((T_stop.translation - T_axis.translation) @ u)
            along = off - float(ctx.grip_shift @ u)
            ctx.grip_shift = ctx.grip_shift + along * u
            ctx.retry_reason = (
                f"grasp by touch: round the rose (gap {gap * 1000:.0f} mm): the lever's axis "
                f"{along * 1000:.0f} mm along the bar from the frames'"
            )
            _back_off(ctx, servo, deadline)
            return "retry"
        elif gap >= HELD_GAP[1] and abs(push) > PAD_TOUCH:  # a finger stopped on the bar's side
            sign = 1.0 if push > 0 else -1.0
            how = f"a finger stopped on it (gap {gap * 1000:.0f} mm, {abs(push):.0f} N across)"
        else:
            sign = -1.0 if float(ctx.grip_shift @ y) > 0 else 1.0
            how = f"nothing between the fingers (gap {gap * 1000:.0f} mm)"
        ctx.grip_shift = ctx.grip_shift + sign * SEARCH_STEP * y
        ctx.retry_reason = (
            f"grasp by touch: {how}; searching {SEARCH_STEP * 100:.0f} cm "
            f"{'up' if sign * y[2] > 0 else 'down'}"
        )
        _back_off(ctx, servo, deadline)
        return "retry"
    on_bar = l_pad > PAD_TOUCH and r_pad > PAD_TOUCH and abs(gap - 2 * BAR_RADIUS) < BAR_GAP_TOL
    if stopped and not on_bar:
        # Something between the fingers, not a bar on both pads, the hand stopped: if the
        # fingertips are on the leaf's face (or the rose), they read it. Off the face,
        # closed again: if no pad feels anything, the bar lies deeper, the frames' standoff
        # in front of the face. (A bar on one pad is centred on below.)
        gap, l_pad, r_pad = _off_the_face(ctx, servo, T_stop, deadline)
        if holds_bar_size(gap) and max(l_pad, r_pad) <= PAD_TOUCH:
            gap, l_pad, r_pad = _onto_bar_from_face(ctx, servo, T_stop, deadline)
    if not (l_pad > PAD_TOUCH and r_pad > PAD_TOUCH):  # the bar is deeper than the pads
        gap, l_pad, r_pad = _retract_until_felt(ctx, servo, deadline)
    T_here = servo.measured_pose()
    ctx.grip_shift = ctx.grip_shift + float((T_here.translation - T_believed.translation) @ x) * x
    if (l_pad > PAD_TOUCH) != (r_pad > PAD_TOUCH):  # one finger on the bar: centre on it
        sign = 1.0 if l_pad > PAD_TOUCH else -1.0
        offset = sign * max(gap / 2 - BAR_RADIUS, 0.0)
        b.set_gripper(ctx.side, 0.08, cfg.gripper_effort)
        ctx.wait(0.25, deadline)
        ctx.grip_shift = ctx.grip_shift + offset * y
        _servo_line(servo, pin.SE3(R, T_here.translation + offset * y), 0.4, deadline)
        log.info("grasp by touch: the bar is %.1f mm off-centre; centring", offset * 1000)
    close_fingers(ctx, GENTLE, deadline)
    ctx.grip_shift = ctx.grip_shift + centre_on_bar(ctx, servo, hand, deadline) * y
    if find_bar_end(ctx, servo, deadline) is not None:  # re-placed along the bar: close again
        _, l_pad, r_pad = close_fingers(ctx, GENTLE, deadline)
        if not (l_pad > PAD_TOUCH and r_pad > PAD_TOUCH):
            _retract_until_felt(ctx, servo, deadline)
        ctx.grip_shift = ctx.grip_shift + centre_on_bar(ctx, servo, hand, deadline) * y
    gap, l_pad, r_pad = close_fingers(ctx, cfg.gripper_effort, deadline)
    if not (l_pad > PAD_TOUCH and r_pad > PAD_TOUCH and holds_bar_size(gap)):
        ctx.retry_reason = (
            f"grasp by touch: the grasp did not verify (gap {gap * 1000:.1f} mm, "
            f"pads {l_pad:.0f}/{r_pad:.0f} N)"
        )
        _back_off(ctx, servo, deadline)
        return "retry"
    log.info("grasp by touch: holding (gap %.1f mm, pads %.0f/%.0f N)", gap * 1000, l_pad, r_pad)
    return "done"
