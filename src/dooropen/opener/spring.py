"""Steps of a pull door with a closer: the leaf is never let go of, its contacts overlap.

A closer (`DoorSpec.closing_spring`, 1–10 N·m/rad) shuts a pull door as soon as nothing
holds it: the hand cannot let go of the handle to take the leaf's edge, nor let go of the edge
to pass. So every change of contact overlaps the next (Chitta et al. 2010, Gray et al. 2013:
the door rests on the robot while its hand moves):

1. The base stands on the latch side of the doorway (`approach_latch_side`), and the arm on
   the hinge's side (the *handle arm*) grasps, turns and pulls the handle (the shared steps);
2. the other arm (the *edge arm*, the one a pull door without a closer works with) takes the
   leaf's latch edge through the gap beside it while the handle arm still holds the handle
   (`hook_edge_other`); then the handle arm lets go and folds (`release_handle_arm`);
3. the edge arm swings the leaf past 90° with the base (`swing.swing_door`), the base ending
   in front of the edge on the doorway's side of the leaf's plane;
4. the handle arm props the leaf from behind: its closed hand slides in along the leaf's
   back face near the edge; the edge arm lets go and folds, and the leaf rests on the prop
   (`prop_leaf`);
5. the base drives onto the doorway's centre line in front of the doorway while the prop
   hand holds where it is (`enter_gap`); the hand slides back off the leaf past its edge and
   the leaf swings onto the base's side, where it rests while the base drives through and
   shuts behind it.

The door moves only because the robot holds or pushes it; the robot side sees only its own
senses (the hinge from the fitted arc, the grip from the fingers).

Experimental (`OpenerConfig.pull_prop`, off by default). Measured on single episodes
(2026-12-15, fast profile, 0.9 m): without perception noise SUCCESS for hinge right with
closers 0, 1 and 5 N·m/rad and hinge left without one (frame contact 0 N); what still
fails: hinge left with a closer and a 10 N·m/rad closer on a 1.2 m door (the leaf comes to
rest on the prop arm's elbow, pushed to its 1.9 rad stop, and pins the arm as it folds:
`entering_gap: folding the prop arm`), and with σ 1 cm noise most episodes (the two arms'
paths meet while propping, or the fold's start touches the planner's leaf, which the robot
places at the landing angle it computed rather than where the leaf rests).
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Side
from dooropen.control import CartesianServo
from dooropen.opener import approach as approach_steps
from dooropen.opener import handle, pull
from dooropen.opener.approach import idle_tuck
from dooropen.opener.carry import PEAK, carry_leaf
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.swing import SPEED_SHARE, release_edge

__all__ = [
    "LATCH_SIDE",
    "WEDGE_HAND_END",
    "approach_latch_side",
    "enter_gap",
    "hook_edge_other",
    "prepare_spring",
    "prop_leaf",
    "release_handle_arm",
]

log = logging.getLogger(__name__)

#: The base stands this far beyond the handle's grip towards the latch side [m]: the handle
#: arm's shoulder (0.19 m off the base's centre) just beside the handle.
LATCH_SIDE = 0.24
#: Where the edge hand ends the swing in front of the base [m] (forward, and towards the
#: hinge side): the base in front of the edge, on the doorway's side of the leaf's plane.
WEDGE_HAND_END = (0.55, -0.12)
#: The prop hand's centre this far in from the latch edge along the back face [m] ...
PROP_IN = 0.25
#: ... this far off the back face (the closed fingers' half thickness and a gap) [m] ...
PROP_OFF = 0.02
#: ... and this far above the handle's axis (clear of the edge hand below it) [m].
PROP_ABOVE = 0.12
#: The prop hand starts this far beyond the edge, then slides in along the back face [m].
PROP_OUT = 0.08
#: The handle arm waits during the swing with its hand here (forward, out to its side, up) [m].
RAISED = (0.35, 0.4, 1.15)
#: Half the base's length and width [m] (the PR2's base is 0.668 m square).
HALF_BASE = 0.334
#: The leaf's edge lands on the base's side this far behind the base's front [m].
LAND_BEHIND = 0.12
#: The prop hand comes in over the base to this far off its centre line [m].
INBOARD = 0.1


def _other(side: Side) -> Side:
    return "right" if side == "left" else "left"


def _fold(ctx: OpenerContext, side: Side, deadline: float, what: str, leaf: bool = False) -> None:
    """Fold arm `side` within the base (planned in the current world; with `leaf` the arm
    may touch the leaf, which rests on the robot)."""
    keep = ctx.side
    ctx.side = side
    try:
        ctx.refresh_world()
        goal = idle_tuck(ctx.robot, side, folded=True)
        with ctx.world.allowed(ctx.arm_links() if leaf else [], ["door_leaf"] if leaf else []):
            path = ctx.planner().plan_to_joints(ctx.q_full(), goal)
        ctx.check_motion(ctx.run_path(path, deadline), what)
    finally:
        ctx.side = keep


def _raise_arm(ctx: OpenerContext, side: Side, deadline: float) -> None:
    """Arm `side` up and out to its side (`RAISED`), clear of the edge arm and the swing."""
    keep = ctx.side
    ctx.side = side
    try:
        ctx.refresh_world()
        s = 1.0 if side == "left" else -1.0
        T = pin.SE3(np.eye(3), np.array([RAISED[0], s * RAISED[1], RAISED[2]]))
        ctx.check_motion(ctx.run_path(ctx.plan_pose(T), deadline), "raising the handle arm")
    finally:
        ctx.side = keep


def prepare_spring(ctx: OpenerContext, deadline: float) -> str:
    """`approach.prepare` with the handle arm on the hinge's side."""
    ctx.handle_arm = "right" if ctx.hinge_right() else "left"
    return approach_steps.prepare(ctx, deadline)


