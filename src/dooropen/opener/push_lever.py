"""Push door with a lever, released before passing (the thesis' sequence, chapter 4.2).

Grasp the lever, turn it along a circle about its axis, push the door open a little along
the hinge arc with the handle held turned, turn the handle back and let go, put the arm in
front and drive through: the arm and the base push the leaf the rest of the way.
"""

from __future__ import annotations

from dooropen.opener import approach, handle, through
from dooropen.opener.config import State
from dooropen.opener.context import OpenerContext
from dooropen.opener.strategy import Strategy, along

__all__ = ["PUSH_LEVER", "push_door"]

S = State
LATCH_CLEAR = 0.03  # the latch edge this far past the strike frees the door [m]


def push_door(ctx: OpenerContext, deadline: float) -> str:
    """Arc about the hinge by `push_angle`, holding the handle turned; the lever and leaf move
    with the hand, so the whole arm may touch them."""
    p, axis = ctx.hinge_axis()
    # Enough of the arc: the share the config asks, or less if the latch edge is already
    # `LATCH_CLEAR` past the strike at the feasible end (the bolt cannot catch again).
    cfg = ctx.config
    clear = LATCH_CLEAR / (ctx.description.width * cfg.push_angle)
    ctx.door_angle = ctx.arc_and_check(
        p,
        axis,
        ctx.config.push_angle,
        deadline,
        "pushing the door (still latched?)",
        ["door_lever", "door_leaf"],
        0.03,
        whole_arm=True,
        min_fraction=min(cfg.min_push_fraction, clear),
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
    ),
    steps={
        S.PREPARING: approach.prepare,
        S.APPROACHING: approach.approach,
        S.PREGRASPING: handle.pregrasp,
        S.GRASPING: handle.grasp,
        S.TURNING_HANDLE: handle.turn_handle,
        S.PUSHING_DOOR: push_door,
        S.RELEASING: handle.release,
        S.ARM_FORWARD: through.arm_forward,
        S.DRIVING_THROUGH: through.drive_through,
    },
    summary="push door, lever: grasp, turn, push a little, release, arm in front, drive through",
)
