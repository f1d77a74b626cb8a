"""Swing a pull door wide with the base: the hand holds the leaf's edge, arm and base move as one.

The hand holds the latch edge (`pull.hook_edge`). The leaf's angle goes from where the pull left it
to `SWING_ANGLE` on a smooth profile (`carry.profile`); at each control tick the hand's goal is its
grasp carried about the hinge axis by that angle (the hinge from the door frames, fixed in
`odom_combined`), and the base's reference pose keeps the hand at a point of the arm's workspace
that moves from where it is at the start to `HAND_END` in front of the base, the base facing the
doorway all the while: the base backs away from the leaf's sweep and slides towards the hinge side
as the edge swings past it (Jain & Kemp 2010: the omnidirectional base makes the arm's workspace
follow the mechanism). The base tracks its reference with the `PathFollower`, and the hand's goal
is put into `base_footprint` with the odometry of that tick, so the arm takes up the base's
tracking error.

Where the base's speed cap sets the swing's pace (`thesis`), the arm takes up part of the bow
of the base's path, the base on a straighter line between the same two ends, as much as the
servo's dry run follows with room to spare (`swing_path`), and the ramps are timed by the
base's and the leaf's own peak rates; where the leaf's `MAX_RATE` sets it (`fast`), the swing
is as before.

The hand is compliant across the arc (an admittance, soft radially and along the axis, stiff
along the arc's tangent), so an error of the hinge estimate costs a few newtons, not the grip.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np
import pinocchio as pin

from dooropen.backend.base import JointState, Side
from dooropen.collision.door_scene import LEAF_OBSTACLE_NAMES
from dooropen.collision.obstacles import Obstacle
from dooropen.control import CartesianServo
from dooropen.opener.carry import (
    RAMP,
    carry_leaf,
    hinge_odom,
    profile,
    ramp_time,
    rotation_about,
    timing,
)
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.handle import wait_open
from dooropen.opener.posture import PostureServo
from dooropen.opener.swing_path import (
    STRAIGHT,
    STRAIGHT_MARGIN,
    base_plan,
    hand_in_base,
    hand_rel,
    linear,
    path_length,
    swing_timing,
)
from dooropen.opener.through import ARM_LAG_S
from dooropen.planning import Trajectory

__all__ = [
    "HAND_END",
    "SWING_ANGLE",
    "DuringSwing",
    "SwingPlan",
    "arm_arrived",
    "base_plan",
    "clear_of_swing",
    "raised",
    "swing_door",
    "track_at",
]

log = logging.getLogger(__name__)

#: The leaf's angle at the end of the swing [rad] (about 95°: the leaf is out of the doorway).
SWING_ANGLE = 1.66
#: Where the hand ends in front of the base [m]: ahead, and to the side of its own shoulder
#: (y for a hinge on the right, whose working arm is the left; mirrored for one on the left),
#: so that the arm does not cross the front of the body.
HAND_END = (0.55, 0.12)
#: The hinge is fitted to the hand's path once the swing has gone this far [rad].
FIT_AFTER = 0.45
#: The shortest partial swing worth its regrasp [rad].
MIN_PARTIAL = 0.25
#: Share of the profile's speed caps the base may use along its reference (the command is
#: clamped at the cap; the rest is the path follower's room to correct). 0.95 binds only
#: where the base sets the pace (`thesis`; with `fast` the leaf's `MAX_RATE` does): 0.85
#: before; 0.95 was reverted once (f96d03f) when, together with `pull._wait_closed`, a `fast`
#: episode lost the leaf; measured again on its own (2026-12-16, see `spring`): the base
#: tracks its reference to 1 mm in swing and gap (`thesis`).
SPEED_SHARE = 0.95
#: The gripper's opening when it lets go of the leaf's edge [m].
EDGE_OPEN = 0.09
#: Fastest the leaf is swung [rad/s].
MAX_RATE = 0.45
#: The open fingers slide off the leaf's edge in this share of `contact_time` (`release_edge`):
#: 0.1-0.12 m along the fingers, away from the leaf (0.6 before: the base stood 0.3-0.4 s
#: longer at each of the pull doors' two let-goes).
SLIDE_SHARE = 0.3


def hand_end(ctx: OpenerContext) -> np.ndarray:
    """Where the hand ends the swing in front of the base (planar, base frame) [m]: the
    strategy's `ctx.hand_end` or `HAND_END`, mirrored for a hinge on the left."""
    fwd, side = ctx.hand_end if ctx.hand_end is not None else HAND_END
    return np.array([fwd, (1.0 if ctx.hinge_right() else -1.0) * side])


