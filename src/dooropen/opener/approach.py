"""Shared steps before the handle: prepare the arms and drive to the optimal pose.

Each step is a function `(ctx, deadline) -> outcome` (`done`, or raises `CheckError`); the
door strategies put them into their transition tables.
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Side
from dooropen.kinematics import TUCK_RIGHT, RobotModel
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.planning import ArmPlanner

__all__ = ["LEFT_IDLE", "MIRROR", "approach", "idle_tuck", "prepare"]

LEFT_IDLE = np.array([0.05, 0.0, 0.0, -1.6, 0.0, -0.4, 0.0])
MIRROR = np.array([-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0])  # left <-> right arm joint values


def idle_tuck(robot: RobotModel, side: Side) -> np.ndarray:
    """Joint goal of the idle arm.

    The right arm takes the SRDF's tuck. The SRDF's left tuck crosses under the right arm and
    puts the left hand under the right shoulder, in the way of a working right arm; an idle
    left arm is instead folded up in front of its own shoulder, within the base's width.
    """
    if side == "right":
        return np.array([TUCK_RIGHT[n] for n in robot.groups["right_arm"]])
    return LEFT_IDLE.copy()


def working_side(ctx: OpenerContext) -> Side:
    """The arm on the handle's side: the one away from the hinge."""
    return "left" if ctx.hinge_right() else "right"


def prepare(ctx: OpenerContext, deadline: float) -> str:
    """Open the working gripper, look at the handle, tuck the other arm, working arm ready."""
    ctx.side = working_side(ctx)
    other: Side = "right" if ctx.side == "left" else "left"
    ctx.backend.set_gripper(ctx.side, 0.08, ctx.config.gripper_effort)
    ctx.look_at(ctx.T_base("handle_grip").translation)
    ctx.refresh_world()
    # The other arm tucked (a joint goal), then the working arm to its ready pose.
    q = ctx.q_full()
    goal = idle_tuck(ctx.robot, other)
    path = ArmPlanner(ctx.robot, ctx.world, f"{other}_arm").plan_to_joints(q, goal)
    ctx.check_motion(ctx.run_path(path, deadline), "tucking the other arm")
    s = 1.0 if ctx.side == "left" else -1.0
    x = np.array([1.0, 0.0, 0.0])
    y = np.array([0.0, 0.0, 1.0])
    T_ready = pin.SE3(np.column_stack([x, y, np.cross(x, y)]), np.array([0.45, 0.3 * s, 1.0]))
    seed = np.array([0.4, 0.1, 0.0, -1.6, 0.0, -0.6, 1.57]) * (1.0 if s > 0 else MIRROR)
    path = ctx.plan_pose(T_ready, seed)
    ctx.check_motion(ctx.run_path(path, deadline), "working arm to its ready pose")
    return "done"


def approach(ctx: OpenerContext, deadline: float) -> str:
    """Drive to the optimal pose: in front of the doorway's centre, the grip `reach` ahead.

    The base faces the door at a staging pose `staging` metres back, so that no turn sweeps
    the arm near the door; the last stretch is straight (omnidirectional, no turning).
    """
    y = ctx.doorway_centre_y()
    # Look again where the door can be in view: at the staging pose (facing it) and at the
    # optimal pose (closest: least noise); a look that moves the goal drives once more.
    for back, look in ((ctx.config.staging, True), (0.0, True), (0.0, False)):
        grip = ctx.tree.lookup_transform("doors", "handle_grip").translation
        x_goal = float(grip[0]) - ctx.config.reach - back
        if back == 0.0 and not look:
            T = ctx.T_base("doors")
            here = T.actInv(np.zeros(3))  # the base's origin in doors
            yaw = math.atan2(T.rotation[0, 1], T.rotation[0, 0])  # base heading in doors
            if abs(here[0] - x_goal) < 0.03 and abs(here[1] - y) < 0.03 and abs(yaw) < 0.03:
                break
        res = ctx.driver.go_to_pose(
            x_goal, y, 0.0, frame="doors", deadline=deadline - ctx.backend.time
        )
        if not res.reached:
            raise CheckError(
                f"did not reach the optimal pose ({res.reason}, {res.position_error:.3f} m)"
            )
        if look:
            ctx.observe(deadline)
    ctx.t_optimal = ctx.backend.time
    ctx.look_at(ctx.T_base("handle_grip").translation)
    ctx.refresh_world()
    return "done"
