"""Push door, latched, the hand kept on the handle while the base drives forward.

Grasp the handle and turn it as the thesis did; then the base drives forward while the hand
keeps the handle turned and the arm follows the door's arc (`hold.drive_holding`) until the
door is `hold_angle` open; let go (the lever springs back), put the arm in front and drive
through: the arm and the base push the leaf the rest of the way.
"""

from __future__ import annotations

import functools

from dooropen.opener import approach, handle, hold, letting_go, through
from dooropen.opener.config import State
from dooropen.opener.strategy import Strategy, along

__all__ = ["PUSH_HOLD"]

S = State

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
        S.PREPARING: functools.partial(approach.prepare, elbow_in=True),
        S.APPROACHING: approach.approach,
        S.PREGRASPING: handle.pregrasp,
        S.GRASPING: handle.grasp,
        S.TURNING_HANDLE: handle.turn_handle,
        S.DRIVING_HOLDING: hold.drive_holding,
        S.RELEASING: letting_go.let_go,
        S.ARM_FORWARD: through.arm_forward,
        S.DRIVING_THROUGH: through.drive_through,
    },
    summary="push door, latched: grasp, turn, drive forward with the hand on the handle "
    "following the door's arc, let go, arm in front, drive through",
)
