"""How high the hand pushes the leaf in front: below a lever at its height.

`through.front_goal` puts the hand about 0.85 m in front at about 0.9 m (the fingertips at
0.88 m). Pushing the leaf there with a lever at 0.9 m, the hand slid along the leaf into the
bar as the leaf swung open while the base drove, and the bar held the fingertips
(`benchmarks/episode.py`'s `fast` variant door, hinge right, handle at 0.9 m: 46-68 N on the
bar, the shoulder pan 0.16 rad behind at its effort limit: `the arm is blocked`). The lever's
height is known before the arm moves (the detector's handle frame, in the planning world), so
the goal is lowered then, from the geometry: the hand's collision boxes against the bar's.
"""

from __future__ import annotations

import logging

import numpy as np

from dooropen.collision.robot_boxes import robot_collision_boxes
from dooropen.opener.context import OpenerContext

__all__ = ["LEVER_CLEARANCE", "SHOULDER_LIFT_MAX", "SHOULDER_LIFT_STEP", "below_lever"]

log = logging.getLogger(__name__)

#: The hand in front keeps this far below the lever's height [m] (perception of the handle's
#: height: 1-2 cm; the arm sags a little pushing the leaf) ...
LEVER_CLEARANCE = 0.03
#: ... by lifting the shoulder down from `front_goal`'s in steps of this [rad] ...
SHOULDER_LIFT_STEP = 0.05
#: ... to at most this [rad] (the hand about 0.6 m above the floor).
SHOULDER_LIFT_MAX = 0.6


def below_lever(ctx: OpenerContext, goal: np.ndarray, quiet: bool = False) -> np.ndarray:
    """The front `goal` with the shoulder lifted down (`SHOULDER_LIFT_STEP` at a time, up to
    `SHOULDER_LIFT_MAX`) until the hand's collision boxes there are `LEVER_CLEARANCE` below
    the door's lever as perceived, when at `goal` they are within it of the lever's height
    (a lever at 0.9 m: the hand pushing the leaf at that height slid along it into the bar
    as the leaf swung open, and the bar held the fingertips: `the arm is blocked`).

    The lever's height comes from the planning world (the detector's handle frame); the hand
    pushes the leaf lower, which the leaf does not mind. Otherwise `goal` as it is (`quiet`:
    not logged, for a foresight)."""
    lever = next((o for o in ctx.world.obstacles if o.name == "door_lever"), None)
    if lever is None:
        return goal
    z = lever.T_base.translation[2]
    half = abs(lever.T_base.rotation[2, 2]) * lever.size[1] + lever.size[0]  # vertical extent
    low, high = z - half - LEVER_CLEARANCE, z + half + LEVER_CLEARANCE
    q = ctx.q_full()
    p = ctx.side[0]
    boxes = [b for b in robot_collision_boxes() if b.link.startswith(f"{p}_gripper")]

    def hand_z(g: np.ndarray) -> tuple[float, float]:
        conf = ctx.configuration(ctx.robot.with_group(q, ctx.group, g))
        zs = []
        for b in boxes:
            T = conf.T_base_frame(b.link) * b.T_link_box
            zs.extend((T.rotation @ b.corners().T)[2] + T.translation[2])
        return min(zs), max(zs)

    bottom, top0 = hand_z(goal)
    if top0 <= low or bottom >= high:
        return goal
    out = goal.copy()
    while out[1] < SHOULDER_LIFT_MAX - 1e-9:
        out[1] = min(out[1] + SHOULDER_LIFT_STEP, SHOULDER_LIFT_MAX)
        bottom, top = hand_z(out)
        if top <= low:
            if quiet:
                return out
            log.info(
                "arm to the front: the hand %.2f m lower, below the lever at %.2f m",
                float(top0 - top),
                float(z),
            )
            return out
    return goal
