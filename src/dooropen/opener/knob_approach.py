"""The approach onto a knob: straight in with the fingers open, the part deeper than the
frames put the knob felt for.

Every attempt goes straight to the grip the frames and what touch learnt put it at
(`ctx.grip_shift`), `knob.KNOB_SHORT` short of it. A knob not found between the fingers is
searched for deeper at the next attempt (`knob.SEARCH_X`): that part of the way is blind, so
the open fingers advance through it by a guarded move (`knob.DEEP`) and stop on anything
that pushes back along them, draw back off it (`knob.DEEP_BACK`) and search no deeper there
(`ctx.knob_blocked`): a knob straddled by the open fingers pushes nothing along them, the leaf
or the door frame in front of the fingertips does. Then `knob.hold_knob`.
"""

from __future__ import annotations

import logging

import pinocchio as pin

from dooropen.collision import CollisionWorld
from dooropen.control import CartesianServo, GuardedMove, GuardLimits, HandForce
from dooropen.control.moves import guarded_approach
from dooropen.opener.context import OpenerContext
from dooropen.opener.knob import DEEP, DEEP_BACK, _move, hold_knob
from dooropen.opener.touch import straight_onto

__all__ = ["approach_knob"]

log = logging.getLogger(__name__)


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
        return "retry"
    push = -float(hand.force() @ x)  # against the fingers: 0 +- 0.5 N when nothing is met
    log.debug("knob approach: %.1f N along the fingers at its end", push)
    if push > DEEP.contact_force:  # the frames put the knob deeper still: the fingertips
        # on the leaf or the frame (or the knob's face on the inner links): off it at once
        _back_off(ctx, T_fast, blind, 0.0, push, deadline)
        return hold_knob(ctx, deadline, 0.0)
    felt = _feel_deeper(ctx, hand, T_grip, blind, deadline) if blind > 0.0 else None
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
    _back_off(ctx, pin.SE3(R, p0), blind, came, step.resistance, deadline)
    return came


def _back_off(
    ctx: OpenerContext, T_at: pin.SE3, blind: float, came: float, push: float, deadline: float
) -> None:
    """The open fingers met something `came` [m] into the blind search (which started at
    `T_at`, `blind` [m] short of the grip sought), pushing back `push` [N]: draw back
    `DEEP_BACK` off it and search no deeper (`ctx.grip_shift`, `ctx.knob_blind`,
    `ctx.knob_blocked`)."""
    servo = CartesianServo(ctx.backend, ctx.robot, ctx.side)
    servo.sync()
    x = T_at.rotation[:, 0]
    keep = came - DEEP_BACK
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
        DEEP_BACK * 1000,
    )
