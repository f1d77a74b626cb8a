"""Carry a held leaf about its hinge: a compliant arc, the hinge fitted on the way, the base along.

The hand holds the leaf (its handle, or its edge) and the leaf turns about the hinge by a
given angle on a smooth profile (`profile`: cosine ramps, a constant rate between). At each
control tick the hand's goal is its grasp carried about the hinge axis (fixed in
`odom_combined`) and is put into `base_footprint` with that tick's odometry, so the arm takes
up the base's tracking error. Optionally the base moves
too: its reference keeps the hand at a point in front of it that moves from where it is to
`rel_end`, the base's heading constant (`PathFollower`).

The hand is compliant across the arc (an admittance, soft radially and along the axis, stiff
along the tangent), so the leaf, not the plan, guides the hand where the hinge estimate is
wrong, and the hand's measured path (in odom) is the leaf's true arc: the hinge is fitted to
it as it goes (`fit_circle` with the known vertical axis: Jain & Kemp 2010) and the rest of
the arc turns about the fitted axis. The fit is kept in `ctx.hinge_estimate` for the next
steps (the edge's position, the swing).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.backend.base import GripperState
from dooropen.control import Admittance, AdmittanceGains, HandForce
from dooropen.estimation import EstimationError, fit_circle
from dooropen.messages import RotDir
from dooropen.opener.config import CheckError
from dooropen.opener.context import ODOM, OpenerContext
from dooropen.opener.posture import PostureServo

__all__ = [
    "GAINS",
    "PEAK",
    "RAMP_S",
    "carry_leaf",
    "hinge_odom",
    "profile",
    "ramp_time",
    "rotation_about",
    "timing",
]

log = logging.getLogger(__name__)

GAINS = AdmittanceGains(
    stiffness=(150.0, 2500.0, 300.0),
    damping=(300.0, 300.0, 300.0),
    max_offset=0.05,
    max_speed=0.1,
    deadband=3.0,
)
#: Share of the motion's duration spent speeding up (and again slowing down) on cosine ramps;
#: the middle runs at a constant rate (a plain cosine profile peaks at pi/2 times its mean
#: rate, this one at `PEAK`, so the same caps allow a shorter motion).
RAMP = 0.3
#: The profile's peak rate over its mean.
PEAK = 1.0 / (1.0 - RAMP)
#: A long motion's ramps last this long [s] at least (`timing`): a share of a long motion's
#: duration would spend seconds speeding up to a cap the base reaches in a fraction of one.
RAMP_S = 0.6
#: Share of the base's acceleration cap a ramp may use (the follower keeps the rest to track).
ACC_SHARE = 0.8
#: Refit the hinge every time the hand has swept this much more [rad].
REFIT_EVERY = 0.12
#: A fit is taken when its points lie this close to the circle [m] ...
FIT_RMS = 0.003
#: ... and its centre this close to the described hinge [m]. The hinge from the handle in
#: the hand (`pull.felt_hinge`) moves the frames, not their heading: a heading error δ of the
#: frames leaves the hinge r·δ off along the handle's arc (r: 0.7-1.1 m). Coverage matrix
#: seed 22013 (frames 0.087 rad off from a start 2.6 m away): the estimate 113 mm off, the
#: swing's fit at 0.45 rad on the true hinge (rms 0.0 mm, radius 1.191 m, the leaf's 1.191)
#: refused at 0.1 m; carried about the wrong hinge the hand's goal left the leaf's arc, the
#: admittance's 5 cm ran out, the arm pulled 114 N across the arc and the leaf slipped out.
FIT_NEAR = 0.15


def rotation_about(p: np.ndarray, k: np.ndarray, a: float) -> pin.SE3:
    """Rotation by `a` [rad] about the axis through `p` along `k` (a rigid transform)."""
    R = pin.AngleAxis(a, k).matrix()
    return pin.SE3(R, p - R @ p)


def profile(s: float, ramp: float = RAMP) -> float:
    """Share of the motion done at share `s` of its duration (0–1): cosine ramps of share
    `ramp` (0–0.5) at both ends (zero rate and acceleration continuous at the start and end),
    a constant rate `1 / (1 - ramp)` in between (`PEAK` for the default `RAMP`)."""
    s = min(max(s, 0.0), 1.0)
    if s > 0.5:
        return 1.0 - profile(1.0 - s, ramp)
    peak = 1.0 / (1.0 - ramp)
    if s < ramp:  # (never below 0: the two terms cancel near the start)
        return max(0.0, peak * (s / 2 - ramp / (2 * math.pi) * math.sin(math.pi * s / ramp)))
    return peak * (ramp / 2 + s - ramp)


def ramp_time(speed: float, acc: float, least: float = RAMP_S) -> float:
    """How long [s] a cosine ramp up to `speed` [m/s] takes at `ACC_SHARE` of the
    acceleration cap `acc` [m/s²] (its peak acceleration is pi/2 times the mean), at least
    `least` [s]."""
    return max(least, math.pi / 2 * speed / (ACC_SHARE * acc))


def timing(
    spans: tuple[tuple[float, float], ...], ramp_s: float = RAMP_S, least: float = 0.0
) -> tuple[float, float]:
    """Duration [s] and ramp share (for `profile`) of a motion covering each `(amount, cap)`
    of `spans` (a distance [m] or angle [rad] and its rate cap) at no more than its cap.

    The ramps last `ramp_s` [s] where that is quicker than the default share `RAMP` of the
    motion (long motions), so a long motion runs nearly all its time at the caps; the
    duration is at least `least` [s].
    """
    t_cap = max((abs(a) / c for a, c in spans), default=0.0)
    duration = max(least, min(PEAK * t_cap, t_cap + ramp_s), 1e-3)
    return duration, min(RAMP, ramp_s / duration)


def hinge_odom(ctx: OpenerContext) -> tuple[np.ndarray, np.ndarray]:
    """A point of the hinge axis and its direction (positive opens) in `odom_combined`: the
    fitted one if the hand has felt it, else the door frames'."""
    if ctx.hinge_estimate is not None:
        p, k = ctx.hinge_estimate
        return p.copy(), k.copy()
    T_od = ctx.tree.lookup_transform(ODOM, "doors")
    sign = -1.0 if ctx.description.rot_dir is RotDir.CLOCKWISE else 1.0
    return T_od.translation.copy(), sign * T_od.rotation[:, 2]


