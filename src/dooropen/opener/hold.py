"""Shared steps of the hand kept on the handle: the base drives forward while the hand holds
the turned handle and the arm follows the door's arc (the thesis' section 3.4 circle method;
pr2_doors' MOVE_THROUGH ∥ PUSH_DOOR), then the hand lets go.

`drive_holding` is one closed loop on simulation time, every `_EVERY` physics steps:

* the door angle the hand asks for, θ(t), rises smoothly (bounded rate and acceleration) to
  `OpenerConfig.hold_angle`;
* the base's reference advances along the door's normal by how far the grip has advanced,
  r·sin θ (the hand stays about `reach` ahead), but never so far that its front corner on the
  hinge side would meet the swinging leaf (`base_advance`);
* the hand's target is the grip on the hinge arc at θ, in `odom_combined`, seen from where
  odometry puts the base now, through a Cartesian servo (`control.CartesianServo`), with an
  admittance soft along the leaf's radius (the hinge comes from the frames, with their error)
  and stiff along the arc (the hand drives the door). The hand keeps its heading in the room
  (the bar turns in the fingers about the closing direction) so the forearm swings away
  from the latch-side jamb as the grip advances, instead of toward it.

The door moves only because the hand pushes it through the handle. A bolt still in the strike
(too small a turn) is felt as `push_by_feel` feels it: the hand pushing `HELD_FORCE` along the
arc before it has moved `GIVE` ends in FAILURE `still latched`, the hand let go, nothing
forced. `let_go` opens the fingers (the lever's spring turns it back) and draws the hand out:
off a lever's free end and back, off a knob straight back.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pinocchio as pin

from dooropen.control import Admittance, AdmittanceGains, CartesianServo, HandForce
from dooropen.kinematics import Configuration
from dooropen.opener import turn
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.handle import KNOB_CLEAR, is_knob
from dooropen.opener.push_feel import GIVE, HELD_FORCE

__all__ = ["BASE_HALF_LENGTH", "BASE_HALF_WIDTH", "base_advance", "drive_holding", "let_go"]

log = logging.getLogger(__name__)

BASE_HALF_WIDTH = 0.335  # PR2 base footprint [m]
BASE_HALF_LENGTH = 0.335
LEAF_MARGIN = 0.08  # the base's front corner stays this far behind the leaf's face [m]
LEAF_THICKNESS = 0.04  # the leaf's assumed thickness (not in the description) [m]
ARM_RADIUS = 0.08  # half the thickness of an arm's link [m]
MAX_REACH = 0.8  # largest distance from the shoulder to the grip while holding [m]
MIN_HOLD_ANGLE = 0.15  # the door must open at least this far by the hand [rad]
MAX_DOOR_RATE = 0.6  # peak door angular speed while holding [rad/s]
DOOR_ACC = 1.0  # door angular acceleration while holding [rad/s²]
MAX_HAND_FORCE = 60.0  # the hand pushing harder than this means the door is stuck [N]
#: Radial / tangential / vertical stiffness of the hand on the hinge arc [N/m].
GAINS = AdmittanceGains(
    stiffness=(200.0, 3000.0, 400.0),
    damping=(300.0, 300.0, 300.0),
    max_offset=0.05,
    max_speed=0.15,
    deadband=3.0,
)
_EVERY = 10  # physics steps per command (20 ms)
#: Letting go of a lever, the hand slides this far along the bar toward its free end [m]: past
#: it from the grip (3.5 cm from the end), with the fingers' half width and a margin.
SLIDE_OFF = 0.08


def base_advance(theta: float, radius: float, points: np.ndarray) -> float:
    """How far the base may advance along the door's normal at door angle `theta` [m].

    Args:
        theta: Door angle [rad].
        radius: Distance of the grip from the hinge axis [m].
        points: (n, 2) points of the robot that must stay behind the swinging leaf: for each,
            its distance from the closed leaf's robot face along the door's normal (before
            it: > 0) and its distance from the hinge along the doorway [m].
    """
    follow = radius * math.sin(theta)
    t = math.tan(min(theta, 1.4))
    clear = float(np.min(points[:, 0] + np.maximum(points[:, 1], 0.0) * t)) - LEAF_MARGIN
    return max(0.0, min(follow, clear))


def _robot_points(ctx: OpenerContext, T_bd: pin.SE3) -> np.ndarray:
    """The base's front corners and the idle arm's joints as `base_advance` points."""
    conf = Configuration(ctx.robot, ctx.q_full())
    other = "r" if ctx.side == "left" else "l"
    pts = [np.array([BASE_HALF_LENGTH, s * BASE_HALF_WIDTH, 0.0]) for s in (-1.0, 1.0)]
    pts += [
        conf.T_base_frame(f"{other}_{n}").translation + np.array([ARM_RADIUS, 0.0, 0.0])
        for n in ("elbow_flex_link", "wrist_flex_link", "gripper_tool_frame")
    ]
    T_db = T_bd.inverse()
    out = []
    for p in pts:
        q = T_db.act(p)
        out.append((-LEAF_THICKNESS - float(q[0]), abs(float(q[1])) - (ARM_RADIUS if p[2] else 0)))
    return np.array(out)


def _angle_profile(theta_end: float, rate: float, acc: float, t: float) -> tuple[float, float]:
    """Door angle and rate at time `t` of a trapezoid in angle from 0 to `theta_end`."""
    t_acc = rate / acc
    if theta_end < rate * t_acc:  # triangular
        t_acc = math.sqrt(theta_end / acc)
        rate = acc * t_acc
    d_acc = 0.5 * acc * t_acc**2
    t_cruise = (theta_end - 2 * d_acc) / rate
    if t <= 0:
        return 0.0, 0.0
    if t < t_acc:
        return 0.5 * acc * t**2, acc * t
    if t < t_acc + t_cruise:
        return d_acc + rate * (t - t_acc), rate
    td = t - t_acc - t_cruise
    if td < t_acc:
        return theta_end - 0.5 * acc * (t_acc - td) ** 2, acc * (t_acc - td)
    return theta_end, 0.0


def _profile_duration(theta_end: float, rate: float, acc: float) -> float:
    """Duration of `_angle_profile`'s trapezoid [s]."""
    t_acc = rate / acc
    if theta_end < rate * t_acc:
        return 2.0 * math.sqrt(theta_end / acc)
    return 2.0 * t_acc + (theta_end - rate * t_acc) / rate


