"""Shared steps after a pull door is swung wide: let go of the edge, and drive past the leaf.

The leaf stands beyond 90° on the hinge side of the doorway, so the base, its arms folded
within its width, passes beside the leaf's back face: first back, then sideways onto the
doorway's centre line (still in front of the leaf's edge) while the arm folds, then straight
through.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from dooropen.backend.base import Side
from dooropen.opener.approach import idle_tuck
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.swing import release_edge
from dooropen.opener.through import drive_through
from dooropen.planning import time_parameterize

__all__ = ["let_go", "pass_leaf"]

log = logging.getLogger(__name__)

#: How far the hand backs off the edge along its fingers after opening [m].
BACK_OFF = 0.12
#: Half the base's length [m] (the PR2's base is 0.668 m square).
HALF_BASE = 0.334
#: Clearance of the base's front from the leaf's edge while it slides sideways in front of
#: it: the folded arms reach about 0.1 m past the base's front [m].
CLEAR_EDGE = 0.35
#: The folded arm is this close to its goal joint by joint [rad].
FOLDED_TOL = 0.1


def clear_x(ctx: OpenerContext) -> float:
    """Where the base's centre is `CLEAR_EDGE` clear of the leaf's edge (x in `doors`) [m]."""
    edge_x = -ctx.description.width * math.sin(min(ctx.door_angle, math.pi / 2))
    return edge_x - HALF_BASE - CLEAR_EDGE


def let_go(ctx: OpenerContext, deadline: float) -> str:
    """Open the hand and slide the fingers off the edge, back away from it to `CLEAR_EDGE`,
    then fold the working arm within the base while the base slides onto the doorway's centre
    line in front of the edge, without turning.

    The fold is planned where the base stands (clear of the leaf there); the base then only
    slides along the leaf's edge away from it, so the folding arm stays clear of it. The arm
    must be folded before the base drives on.
    """
    b = ctx.backend
    release_edge(ctx, deadline, BACK_OFF)
    # Back away from the edge first (not turning): the folded arm would reach the leaf here.
    here = ctx.T_base("doors").inverse().translation
    back = float(here[0]) - clear_x(ctx)
    if back > 0.01:
        ctx.driver.drive(-back, 0.0, deadline=deadline - b.time)
    ctx.refresh_world()
    side: Side = ctx.side
    path = ctx.planner().plan_to_joints(ctx.q_full(), idle_tuck(ctx.robot, side, folded=True))
    cfg = ctx.config
    traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
    names = list(traj.names)
    b.set_joint_trajectory(names, traj.times.tolist(), traj.positions)
    here = ctx.T_base("doors").inverse().translation  # the base in doors
    x = min(float(here[0]), clear_x(ctx))
    # Omnidirectional, without turning: a turn would sweep the arm into the leaf.
    goal = ctx.T_base("doors").act(np.array([x, ctx.doorway_centre_y(), 0.0]))
    t0 = b.time
    res = ctx.driver.drive(float(goal[0]), float(goal[1]), deadline=deadline - b.time)
    t_drive = b.time
    while not b.trajectory_done(names) and b.time < deadline:
        b.step(10)
    log.info(
        "let go: the arm folds in %.1f s, the base slid %.2f m in %.1f s (waited %.1f s more)",
        traj.duration,
        math.hypot(float(goal[0]), float(goal[1])),
        t_drive - t0,
        b.time - t_drive,
    )
    err = float(np.max(np.abs(b.joint_state().positions(names) - traj.positions[-1])))
    if err > FOLDED_TOL:
        raise CheckError(f"folding the working arm: {err:.2f} rad from the folded pose")
    if not res.reached:
        raise CheckError(f"onto the doorway's centre line: {res.reason}")
    return "done"


def pass_leaf(ctx: OpenerContext, deadline: float) -> str:
    """Drive through past the leaf's back face, the arms folded within the base."""
    return drive_through(ctx, deadline)
