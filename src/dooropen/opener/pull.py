"""Shared steps of pull doors: pull the leaf ajar by the handle, take its edge in the hand.

A pull door opens towards the robot, and an arm alone cannot pull a 0.8–1.2 m leaf far: the
hand on the handle runs into the robot's own shoulder after about 0.3 rad. So the leaf is
opened in two phases (Jain & Kemp 2010; Chitta et al. 2010 switch contacts the same way):

1. `pull_door`: the hand holding the turned handle pulls the leaf ajar along the hinge arc
   (the hinge from the `doors` frame, the door angle measured from the hand's path);
2. `hook_edge`: the hand lets go of the handle (`handle.release`), reaches through the gap
   beside the leaf's latch edge and takes the edge between its fingers, the fingers along the
   leaf towards the hinge and closing across its faces, below the handle and the bolt. From
   then on the leaf cannot swing away from (or back against) the hand; `swing.swing_door`
   carries it wide open with the base.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pinocchio as pin

from dooropen.collision import CollisionWorld
from dooropen.messages import RotDir
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.planning import PlanningError

__all__ = [
    "EDGE_IN",
    "PULL_ANGLE",
    "edge_grasp_pose",
    "hinge_in_doors",
    "hook_edge",
    "measured_door_angle",
    "pull_door",
]

log = logging.getLogger(__name__)

#: How far the hand pulls the leaf by its handle before switching to the edge [rad].
PULL_ANGLE = 0.34
#: Shortest pull accepted: the gap beside the latch edge must take the fingers [rad].
MIN_PULL_ANGLE = 0.22
#: The pads' centre this far in from the leaf's latch edge [m].
EDGE_IN = 0.016
#: The hand takes the edge this far below the handle's axis (clear of the bolt and rose) [m].
BELOW_HANDLE = 0.2
#: The pre-hook pose: the fingertips this far beyond the edge, along the leaf's plane [m].
HOOK_OUT = 0.1
GAP = 0.003  # the leaf's gap to the jamb (the description has no such field) [m]


def _axis_doors(ctx: OpenerContext) -> np.ndarray:
    """The hinge axis (positive opens) in `doors`."""
    sign = -1.0 if ctx.description.rot_dir is RotDir.CLOCKWISE else 1.0
    return np.array([0.0, 0.0, sign])


def hinge_in_doors(ctx: OpenerContext) -> tuple[np.ndarray, float]:
    """The hinge axis in `doors` (positive opens), and the side `sy` towards which the leaf
    runs from its hinge (+1: towards +y, a hinge on the right)."""
    return _axis_doors(ctx), (1.0 if ctx.hinge_right() else -1.0)


def measured_door_angle(ctx: OpenerContext, start: np.ndarray, now: np.ndarray) -> float:
    """The angle [rad] about the hinge axis from `start` to `now` (points in base_footprint)."""
    p, k = ctx.hinge_axis()
    a, b = start - p, now - p
    a, b = a - (a @ k) * k, b - (b @ k) * k
    return math.atan2(float(np.cross(a, b) @ k), float(a @ b))


def pull_door(ctx: OpenerContext, deadline: float) -> str:
    """Pull the leaf ajar by `PULL_ANGLE` along the hinge arc with the handle held turned (at
    least `MIN_PULL_ANGLE`: the bolt is far past the strike and the fingers fit the gap)."""
    p, axis = ctx.hinge_axis()
    start = ctx.tool_pose_measured().translation
    ctx.arc_and_check(
        p,
        axis,
        PULL_ANGLE,
        deadline,
        "pulling the door (still latched?)",
        ["door_lever", "door_leaf"],
        0.04,
        whole_arm=True,
        min_fraction=MIN_PULL_ANGLE / PULL_ANGLE,
    )
    # What the hand did to the leaf, from the encoders (not what was planned).
    ctx.door_angle = measured_door_angle(ctx, start, ctx.tool_pose_measured().translation)
    ctx.holding("pulling the door")
    if ctx.door_angle < 0.8 * MIN_PULL_ANGLE:
        raise CheckError(f"pulling the door: it opened only {ctx.door_angle:.2f} rad")
    log.info("pulled the door to %.3f rad", ctx.door_angle)
    return "done"


def edge_grasp_pose(ctx: OpenerContext, angle: float, out: float = 0.0, flip: bool = False):
    """Tool pose taking the latch edge at door angle `angle` [rad], in base_footprint.

    The tool's x (the fingers) runs along the leaf towards the hinge, its y (closing) across
    the leaf's faces towards the back face, so z is up for a hinge on the right and down for
    one on the left (the two arms mirror each other; `flip` rolls it half a turn). The pads'
    centre is `EDGE_IN` in from the edge (only the fingertips reach over the leaf: the
    proximal fingers are closer together than a leaf is thick) at mid-thickness,
    `BELOW_HANDLE` below the handle; `out` moves it beyond the edge [m].
    """
    d = ctx.description
    k, sy = hinge_in_doors(ctx)
    grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
    s = d.width - GAP - EDGE_IN + out  # along the leaf from the hinge [m]
    p = np.array([d.leaf_thickness / 2, sy * s, float(grip[2]) - BELOW_HANDLE])
    x = np.array([0.0, -sy, 0.0])
    y = np.array([1.0, 0.0, 0.0]) * (-1.0 if flip else 1.0)
    R_leaf = pin.AngleAxis(angle, k).matrix()
    R = R_leaf @ np.column_stack([x, y, np.cross(x, y)])
    T_bd = ctx.T_base("doors")
    return T_bd * pin.SE3(R, R_leaf @ p)


def hook_edge(ctx: OpenerContext, deadline: float) -> str:
    """Reach through the gap beside the latch edge and take the edge between the fingers."""
    cfg = ctx.config
    ctx.backend.set_gripper(ctx.side, 0.09, cfg.gripper_effort)
    ctx.refresh_world()
    path = None
    for flip in (False, True):
        try:
            path = ctx.plan_pose(edge_grasp_pose(ctx, ctx.door_angle, HOOK_OUT, flip))
            ctx.flip = flip
            break
        except PlanningError as exc:
            if flip:
                raise
            log.info("pre-hook with z up failed (%s); trying it down", exc)
    assert path is not None
    ctx.check_motion(ctx.run_path(path, deadline), "to the leaf's edge")
    touch = CollisionWorld.GRIPPER_LINKS[ctx.side]
    with ctx.world.allowed(touch, ["door_leaf"]):
        line = ctx.planner().cartesian_line(
            ctx.q_full(), edge_grasp_pose(ctx, ctx.door_angle, 0.0, ctx.flip)
        )
    if line.fraction < 0.999:
        raise CheckError(f"onto the leaf's edge: blocked at {line.fraction:.0%} ({line.reason})")
    ctx.run_path(line.path, deadline, duration=cfg.contact_time, tolerance=math.inf)
    ctx.backend.set_gripper(ctx.side, -0.01, cfg.gripper_effort)
    ctx.wait(0.4, deadline)
    gs = ctx.backend.gripper_state(ctx.side)
    thick = ctx.description.leaf_thickness
    if not (gs.in_contact and abs(gs.gap - thick) < 0.015):
        raise CheckError(
            f"taking the leaf's edge: not held (gap {gs.gap * 1000:.0f} mm for a "
            f"{thick * 1000:.0f} mm leaf, pads {gs.finger_forces[0]:.0f}/"
            f"{gs.finger_forces[1]:.0f} N)"
        )
    return "done"