class DryArm:
    """Stands in for the backend in a dry run of the servo: the arm is where it is commanded."""

    def __init__(self, names: tuple[str, ...], position: np.ndarray) -> None:
        self.names, self.position = names, position.copy()

    def joint_state(self) -> JointState:
        z = np.zeros_like(self.position)
        return JointState(0.0, self.names, self.position.copy(), z, z)

    def set_joint_targets(self, targets: dict[str, float]) -> None:
        for n, v in targets.items():
            self.position[self.names.index(n)] = v


def track_at(track: list[tuple[float, np.ndarray]], s: float) -> np.ndarray:
    """The joints at `s` in a dry run's (time [s] or share, joints) samples `track`, in
    order: linear between samples, the first or last beyond them."""
    ss = np.array([t[0] for t in track])
    qs = np.array([t[1] for t in track])
    return np.array([np.interp(s, ss, qs[:, j]) for j in range(qs.shape[1])])


def swing_reach(
    ctx: OpenerContext,
    T_bh0: pin.SE3,
    sweep: float,
    q_grasp: np.ndarray,
    ticks: int = 150,
    track: list[tuple[float, np.ndarray]] | None = None,
    straight: float = 0.0,
) -> float:
    """Share of the swing the working arm follows from the grasp `T_bh0` (base frame): a dry
    run of the swing's own servo (`PostureServo`) on the kinematic model, from the arm's
    configuration at the grasp `q_grasp` (full joint vector) along the hand's goals, until its
    residual passes 1 cm or a joint comes within 0.02 rad of a limit (kinematics only:
    nothing moves); `track`, if given, gets the arm's (share of the swing, joints) at every
    tick; `straight`: the share of the base path's bow the arm takes up (`hand_rel`)."""
    p_o, k_o = hinge_odom(ctx)
    T_bo = ctx.backend.odometry().T_odom_base.inverse()
    p, k = T_bo.act(p_o), T_bo.rotation @ k_o
    rel_at = hand_rel(
        T_bh0.translation, T_bh0.translation[:2], hand_end(ctx), p, k, sweep, straight
    )
    js = ctx.backend.joint_state()
    dry = DryArm(js.names, js.position)
    idx = [js.names.index(n) for n in ctx.robot.groups[ctx.group]]
    dry.position[idx] = q_grasp[ctx.robot.group_indices(ctx.group)]
    servo = PostureServo(dry, ctx.robot, ctx.side)  # type: ignore[arg-type]
    lo, hi = ctx.robot.limits(ctx.group)
    if track is not None:
        track.append((0.0, dry.position[idx].copy()))
    for i in range(1, ticks + 1):
        u = 0.5 * (1 - math.cos(math.pi * i / ticks))
        res = servo.command(hand_in_base(T_bh0, p, k, sweep, rel_at, u))
        qa = dry.position[idx]
        if track is not None:
            track.append((u, qa.copy()))
        if res > 0.01 or float(np.min(np.minimum(qa - lo, hi - qa))) < 0.02:
            return (i - 1) / ticks
    return 1.0


