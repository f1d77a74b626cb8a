"""Shared step on the leaf itself (no handle): the arm comes forward onto it, the base drives.

Used where there is no latch to release (ajar doors). The working arm gets ready drawn in
before the base (`LEAF_READY`, the gripper closed) while the base approaches; from the optimal
pose its move to the front (`through.front_goal`: the hand about 0.85 m in front, inside the
base's width) reaches beyond the closed leaf's face, so the hand meets the leaf on its way and
pushes it open; the base starts driving through as soon as the hand is on the leaf and the
rest of the move is clear of the frame (`through.clear_to_drive`), and the hand, then the
base, push the leaf the rest of the way while it drives.

The stretch of the move from `CONTACT_MARGIN` before the perceived leaf on is timed for the
hand at `CONTACT_SPEED` at most, so it meets the leaf as gently as a guarded move (at the arm's
full speed the fingertips struck it with 250-300 N over 10 ms, the wrist sensor read 660 N).

Before, the hand first pushed the leaf 0.3 rad open along the hinge arc with the base standing,
backed off, and only then came to the front (3.2-3.8 s of the 7.6 / 13.8 s from the optimal
pose to 0.5 m past): the base drove only once all that was done.
"""

from __future__ import annotations

import itertools
import logging
from dataclasses import replace

import numpy as np
import pinocchio as pin

from dooropen.collision.obstacles import Obstacle
from dooropen.opener.approach import prepare
from dooropen.opener.context import OpenerContext
from dooropen.opener.leaf_ready import ready_clear_of_lever
from dooropen.opener.through import LEAF_OBSTACLES, arm_forward, grown_obstacle
from dooropen.planning import JointPath, Trajectory, time_parameterize

__all__ = [
    "CONTACT_MARGIN",
    "CONTACT_SPEED",
    "LEAF_READY",
    "arm_forward_released",
    "arm_onto_leaf",
    "onto_leaf",
    "prepare_for_leaf",
    "toward_leaf_capped",
]

log = logging.getLogger(__name__)

#: The arm slows down this far before the leaf as perceived [m] (perception: 1-2 cm at the
#: optimal pose; the arm's tracking: under 1 cm).
#:
#: Measured after letting go of the handle (release first, 85f04e7): where the hand's box
#: corners were, against the leaf as felt, at their first touch of the real leaf: 20 latched
#: doors without a closer (σ 1 cm) -2.7 to +0.8 cm before it, 22 lever doors at σ 3-5 cm
#: -4.2 to +3.8 cm; with a 5 N·m/rad closer the leaf swings back toward the hand after the
#: release, touched 1.7 to 8.4 cm before where it was felt (5 of 20 before this margin: the
#: first touch then at the arm's speed, 260-280 N between fingertip and leaf). Slowing only
#: from 2 cm before the leaf cut 0.10-0.32 s on the default door and the known strikes (the
#: 0.78 m safety door, robustness σ 3 cm #20 and σ 5 cm #0) and kept them at 73-92 N, from
#: 1 cm it gave 123-180 N; but the touches measured reach 3.8 cm before the leaf under noise,
#: so the margin stays.
CONTACT_MARGIN = 0.05
#: The fastest any point of the working hand moves from there on [m/s] (as the guarded
#: moves onto the handle: 0.2 m in `contact_time`).
CONTACT_SPEED = 0.15
#: The working arm's ready pose (a left arm's joints, mirrored for the right): the front goal
#: (`through.front_goal`) drawn in, the hand 0.65 m ahead at 0.97 m, inside the base's width:
#: at the optimal pose about 0.1 m short of the closed leaf, so the move onto it is a short
#: reach forward (from the ready pose before a handle it turned the forearm roll by 2.5 rad,
#: 2 s at full speed, with the elbow near the latch-side jamb: the base waited for it).
LEAF_READY = np.array([-0.05, 0.6, 0.0, -1.4, 0.0, -0.5, 0.0])
#: Timings of the slow stretch tried at most, and the lowest share of the joints' speed
#: limits it may get.
SLOW_TRIES = 6
MIN_SCALE = 0.02
#: The path is checked at most this far apart in joint space (max-norm) [rad].
CHECK_STEP = 0.02