def drive_holding(ctx: OpenerContext, deadline: float) -> str:
    """Base forward while the hand holds the turned handle on the door's arc to `hold_angle`."""
    cfg = ctx.config
    b = ctx.backend
    servo = CartesianServo(b, ctx.robot, ctx.side)
    hand = HandForce(b, ctx.robot, ctx.side)
    servo.sync()
    follower = ctx.driver.path_follower()
    # Everything in odom_combined, from the start.
    T_ob0 = b.odometry().T_odom_base
    p_h, k_b = ctx.hinge_axis()
    T_bd = ctx.T_base("doors")
    T_b_tool0 = servo.measured_pose()
    c = T_ob0.act(p_h)
    k = T_ob0.rotation @ k_b
    p0 = T_ob0.act(T_b_tool0.translation)
    R0 = T_ob0.rotation @ T_b_tool0.rotation
    u = T_ob0.rotation @ T_bd.rotation[:, 0]
    u[2] = 0.0
    u /= np.linalg.norm(u)
    r_vec = p0 - c
    radius = float(np.linalg.norm(r_vec - (r_vec @ k) * k))
    # Base geometry in doors: its front's distance from the leaf's robot face, and how far its
    # hinge-side edge is from the hinge along the doorway.
    points = _robot_points(ctx, T_bd)

    def advance(th: float) -> float:
        return base_advance(th, radius, points)

    # As far as the hand can reach with the base held back by the leaf.
    shoulder = T_ob0.act(
        Configuration(ctx.robot, ctx.q_full())
        .T_base_frame(f"{ctx.side[0]}_shoulder_pan_link")
        .translation
    )
    # The arm reaches what it holds now: a knob far out on the latch side may start beyond
    # `MAX_REACH`, and may go a little farther still.
    reach = max(MAX_REACH, float(np.linalg.norm(p0 - shoulder)) + 0.03)
    theta_end = 0.0
    for th_k in np.linspace(0.0, cfg.hold_angle, 60):
        grip = c + pin.AngleAxis(float(th_k), k).matrix() @ (p0 - c)
        d_k = advance(float(th_k))
        if np.linalg.norm(grip - (shoulder + d_k * u)) > reach:
            break
        theta_end = float(th_k)
    log.debug(
        "hold: radius %.3f reach %.3f theta_end %.3f points %s",
        radius,
        reach,
        theta_end,
        np.round(points, 3).tolist(),
    )
    if theta_end < MIN_HOLD_ANGLE:
        raise CheckError(
            f"holding the handle while driving: the hand can follow the door only to "
            f"{theta_end:.2f} rad (needs {MIN_HOLD_ANGLE} rad)"
        )
    rate = min(MAX_DOOR_RATE, 0.8 * cfg.drive.max_lin / radius)
    acc = min(DOOR_ACC, 0.8 * cfg.drive.max_lin_acc / radius)
    o0 = b.odometry()
    x0, y0, yaw0 = o0.x, o0.y, o0.yaw
    adm = Admittance(GAINS)
    hand.zero()  # the handle's spring pull is the reference: only changes are felt
    t_end = _profile_duration(theta_end, rate, acc)
    t0 = b.time
    t_start = np.cross(k, (p0 - c) - ((p0 - c) @ k) * k)  # the arc's direction at the start
    t_start /= np.linalg.norm(t_start)
    gave = False
    held = 0.0
    f_max = 0.0
    i = 0
    th = 0.0
    while True:
        t = b.time - t0
        th, rate_now = _angle_profile(theta_end, rate, acc, t)
        d = advance(th)
        dd = (advance(th + 1e-3) - d) / 1e-3 * rate_now
        follower.step_toward(x0 + d * u[0], y0 + d * u[1], yaw0, dd * u[0], dd * u[1], 0.0)
        o = b.odometry()
        T_ob = o.T_odom_base
        # The hand's target on the arc, with the admittance's offset across it.
        R = pin.AngleAxis(th, k).matrix()
        p_nom = c + R @ (p0 - c)
        radial = R @ (p0 - c)
        radial -= (radial @ k) * k
        radial /= np.linalg.norm(radial)
        tangent = np.cross(k, radial)
        f_odom = T_ob.rotation @ hand.force()
        f_max = max(f_max, float(np.linalg.norm(f_odom)))
        if not gave:  # the bolt may still hold (too small a turn): feel it, force nothing
            travel = float((T_ob.act(servo.measured_pose().translation) - p0) @ t_start)
            push = -float(f_odom @ t_start)
            if travel > GIVE:
                gave = True
            elif push > HELD_FORCE:
                servo.command(servo.measured_pose())  # relax at once
                for _ in range(40):  # the base to standstill, rate-limited
                    if not any(follower.stop()):
                        break
                    b.step(_EVERY)
                turn.let_go(ctx, servo, deadline)
                raise CheckError(
                    f"holding the handle while driving: still latched: it does not give way "
                    f"({push:.0f} N along the arc, the hand moved {travel * 1000:.1f} mm)"
                )
        adm.set_frame(np.column_stack([radial, tangent, np.cross(radial, tangent)]))
        off = adm.update(_EVERY * b.timestep, f_odom - (f_odom @ tangent) * tangent)
        T_target = T_ob.inverse() * pin.SE3(R0, p_nom + off)
        servo.command(T_target)
        b.step(_EVERY)
        i += 1
        if o.speed > 0.01:
            held += _EVERY * b.timestep
        if i % 5 == 0:
            log.debug(
                "hold: t %.2f th %.3f d %.3f base %.3f,%.3f hand err %.3f off %s f %.0f",
                t,
                th,
                d,
                o.x - x0,
                o.y - y0,
                float(np.linalg.norm(servo.measured_pose().translation - T_target.translation)),
                np.round(off, 3),
                float(np.linalg.norm(f_odom)),
            )
            gs = b.gripper_state(ctx.side)
            if not gs.in_contact:
                raise CheckError(
                    f"holding the handle while driving: lost it at {th:.2f} rad "
                    f"(pad forces {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
                )
            if f_max > MAX_HAND_FORCE:
                raise CheckError(
                    f"holding the handle while driving: the hand pushes {f_max:.0f} N at "
                    f"{th:.2f} rad (the door is stuck?)"
                )
        if th >= theta_end and (abs(o.vx) < 0.05 or t > t_end + 0.3):
            break
        if b.time >= deadline:
            raise CheckError(f"holding the handle while driving: deadline at {th:.2f} rad")
    follower.stop()
    ctx.hand_on_handle_s += held
    ctx.door_angle = th
    log.info("held the handle %.2f s while driving; door at %.2f rad, %.0f N", held, th, f_max)
    ctx.refresh_world()
    return "done"


