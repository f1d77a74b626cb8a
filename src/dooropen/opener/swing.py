"""Swing a pull door wide with the base: the hand holds the leaf's edge, arm and base move as one.

The hand holds the latch edge (`pull.hook_edge`). The leaf's angle goes from where the pull
left it to `SWING_ANGLE` on a smooth (cosine) profile; at each control tick the hand's goal is
its grasp carried about the hinge axis by that angle (the hinge from the door frames, fixed in
`odom_combined`), and the base's reference pose keeps the hand at a point of the arm's
workspace that moves from where it is at the start to `HAND_END` in front of the base, the base
facing the doorway all the while: the base backs away from the leaf's sweep and slides towards
the hinge side as the edge swings past it (Jain & Kemp 2010: the omnidirectional base makes
the arm's workspace follow the mechanism). The base tracks its reference with the
`PathFollower`, and the hand's goal is put into `base_footprint` with the odometry of that
tick, so the arm takes up the base's tracking error.

The hand is compliant across the arc (an admittance, soft radially and along the axis, stiff
along the arc's tangent), so an error of the hinge estimate costs a few newtons, not the grip.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pinocchio as pin

from dooropen.control import Admittance, AdmittanceGains, CartesianServo, HandForce
from dooropen.messages import RotDir
from dooropen.opener.config import CheckError
from dooropen.opener.context import ODOM, OpenerContext

__all__ = ["HAND_END", "SWING_ANGLE", "base_plan", "swing_door"]

log = logging.getLogger(__name__)

#: The leaf's angle at the end of the swing [rad] (about 95°: the leaf is out of the doorway).
SWING_ANGLE = 1.66
#: Where the hand ends in front of the base [m]: ahead, and to the side of its own shoulder
#: (y for a hinge on the right, whose working arm is the left; mirrored for one on the left),
#: so that the arm does not cross the front of the body.
HAND_END = (0.55, 0.12)
#: Share of the profile's speed caps the base may use along its reference.
SPEED_SHARE = 0.7
#: Fastest the leaf is swung [rad/s].
MAX_RATE = 0.45
GAINS = AdmittanceGains(
    stiffness=(150.0, 2500.0, 300.0),
    damping=(300.0, 300.0, 300.0),
    max_offset=0.05,
    max_speed=0.1,
    deadband=3.0,
)


def _rot(p: np.ndarray, k: np.ndarray, a: float) -> pin.SE3:
    """Rotation by `a` [rad] about the axis through `p` along `k` (a rigid transform)."""
    R = pin.AngleAxis(a, k).matrix()
    return pin.SE3(R, p - R @ p)


def base_plan(
    hand0: np.ndarray,
    rel0: np.ndarray,
    rel1: np.ndarray,
    p: np.ndarray,
    k: np.ndarray,
    sweep: float,
    yaw: float,
    n: int = 60,
) -> np.ndarray:
    """The base's planar reference positions (n, 2) along the sweep, in odom.

    Args:
        hand0: The hand's position at the start, in odom [m].
        rel0: The hand in the base's frame at the start (planar) [m].
        rel1: ... at the end [m].
        p: A point of the hinge axis in odom [m]. k: Its direction (positive opens).
        sweep: Angle the leaf turns [rad].
        yaw: The base's constant heading [rad].
        n: Samples.
    """
    c, s = math.cos(yaw), math.sin(yaw)
    R2 = np.array([[c, -s], [s, c]])
    out = np.empty((n, 2))
    for i, u in enumerate(np.linspace(0.0, 1.0, n)):
        h = _rot(p, k, u * sweep).act(hand0)
        rel = (1 - u) * rel0 + u * rel1
        out[i] = h[:2] - R2 @ rel
    return out


def swing_door(ctx: OpenerContext, deadline: float) -> str:
    """Carry the held edge from `ctx.door_angle` to `SWING_ANGLE` with arm and base."""
    b = ctx.backend
    sweep = SWING_ANGLE - ctx.door_angle
    if sweep <= 0.05:
        return "done"
    ctx.publish_odometry()
    T_ob = b.odometry().T_odom_base
    T_od = ctx.tree.lookup_transform(ODOM, "doors")
    sign = -1.0 if ctx.description.rot_dir is RotDir.CLOCKWISE else 1.0
    p = T_od.translation.copy()
    k = sign * T_od.rotation[:, 2]  # positive opens, in odom
    servo = CartesianServo(b, ctx.robot, ctx.side)
    hand = HandForce(b, ctx.robot, ctx.side)
    servo.sync()
    T_bh0 = servo.measured_pose()
    servo.command(T_bh0)
    ctx.wait(0.06, deadline)
    hand.zero()  # the leaf's pull on the hand is what it is now; changes are what matter
    T_oh0 = T_ob * T_bh0
    yaw0 = b.odometry().yaw
    sy = 1.0 if ctx.hinge_right() else -1.0
    rel0 = T_bh0.translation[:2].copy()
    rel1 = np.array([HAND_END[0], sy * HAND_END[1]])
    plan = base_plan(T_oh0.translation, rel0, rel1, p, k, sweep, yaw0)
    # The sweep's duration: the base's path at SPEED_SHARE of the caps, the leaf at MAX_RATE,
    # on a cosine profile (peak rate pi/2 times the mean).
    length = float(np.sum(np.linalg.norm(np.diff(plan, axis=0), axis=1)))
    v_max = SPEED_SHARE * ctx.config.drive.max_lin
    duration = max(math.pi / 2 * length / v_max, math.pi / 2 * sweep / MAX_RATE, 1.0)
    log.info("swinging the door %.2f rad in %.1f s (base path %.2f m)", sweep, duration, length)
    adm = Admittance(GAINS)
    follower = ctx.driver.path_follower()
    period = ctx.config.drive.control_period
    steps = max(1, round(period / b.timestep))
    c, s_ = math.cos(yaw0), math.sin(yaw0)
    R2 = np.array([[c, -s_], [s_, c]])
    t0 = b.time

    def ref(t: float) -> tuple[pin.SE3, np.ndarray]:
        u = 0.5 * (1 - math.cos(math.pi * min(max(t / duration, 0.0), 1.0)))
        T = _rot(p, k, u * sweep) * T_oh0
        rel = (1 - u) * rel0 + u * rel1
        return T, T.translation[:2] - R2 @ rel

    i = 0
    while True:
        t = b.time - t0
        T_goal, xy = ref(t)
        _, xy_next = ref(t + period)
        v = (xy_next - xy) / period
        follower.step_toward(float(xy[0]), float(xy[1]), yaw0, float(v[0]), float(v[1]), 0.0)
        T_ob = b.odometry().T_odom_base
        T_bg = T_ob.inverse() * T_goal
        # Compliance across the arc: the force off the tangent moves the hand off the arc.
        p_b = T_ob.inverse().act(p)
        k_b = T_ob.inverse().rotation @ k
        r = T_bg.translation - p_b
        r -= (r @ k_b) * k_b
        radial = r / max(float(np.linalg.norm(r)), 1e-9)
        tangent = np.cross(k_b, radial)
        adm.set_frame(np.column_stack([radial, tangent, k_b]))
        f = hand.force()
        off = adm.update(period, f - (f @ tangent) * tangent)
        res = servo.command(pin.SE3(T_bg.rotation, T_bg.translation + off))
        if i % 25 == 0:
            log.debug(
                "swing %.2f s: servo residual %.3f m, hand error %.3f m, force %s N",
                t,
                res,
                float(np.linalg.norm(servo.measured_pose().translation - T_bg.translation)),
                np.round(f, 1),
            )
        b.step(steps)
        i += 1
        if i % 10 == 0:
            gs = b.gripper_state(ctx.side)
            if not gs.in_contact:
                follower.stop()
                raise CheckError(
                    f"swinging the door: lost the leaf's edge at {t:.1f} s of {duration:.1f} s "
                    f"(pads {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
                )
        if t >= duration or b.time >= deadline:
            break
    for _ in range(200):  # brake: rate-limited commands to standstill
        cmd = follower.stop()
        b.step(steps)
        if abs(cmd.vx) + abs(cmd.vy) + abs(cmd.wz) < 1e-6:
            break
    if b.time >= deadline:
        raise CheckError("swinging the door: deadline passed")
    T_oh = b.odometry().T_odom_base * servo.measured_pose()
    moved = _angle_about(p, k, T_oh0.translation, T_oh.translation)
    ctx.door_angle += moved
    ctx.publish_odometry()
    log.info(
        "door swung to %.2f rad (base tracking error up to %.3f m)",
        ctx.door_angle,
        follower.max_position_error,
    )
    if moved < 0.8 * sweep:
        raise CheckError(f"swinging the door: the hand carried it only {moved:.2f} rad")
    return "done"


def _angle_about(p: np.ndarray, k: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    u, v = a - p, b - p
    u, v = u - (u @ k) * k, v - (v @ k) * k
    return math.atan2(float(np.cross(u, v) @ k), float(u @ v))
