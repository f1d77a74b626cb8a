"""Shared step on the leaf itself (no handle): push it open with the closed hand.

Used where there is no latch to release (ajar doors): the closed gripper's fingertips go to
the leaf's face below the handle, push it open along the hinge arc, and back off, so that the
arm in front and the base find the leaf already swinging away.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from dooropen.opener.context import OpenerContext
from dooropen.opener.handle import grasp_pose

__all__ = ["LEAF_PUSH_ANGLE", "push_leaf"]

LEAF_PUSH_ANGLE = 0.3  # how far the hand pushes the leaf open [rad]
BELOW_HANDLE = 0.15  # contact point below the handle's axis [m]
FINGER_REACH = 0.02  # the fingertips are this far beyond the tool frame along its x [m]


def leaf_pose(ctx: OpenerContext, offset: float) -> pin.SE3:
    """Tool pose with the fingertips `offset` before the leaf's robot face (along the door
    normal), below the handle, in base_footprint."""
    T = grasp_pose(ctx, 0.0)
    x = T.rotation[:, 0]
    T_bd = ctx.T_base("doors")
    standoff = float(
        -ctx.tree.lookup_transform("doors", "handle_grip").translation[0]
    )  # grip to the hinge plane along the normal (push: leaf thickness + standoff)
    thickness = 0.04  # the leaf's (assumed) thickness [m]
    to_face = standoff - thickness
    p = T.translation + (to_face + offset - FINGER_REACH) * x - BELOW_HANDLE * T_bd.rotation[:, 2]
    return pin.SE3(T.rotation, p)


def push_leaf(ctx: OpenerContext, deadline: float) -> str:
    """Closed hand onto the leaf's face below the handle, push it open along the hinge arc,
    back off 0.12 m."""
    cfg = ctx.config
    ctx.flip = False
    ctx.backend.set_gripper(ctx.side, 0.0, cfg.gripper_effort)
    path = ctx.plan_pose(leaf_pose(ctx, -cfg.pregrasp_distance))
    ctx.check_motion(ctx.run_path(path, deadline), "to the leaf")
    touch = ctx.arm_links()
    with ctx.world.allowed(touch, ["door_leaf"]):
        line = ctx.planner().cartesian_line(ctx.q_full(), leaf_pose(ctx, 0.01))
    ctx.run_path(line.path, deadline, duration=cfg.contact_time, tolerance=math.inf)
    p, axis = ctx.hinge_axis()
    ctx.door_angle = ctx.arc_and_check(
        p,
        axis,
        LEAF_PUSH_ANGLE,
        deadline,
        "pushing the leaf",
        ["door_leaf", "door_lever"],
        0.05,
        whole_arm=True,
        min_fraction=cfg.min_push_fraction,
    )
    ctx.refresh_world()
    T = ctx.tool_pose_measured()
    back = pin.SE3(T.rotation, T.translation - 0.12 * np.asarray(T.rotation[:, 0]))
    with ctx.world.allowed(touch, ["door_leaf", "door_lever"]):
        line = ctx.planner().cartesian_line(ctx.q_full(), back)
    ctx.run_path(line.path, deadline, duration=0.6 * cfg.contact_time, tolerance=math.inf)
    return "done"
