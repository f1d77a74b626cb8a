"""The approach onto a knob: straight in with the fingers open, the part deeper than the
frames put the knob felt for.

Every attempt goes straight to the grip the frames and what touch learnt put it at
(`ctx.grip_shift`), `knob.KNOB_SHORT` short of it. A knob not found between the fingers is
searched for deeper at the next attempt (`knob.SEARCH_X`): that part of the way is blind, so
the open fingers advance through it by a guarded move (`knob.DEEP`) and stop on anything
that pushes back along them, draw back off it (`knob.DEEP_BACK`) and search no deeper there
(`ctx.knob_blocked`): a knob straddled by the open fingers pushes nothing along them, the leaf
or the door frame in front of the fingertips does. The fast part's end pushed back with no
fingertip pad pressed: the knob's face on the palm, drawn back `PALM_BACK`. An approach
stopped short on one fingertip pad (it came down on the knob's rim) goes `ACROSS` towards it
at the next attempt. Then `knob.hold_knob`.
"""

from __future__ import annotations

import logging

import numpy as np
import pinocchio as pin

from dooropen.collision import CollisionWorld
from dooropen.control import CartesianServo, GuardedMove, GuardLimits, HandForce
from dooropen.control.moves import guarded_approach
from dooropen.opener.context import OpenerContext
from dooropen.opener.knob import DEEP, DEEP_BACK, _move, hold_knob
from dooropen.opener.touch import PAD_TOUCH, straight_onto

__all__ = ["ACROSS", "PALM_BACK", "approach_knob"]

log = logging.getLogger(__name__)

#: The approach's end pushed back along the open fingers and no fingertip pad pressed: the
#: knob passed between the open fingers (8 cm; knobs are 40-65 mm across) and its front face
#: met the palm, its centre some 3 cm behind the tool frame (fresh soak episode 125: 31 mm,
#: the ground truth; a grasp holds it 7-8 mm in front); the hand draws back this far [m]
#: (`knob.DEEP_BACK`, 2 cm, left the knob on the fingers' inner links, where the pads do not
#: reach it: closed there three times, the fingers read 43-60 mm, pads 0 / 0 N).
PALM_BACK = 0.039
#: The approach stopped short on one fingertip pad: the next attempt goes this far across
#: the fingers towards it [m] (the open fingertips 40 mm off the palm's middle, the knob's
#: radius 20-32 mm; `touch.centre_on_bar` takes up the rest). Fresh soak episode 3: the
#: frames 21 mm off across the fingers, the right fingertip on the knob's rim (160 N) stopped
#: the approach 27 mm short three times over.
ACROSS = 0.02
#: The approach's end, or the blind search's guarded move within this much of its start [m],
#: pushed back along the fingers `TIP_LEVER` or more off their middle: one open fingertip's
#: end on the knob's face (the knob stands 4-6 cm proud of the leaf and the jamb; the frames
#: off across the fingers by more than the open fingertips' half-gap less the knob's radius,
#: 26 mm: matrix seeds 30005 and 31008, 39 mm by the ground truth, the push 44 and -42 mm
#: off); the next attempt goes `ACROSS` towards that finger, not deeper. (Before, it was taken
#: for the leaf or the frame: the search stopped there and the grasp gave up.)
TIP_DEPTH = 0.02
#: ... [m]: a fingertip's end acts 40-52 mm off the middle (its 12 mm pad about 46 mm); the
#: knob's face on the palm or on the fingers' inner links pushes within about its radius of
#: it (17-28 mm in seeds 21006 and 29006, where the search by the pads finds it; at 25 mm
#: 29006 was sent across three times and lost).
TIP_LEVER = 0.035
#: `_feel_deeper`'s answer when one fingertip met the knob's face.
TIP_ON_KNOB = -1.0


