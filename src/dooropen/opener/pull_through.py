"""Shared steps after a pull door is swung wide: let go of the edge, and drive past the leaf.

The leaf stands beyond 90° on the hinge side of the doorway, so the base, its arms folded
within its width, passes beside the leaf's back face: first sideways onto the doorway's
centre line (still in front of the leaf's edge), then straight through.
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

__all__ = ["let_go", "pass_leaf"]

log = logging.getLogger(__name__)

#: How far the hand backs off the edge along its fingers after opening [m].
BACK_OFF = 0.12
#: Half the base's length [m] (the PR2's base is 0.668 m square).
HALF_BASE = 0.334
#: Clearance of the base's front from the leaf's edge while it slides sideways in front of
#: it: the folded arms reach about 0.1 m past the base's front [m].
CLEAR_EDGE = 0.35


def clear_x(ctx: OpenerContext) -> float:
    """Where the base's centre is `CLEAR_EDGE` clear of the leaf's edge (x in `doors`) [m]."""
    edge_x = -ctx.description.width * math.sin(min(ctx.door_angle, math.pi / 2))
    return edge_x - HALF_BASE - CLEAR_EDGE


def let_go(ctx: OpenerContext, deadline: float) -> str:
    """Open the hand, slide the fingers off the edge, fold the working arm within the base."""
    b = ctx.backend
    release_edge(ctx, deadline, BACK_OFF)
    # Back away from the edge (not turning) so that the folding arm stays clear of it.
    here = ctx.T_base("doors").inverse().translation
    back = float(here[0]) - clear_x(ctx)
    if back > 0.01:
        ctx.driver.drive(-back, 0.0, deadline=deadline - b.time)
    ctx.refresh_world()
    side: Side = ctx.side
    path = ctx.planner().plan_to_joints(ctx.q_full(), idle_tuck(ctx.robot, side, folded=True))
    ctx.check_motion(ctx.run_path(path, deadline), "folding the working arm")
    return "done"


def pass_leaf(ctx: OpenerContext, deadline: float) -> str:
    """Sideways onto the doorway's centre line, in front of the leaf's edge (its folded arms
    `CLEAR_EDGE` clear of it), then through."""
    here = ctx.T_base("doors").inverse().translation  # the base in doors
    x = min(float(here[0]), clear_x(ctx))
    # Omnidirectional, without turning: a turn would sweep the folded arms into the leaf.
    goal = ctx.T_base("doors").act(np.array([x, ctx.doorway_centre_y(), 0.0]))
    res = ctx.driver.drive(float(goal[0]), float(goal[1]), deadline=deadline - ctx.backend.time)
    if not res.reached:
        raise CheckError(f"onto the doorway's centre line: {res.reason}")
    return drive_through(ctx, deadline)
