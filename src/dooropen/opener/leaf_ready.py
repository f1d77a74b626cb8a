"""The ready pose before an ajar leaf, clear of its lever where the base will stand.

`leaf.LEAF_READY` puts the closed hand about 0.65 m ahead of the base at 0.82-0.99 m, about
0.1 m short of the closed leaf at the optimal pose (doorway-centred, the grip `reach` ahead).
A lever sticks out about 6 cm from the leaf toward the robot, from the latch edge toward the
hinge: on a doorway narrower than about 0.81 m its free end is in front of the hand, and at
0.8-1.0 m high it is at the hand's height. The base then drove the fingers against it (the
ground truth: 0-0.8 mm apart; 2-4 mm into it as perceived) and the move to the front, which
may not touch the lever, was refused from the start (`INVALID_START ... finger-door_lever`:
soak episodes 13, 28 and 199, unlatched push levers 0.76-0.79 m wide, handles at 0.93-0.95 m).

The lever's pose is known before the arm moves (the detector's handle frame) and so is where
the base will stand, so the ready pose is chosen then: `LEAF_READY` if its hand is
`READY_CLEARANCE` clear of the lever as seen from the optimal pose, else the hand lowered
(the shoulder lifted down: it then comes forward below the lever, where the front goal is
lowered too, `front_height.below_lever`), else drawn back (the elbow flexed), a step at a time.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator

import numpy as np
import pinocchio as pin

from dooropen.collision.obstacles import Obstacle
from dooropen.opener.approach import MIRROR, working_side
from dooropen.opener.context import OpenerContext

__all__ = ["READY_CLEARANCE", "lever_at_optimal_pose", "ready_candidates", "ready_clear_of_lever"]

log = logging.getLogger(__name__)

#: The hand's collision boxes keep this far from the lever as perceived [m] (the lever's
#: pose is known to 1-2 cm; the base stops within 3 cm of the optimal pose).
READY_CLEARANCE = 0.03
#: Shoulder-lift steps lowering the hand [rad] and how many at most (the hand about 0.17 m
#: lower at the last) ...
LOWER_STEP, LOWER_STEPS = 0.05, 6
#: ... then elbow-flex steps drawing it back [rad] and how many at most (about 0.12 m back).
BACK_STEP, BACK_STEPS = 0.05, 6
#: The joints stepped (their places in an arm's joint group).
SHOULDER_LIFT, ELBOW_FLEX = 1, 3


def lever_at_optimal_pose(ctx: OpenerContext) -> Obstacle | None:
    """The lever as perceived, in base_footprint with the base at the optimal pose (as
    `approach.approach` drives to it: the grip `reach` ahead, on the doorway's centre line or
    `ctx.approach_y`, facing the door); None if the world has no lever."""
    lever = next((o for o in ctx.world.obstacles if o.name == "door_lever"), None)
    if lever is None:
        return None
    T_doors_lever = ctx.T_base("doors").inverse() * lever.T_base
    grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
    y = ctx.doorway_centre_y() if ctx.approach_y is None else ctx.approach_y
    T_doors_base = pin.SE3(np.eye(3), np.array([float(grip[0]) - ctx.config.reach, y, 0.0]))
    return Obstacle(lever.name, lever.shape, T_doors_base.actInv(T_doors_lever), lever.size)


def ready_candidates(ready: np.ndarray) -> Iterator[np.ndarray]:
    """`ready` (an arm's joint goal), then lowered step by step, then drawn back."""
    yield ready.copy()
    for k in range(1, LOWER_STEPS + 1):
        out = ready.copy()
        out[SHOULDER_LIFT] += k * LOWER_STEP
        yield out
    for k in range(1, BACK_STEPS + 1):
        out = ready.copy()
        out[ELBOW_FLEX] -= k * BACK_STEP
        yield out


def ready_clear_of_lever(ctx: OpenerContext, ready: np.ndarray) -> np.ndarray:
    """The first of `ready_candidates(ready)` (a left arm's joint goal, mirrored for the
    right; returned the same way) whose working arm is `READY_CLEARANCE` clear of the lever
    as seen from the optimal pose (`lever_at_optimal_pose`); `ready` if none is or there is
    no lever."""
    lever = lever_at_optimal_pose(ctx)
    if lever is None:
        return ready
    side = working_side(ctx)
    group = f"{side}_arm"
    mirror = np.ones(len(ready)) if side == "left" else MIRROR
    r, half = lever.size
    grown = Obstacle(
        lever.name, lever.shape, lever.T_base, (r + READY_CLEARANCE, half + READY_CLEARANCE)
    )
    world = ctx.world
    nominal = world.obstacles
    checker = world.group_checker(group)
    q = ctx.q_full()
    try:
        world.set_obstacles([grown])
        checker.set_fixed(q)
        for k, cand in enumerate(ready_candidates(ready)):
            hits = [p for p in checker.collisions(cand * mirror) if lever.name in p]
            if not hits:
                if k:
                    log.info("ready before the leaf: %s, clear of the lever", np.round(cand, 2))
                return cand
    finally:
        world.set_obstacles(nominal)
    log.info("ready before the leaf: no candidate clear of the lever")
    return ready