def approach_knob(ctx: OpenerContext, T_grip: pin.SE3, deadline: float) -> str:
    """Straight onto the knob at `T_grip` (the fingers open, short of it: `KNOB_SHORT`), the
    part of it deeper than the frames put the knob (`ctx.knob_blind`) felt for, then
    `hold_knob`.

    Returns:
        `done` or `retry` (with `ctx.retry_reason`), as `hold_knob`.

    Raises:
        CheckError: The approach is blocked in the planning world.
    """
    b = ctx.backend
    x = T_grip.rotation[:, 0]
    blind = max(ctx.knob_blind, 0.0)
    hand = HandForce(b, ctx.robot, ctx.side)
    hand.zero()  # at the pre-grasp pose: the open hand touches nothing
    T_fast = pin.SE3(T_grip.rotation, T_grip.translation - blind * x)
    if not straight_onto(ctx, T_fast, deadline):  # met something early: feel for it
        _across(ctx, T_grip)
        return "retry"
    push = -float(hand.force() @ x)  # against the fingers: 0 +- 0.5 N when nothing is met
    log.debug("knob approach: %.1f N along the fingers at its end", push)
    if push > DEEP.contact_force:  # the frames put the knob deeper still: the fingertips
        # on the leaf or the frame, or (no pad pressed) the knob's face on the palm, or
        # one open fingertip's end on the knob's face (the push off the fingers' middle)
        tips = max(b.gripper_state(ctx.side).finger_forces) > PAD_TOUCH
        lever = _push_across(ctx, hand, T_grip)
        log.info("knob approach: %.0f N back along the fingers, %.1f mm across", push, lever * 1000)
        if abs(lever) > TIP_LEVER:
            _tip_on_knob(ctx, T_fast, 0.0, lever, deadline)
            return "retry"
        _back_off(ctx, T_fast, blind, 0.0, push, deadline, DEEP_BACK if tips else PALM_BACK)
        return hold_knob(ctx, deadline, 0.0)
    felt = _feel_deeper(ctx, hand, T_grip, blind, deadline) if blind > 0.0 else None
    if felt == TIP_ON_KNOB:
        return "retry"
    return hold_knob(ctx, deadline, felt)


def _feel_deeper(
    ctx: OpenerContext, hand: HandForce, T_grip: pin.SE3, blind: float, deadline: float
) -> float | None:
    """Advance the open fingers the last `blind` [m] to `T_grip` by a guarded move (`DEEP`,
    no further than the planning world lets the hand go). On a contact, draw back
    `DEEP_BACK`, keep the search this shallow (`ctx.knob_blind`, `ctx.knob_blocked`) and
    return how far in it came [m] (None: nothing felt)."""
    b = ctx.backend
    R = T_grip.rotation
    x = R[:, 0]
    with ctx.world.allowed(CollisionWorld.GRIPPER_LINKS[ctx.side], ["door_lever"]):
        room = ctx.planner().cartesian_line(ctx.q_full(), T_grip).fraction * blind
    servo = CartesianServo(b, ctx.robot, ctx.side)
    servo.sync()
    p0 = T_grip.translation - blind * x
    limits = GuardLimits(
        speed=DEEP.speed,
        contact_force=DEEP.contact_force,
        max_force=DEEP.max_force,
        max_travel=max(room, 1e-3),
    )
    step = guarded_approach(servo, hand, GuardedMove(p0, x, limits, b.time), R, deadline)
    if step.state not in ("contact", "overload"):
        if room < blind:  # the perceived leaf or frame: the search goes no deeper
            ctx.grip_shift = ctx.grip_shift - (blind - room) * x
            ctx.knob_blind = room
            ctx.knob_blocked = (
                f"the planning world's leaf or frame {room * 100:.1f} cm past the frames' depth"
            )
        return None
    came = max(float(step.travelled), 0.0)
    lever = _push_across(ctx, hand, T_grip)
    log.info("knob by touch: met %.1f cm in, %.1f mm across the fingers", came * 100, lever * 1000)
    if came < TIP_DEPTH and abs(lever) > TIP_LEVER:  # one fingertip on the knob's face
        _tip_on_knob(ctx, pin.SE3(R, p0), came, lever, deadline)
        return TIP_ON_KNOB
    _back_off(ctx, pin.SE3(R, p0), blind, came, step.resistance, deadline)
    return came


