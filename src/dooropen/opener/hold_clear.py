"""The base behind the swinging leaf while the hand holds the handle (`hold.drive_holding`):
how far the base may advance along the door's normal at a door angle without its front
corners or the idle arm's joints meeting the leaf (`base_advance`), the robot's points that
counts (`robot_points`), and the largest angle to which the base follows the grip unhindered
(`free_angle`): the hold ends there, not with the base pinned behind the leaf.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.kinematics import Configuration
from dooropen.opener.context import OpenerContext

__all__ = [
    "ARM_RADIUS",
    "BASE_HALF_LENGTH",
    "BASE_HALF_WIDTH",
    "LEAF_MARGIN",
    "LEAF_THICKNESS",
    "base_advance",
    "context_points",
    "free_angle",
    "robot_points",
]

BASE_HALF_WIDTH = 0.335  # PR2 base footprint [m]
BASE_HALF_LENGTH = 0.335
LEAF_MARGIN = 0.08  # the base's front corner stays this far behind the leaf's face [m]
LEAF_THICKNESS = 0.04  # the leaf's assumed thickness (not in the description) [m]
ARM_RADIUS = 0.08  # half the thickness of an arm's link [m]
#: `free_angle` looks at door angles this far apart [rad] ...
FREE_STEP = 0.005
#: ... for the base held back behind the leaf by more than this [m].
FREE_TOL = 1e-4


def base_advance(theta: float, radius: float, points: np.ndarray) -> float:
    """How far the base may advance along the door's normal at door angle `theta` [m].

    Args:
        theta: Door angle [rad].
        radius: Distance of the grip from the hinge axis [m].
        points: (n, 2) points of the robot that must stay behind the swinging leaf: for each,
            its distance from the closed leaf's robot face along the door's normal (before
            it: > 0) and its distance from the hinge along the doorway [m].
    """
    follow = radius * math.sin(theta)
    t = math.tan(min(theta, 1.4))
    clear = float(np.min(points[:, 0] + np.maximum(points[:, 1], 0.0) * t)) - LEAF_MARGIN
    return max(0.0, min(follow, clear))


def context_points(ctx: OpenerContext, T_bd: pin.SE3) -> np.ndarray:
    """The base's front corners and the idle arm's joints as `base_advance` points."""
    return robot_points(Configuration(ctx.robot, ctx.q_full()), ctx.side, T_bd)


def free_angle(theta_end: float, radius: float, advance: Callable[[float], float]) -> float:
    """The largest door angle up to `theta_end` [rad] to which the base follows the grip
    unhindered: `advance` (the base's advance at an angle [m], `base_advance`) is the whole
    r·sin θ the grip advanced at every angle up to it, nothing of the robot held back behind
    the leaf (`FREE_STEP` apart)."""
    out = 0.0
    for th in np.arange(FREE_STEP, theta_end + 0.5 * FREE_STEP, FREE_STEP):
        th = min(float(th), theta_end)
        if advance(th) < radius * math.sin(th) - FREE_TOL:
            break
        out = th
    return out


def robot_points(conf: Configuration, side: str, T_bd: pin.SE3) -> np.ndarray:
    """The base's front corners and the idle arm's joints (the working arm on `side`, the
    robot at `conf`, `doors` at `T_bd` in base_footprint) as `base_advance` points."""
    other = "r" if side == "left" else "l"
    pts = [np.array([BASE_HALF_LENGTH, s * BASE_HALF_WIDTH, 0.0]) for s in (-1.0, 1.0)]
    pts += [
        conf.T_base_frame(f"{other}_{n}").translation + np.array([ARM_RADIUS, 0.0, 0.0])
        for n in ("elbow_flex_link", "wrist_flex_link", "gripper_tool_frame")
    ]
    T_db = T_bd.inverse()
    out = []
    for p in pts:
        q = T_db.act(p)
        out.append((-LEAF_THICKNESS - float(q[0]), abs(float(q[1])) - (ARM_RADIUS if p[2] else 0)))
    return np.array(out)
