"""Shared step on the leaf itself (no handle): push it open with the closed hand.

Used where there is no latch to release (ajar doors): the closed gripper's fingertips go to
the leaf's face below the handle, push it open along the hinge arc, and back off, so that the
arm in front and the base find the leaf already swinging away.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from dooropen.messages import PushPull
from dooropen.opener.context import OpenerContext

__all__ = ["LEAF_PUSH_ANGLE", "push_leaf"]

LEAF_PUSH_ANGLE = 0.3  # how far the hand pushes the leaf open [rad]
LEAF_MIN_ANGLE = 0.1  # enough for the arm in front to meet the leaf's face [rad]
BELOW_HANDLE = 0.15  # contact point below the handle's axis [m]
FROM_LATCH_EDGE = 0.25  # contact point in from the leaf's latch edge [m]
LEAF_THICKNESS = 0.04  # the leaf's assumed thickness (not in the description) [m]
FINGER_REACH = 0.02  # the fingertips are this far beyond the tool frame along its x [m]


def leaf_pose(ctx: OpenerContext, offset: float) -> pin.SE3:
    """Tool pose with the fingertips `offset` before the leaf's robot face (along the door
    normal), `FROM_LATCH_EDGE` in from the latch edge and `BELOW_HANDLE` below the handle, in
    base_footprint."""
    grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
    side = 1.0 if grip[1] > 0 else -1.0  # the leaf runs from the hinge toward the handle
    # The leaf's face: the handle's grip sits `standoff` before it; the lever's bar (or the
    # knob's axis) is at the grip, the leaf (assumed 4 cm thick) behind the hinge plane.
    face_x = -LEAF_THICKNESS if ctx.description.push_pull is PushPull.PUSH else 0.0
    y = side * max(ctx.description.width - FROM_LATCH_EDGE, 0.3)
    p_doors = np.array([face_x + offset - FINGER_REACH, y, grip[2] - BELOW_HANDLE])
    T_bd = ctx.T_base("doors")
    x = T_bd.rotation[:, 0]
    yv = T_bd.rotation[:, 2]
    R = np.column_stack([x, yv, np.cross(x, yv)])
    return pin.SE3(R, T_bd.act(p_doors))


def push_leaf(ctx: OpenerContext, deadline: float) -> str:
    """Closed hand onto the leaf's face below the handle, push it open along the hinge arc,
    back off 0.12 m."""
    cfg = ctx.config
    ctx.backend.set_gripper(ctx.side, 0.0, cfg.gripper_effort)
    path = ctx.plan_pose(leaf_pose(ctx, -cfg.pregrasp_distance))
    ctx.check_motion(ctx.run_path(path, deadline), "to the leaf")
    touch = ctx.arm_links()
    with ctx.world.allowed(touch, ["door_leaf"]):
        line = ctx.planner().cartesian_line(ctx.q_full(), leaf_pose(ctx, 0.01))
    ctx.run_path(line.path, deadline, duration=cfg.contact_time, tolerance=math.inf)
    p, axis = ctx.hinge_axis()
    # As far as the arm can follow the leaf (wide doors take it out of reach), at least
    # `LEAF_MIN_ANGLE`: the arm in front and the base push it the rest of the way.
    ctx.door_angle = ctx.arc_and_check(
        p,
        axis,
        LEAF_PUSH_ANGLE,
        deadline,
        "pushing the leaf",
        ["door_leaf", "door_lever"],
        0.05,
        whole_arm=True,
        min_fraction=LEAF_MIN_ANGLE / LEAF_PUSH_ANGLE,
    )
    ctx.refresh_world()
    T = ctx.tool_pose_measured()
    back = pin.SE3(T.rotation, T.translation - 0.12 * np.asarray(T.rotation[:, 0]))
    with ctx.world.allowed(touch, ["door_leaf", "door_lever"]):
        line = ctx.planner().cartesian_line(ctx.q_full(), back)
    ctx.run_path(line.path, deadline, duration=0.6 * cfg.contact_time, tolerance=math.inf)
    return "done"