def _tip_on_knob(
    ctx: OpenerContext, T_at: pin.SE3, came: float, lever: float, deadline: float
) -> None:
    """One open fingertip's end met the knob's face `came` [m] past `T_at`, the push back
    `lever` [m] across the fingers: draw back `DEEP_BACK` off it, and the next attempt goes
    `ACROSS` towards that finger (`ctx.grip_shift`)."""
    servo = CartesianServo(ctx.backend, ctx.robot, ctx.side)
    servo.sync()
    R, x = T_at.rotation, T_at.rotation[:, 0]
    _move(servo, pin.SE3(R, T_at.translation + (came - DEEP_BACK) * x), deadline)
    sign = 1.0 if lever > 0.0 else -1.0
    ctx.grip_shift = ctx.grip_shift + sign * ACROSS * R[:, 1]
    ctx.retry_reason = (
        f"knob by touch: one open fingertip met the knob's face {came * 100:.1f} cm into the "
        f"blind search (the push {lever * 1000:.0f} mm across the fingers): "
        f"{ACROSS * 100:.0f} cm towards it"
    )


def _push_across(ctx: OpenerContext, hand: HandForce, T_grip: pin.SE3) -> float:
    """Where across the open fingers (along the tool's y, the left finger's side +) the push
    back along them acts [m]: from the wrist's moment about the tool frame (a push on one
    fingertip 45 mm off the palm's middle, a push on both or on the palm about 0)."""
    force, moment, origin = hand.applied_wrench()  # in base_footprint, about the sensor
    R = T_grip.rotation
    T_tool = ctx.tool_pose_measured()
    m_tool = R.T @ (moment + np.cross(origin - T_tool.translation, force))
    f_x = float(R[:, 0] @ force)  # the hand pushing on along its fingers
    if f_x <= 1e-6:
        return 0.0
    return -float(m_tool[2]) / f_x


def _across(ctx: OpenerContext, T_grip: pin.SE3) -> None:
    """The approach stopped short with one fingertip pad pressed: that open fingertip came
    down on the knob's rim (the knob `OPEN_GAP` / 2 less its radius off the palm's middle
    towards it). The next attempt goes `ACROSS` towards that finger (`ctx.grip_shift`)."""
    pads = ctx.backend.gripper_state(ctx.side).finger_forces
    if (pads[0] > PAD_TOUCH) == (pads[1] > PAD_TOUCH):
        return
    sign = 1.0 if pads[0] > PAD_TOUCH else -1.0  # the left finger at the tool's +y
    ctx.grip_shift = ctx.grip_shift + sign * ACROSS * T_grip.rotation[:, 1]
    ctx.retry_reason += (
        f"; a fingertip on the knob (pads {pads[0]:.0f}/{pads[1]:.0f} N): "
        f"{ACROSS * 100:.0f} cm towards it"
    )


def _back_off(
    ctx: OpenerContext,
    T_at: pin.SE3,
    blind: float,
    came: float,
    push: float,
    deadline: float,
    back: float = DEEP_BACK,
) -> None:
    """The open fingers met something `came` [m] into the blind search (which started at
    `T_at`, `blind` [m] short of the grip sought), pushing back `push` [N]: draw back
    `back` [m] off it and search no deeper (`ctx.grip_shift`, `ctx.knob_blind`,
    `ctx.knob_blocked`)."""
    servo = CartesianServo(ctx.backend, ctx.robot, ctx.side)
    servo.sync()
    x = T_at.rotation[:, 0]
    keep = came - back
    _move(servo, pin.SE3(T_at.rotation, T_at.translation + keep * x), deadline)
    ctx.grip_shift = ctx.grip_shift - (blind - keep) * x
    ctx.knob_blind = max(keep, 0.0)
    ctx.knob_blocked = (
        "the open fingertips met something that is not the knob, the leaf or the door frame, "
        f"{came * 100:.1f} cm deeper than the frames put it"
    )
    log.info(
        "knob by touch: the open fingers met something %.1f cm into the blind search "
        "(%.0f N along them): not the knob; %.0f mm back",
        came * 100,
        push,
        back * 1000,
    )
