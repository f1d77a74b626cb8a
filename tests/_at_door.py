"""An opener context before a door, its world built from the detector's (noise-free) frames."""

from __future__ import annotations

import numpy as np

from dooropen import DoorSpec, FrameTree, RobotModel
from dooropen.backend import MuJoCoBackend
from dooropen.detector import DoorDetector
from dooropen.opener import OpenerConfig
from dooropen.opener.context import OpenerContext


def context_at(door: DoorSpec, start: tuple[float, float, float] | None = None) -> OpenerContext:
    """The `fast` context with the base at `start` (default: the optimal pose, as
    `approach.approach` drives to it: the grip `reach` ahead, on the doorway's centre line,
    facing the door), the left arm working."""
    cfg = OpenerConfig.for_profile("fast")
    sim = MuJoCoBackend(door, start=start or (-1.0, 0.0, 0.0))
    tree = FrameTree()
    ctx = OpenerContext(sim, tree, cfg, RobotModel())
    ctx.desc, ctx.side = DoorDetector(sim, door).detect(tree), "left"
    if start is None:  # from (-1, 0) facing +x to the optimal pose
        T_bd = ctx.T_base("doors")
        grip = tree.lookup_transform("doors", "handle_grip").translation
        goal = T_bd.act(np.array([float(grip[0]) - cfg.reach, ctx.doorway_centre_y(), 0.0]))
        return context_at(door, start=(-1.0 + float(goal[0]), float(goal[1]), 0.0))
    ctx.refresh_world()
    return ctx