def prepare_for_leaf(ctx: OpenerContext, deadline: float) -> str:
    """`approach.prepare` with the working arm's ready pose `LEAF_READY` (lowered or drawn
    back where the base will stand if the lever is in its way: `leaf_ready`), and the
    gripper closed (the fingers together push as one)."""
    ctx.refresh_world()
    outcome = prepare(ctx, deadline, ready=ready_clear_of_lever(ctx, LEAF_READY))
    ctx.backend.set_gripper(ctx.side, 0.0, ctx.config.gripper_effort)
    return outcome


def arm_onto_leaf(ctx: OpenerContext, deadline: float) -> str:
    """`through.arm_forward` with the move timed by `toward_leaf_capped`: the hand meets the
    leaf at `CONTACT_SPEED` at most, the base drives on once it is there. The arm may touch
    the leaf, not its handle (coming from beside it, the forearm pressed a lever down 0.67 rad).

    `onto_leaf` (slowed all along the stretch near the leaf, stopping at its ends) was 0.08 s
    (`fast`) and 0.12 s (`thesis`) later onto the default ajar door."""
    return arm_forward(ctx, deadline, timing=toward_leaf_capped, touch=("door_leaf",))


def arm_forward_released(ctx: OpenerContext, deadline: float) -> str:
    """`through.arm_forward` after letting go of the handle (release first), timed by
    `toward_leaf_capped`: where the hand meets the leaf, and the handle it let go of, it moves
    toward the leaf at `CONTACT_SPEED` at most. The arm may touch both
    (`through.LEAF_OBSTACLES`), as it must to push.

    At the arm's full speed from the released lever onto a leaf opened only `push_angle`
    (0.12 rad), a fingertip met the leaf face at 0.5 m/s (0.9 m/s in all, sliding down off
    the lever) and struck it with 800-1150 N in one 20 ms period: the wrist read 633-890 N,
    the safety monitor's stop (the first touch at 0.23 m/s: 100-130 N).
    """
    return arm_forward(ctx, deadline, timing=toward_leaf_capped)


def _leaf_band(ctx: OpenerContext, path: JointPath) -> tuple[np.ndarray, int, int] | None:
    """The path's dense rows and the indices where the hand comes within `CONTACT_MARGIN` of
    the leaf as perceived and where it is `CONTACT_MARGIN` into it (None: it never comes near)."""
    rows = _dense(np.asarray(path.positions))
    near = _first_at_leaf(ctx, rows, CONTACT_MARGIN)
    if near is None or near >= len(rows) - 1:
        return None
    beyond = _first_at_leaf(ctx, rows, -CONTACT_MARGIN)
    beyond = len(rows) - 1 if beyond is None else max(beyond, near + 1)
    return rows, near, beyond


