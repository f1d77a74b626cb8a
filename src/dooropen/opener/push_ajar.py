"""Push door that is not latched (ajar, or closed with the bolt held back).

There is no handle to turn: after preparing the arms and reaching the optimal pose, the arm
comes to the front and meets the leaf on the way, its speed toward the leaf capped where it
meets it (`leaf.arm_onto_leaf`); the base
drives through as soon as the hand is on the leaf, and the hand, then the base, push it open
the rest of the way.
"""

from __future__ import annotations

from dooropen.opener import approach, leaf, through
from dooropen.opener.config import State
from dooropen.opener.strategy import Strategy, along

__all__ = ["PUSH_AJAR"]

S = State

SEQUENCE = (S.PREPARING, S.APPROACHING, S.ARM_FORWARD, S.DRIVING_THROUGH)

PUSH_AJAR = Strategy(
    name="push_ajar",
    sequence=SEQUENCE,
    table=along(SEQUENCE),
    steps={
        S.PREPARING: leaf.prepare_for_leaf,
        S.APPROACHING: approach.approach,
        S.ARM_FORWARD: leaf.arm_onto_leaf,
        S.DRIVING_THROUGH: through.drive_through,
    },
    summary="unlatched push door: arm in front onto the leaf, drive through pushing it",
)
