"""Shared steps after the door is open: the arm to the front, and driving through.

Driving through ends well when the base is past the doorway by the required distance inside
the corridor (what the protocol needs), not when it reaches an exact point: the base aims at
`drive_past` and may stop short of it on the swinging leaf.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence
from dataclasses import replace
from typing import Any

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Backend
from dooropen.collision.obstacles import Obstacle
from dooropen.opener.config import CheckError, OpenerConfig
from dooropen.opener.context import OpenerContext
from dooropen.opener.front_height import below_lever
from dooropen.opener.front_path import (
    FRAME_OBSTACLES,
    LEAF_OBSTACLES,
    hand_near_hinge_until,
    plan_clear_of_frame,
    start_clear,
)
from dooropen.planning import JointPath, Trajectory, time_parameterize

log = logging.getLogger(__name__)

__all__ = [
    "arm_blocked",
    "arm_forward",
    "base_reach",
    "clear_however_far",
    "clear_to_drive",
    "drive_through",
    "front_goal",
    "start_clear",
    "swept_frame",
    "through_problem",
]

#: An arm joint pushing at this share of its effort limit ...
BLOCKED_EFFORT = 0.9
#: ... while this far behind the trajectory sent to it [rad] is held by something: nominal
#: moves to the front lag at most 0.12 rad (fast profile, the wrist rolls) without pushing hard.
BLOCKED_LAG = 0.15
#: The joints watched: shoulder and elbow, 30 N·m motors that the freely swinging leaf cannot
#: hold (the wrist's 10 N·m ones saturate on it when the base pushes the leaf by the hand).
WATCHED = ("shoulder_pan_joint", "shoulder_lift_joint", "upper_arm_roll_joint", "elbow_flex_joint")
#: The wrist roll's place in an arm's joint group.
WRIST_ROLL = 6
#: Driving through, a target within this of the base's bearing [rad] is driven to without
#: facing it first if the base still rolls on faster than `ROLLING` [m/s]: the facing turn
#: (to 0.002 rad, holding the position) stopped it for about 0.25 s to turn about 0.01 rad.
FACE_WITHIN, ROLLING = 0.1, 0.05
#: Physics steps between two looks at the arm while the base drives through.
WATCH_STEPS = 10
#: How far toward the robot the frame is swept for the check that the base may drive on
#: while the arm still comes forward [m] (the base's whole way through).
SWEEP = 2.0
#: The clearance [m] that sweep is grown by (perception and the arm's lag).
SWEEP_CLEARANCE = 0.03
#: The sweeps checked while the arm still moves are multiples of this [m] (rounded up).
SWEEP_STEP = 0.02
#: The base's reach from rest is taken this much longer than its caps allow (the velocity
#: servos overshoot a cap by at most 0.03 %; the rest is headroom).
BASE_REACH_MARGIN = 1.1
#: How long the arm may lag its trajectory [s] (nominal moves: under 0.1 s).
ARM_LAG_S = 0.1


#: Times an arm path to the front: the trajectory, and how long [s] the base waits at least
#: once it starts (before `clear_to_drive`'s own wait).
Timing = Callable[[OpenerContext, JointPath], tuple[Trajectory, float]]


def arm_forward(
    ctx: OpenerContext,
    deadline: float,
    timing: Timing | None = None,
    touch: Sequence[str] = LEAF_OBSTACLES,
) -> str:
    """Arm straight in front (`front_goal`); the base starts driving once `drive_overlap` of
    the move is done and the rest of it is clear (`clear_to_drive`; the next state drives
    while the arm moves). `timing` times the planned path instead (e.g. `leaf.onto_leaf`:
    slowly where the hand meets the leaf); the arm may touch the obstacles named in `touch`.
    """
    roll = float(ctx.q_full()[ctx.robot.group_indices(ctx.group)][WRIST_ROLL])
    ctx.refresh_world()
    goal = below_lever(ctx, front_goal(ctx.side, roll))
    path = plan_clear_of_frame(ctx, goal, deadline, touch)
    cfg = ctx.config
    if timing is None:
        traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
        earliest = (1.0 - cfg.drive_overlap) * traj.duration
    else:
        traj, earliest = timing(ctx, path)
    # The arm's servos follow the trajectory while the driver steps the simulation.
    ctx.backend.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
    t0 = ctx.backend.time
    # The base drives on only once the rest of the move keeps the arm between the jambs.
    # (and keeps the hand away from the hinge: the leaf pushed there must turn fast).
    rolling = ctx.rolling  # the base still rolling on after holding the handle
    near_hinge = hand_near_hinge_until(ctx, traj, ARM_LAG_S)
    if rolling is not None:  # already moving: on only if clear however far it drives
        t_clear = max(clear_however_far(ctx, traj), near_hinge)
        lead = t0 + max(earliest, t_clear)
    else:  # from standstill: once clear of as far as it can have driven
        t_clear = max(clear_to_drive(ctx, traj, earliest), near_hinge)
        lead = t0 + t_clear
    log.debug("arm to the front: %.2f s, base may drive on after %.2f s", traj.duration, t_clear)
    blocked = arm_blocked(ctx, traj.names, traj.times, traj.positions, t0)
    while ctx.backend.time < min(lead, deadline):
        if rolling is not None:  # on while the whole move is clear of the frame, else brake
            if t_clear > 0 and rolling.brake():
                rolling = None
            elif t_clear <= 0:  # clear however far it drives: up to the drive's cap
                rolling.step(ctx.backend.time, (cfg.drive.max_lin, cfg.drive.max_lin_acc))
        ctx.backend.step(WATCH_STEPS)
        if (problem := blocked(ctx.backend)) is not None:
            _hold(ctx.backend, traj.names)
            raise CheckError(f"the arm is blocked coming forward ({problem})")
    ctx.rolling = None  # driving through goes on from the base's last command
    ctx.arm_goal = (traj.names, traj.positions[-1])
    ctx.arm_watch = blocked
    return "done"


def front_goal(side: str, wrist_roll: float) -> np.ndarray:
    """The arm's joint goal in front: the whole arm inside the base's width, the hand about
    0.85 m in front at 0.9 m, to push the leaf as the base drives (an IK pose goal let the
    elbow stick out sideways into the jamb).

    The gripper is the same turned half a turn about its fingers' axis (two like fingers), so
    the continuous wrist roll goes to the nearest multiple of pi from `wrist_roll` [rad], not
    back round to 0: from a lever gripped with the wrist rolled, 3.8 rad of roll set the
    move's length (1.9 s of it at the thesis' arm speed; 1.45 s with the half turn).
    """
    s = 1.0 if side == "left" else -1.0
    goal = np.array([-0.05 * s, 0.25, 0.0, -0.5, 0.0, -0.5, 0.0])
    goal[WRIST_ROLL] = math.pi * round(wrist_roll / math.pi)
    return goal


def clear_however_far(ctx: OpenerContext, traj: Trajectory) -> float:
    """When the base may drive on however far [s after the arm's trajectory starts]: once
    the rest of the arm's move stays clear of the wall and frame swept `SWEEP` toward the
    robot (grown by `SWEEP_CLEARANCE`), plus `ARM_LAG_S`; the whole move if its end is not
    clear (for a base already rolling, whose reach from rest `clear_to_drive` cannot bound).
    """
    world = ctx.world
    nominal = world.obstacles
    try:
        world.set_obstacles([swept_frame(o) for o in nominal])
        with world.allowed(ctx.arm_links(), list(LEAF_OBSTACLES)):
            return clear_from(ctx, traj)
    finally:
        world.set_obstacles(nominal)


def sweep_levels(
    world: Any,
    checker: Any,
    grown: list[Any],
    rows: np.ndarray,
    part: np.ndarray,
    levels: np.ndarray,
    clear: np.ndarray,
    least: np.ndarray | None = None,
    short: list[int] | None = None,
) -> np.ndarray | None:
    """Shift the `grown` obstacles toward the robot level by level [m] and mark in `clear`
    the largest level each sample of `part` (indices into `rows`) stays clear of at every
    level up to it; return the samples clear of all of them.

    With `least` (per sample of `rows`, [m]), stop as soon as a sample is found clear of
    less than its `least` and return None (`clear` then holds only what was found so far;
    `short`, if given, gets the indices of the samples found short).
    """
    for level in levels:
        shift = pin.SE3(np.eye(3), np.array([-level, 0.0, 0.0]))
        world.set_obstacles([replace(o, T_base=shift * o.T_base) for o in grown])
        if len(part):
            free = checker.valid_rows(rows[part])
            if least is not None:
                out = part[~free]
                out = out[least[out] > clear[out]]
                if len(out):
                    if short is not None:
                        short.extend(int(k) for k in out)
                    return None
            part = part[free]
        clear[part] = level
        if not len(part):
            break
    return part


def clear_from(ctx: OpenerContext, traj: Trajectory) -> float:
    """When the rest of the arm's move is clear of the world's obstacles as they are set
    [s after the trajectory starts]: after its last sample in collision, plus `ARM_LAG_S`
    (0 if none is; the whole move if its end is in collision)."""
    cols = [list(traj.names).index(n) for n in ctx.robot.groups[ctx.group]]
    checker = ctx.world.group_checker(ctx.group)
    checker.set_fixed(ctx.q_full())
    for k in range(len(traj.times) - 1, -1, -1):
        if not checker.is_valid(traj.positions[k, cols]):
            if k == len(traj.times) - 1:
                return float(traj.duration)
            return min(float(traj.times[k + 1]) + ARM_LAG_S, float(traj.duration))
    return 0.0


def clear_to_drive(ctx: OpenerContext, traj: Trajectory, earliest: float = 0.0) -> float:
    """When the base may start driving on [s after the arm's trajectory starts, not before
    `earliest`]: once the rest of the arm's move stays clear of the wall and frame however
    far the base can have driven toward the doorway by then (each box swept toward the robot
    by the base's reach, `base_reach`, grown by `SWEEP_CLEARANCE`; the arm's end pose by the
    whole `SWEEP`), the arm lagging its samples by up to `ARM_LAG_S`; the whole move if its
    end is not clear.

    With the base driving at 0.5 m/s while the arm still swung its elbow out from the
    handle beside the jamb, the upper arm hit the jamb with 4.8 kN in one physics step (no
    monitor can stop an impact; the base must not bring the frame to the arm). A sweep of the
    base's whole way for every sample kept the thesis' slow base standing for most of the
    move, though it covers only centimetres before the arm is in front.
    """
    world = ctx.world
    nominal = world.obstacles
    cols = [list(traj.names).index(n) for n in ctx.robot.groups[ctx.group]]
    times, rows, duration = traj.times, traj.positions[:, cols], float(traj.duration)
    drive = ctx.config.drive
    # The longest sweep any sample can need, on `SWEEP_STEP` levels (rounded up).
    most = float(base_reach(duration + ARM_LAG_S - earliest, drive.max_lin, drive.max_lin_acc))
    levels = SWEEP_STEP * np.arange(math.ceil(most / SWEEP_STEP) + 1)
    # clear[k]: the longest level sample k is clear of (-1: not even standing).
    clear = np.full(len(times), -1.0)
    live = np.flatnonzero(times + ARM_LAG_S > earliest)
    arm = ctx.arm_links()
    leaf = [o for o in nominal if o.name in LEAF_OBSTACLES]
    grown = [grown_obstacle(o, SWEEP_CLEARANCE) for o in nominal]
    try:
        checker = world.group_checker(ctx.group)
        checker.set_fixed(ctx.q_full())
        with world.allowed(arm, list(LEAF_OBSTACLES)):
            world.set_obstacles([swept_frame(o, SWEEP) for o in nominal])
            if not checker.is_valid(rows[-1]):
                return duration  # the base drives on past where the arm ends: after it
        # The first sample at which the arm meets the leaf or lever as planned: before it,
        # the base must not bring them to the arm (an arm still swinging into the leaf with
        # the base's speed added hit it with 846 N); from it on, the arm is pushing already.
        world.set_obstacles(leaf)
        touch = next((k for k in range(len(times)) if not checker.is_valid(rows[k])), len(times))
        # The sweep as the obstacles shifted toward the robot level by level (grown by more
        # than half a level: no gaps); a sample is clear of a sweep if clear at every level.
        for part, allowed in ((live[live < touch], []), (live[live >= touch], LEAF_OBSTACLES)):
            with world.allowed(arm, list(allowed)):
                sweep_levels(world, checker, grown, rows, part, levels, clear)
    finally:
        world.set_obstacles(nominal)
    # The earliest start (on control periods) from which every later sample is clear of the
    # sweep the base can have covered while the arm is there.
    t = max(earliest, 0.0)
    while t < duration:
        need = base_reach(times + ARM_LAG_S - t, drive.max_lin, drive.max_lin_acc)
        later = times + ARM_LAG_S > t
        if np.all(~later | (need <= clear + 1e-9)):
            return t
        t += drive.control_period
    return duration


def base_reach(t: float | np.ndarray, v_max: float, a_max: float) -> np.ndarray:
    """How far a base starting from rest can drive in `t` [s] at most [m]: accelerating at
    `a_max` [m/s²] to `v_max` [m/s], times `BASE_REACH_MARGIN`; 0 for t <= 0."""
    t = np.maximum(np.asarray(t, float), 0.0)
    t_acc = v_max / a_max
    d = np.where(t < t_acc, 0.5 * a_max * t**2, v_max * t - 0.5 * v_max * t_acc)
    return BASE_REACH_MARGIN * d


def grown_obstacle(o: Obstacle, by: float) -> Obstacle:
    """An obstacle grown by `by` [m] on every side (a capsule's radius)."""
    if o.shape == "box":
        return replace(o, size=tuple(v + by for v in o.size))
    return replace(o, size=(o.size[0] + by, o.size[1]))


def swept_frame(o: Obstacle, sweep: float = SWEEP) -> Obstacle:
    """A wall or frame box swept `sweep` [m] toward the robot (the doorway's -x: the boxes
    are doorway-aligned) and grown by `SWEEP_CLEARANCE`; others as they are."""
    if o.name not in FRAME_OBSTACLES or o.shape != "box":
        return o
    c = SWEEP_CLEARANCE
    hx, hy, hz = o.size
    T = o.T_base * pin.SE3(np.eye(3), np.array([-sweep / 2, 0.0, 0.0]))
    return Obstacle(o.name, o.shape, T, (hx + sweep / 2 + c, hy + c, hz + c))


def arm_blocked(
    ctx: OpenerContext,
    names: Sequence[str],
    times: np.ndarray,
    positions: np.ndarray,
    t0: float,
    lag_limit: float = BLOCKED_LAG,
) -> Callable[[Backend], str | None]:
    """A look at the arm following a trajectory sent at `t0` [s]: why it is held by something
    (a `WATCHED` joint at `BLOCKED_EFFORT` of its effort limit and `lag_limit` [rad] behind),
    or None.

    Only the robot's senses: the encoders against the trajectory, the motors' efforts.
    """
    keep = [k for k, n in enumerate(names) if n[2:] in WATCHED]
    names = [names[k] for k in keep]
    positions = positions[:, keep]
    model = ctx.robot.model
    idx_v = [model.joints[model.getJointId(n)].idx_v for n in names]
    lim = np.array([float(model.effortLimit[i]) for i in idx_v])
    times = np.asarray(times, float)
    positions = np.asarray(positions, float)

    where: dict[tuple[str, ...], list[int]] = {}  # the joint state's names -> the watched

    def look(backend: Backend) -> str | None:
        js = backend.joint_state()
        idx = where.get(js.names)
        if idx is None:
            idx = where[js.names] = [js.names.index(n) for n in names]
        t = backend.time - t0
        # every joint's `np.interp(t, times, column)` at once (its arithmetic, to the bit)
        if t <= times[0]:
            want = positions[0]
        elif t >= times[-1]:
            want = positions[-1]
        else:
            j = int(times.searchsorted(t, side="right")) - 1
            slope = (positions[j + 1] - positions[j]) / (times[j + 1] - times[j])
            want = slope * (t - times[j]) + positions[j]
        lag = np.abs(js.position[idx] - want)
        share = np.abs(js.effort[idx]) / np.where(lim > 0, lim, np.inf)
        bad = (lag > lag_limit) & (share >= BLOCKED_EFFORT)
        if not bad.any():
            return None
        k = int(np.argmax(np.where(bad, lag, -1.0)))
        return f"{names[k]} {lag[k]:.2f} rad behind at {share[k]:.0%} of its effort limit"

    return look


def _hold(backend: Backend, names: Sequence[str]) -> None:
    """Stop the base and hold the arm where it is (it was pressing against something)."""
    backend.set_base_velocity(0.0, 0.0, 0.0)
    q = backend.joint_state().positions(names)
    backend.set_joint_trajectory(list(names), [0.0], q[None, :])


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


def drive_through(ctx: OpenerContext, deadline: float, face_first: bool = True) -> str:
    """Drive to `drive_past` beyond the `doors` frame on the doorway's centre line while the
    arm finishes coming forward; the arm and base push the leaf open. `face_first`: a base
    at a standstill faces the target before it drives (else, within `FACE_WITHIN`, it
    turns to it on the way, as a rolling base does)."""
    # Position only: the base already faces the doorway; a final heading fight against the
    # swinging leaf would only cost time.
    wall = 0.0 if ctx.description.push_pull.value == "PUSH" else ctx.description.wall_thickness
    names, goal = ctx.arm_goal
    watch, caught = ctx.arm_watch, [""]

    def look(b: Backend) -> None:
        # The base must not drive on with the arm caught on the jamb: it would wedge it in.
        if watch is None or caught[0]:
            return
        if (why := watch(b)) is not None:
            caught[0] = why
            _hold(b, names)
            raise CheckError(f"the arm is blocked while driving through ({why})")

    # From standstill the turn costs no braking, and gives an arm still coming forward time.
    rolling = ctx.backend.odometry().speed > ROLLING or not face_first
    ctx.backend.add_step_hook(after=look, every=WATCH_STEPS)
    try:
        res = ctx.driver.drive_to_target(
            (ctx.config.drive_past + wall, ctx.doorway_centre_y()),
            frame="doors",
            deadline=deadline - ctx.backend.time,
            face_within=FACE_WITHIN if rolling else 0.0,
        )
    finally:
        ctx.backend.remove_step_hook(look)
        ctx.arm_watch = None
    if names:  # (an arm still moving when the base stops finishes first)
        ctx.wait_trajectory(names, deadline, WATCH_STEPS)
        err = float(np.max(np.abs(ctx.backend.joint_state().positions(names) - goal)))
        if not ctx.backend.trajectory_done(list(names)) or err > 0.3:
            raise CheckError(f"the arm did not come forward (joint error {err:.2f} rad)")
    if not res.reached:
        x_past, y_off = base_past_doorway(ctx)
        problem = through_problem(x_past, y_off, ctx.description.width / 2, ctx.config)
        if problem is not None:
            raise CheckError(f"blocked while driving through ({res.reason}, {problem})")
    return "done"