@dataclass(frozen=True)
class SwingPlan:
    """A swing about to start, for what runs during it (`swing_door`'s `during`).

    Attributes:
        plan: The base's reference positions (n, 2) in odom along the swing [m].
        hinge: A point and the direction of the hinge axis in odom.
        sweep: Angle the leaf turns [rad].
        duration: The swing's duration [s]. ramp: Its profile's ramp share
            (`carry.profile`: the leaf at `profile(t / duration, ramp)` of `sweep` at time t).
        track: The working arm's (share of the swing, joints) along it, from the servo's dry
            run (`swing_reach`).
        moving: The other arm's trajectory still running, and when it was sent [s, sim].
    """

    plan: np.ndarray
    hinge: tuple[np.ndarray, np.ndarray]
    sweep: float
    duration: float
    ramp: float
    track: tuple[tuple[float, np.ndarray], ...]
    moving: tuple[Trajectory, float]


class DuringSwing(Protocol):
    """Called at each control tick of the swing with its time [s]; `sent`: the other arm's
    trajectory it sent and when [s, sim], or None."""

    sent: tuple[Trajectory, float] | None

    def __call__(self, t: float) -> None: ...


def swing_door(
    ctx: OpenerContext,
    deadline: float,
    during: Callable[[SwingPlan], DuringSwing | None] | None = None,
) -> str:
    """Carry the held edge from `ctx.door_angle` to `ctx.swing_to` (default `SWING_ANGLE`)
    with arm and base.

    `during`, given the swing about to start while the other arm still moves, may return
    what runs at each of its control ticks (`spring.swing_wide`); if that sends the other
    arm on, `ctx.moving_arm` is that move when the swing ends (else the other arm is checked
    to have arrived).

    A dry run of the servo from the arm's configuration says how much of the swing the arm
    can follow from this grasp; if not all, the hand carries the leaf that far (less a
    margin), lets go and backs off, and the machine takes the edge again (`retry`, counted).
    """
    sweep = (ctx.swing_to or SWING_ANGLE) - ctx.door_angle
    if sweep <= 0.05:
        return "done"
    p, k = hinge_odom(ctx)
    o = ctx.backend.odometry()
    T_bh = ctx.tool_pose_measured()
    T_oh0 = o.T_odom_base * T_bh
    rel0 = T_bh.translation[:2]
    rel1 = hand_end(ctx)
    track: list[tuple[float, np.ndarray]] = []
    share = swing_reach(ctx, T_bh, sweep, ctx.q_full(), track=track)
    partial = share < 1.0
    straight = 0.0
    if partial:  # as far as the arm follows (the cosine profile's share at that time)
        u = max(0.5 * (1 - math.cos(math.pi * share)) - 0.08, 0.0)
        if u * sweep < MIN_PARTIAL:
            raise CheckError(
                f"swinging the door: the arm cannot follow the leaf from this grasp "
                f"({u * sweep:.2f} rad of {sweep:.2f})"
            )
        rel1 = (1 - u) * rel0 + u * rel1
        sweep *= u
    v_max = SPEED_SHARE * ctx.config.drive.max_lin
    bowed = path_length(base_plan(T_oh0.translation, linear(rel0, rel1), p, k, sweep, o.yaw))
    if not partial and bowed / v_max > sweep / MAX_RATE:
        # The base sets the pace (`thesis`): the base on a straighter path, as much of it as
        # the arm follows all the way (`swing_path`).
        q = ctx.q_full()
        for s in STRAIGHT:  # (followed with `STRAIGHT_MARGIN` more too: room for the leaf)
            if swing_reach(ctx, T_bh, sweep, q, straight=min(1.0, s + STRAIGHT_MARGIN)) < 1.0:
                continue
            straight_track: list[tuple[float, np.ndarray]] = []
            if swing_reach(ctx, T_bh, sweep, q, track=straight_track, straight=s) >= 1.0:
                straight, track = s, straight_track
                break
    T_ob = o.T_odom_base
    rel_b = hand_rel(
        T_bh.translation, rel0, rel1, T_ob.inverse().act(p), T_ob.rotation.T @ k, sweep, straight
    )
    plan = base_plan(T_oh0.translation, rel_b, p, k, sweep, o.yaw)
    # The sweep's duration: the base's path at SPEED_SHARE of the caps, the leaf at MAX_RATE,
    # at the profile's peak (`carry.timing`); where the base sets the pace its ramps as short
    # as its acceleration and the leaf's allow at their own peak rates on this swing
    # (`swing_path.swing_timing`), else as short as the base's acceleration allows at its cap.
    length = path_length(plan)
    acc = ctx.config.drive.max_lin_acc
    if length / v_max > sweep / MAX_RATE:
        duration, ramp = swing_timing(length, sweep, v_max, MAX_RATE, acc)
    else:  # the leaf sets the pace (`fast`)
        spans = ((length, v_max), (sweep, MAX_RATE))
        duration, ramp = timing(spans, ramp_time(v_max, acc), 1.0)
    log.info(
        "swinging the door %.2f rad in %.2f s (base path %.2f m, the arm taking up %.0f%% of "
        "its bow)",
        sweep,
        duration,
        length,
        100 * straight,
    )
    moving, ctx.moving_arm = ctx.moving_arm, None
    if moving is not None:  # the other arm still on its way (`spring.release_handle_arm`)
        wait = clear_of_swing(ctx, moving[0], moving[1], plan, (p, k), sweep, duration, ramp)
        log.info("swinging the door: waits %.2f s for the other arm's move", wait)
        ctx.wait(wait, deadline)
        other: Side = "right" if moving[0].names[0].startswith("r_") else "left"
        if ctx.backend.gripper_state(other).in_contact:  # (the hand left the handle open)
            raise CheckError("swinging the door: the other hand still touches the handle")
    tick = None
    if during is not None and moving is not None and not partial:
        # Something to send on its way during the swing (`spring.swing_wide`).
        tick = during(SwingPlan(plan, (p, k), sweep, duration, ramp, tuple(track), moving))
    moved = carry_leaf(
        ctx,
        sweep,
        duration,
        deadline,
        "swinging the door",
        rel1,
        FIT_AFTER,
        ramp=ramp,
        rel_at=rel_b if straight > 0.0 else None,  # (None: the line to rel1, as before)
        on_tick=tick,
    )
    if tick is not None and tick.sent is not None:
        ctx.moving_arm = tick.sent  # the next step waits for it
    elif moving is not None:
        arm_arrived(ctx, moving[0], deadline, "the other arm during the swing")
    ctx.door_angle += moved
    log.info("door swung to %.2f rad", ctx.door_angle)
    if moved < 0.8 * sweep:
        raise CheckError(f"swinging the door: the hand carried it only {moved:.2f} rad")
    if partial:
        release_edge(ctx, deadline)
        ctx.retry_reason = (
            f"swinging the door: the arm follows only {share:.0%} of the swing from its "
            f"grasp; the edge taken again at {ctx.door_angle:.2f} rad"
        )
        return "retry"
    return "done"