def approach_latch_side(ctx: OpenerContext, deadline: float) -> str:
    """`approach.approach` to the optimal pose moved `LATCH_SIDE` beyond the handle's grip
    towards the latch side (the hinge-side arm's shoulder beside the handle)."""
    grip_y = float(ctx.tree.lookup_transform("doors", "handle_grip").translation[1])
    sy = 1.0 if ctx.hinge_right() else -1.0
    ctx.approach_y = grip_y + sy * LATCH_SIDE
    try:
        return approach_steps.approach(ctx, deadline)
    finally:
        ctx.approach_y = None


def hook_edge_other(ctx: OpenerContext, deadline: float) -> str:
    """The edge arm takes the leaf's latch edge (`pull.hook_edge`) while the handle arm holds
    the handle; the swing's end is `WEDGE_HAND_END`."""
    ctx.side = _other(ctx.handle_arm or ctx.side)
    ctx.hand_end = WEDGE_HAND_END
    return pull.hook_edge(ctx, deadline)


def release_handle_arm(ctx: OpenerContext, deadline: float) -> str:
    """The handle arm turns the handle back, lets go (`handle.release`) and folds; the leaf
    hangs in the edge hand."""
    edge_arm = ctx.side
    assert ctx.handle_arm is not None
    ctx.side = ctx.handle_arm
    try:
        handle.release(ctx, deadline)
    finally:
        ctx.side = edge_arm
    _raise_arm(ctx, ctx.handle_arm, deadline)
    if not ctx.backend.gripper_state(edge_arm).in_contact:
        raise CheckError("letting go of the handle: the edge hand lost the leaf")
    return "done"


def _leaf_pose(ctx: OpenerContext, s: float, off: float, z: float) -> pin.SE3:
    """Tool pose beside the back face at `s` [m] from the hinge along the leaf, `off` [m] off
    it, at height `z` [m] in `doors`, the fingers along the leaf towards the hinge, in
    base_footprint (about the hinge the hand felt)."""
    d = ctx.description
    _, sy = pull.hinge_in_doors(ctx)
    p = np.array([d.leaf_thickness + off, sy * s, z])
    x = np.array([0.0, -sy, 0.0])
    y = np.array([1.0, 0.0, 0.0])  # across the leaf, away from its back face
    return pull.leaf_tool_pose(ctx, p, x, y, ctx.door_angle)