def carry_leaf(
    ctx: OpenerContext,
    sweep: float,
    duration: float,
    deadline: float,
    what: str,
    rel_end: np.ndarray | None = None,
    fit_after: float | None = None,
    grip: bool = True,
    ramp: float = RAMP,
    rel_at: Callable[[float], np.ndarray] | None = None,
    on_tick: Callable[[float], None] | None = None,
    twist: Callable[[float], pin.SE3] | None = None,
    reach_ends: float | None = None,
    held: Callable[[GripperState], bool] | None = None,
) -> float:
    """Turn the held leaf by `sweep` [rad] in `duration` [s]; return the angle it turned.

    Args:
        ctx: The context (the working arm holds the leaf).
        sweep: Angle to turn the leaf, positive opening [rad].
        duration: Duration of the motion [s].
        deadline: Simulation time by which it must end [s].
        what: What is being done, for the messages.
        rel_end: Where the hand ends in front of the base (planar, base frame) [m]; None: the
            base stays.
        fit_after: Fit the hinge once the hand has swept this far [rad] (a shorter arc
            leaves the radius, and so the centre, ill-determined), and again every
            `REFIT_EVERY`; None: no fit.
        grip: The hand grips the leaf (checked on the way); False: it props it (a closed
            hand beside a face).
        ramp: Share of the duration of each of the profile's ramps (`profile`, `timing`).
        rel_at: Where the hand is in front of the base at share u (0–1) of the motion
            (planar, base frame at the start) [m], instead of on the straight line to
            `rel_end` (which must be given too: the base moves).
        on_tick: Called at each control tick with the motion's time [s] before the tick's
            commands (e.g. to send the other arm on its way at a planned time).
        twist: The hand's goal moved by this transform in its own frame at share u (0-1)
            of the motion (e.g. a held knob turned back once the bolt is clear); None: none.
        reach_ends: Stop where the arm's servo is this far [m] from the hand's goal (the
            arm's reach ends: pulling on wrenches the grip), holding the hand where it is;
            None: go on (the caller checks the angle turned).
        held: Whether the gripper's report (every 0.2 s) says the hand still holds the
            leaf; None: both pads touch (`GripperState.in_contact`).

    Raises:
        CheckError: The hand lost the leaf, or the deadline passed.
    """
    b = ctx.backend
    p, k = hinge_odom(ctx)
    servo = PostureServo(b, ctx.robot, ctx.side)
    hand = HandForce(b, ctx.robot, ctx.side)
    servo.sync()
    T_bh0 = servo.measured_pose()
    servo.command(T_bh0)
    ctx.wait(0.06, deadline)
    hand.zero()  # the leaf's pull on the hand is what it is now; changes are what matter
    o = b.odometry()
    T_oh0 = o.T_odom_base * T_bh0
    yaw0 = o.yaw
    R2 = np.array([[math.cos(yaw0), -math.sin(yaw0)], [math.sin(yaw0), math.cos(yaw0)]])
    rel0 = T_bh0.translation[:2].copy()
    follower = ctx.driver.path_follower() if rel_end is not None else None
    adm = Admittance(GAINS)
    period = ctx.config.drive.control_period
    steps = max(1, round(period / b.timestep))
    anchor, th_anchor = T_oh0, 0.0  # the goal turns about (p, k) from this pose and angle
    path = [T_oh0.translation.copy()]
    fitted_at = -math.inf if fit_after is None else fit_after - REFIT_EVERY
    t0 = b.time

    def goal(t: float) -> tuple[pin.SE3, np.ndarray, float]:
        u = profile(t / duration, ramp)
        T = rotation_about(p, k, u * sweep - th_anchor) * anchor
        if rel_at is not None:
            rel = rel_at(u)
        else:
            rel = rel0 if rel_end is None else (1 - u) * rel0 + u * rel_end
        return T, T.translation[:2] - R2 @ rel, u * sweep

    i = 0
    while True:
        t = b.time - t0
        if on_tick is not None:
            on_tick(t)
        T_goal, xy, th = goal(t)
        if twist is not None:
            T_goal = T_goal * twist(profile(t / duration, ramp))
        if follower is not None:
            xy_next = goal(t + period)[1]
            v = (xy_next - xy) / period
            follower.step_toward(float(xy[0]), float(xy[1]), yaw0, float(v[0]), float(v[1]))
        T_ob = b.odometry().T_odom_base
        T_bg = T_ob.inverse() * T_goal
        # Compliance across the arc: the force off the tangent moves the hand off the arc.
        k_b = T_ob.inverse().rotation @ k
        r = T_bg.translation - T_ob.inverse().act(p)
        r -= (r @ k_b) * k_b
        radial = r / max(float(np.linalg.norm(r)), 1e-9)
        tangent = np.cross(k_b, radial)
        adm.set_frame(np.column_stack([radial, tangent, k_b]))
        f = hand.force()
        off = adm.update(period, f - (f @ tangent) * tangent)
        residual = servo.command(pin.SE3(T_bg.rotation, T_bg.translation + off))
        if reach_ends is not None and residual > reach_ends:
            servo.sync()
            servo.command(servo.measured_pose())
            log.info("%s: the arm's reach ends at %.2f rad of %.2f", what, th, sweep)
            break
        b.step(steps)
        i += 1
        if i % 5 == 0:
            path.append((b.odometry().T_odom_base * servo.measured_pose()).translation)
        if fit_after is not None and th - fitted_at > REFIT_EVERY and len(path) >= 8:
            fitted_at = th
            try:
                fit = fit_circle(np.array(path), axis=k)
                shift = fit.centre - p
                shift -= (shift @ k) * k
                if fit.rms < FIT_RMS and float(np.linalg.norm(shift)) < FIT_NEAR:
                    anchor, th_anchor = T_goal, th  # the rest of the arc about the fitted axis
                    p = p + shift
                    ctx.hinge_estimate = (p.copy(), k.copy())
                    log.info(
                        "%s: hinge fitted %.1f mm from the last estimate (rms %.1f mm)",
                        what,
                        1000 * float(np.linalg.norm(shift)),
                        1000 * fit.rms,
                    )
            except EstimationError as exc:
                log.info("%s: hinge not fitted yet (%s)", what, exc)
        if grip and i % 10 == 0:
            gs = b.gripper_state(ctx.side)
            if not (gs.in_contact if held is None else held(gs)):
                if follower is not None:
                    follower.stop()
                raise CheckError(
                    f"{what}: lost the leaf at {t:.1f} s of {duration:.1f} s "
                    f"(pads {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
                )
        if t >= duration or b.time >= deadline:
            break
    if follower is not None:
        for _ in range(200):  # brake: rate-limited commands to standstill
            cmd = follower.stop()
            b.step(steps)
            if abs(cmd.vx) + abs(cmd.vy) + abs(cmd.wz) < 1e-6:
                break
        log.info("%s: base tracking error up to %.3f m", what, follower.max_position_error)
    if b.time >= deadline:
        raise CheckError(f"{what}: deadline passed")
    ctx.publish_odometry()
    T_oh = b.odometry().T_odom_base * servo.measured_pose()
    # How far the hand's grip point turned about the hinge (its heading twists in the grip).
    return _angle_about(p, k, T_oh0.translation, T_oh.translation)


def _angle_about(p: np.ndarray, k: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    u, v = a - p, b - p
    u, v = u - (u @ k) * k, v - (v @ k) * k
    return math.atan2(float(np.cross(u, v) @ k), float(u @ v))