def raised(ctx: OpenerContext, moving: tuple[Trajectory, float] | None) -> bool:
    """Whether the other arm's move `moving` has ended within 0.05 rad of its goal."""
    if moving is None:
        return True
    names = list(moving[0].names)
    b = ctx.backend
    err = float(np.max(np.abs(b.joint_state().positions(names) - moving[0].positions[-1])))
    return b.trajectory_done(names) and err <= 0.05


def release_edge(ctx: OpenerContext, deadline: float, back: float = 0.12) -> None:
    """Open the hand and slide the fingers `back` [m] off the edge along them."""
    b = ctx.backend
    b.set_gripper(ctx.side, EDGE_OPEN, ctx.config.gripper_effort)
    wait_open(ctx, deadline, EDGE_OPEN)  # (it waited 0.3 s; the fingers open in ~0.05 s)
    servo = CartesianServo(b, ctx.robot, ctx.side)
    servo.sync()
    T = servo.measured_pose()
    n = 25
    for a in np.linspace(0.0, 1.0, n + 1)[1:]:
        servo.command(pin.SE3(T.rotation, T.translation - a * back * T.rotation[:, 0]))
        b.step(max(1, round(SLIDE_SHARE * ctx.config.contact_time / n / b.timestep)))
    if b.gripper_state(ctx.side).in_contact:
        raise CheckError("letting go of the leaf's edge: still held")


