"""Pull doors, the leaf never let go of: two arms and the base take turns holding it.

Works with a door closer (`DoorSpec.closing_spring`) and without one (the robot cannot tell
from the description, so every pull door is opened this way; see `spring` for the steps):
the base stands on the latch side, the hinge-side arm grasps, turns and pulls the handle,
the other arm takes the leaf's edge while the handle is still held, the handle arm lets go,
the edge arm swings the leaf past 90° with the base, the handle arm takes the edge over, the
edge arm lets go, the base drives onto the centre line and into the gap with the hand on the
edge, the leaf is let down onto the base's flank and rests there while the base drives
through. The default for pull doors (`OpenerConfig.pull_prop`; `pull_lever` without it).

Measured on the coverage matrix's pull cells (σ 1 cm / 0.02 rad noise, widths 0.8–1.2 m, the
thesis' start poses; 2026-12-15, see docs/benchmarks.md and `spring` for what still fails).
"""

from __future__ import annotations

from dooropen.opener import gap, handle, pull_through, spring
from dooropen.opener.config import State
from dooropen.opener.strategy import Strategy, along

__all__ = ["PULL_SPRING", "PULL_SPRING_AJAR"]

S = State

SEQUENCE = (
    S.PREPARING,
    S.APPROACHING,
    S.PREGRASPING,
    S.GRASPING,
    S.TURNING_HANDLE,
    S.PULLING_DOOR,
    S.HOOKING_EDGE,
    S.RELEASING,
    S.SWINGING_DOOR,
    S.HANDING_OVER,
    S.ENTERING_GAP,
    S.DRIVING_THROUGH,
)
AJAR = tuple(s for s in SEQUENCE if s is not S.TURNING_HANDLE)

STEPS = {
    S.PREPARING: spring.prepare_spring,
    S.APPROACHING: spring.approach_latch_side,
    S.PREGRASPING: handle.pregrasp,
    S.GRASPING: handle.grasp,
    S.TURNING_HANDLE: handle.turn_handle,
    S.PULLING_DOOR: spring.pull_gap,
    S.HOOKING_EDGE: spring.hook_edge_other,
    S.RELEASING: spring.release_handle_arm,
    S.SWINGING_DOOR: spring.swing_wide,
    S.HANDING_OVER: spring.hand_over_edge,
    S.ENTERING_GAP: gap.land_leaf,
    S.DRIVING_THROUGH: pull_through.pass_leaf,
}

PULL_SPRING = Strategy(
    name="pull_spring",
    sequence=SEQUENCE,
    table=(
        *along(SEQUENCE),
        ("retry", S.GRASPING, S.PREGRASPING),  # fingers closed on nothing: back off, again
        ("retry", S.TURNING_HANDLE, S.PREGRASPING),  # lost the lever: grasp it again by touch
    ),
    steps={s: STEPS[s] for s in SEQUENCE},
    summary="pull door (closer or not): from the latch side the hinge-side arm grasps, turns "
    "and pulls the handle, the other arm takes the edge, the handle let go, the leaf swung "
    "wide with arm and base, the edge taken over by the first arm, the base into the gap, "
    "the leaf let down onto the base's flank, and the base drives through with it resting "
    "on it",
)

PULL_SPRING_AJAR = Strategy(
    name="pull_spring_ajar",
    sequence=AJAR,
    table=(
        *along(AJAR),
        ("retry", S.GRASPING, S.PREGRASPING),  # fingers closed on nothing: back off, again
    ),
    steps={s: STEPS[s] for s in AJAR},
    summary="unlatched pull door (closer or not): as `pull_spring` without turning the handle",
)