def let_go(ctx: OpenerContext, deadline: float) -> str:
    """Open the fingers (the lever's spring turns it back) and draw the hand out of the handle,
    toward the hinge along the leaf as the door turned it: off a lever's free end while
    drawing back (`SLIDE_OFF`); back off a knob, then `handle.KNOB_CLEAR` beside it.

    Drawn straight back, the hand leaves a lever's bar (or a knob) in front of it, between it
    and the doorway's centre: coming forward, the fingers pushed the bar along its length (no
    torque about the hinge) and the shoulder stalled (`the arm is blocked coming forward`).
    """
    b = ctx.backend
    servo = CartesianServo(b, ctx.robot, ctx.side)
    servo.sync()
    b.set_gripper(ctx.side, 0.08, ctx.config.gripper_effort)
    ctx.wait(0.2, deadline)
    ctx.handle_angle = 0.0
    T = servo.measured_pose()
    _, axis = ctx.hinge_axis()
    along = pin.AngleAxis(ctx.door_angle, axis).matrix() @ ctx.T_base("handle_axis").rotation[:, 1]
    along -= (along @ T.rotation[:, 0]) * T.rotation[:, 0]
    along /= np.linalg.norm(along)
    back = -0.12 * T.rotation[:, 0]
    moves = (back, KNOB_CLEAR * along) if is_knob(ctx) else (back + SLIDE_OFF * along,)
    steps = max(2, round(0.5 * ctx.config.contact_time / (_EVERY * b.timestep)))
    p = T.translation.copy()
    for move in moves:
        for a in np.linspace(0.0, 1.0, steps)[1:]:
            servo.command(pin.SE3(T.rotation, p + a * move))
            b.step(_EVERY)
        p = p + move
    if b.gripper_state(ctx.side).in_contact:
        raise CheckError("could not let go of the handle")
    ctx.refresh_world()
    return "done"
