"""Grasp by touch: find the lever's bar with the fingers and the wrist, centre on it, verify.

The first grasp trusts the frames (fast: the clean case loses no time). When it closes on
nothing, the regrasps feel their way (Willow Garage's pr2_doors and Jain & Kemp close the loop
the same way):

1. from 6 cm before the believed grip, fingers open, a guarded approach along the fingers
   (3 cm/s) until the wrist feels contact (the fingertips on the door's face, the bar on a
   fingertip) or 6 cm past the believed grip;
2. close gently (20 N) and read the gap and the pads: a bar's thickness between the fingers
   and both pads pressed — found; a bar between the fingers but not on the pads (deeper, on
   the fingers' inner links) — slide back, squeezing gently, until the pads feel it; one pad
   only — the bar is `gap/2 - BAR_RADIUS` off-centre towards it: open, centre, close;
   nothing between the fingers — shift `SEARCH_STEP` towards the finger that felt the bar
   (its pad, or the force across the fingers while closing), else alternately, and retry;
3. squeeze and verify (both pads, a gap of a bar's thickness).

What was learnt (`ctx.grip_shift`) carries over to the next attempt. Every regrasp is counted
by the machine (`max_retries`) and says why it was needed.
"""

from __future__ import annotations

import logging

import pinocchio as pin

from dooropen.control import CartesianServo, GuardedMove, GuardLimits, HandForce
from dooropen.control.moves import guarded_approach
from dooropen.opener.context import OpenerContext

__all__ = ["BAR_RADIUS", "grasp_by_touch"]

log = logging.getLogger(__name__)

#: Radius assumed for a lever's bar [m] (lever handles are 16-25 mm thick).
BAR_RADIUS = 0.011
#: Where the feeling starts: this far before the believed grip [m].
START_BACK = 0.06
#: How far past the believed grip the fingers feel for the bar [m].
REACH_PAST = 0.06
#: A pad touches above this force [N].
PAD_TOUCH = 2.0
#: Vertical step of the search when the bar is not between the fingers [m].
SEARCH_STEP = 0.03
TOUCH = GuardLimits(speed=0.03, contact_force=5.0, max_force=80.0, max_travel=0.2)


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


def _close(ctx: OpenerContext, effort: float, deadline: float) -> tuple[float, float, float]:
    """Close the fingers with `effort` [N]; return (gap [m], left pad [N], right pad [N])."""
    ctx.backend.set_gripper(ctx.side, -0.01, effort)
    ctx.wait(0.35, deadline)
    gs = ctx.backend.gripper_state(ctx.side)
    return gs.gap, gs.finger_forces[0], gs.finger_forces[1]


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
    gap, l_pad, r_pad = _close(ctx, 20.0, deadline)
    push = float(hand.force() @ y)  # the bar pushes back on the finger that closed on it
    if not 0.008 < gap < 0.045:  # the bar is not between the pads at this height
        if step.state in ("contact", "overload") and max(tip_pads) > PAD_TOUCH:
            sign = 1.0 if tip_pads[0] >= tip_pads[1] else -1.0  # towards the finger that felt
            how = f"a fingertip met it {step.travelled * 100:.1f} cm in"
        elif gap >= 0.045 and abs(push) > PAD_TOUCH:  # a finger stopped on the bar's side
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
    gap, l_pad, r_pad = _close(ctx, cfg.gripper_effort, deadline)
    if not (l_pad > PAD_TOUCH and r_pad > PAD_TOUCH and 0.008 < gap < 0.045):
        ctx.retry_reason = (
            f"grasp by touch: the grasp did not verify (gap {gap * 1000:.1f} mm, "
            f"pads {l_pad:.0f}/{r_pad:.0f} N)"
        )
        _back_off(ctx, servo, deadline)
        return "retry"
    log.info("grasp by touch: holding (gap %.1f mm, pads %.0f/%.0f N)", gap * 1000, l_pad, r_pad)
    return "done"
