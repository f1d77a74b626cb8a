"""Push door, latched, the hand kept on the handle while the base drives forward.

Grasp the handle and turn it as the thesis did; then the base drives forward while the hand
keeps the handle turned and the arm follows the door's arc (`hold.drive_holding`) until the
door is `hold_angle` open; let go (the lever springs back), put the arm in front and drive
through: the arm and the base push the leaf the rest of the way (`arm_forward_held`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from dooropen.opener import approach, handle, hold, leaf, letting_go, through, turn
from dooropen.opener.config import State
from dooropen.opener.context import OpenerContext
from dooropen.opener.strategy import Strategy, along

__all__ = [
    "PUSH_HOLD",
    "arm_forward_held",
    "pregrasp_from_optimal",
    "prepare_at_pregrasp",
    "turn_to_hold",
]

S = State


def pregrasp_from_optimal(ctx: OpenerContext) -> pin.SE3:
    """The upright pre-grasp tool pose (`handle.grasp_pose` at `-pregrasp_distance`) as seen
    from the optimal pose the approach drives to [base_footprint there], by the frames now."""
    T_bd = ctx.T_base("doors")
    here = T_bd.actInv(np.zeros(3))  # the base's origin in doors (its height kept)
    grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
    y = ctx.doorway_centre_y() if ctx.approach_y is None else ctx.approach_y
    opt = np.array([float(grip[0]) - ctx.config.reach, y, float(here[2])])
    x, up = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    p = grip - opt + (-ctx.config.pregrasp_distance - 0.004) * x  # as `grasp_pose`
    return pin.SE3(np.column_stack([x, up, np.cross(x, up)]), p)


def prepare_at_pregrasp(ctx: OpenerContext, deadline: float) -> str:
    """`approach.prepare` (elbow in) with the working arm's ready pose the pre-grasp as seen
    from the optimal pose: the arm is there when the base arrives (while it drives when the
    wall stays out of reach), and the pre-grasp at the optimal pose only corrects it by what
    the last looks moved the handle. The base passes the staging pose while the arm still
    moves once the rest of its motion reaches no farther than the pre-grasp (`early`)."""
    return approach.prepare(ctx, deadline, elbow_in=True, tool=pregrasp_from_optimal, early=True)


def turn_to_hold(ctx: OpenerContext, deadline: float) -> str:
    """`handle.turn_handle` ended as soon as the hand is within `turn.CAUGHT_UP` of the arc's
    end: the hold's servo takes the arm over from the turn's last command (`turn.take_over`),
    so the hand goes on catching up with the turn's end (0.04-0.07 rad behind it after a 1 s
    turn) while the hold sets off, instead of the base waiting `turn.SETTLE` for it. The bolt
    is clear by then (0.58-0.61 rad of the matrix' 0.65 rad turns, the bolt free at 0.50), and
    the hold feels it if not (`hold.drive_holding`: `still latched`)."""
    return handle.turn_handle(ctx, deadline, caught_up=turn.CAUGHT_UP)


def arm_forward_held(ctx: OpenerContext, deadline: float) -> str:
    """The arm to the front after holding the handle.

    After a whole hold the base rolls on (`ctx.rolling`) beside a leaf the hand opened
    `hold_angle`, and the arm comes forward at full speed (`through.arm_forward`): on the 16
    held episodes of `benchmarks/push_hold.py`'s cells (n 2) the wrist read at most 124 N
    while it did, against 600-1150 N when a released arm met a leaf opened 0.12 rad head-on.
    A hold cut short (the handle lost once the leaf was ajar: the base stopped, the leaf
    perhaps only `hold.AJAR_ENOUGH` open) goes on as releasing first, the hand moving toward
    the leaf at `leaf.CONTACT_SPEED` at most where it meets it (`leaf.arm_forward_released`).
    """
    if ctx.rolling is None:
        return leaf.arm_forward_released(ctx, deadline)
    return through.arm_forward(ctx, deadline)


SEQUENCE = (
    S.PREPARING,
    S.APPROACHING,
    S.PREGRASPING,
    S.GRASPING,
    S.TURNING_HANDLE,
    S.DRIVING_HOLDING,
    S.RELEASING,
    S.ARM_FORWARD,
    S.DRIVING_THROUGH,
)

PUSH_HOLD = Strategy(
    name="push_hold",
    sequence=SEQUENCE,
    table=(
        *along(SEQUENCE),
        ("retry", S.GRASPING, S.PREGRASPING),  # fingers closed on nothing: back off, again
        ("retry", S.TURNING_HANDLE, S.PREGRASPING),  # lost the lever: grasp it again by touch
    ),
    steps={
        S.PREPARING: prepare_at_pregrasp,
        S.APPROACHING: approach.approach,
        S.PREGRASPING: handle.pregrasp,
        S.GRASPING: handle.grasp,
        S.TURNING_HANDLE: turn_to_hold,
        S.DRIVING_HOLDING: hold.drive_holding,
        S.RELEASING: letting_go.let_go,
        S.ARM_FORWARD: arm_forward_held,
        S.DRIVING_THROUGH: through.drive_through,
    },
    summary="push door, latched: grasp, turn, drive forward with the hand on the handle "
    "following the door's arc, let go, arm in front, drive through",
)