def toward_leaf_capped(ctx: OpenerContext, path: JointPath) -> tuple[Trajectory, float]:
    """Time the arm's `path` to the front at the configuration's arm speed, capped on each
    segment from where the arm comes within `CONTACT_MARGIN` of the leaf (or its handle) as
    perceived to where it is `CONTACT_MARGIN` into it, so that none of the hand's tool, palm
    and fingertip frames moves toward the leaf (along its normal) faster than `CONTACT_SPEED`
    (forward kinematics at the path's points, at most `CHECK_STEP` apart). Unlike `onto_leaf`
    the motion along the leaf is not slowed and the arm does not stop where the cap begins
    or ends.

    Returns:
        The trajectory, and the earliest the base may start driving [s after its start]:
        the configuration's `drive_overlap` of the time before the capped stretch
        (`through.clear_to_drive` then holds the base back until the arm is on the leaf).
    """
    cfg = ctx.config
    band = _leaf_band(ctx, path)
    if band is None:  # the move never comes near the leaf
        traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
        return traj, (1.0 - cfg.drive_overlap) * traj.duration
    rows, near, beyond = band
    # How far [m] the hand's fastest point moves toward the leaf per radian along each segment.
    pts = _hand_points(ctx, rows)
    toward = (np.diff(pts, axis=0) @ _leaf_normal(ctx)).max(axis=1)
    length = np.maximum(np.linalg.norm(np.diff(rows, axis=0), axis=1), 1e-12)
    rate = np.maximum(toward, 0.0) / length
    cap = np.full(len(rows) - 1, np.inf)
    seg = slice(near, beyond)
    with np.errstate(divide="ignore"):
        cap[seg] = np.where(rate[seg] > 0, CONTACT_SPEED / rate[seg], np.inf)
    names = path.names
    traj = time_parameterize(
        JointPath(names, rows),
        ctx.robot,
        vel_scale=cfg.arm_speed,
        acc_limit=cfg.arm_acc,
        seg_speed=cap,
    )
    k = int(np.argmin(np.abs(traj.positions - rows[near]).max(axis=1)))
    log.debug(
        "arm toward the leaf: %.2f s, capped from %.2f s to %.2f s",
        traj.duration,
        traj.times[k],
        traj.times[int(np.argmin(np.abs(traj.positions - rows[beyond]).max(axis=1)))],
    )
    return traj, (1.0 - cfg.drive_overlap) * float(traj.times[k])


def onto_leaf(ctx: OpenerContext, path: JointPath) -> tuple[Trajectory, float]:
    """Time the arm's `path` to the front: at the configuration's arm speed, except from where
    the arm comes within `CONTACT_MARGIN` of the leaf (or its handle) as perceived to where it
    reaches `CONTACT_MARGIN` beyond it (the hand on the leaf for sure), slowed so that no point
    of the hand moves toward the leaf faster than `CONTACT_SPEED`.

    Returns:
        The trajectory, and the earliest the base may start driving [s after its start]:
        the configuration's `drive_overlap` of the stretch before the slow one
        (`through.clear_to_drive` then holds the base back until the arm is on the leaf).
    """
    cfg = ctx.config
    band = _leaf_band(ctx, path)
    if band is None:  # the move never comes near the leaf
        traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
        return traj, (1.0 - cfg.drive_overlap) * traj.duration
    rows, near, beyond = band
    names = path.names
    parts = [rows[: near + 1], rows[near : beyond + 1], rows[beyond:]]
    timed = []
    for i, part in enumerate(parts):
        if len(part) < 2:
            continue
        piece = JointPath(names, part)
        scale = cfg.arm_speed
        traj = time_parameterize(piece, ctx.robot, vel_scale=scale, acc_limit=cfg.arm_acc)
        # The slow stretch: the speed limits scaled down until the hand keeps to the contact
        # speed (a stretch too short to reach its limits moves slower than they allow, so one
        # scaling may not be enough).
        for _ in range(SLOW_TRIES if i == 1 else 0):
            speed = _speed_to_leaf(ctx, traj)
            if speed <= CONTACT_SPEED or scale <= MIN_SCALE:
                break
            scale = max(scale * CONTACT_SPEED / speed, MIN_SCALE)
            traj = time_parameterize(piece, ctx.robot, vel_scale=scale, acc_limit=cfg.arm_acc)
        timed.append(traj)
    log.debug(
        "arm onto the leaf: %s s (the second slowed)",
        " + ".join(f"{t.duration:.2f}" for t in timed),
    )
    t0 = np.cumsum([0.0] + [t.duration for t in timed[:-1]])
    traj = Trajectory(
        names,
        np.concatenate([timed[0].times] + [t0[i] + t.times[1:] for i, t in enumerate(timed) if i]),
        np.concatenate([timed[0].positions] + [t.positions[1:] for t in timed[1:]]),
        np.concatenate([timed[0].velocities] + [t.velocities[1:] for t in timed[1:]]),
    )
    before = timed[0].duration if len(parts[0]) >= 2 else 0.0
    return traj, (1.0 - cfg.drive_overlap) * before


