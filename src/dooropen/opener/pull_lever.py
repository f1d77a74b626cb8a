"""Pull door with a lever (or a knob): unlatch, pull it ajar, take its edge, swing it wide, pass.

Grasp the handle and turn it (the shared steps), pull the leaf ajar along the hinge arc with
the handle held turned, turn the handle back and let go (`handle.release`), take the leaf's
latch edge in the hand through the gap beside it (`pull.hook_edge`), swing the leaf past 90°
with the arm and the base moving as one (`swing.swing_door`: the base backs away from the
leaf's sweep towards the hinge side), let go and fold the arm, and drive past the leaf's back
face through the doorway (`pull_through`).
"""

from __future__ import annotations

from dooropen.opener import approach, handle, pull, pull_through, swing
from dooropen.opener.config import State
from dooropen.opener.strategy import Strategy, along

__all__ = ["PULL_LEVER"]

S = State

SEQUENCE = (
    S.PREPARING,
    S.APPROACHING,
    S.PREGRASPING,
    S.GRASPING,
    S.TURNING_HANDLE,
    S.PULLING_DOOR,
    S.RELEASING,
    S.HOOKING_EDGE,
    S.SWINGING_DOOR,
    S.LETTING_GO,
    S.DRIVING_THROUGH,
)

PULL_LEVER = Strategy(
    name="pull_lever",
    sequence=SEQUENCE,
    table=(
        *along(SEQUENCE),
        ("retry", S.GRASPING, S.PREGRASPING),  # fingers closed on nothing: back off, again
        ("retry", S.SWINGING_DOOR, S.HOOKING_EDGE),  # the arm's reach ends: take it again
        ("retry", S.TURNING_HANDLE, S.PREGRASPING),  # lost the lever: grasp it again by touch
    ),
    steps={
        S.PREPARING: approach.prepare,
        S.APPROACHING: approach.approach,
        S.PREGRASPING: handle.pregrasp,
        S.GRASPING: handle.grasp,
        S.TURNING_HANDLE: handle.turn_handle,
        S.PULLING_DOOR: pull.pull_door,
        S.RELEASING: pull.release_handle,
        S.HOOKING_EDGE: pull.hook_edge,
        S.SWINGING_DOOR: swing.swing_door,
        S.LETTING_GO: pull_through.let_go,
        S.DRIVING_THROUGH: pull_through.pass_leaf,
    },
    summary="pull door: grasp, turn, pull ajar, release, take the leaf's edge, swing it wide "
    "with arm and base, let go, drive past the leaf",
)
