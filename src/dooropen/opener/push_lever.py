"""Push door with a lever, released before passing (the thesis' sequence, chapter 4.2).

Grasp the lever, turn it along a circle about its axis, push the door open a little along
the hinge arc with the handle held turned, turn the handle back and let go, put the arm in
front and drive through: the arm and the base push the leaf the rest of the way.
"""

from __future__ import annotations

import logging

from dooropen.opener import approach, handle, leaf, through
from dooropen.opener.config import CheckError, State
from dooropen.opener.context import OpenerContext
from dooropen.opener.push_feel import push_by_feel
from dooropen.opener.strategy import Strategy, along
from dooropen.opener.turn import LostGripError

log = logging.getLogger(__name__)

__all__ = ["PUSH_LEVER", "push_door"]

S = State
#: The latch edge this far past the strike frees the door [m]. A latch bolt's flat face sits a
#: millimetre or two behind the strike's lip; once it is past the lip the spring can only throw
#: the bevelled tip against the lip's edge, which pushes the door further open, never holds it.
#: (1.5 cm leaves room for an arc about a hinge the frames got a few centimetres wrong.)
LATCH_CLEAR = 0.015
#: The arc is checked in steps that move the latch edge by this share of `LATCH_CLEAR`: the
#: feasible end is known to a step, and the planner's default step (0.01 rad, about 1 cm at
#: the latch edge) is most of the clearance itself (fresh soak episodes 233 and 247: the arc
#: free for about 1.5 cm at the latch edge, counted as 0.9 cm: FAILURE at 8 % of the arc).
ARC_STEP_SHARE = 0.1


def push_door(ctx: OpenerContext, deadline: float) -> str:
    """Arc about the hinge by `push_angle`, holding the handle turned; the lever and leaf move
    with the hand, so the whole arm may touch them.

    The hand on a lever turned far (a 1.2 rad unlatch angle) is rolled so that one finger
    points at the latch-side jamb, a few centimetres from its inner face; held in front of the
    leaf, the hand sweeps outward toward that face as the door turns about its hinge, so only
    the first few hundredths of a radian are free of the jamb. That is enough: the door only
    has to be clear of the latch; the arm in front and the base push it the rest of the way.
    """
    p, axis = ctx.hinge_axis()
    # Enough of the arc: the share the config asks, or less if the latch edge is already
    # `LATCH_CLEAR` past the strike at the feasible end (the bolt cannot catch again). The
    # planner says how far the arm may go without meeting the jamb; the hand goes there by
    # feel (`push_by_feel`): compliant across the arc, the door felt giving way, the hinge
    # estimated from the hand's path on the way.
    cfg = ctx.config
    width = ctx.description.width
    clear = LATCH_CLEAR / (width * cfg.push_angle)
    planner = ctx.planner()
    with ctx.world.allowed(ctx.arm_links(), ["door_lever", "door_leaf"]):
        arc = planner.cartesian_arc(
            ctx.q_full(), p, axis, cfg.push_angle, step=ARC_STEP_SHARE * LATCH_CLEAR / width
        )
    if arc.fraction < min(cfg.min_push_fraction, clear):
        raise CheckError(
            f"pushing the door: the arc is only {arc.fraction:.0%} feasible ({arc.reason})"
        )
    try:
        felt = push_by_feel(ctx, p, axis, arc.fraction * cfg.push_angle, deadline, cfg.contact_time)
    except LostGripError as exc:  # the lever sprang back: open, and grasp it again by touch
        ctx.retry_reason = str(exc)
        ctx.handle_angle = 0.0
        ctx.backend.set_gripper(ctx.side, 0.08, cfg.gripper_effort)
        ctx.wait(0.3, deadline)
        ctx.refresh_world()
        return "retry"
    if felt.hinge is not None:
        ctx.hinge_in_doors = ctx.T_base("doors").actInv(felt.hinge)
    ctx.door_angle = felt.angle
    log.info(
        "door pushed to %.3f rad (gave way at %.0f N; hinge %s %.1f cm from the frames')",
        felt.angle,
        felt.gave_way_N,
        felt.method or "not estimated",
        felt.hinge_moved * 100,
    )
    ctx.holding("pushing the door")
    return "done"


SEQUENCE = (
    S.PREPARING,
    S.APPROACHING,
    S.PREGRASPING,
    S.GRASPING,
    S.TURNING_HANDLE,
    S.PUSHING_DOOR,
    S.RELEASING,
    S.ARM_FORWARD,
    S.DRIVING_THROUGH,
)

PUSH_LEVER = Strategy(
    name="push_lever",
    sequence=SEQUENCE,
    table=(
        *along(SEQUENCE),
        ("retry", S.GRASPING, S.PREGRASPING),  # fingers closed on nothing: back off, again
        ("retry", S.TURNING_HANDLE, S.PREGRASPING),  # lost the lever: grasp it again by touch
        ("retry", S.PUSHING_DOOR, S.PREGRASPING),  # ... while pushing: the same
    ),
    steps={
        S.PREPARING: approach.prepare,
        S.APPROACHING: approach.approach,
        S.PREGRASPING: handle.pregrasp,
        S.GRASPING: handle.grasp,
        S.TURNING_HANDLE: handle.turn_handle,
        S.PUSHING_DOOR: push_door,
        S.RELEASING: handle.release_clear,
        S.ARM_FORWARD: leaf.arm_forward_released,
        S.DRIVING_THROUGH: through.drive_through,
    },
    summary="push door, lever: grasp, turn, push a little, release, arm in front, drive through",
)
