"""Shared steps after the door is open: the arm to the front, and driving through.

Driving through ends well when the base is past the doorway by the required distance inside
the corridor (what the protocol needs), not when it reaches an exact point: the base aims at
`drive_past` and may stop short of it on the swinging leaf.
"""

from __future__ import annotations

import numpy as np

from dooropen.opener.config import CheckError, OpenerConfig
from dooropen.opener.context import OpenerContext
from dooropen.planning import time_parameterize

__all__ = ["arm_forward", "drive_through", "through_problem"]


def arm_forward(ctx: OpenerContext, deadline: float) -> str:
    """Arm straight in front (a joint goal within the base's width); the base starts driving
    once `drive_overlap` of the move is done (the next state drives while the arm moves)."""
    # A joint goal that keeps the whole arm inside the base's width, the hand about 0.85 m
    # in front at 0.9 m: it pushes the leaf as the base drives (an IK pose goal let the
    # elbow stick out sideways into the jamb).
    s = 1.0 if ctx.side == "left" else -1.0
    goal = np.array([-0.05 * s, 0.25, 0.0, -0.5, 0.0, -0.5, 0.0])
    ctx.refresh_world()
    with ctx.world.allowed(ctx.arm_links(), ["door_leaf", "door_lever"]):
        path = ctx.planner().plan_to_joints(ctx.q_full(), goal)
    cfg = ctx.config
    traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
    # The arm's servos follow the trajectory while the driver steps the simulation.
    ctx.backend.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
    lead = ctx.backend.time + (1.0 - cfg.drive_overlap) * traj.duration
    while ctx.backend.time < min(lead, deadline):
        ctx.backend.step(10)
    ctx.arm_goal = (traj.names, traj.positions[-1])
    return "done"


def through_problem(
    x_past: float, y_offset: float, half_width: float, config: OpenerConfig
) -> str | None:
    """Why the base is not through the doorway yet, or None if it is.

    Args:
        x_past: Distance of base_footprint past the doorway's far face [m].
        y_offset: Distance of base_footprint from the doorway's centre line [m].
        half_width: Half the doorway's width [m].
        config: `through_past` and `through_corridor` are the bounds.
    """
    if x_past < config.through_past:
        return f"{config.through_past - x_past:.2f} m short of {config.through_past:.2f} m past"
    if abs(y_offset) > config.through_corridor * half_width:
        return f"{abs(y_offset):.2f} m off the doorway's centre line"
    return None


def base_past_doorway(ctx: OpenerContext) -> tuple[float, float]:
    """The base's position past the doorway's far face and off its centre line [m]
    (in the door frames, from odometry).

    The `doors` frame sits on the hinge axis, on the wall face toward which the door opens:
    for a push door that is the far face, for a pull door the near one (the described wall
    thickness is added).
    """
    p = ctx.T_base("doors").inverse().translation  # base in doors
    wall = 0.0 if ctx.description.push_pull.value == "PUSH" else ctx.description.wall_thickness
    return float(p[0]) - wall, float(p[1]) - ctx.doorway_centre_y()


def drive_through(ctx: OpenerContext, deadline: float) -> str:
    """Drive to `drive_past` beyond the `doors` frame on the doorway's centre line while the
    arm finishes coming forward; the arm and base push the leaf open."""
    # Position only: the base already faces the doorway; a final heading fight against the
    # swinging leaf would only cost time.
    wall = 0.0 if ctx.description.push_pull.value == "PUSH" else ctx.description.wall_thickness
    res = ctx.driver.drive_to_target(
        (ctx.config.drive_past + wall, ctx.doorway_centre_y()),
        frame="doors",
        deadline=deadline - ctx.backend.time,
    )
    names, goal = ctx.arm_goal
    if names:
        err = float(np.max(np.abs(ctx.backend.joint_state().positions(names) - goal)))
        if not ctx.backend.trajectory_done(list(names)) or err > 0.3:
            raise CheckError(f"the arm did not come forward (joint error {err:.2f} rad)")
    if not res.reached:
        x_past, y_off = base_past_doorway(ctx)
        problem = through_problem(x_past, y_off, ctx.description.width / 2, ctx.config)
        if problem is not None:
            raise CheckError(f"blocked while driving through ({res.reason}, {problem})")
    return "done"