def prop_leaf(ctx: OpenerContext, deadline: float) -> str:
    """The handle arm's closed hand slides in beside the leaf's back face near its edge; the
    edge hand lets go and folds, and the leaf rests on the prop."""
    d = ctx.description
    edge_arm = ctx.side
    assert ctx.handle_arm is not None
    prop: Side = ctx.handle_arm
    ctx.backend.set_gripper(prop, 0.0, ctx.config.gripper_effort)
    z = float(ctx.tree.lookup_transform("doors", "handle_grip").translation[2]) + PROP_ABOVE
    edge = d.width - pull.GAP
    ctx.side = prop
    try:
        ctx.refresh_world()
        path = ctx.plan_pose(_leaf_pose(ctx, edge + PROP_OUT, PROP_OFF, z))
        ctx.check_motion(ctx.run_path(path, deadline), "propping the leaf: to its edge")
        with ctx.world.allowed(ctx.arm_links(), ["door_leaf"]):
            line = ctx.planner().cartesian_line(
                ctx.q_full(), _leaf_pose(ctx, edge - PROP_IN, PROP_OFF, z)
            )
        if line.fraction < 0.999:
            raise CheckError(
                f"propping the leaf: along its back face blocked at {line.fraction:.0%} "
                f"({line.reason})"
            )
        ctx.run_path(line.path, deadline, duration=ctx.config.contact_time, tolerance=math.inf)
    finally:
        ctx.side = edge_arm
    release_edge(ctx, deadline, 0.06)
    ctx.wait(0.5, deadline)  # the leaf closes onto the prop
    _fold(ctx, edge_arm, deadline, "folding the edge arm")
    ctx.side = prop
    return "done"


def enter_gap(ctx: OpenerContext, deadline: float) -> str:
    """Drive sideways onto the doorway's centre line, then forward until the base's side
    spans where the leaf's edge meets it, the prop hand holding where it is; slide the hand
    back off past the edge and bring it in over the base (the leaf follows it onto the base's
    side), fold the arm."""
    d = ctx.description
    b = ctx.backend
    leaf = d.width - pull.GAP
    flank = d.width / 2 - HALF_BASE  # the base's side from the hinge's plane on the centre line
    if flank <= 0.0:
        raise CheckError(f"entering the gap: a {d.width:.2f} m doorway is narrower than the base")
    land_x = -math.sqrt(max(leaf**2 - flank**2, 0.0))  # where the edge meets the side (doors)
    x_goal = land_x + LAND_BEHIND - HALF_BASE
    # First sideways onto the centre line (the base's front stays in front of the edge),
    # then forward: a diagonal would sweep the base's front corner into the edge.
    here = ctx.T_base("doors").inverse().translation  # the base in doors
    for x_to in (float(here[0]), x_goal):
        T_bd = ctx.T_base("doors")
        goal_b = T_bd.act(np.array([x_to, ctx.doorway_centre_y(), 0.0]))  # in base_footprint
        T_bh = ctx.tool_pose_measured()
        rel_end = T_bh.translation[:2] - goal_b[:2]  # the hand in the base frame at the goal
        dist = float(np.linalg.norm(goal_b[:2]))
        if dist < 0.01:
            continue
        duration = max(1.0, PEAK * dist / (SPEED_SHARE * ctx.config.drive.max_lin))
        log.info("entering the gap: the base %.2f m in %.1f s, the prop holding", dist, duration)
        carry_leaf(ctx, 0.0, duration, deadline, "entering the gap", rel_end, grip=False)
    # Slide the prop hand back along the leaf past its edge, then bring it (and its elbow,
    # on which the leaf may rest) in over the base: the leaf, pushed by its closer, follows
    # the arm onto the base's side.
    a_land = math.atan2(-land_x, flank)
    servo = CartesianServo(b, ctx.robot, ctx.side)
    servo.sync()
    T = servo.measured_pose()
    p_back = T.translation - (PROP_IN + PROP_OUT) * T.rotation[:, 0]
    s = 1.0 if ctx.side == "left" else -1.0
    p_in = np.array([p_back[0], s * INBOARD, p_back[2]])
    n = 40
    for p_from, p_to in ((T.translation, p_back), (p_back, p_in)):
        for a in np.linspace(0.0, 1.0, n + 1)[1:]:
            servo.command(pin.SE3(T.rotation, (1 - a) * p_from + a * p_to))
            b.step(max(1, round(ctx.config.contact_time / n / b.timestep)))
    ctx.wait(0.5, deadline)  # the leaf comes to rest on the base's side
    ctx.door_angle = a_land
    ctx.refresh_world()
    _fold(ctx, ctx.side, deadline, "folding the prop arm", leaf=True)
    ctx.arm_goal = ((), np.zeros(0))
    return "done"
