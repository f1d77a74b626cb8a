"""Pull door that is not latched (the bolt held back): no handle to turn.

The handle is only a grip: grasp it and pull the leaf ajar along the hinge arc without turning
it, let go, take the leaf's latch edge through the gap, swing it wide with arm and base, let go
and drive past the leaf (the steps of `pull_lever` without the turn).
"""

from __future__ import annotations

from dooropen.opener import approach, handle, pull, pull_through, swing
from dooropen.opener.config import State
from dooropen.opener.strategy import Strategy, along

__all__ = ["PULL_AJAR"]

S = State

SEQUENCE = (
    S.PREPARING,
    S.APPROACHING,
    S.PREGRASPING,
    S.GRASPING,
    S.PULLING_DOOR,
    S.RELEASING,
    S.HOOKING_EDGE,
    S.SWINGING_DOOR,
    S.LETTING_GO,
    S.DRIVING_THROUGH,
)

PULL_AJAR = Strategy(
    name="pull_ajar",
    sequence=SEQUENCE,
    table=(
        *along(SEQUENCE),
        ("retry", S.GRASPING, S.PREGRASPING),  # fingers closed on nothing: back off, again
        ("retry", S.SWINGING_DOOR, S.HOOKING_EDGE),  # the arm's reach ends: take it again
    ),
    steps={
        S.PREPARING: approach.prepare,
        S.APPROACHING: approach.approach,
        S.PREGRASPING: handle.pregrasp,
        S.GRASPING: handle.grasp,
        S.PULLING_DOOR: pull.pull_door,
        S.RELEASING: pull.release_handle,
        S.HOOKING_EDGE: pull.hook_edge,
        S.SWINGING_DOOR: swing.swing_door,
        S.LETTING_GO: pull_through.let_go,
        S.DRIVING_THROUGH: pull_through.pass_leaf,
    },
    summary="unlatched pull door: grasp the handle, pull ajar unturned, release, take the "
    "leaf's edge, swing it wide with arm and base, let go, drive past the leaf",
)