def _dense(rows: np.ndarray) -> np.ndarray:
    """The path's waypoints with points put in between, at most `CHECK_STEP` apart."""
    out = [rows[0]]
    for a, b in itertools.pairwise(rows):
        n = max(1, int(np.ceil(float(np.abs(b - a).max()) / CHECK_STEP)))
        out.extend(a + (b - a) * (i / n) for i in range(1, n + 1))
    return np.array(out)


def _first_at_leaf(ctx: OpenerContext, rows: np.ndarray, margin: float) -> int | None:
    """The first row at which the arm touches the leaf or its handle of the planning world
    grown by `margin` [m] (the wall and frame left out), or None; a negative `margin` moves
    them `-margin` away from the robot instead (the arm that far into the leaf as perceived)."""
    world = ctx.world
    nominal = world.obstacles
    leaf = [o for o in nominal if o.name in LEAF_OBSTACLES]
    leaf = [grown_obstacle(o, margin) if margin >= 0 else _moved_away(o, -margin) for o in leaf]
    try:
        world.set_obstacles(leaf)
        checker = world.group_checker(ctx.group)
        checker.set_fixed(ctx.q_full())
        return next((k for k, row in enumerate(rows) if not checker.is_valid(row)), None)
    finally:
        world.set_obstacles(nominal)


def _moved_away(o: Obstacle, by: float) -> Obstacle:
    """An obstacle moved `by` [m] along the leaf's normal, away from the robot (base_footprint's
    origin)."""
    T = o.T_base
    n = T.rotation[:, int(np.argmin(o.size))] if o.shape == "box" else T.rotation[:, 0]
    if float(n @ T.translation) < 0:
        n = -n
    return replace(o, T_base=pin.SE3(T.rotation, T.translation + by * n))


def _leaf_normal(ctx: OpenerContext) -> np.ndarray:
    """The leaf's normal away from the robot, in base_footprint (the perceived `doors`' x
    turned by the leaf's perceived angle)."""
    for o in ctx.world.obstacles:
        if o.name == "door_leaf" and o.shape == "box":
            n = o.T_base.rotation[:, int(np.argmin(o.size))]
            return n if float(n @ o.T_base.translation) >= 0 else -n
    return np.asarray(ctx.T_base("doors").rotation[:, 0])


def _hand_points(ctx: OpenerContext, rows: np.ndarray) -> np.ndarray:
    """The working hand's tool, palm and fingertip frames' origins at each row of the arm's
    joints [m, base_footprint], shape (rows, 4, 3)."""
    q = ctx.q_full()
    p = ctx.side[0]
    frames = [
        ctx.tool,
        f"{p}_gripper_palm_link",
        f"{p}_gripper_l_finger_tip_link",
        f"{p}_gripper_r_finger_tip_link",
    ]
    pts = []
    for row in rows:
        conf = ctx.configuration(ctx.robot.with_group(q, ctx.group, row))
        pts.append([conf.T_base_frame(f).translation for f in frames])
    return np.array(pts)


def _speed_to_leaf(ctx: OpenerContext, traj: Trajectory) -> float:
    """The fastest any of the working hand's tool, palm and fingertip frames moves toward the
    leaf (along its normal) on `traj` [m/s] (forward kinematics at its samples)."""
    toward = np.diff(_hand_points(ctx, traj.positions), axis=0) @ _leaf_normal(ctx)
    dt = np.maximum(np.diff(traj.times), 1e-9)
    return float(np.max(toward.max(axis=1) / dt, initial=0.0))