#: Steps [s] of the search for the swing's start while another arm still moves.
START_STEP = 0.1
#: The leaf is checked every this much of its turn while another arm still moves [rad].
LEAF_STEP = 0.03


def clear_of_swing(
    ctx: OpenerContext,
    traj: Trajectory,
    t_sent: float,
    plan: np.ndarray,
    hinge: tuple[np.ndarray, np.ndarray],
    sweep: float,
    duration: float,
    ramp: float = RAMP,
) -> float:
    """How long [s] to wait before the swing starts so that the rest of arm trajectory
    `traj` (sent at `t_sent` [s, sim], planned round the leaf where it stands) stays clear of
    the leaf and its lever as the swing carries them until the arm is there: the leaf where
    the swing will have turned it, seen from where the base will be (`plan`, the base's
    positions in odom along the swing; `hinge` a point and the direction of the axis in
    odom), every `LEAF_STEP` of its turn (`ramp`: the swing's `carry.profile`). The whole
    rest of the trajectory if no earlier start is clear."""
    b, world = ctx.backend, ctx.world
    nominal = world.obstacles
    leaf = [o for o in nominal if o.name in LEAF_OBSTACLE_NAMES]
    group = "right_arm" if traj.names[0].startswith("r_") else "left_arm"
    cols = [list(traj.names).index(n) for n in ctx.robot.groups[group]]
    o = b.odometry()
    T_ob0, R = o.T_odom_base, o.T_odom_base.rotation
    elapsed = b.time - t_sent
    rest = max(float(traj.duration) - elapsed, 0.0)
    n = len(plan)
    try:
        checker = world.group_checker(group)
        checker.set_fixed(ctx.q_full())
        for wait in np.arange(0.0, rest, START_STEP):
            # The samples the arm may still be at once the leaf moves (lagging by up to
            # `ARM_LAG_S`): those it has passed by then were planned round the leaf standing.
            todo = traj.positions[traj.times + ARM_LAG_S >= elapsed + wait][:, cols]
            # Where the leaf goes while the arm still moves (the share of the swing by then).
            u_end = profile((rest - wait) / duration, ramp)
            copies = list(nominal)
            for i, u in enumerate(np.linspace(0.0, u_end, 2 + int(u_end * abs(sweep) / LEAF_STEP))):
                xy = plan[min(n - 1, round(float(u) * (n - 1)))]
                T_ob = pin.SE3(R, np.array([xy[0], xy[1], T_ob0.translation[2]]))
                T_rel = T_ob.inverse() * rotation_about(*hinge, float(u) * sweep) * T_ob0
                copies += [
                    Obstacle(f"{x.name}_{i}", x.shape, T_rel * x.T_base, x.size) for x in leaf
                ]
            world.set_obstacles(copies)
            if all(checker.is_valid(q) for q in todo):
                return float(wait)
    finally:
        world.set_obstacles(nominal)
    return rest


def arm_arrived(ctx: OpenerContext, traj: Trajectory, deadline: float, what: str) -> None:
    """Wait for arm trajectory `traj` to end (and settle), and check it got there.

    Raises:
        CheckError: The arm is more than 0.05 rad from the trajectory's end.
    """
    b, names = ctx.backend, list(traj.names)
    ctx.wait_trajectory(names, deadline)
    ctx.wait(ctx.config.settle, deadline)
    err = float(np.max(np.abs(b.joint_state().positions(names) - traj.positions[-1])))
    if err > 0.05:
        raise CheckError(f"{what}: arm did not get there (joint error {err:.3f} rad)")
