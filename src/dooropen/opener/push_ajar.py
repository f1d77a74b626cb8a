"""Push door that is not latched (ajar, or closed with the bolt held back).

There is no handle to turn: after preparing the arms and reaching the optimal pose, the closed
hand pushes the leaf open along the hinge arc (below the handle), backs off, the arm goes to
the front and the base drives through; the arm, then the base, push the leaf the rest of the
way.
"""

from __future__ import annotations

from dooropen.opener import approach, leaf, through
from dooropen.opener.config import State
from dooropen.opener.strategy import Strategy, along

__all__ = ["PUSH_AJAR"]

S = State

SEQUENCE = (S.PREPARING, S.APPROACHING, S.PUSHING_LEAF, S.ARM_FORWARD, S.DRIVING_THROUGH)

PUSH_AJAR = Strategy(
    name="push_ajar",
    sequence=SEQUENCE,
    table=along(SEQUENCE),
    steps={
        S.PREPARING: approach.prepare,
        S.APPROACHING: approach.approach,
        S.PUSHING_LEAF: leaf.push_leaf,
        S.ARM_FORWARD: through.arm_forward,
        S.DRIVING_THROUGH: through.drive_through,
    },
    summary="unlatched push door: push the leaf with the hand, arm in front, drive through",
)
