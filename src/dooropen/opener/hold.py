"""Shared steps of the hand kept on the handle: the base drives forward while the hand holds
the turned handle and the arm follows the door's arc (the thesis' section 3.4 circle method;
pr2_doors' MOVE_THROUGH ∥ PUSH_DOOR), then the hand lets go while the base rolls on.

`drive_holding` is one closed loop on simulation time, every `_EVERY` physics steps:

* the door angle the hand asks for, θ(t), speeds up (bounded acceleration) to a rate whose
  hand speed is up to `HAND_SHARES` times the base's speed cap, and is not braked at the end: at
  the angle the arm can reach (at most `OpenerConfig.hold_angle`) the hand lets go with the
  door and the base still moving (`Rolling`);
* the base's reference advances along the door's normal by how far the grip has advanced,
  r·sin θ (the hand stays about `reach` ahead), within `BASE_SHARE` of its caps from rest (the
  angle the arm can reach counts with that), but never so far that its front corner on the
  hinge side, or the idle arm, would meet the swinging leaf (`base_advance`); the hold ends
  before that holds the base back (`free_angle`), so that it rolls on at the hand's pace;
* the hand's target is the grip on the hinge arc at θ, in `odom_combined`, seen from where
  odometry puts the base now, through a Cartesian servo (`control.CartesianServo`), with an
  admittance soft along the leaf's radius and stiff along the arc (the hand drives the door).
  The hinge is estimated online from the hand's measured path (`estimate_hinge`, every
  `REFIT_EVERY` of travel): the rest of the arc turns about it, and the leaf the base keeps
  clear of is where the hand found it. The hand keeps its heading in the room (the bar turns
  in the fingers about the closing direction) so the forearm swings away from the latch-side
  jamb as the grip advances, instead of toward it. A knob's grip is its axis where the
  fingers found it (`knob.ASIDE` beside the tool frame): the hand turns about that.

Before the base moves, the arm over the whole hold is predicted from its measured joints
(`hold_posture.held_postures`, the base at its reference) and checked as the frame guard will
check it every period (`FrameGuard.foresee`). A hold the guard would stop is not driven: the
base stands, the hand pushes the leaf ajar (`OpenerConfig.push_angle`) and the sequence goes
on as releasing first. (Driven, the guard stopped the base from 0.34 m/s with a forearm
beside the jamb's edge; the base carried deep into the doorway trapped the arm there: the arm
was blocked coming forward, fresh soak episode 394.) The hold also ends where the arm's
straight move to the front from its predicted posture would still keep its clearance from
the frame (`hold_front.straight_until`), and is not driven if that is short of
`MIN_HOLD_ANGLE` (held deeper, the arm's way round the jamb took 6.6 s and the closer swung
the leaf back onto the open hand meanwhile: soak 11 episode 25).

The door moves only because the hand pushes it through the handle. A bolt still in the strike
(too small a turn) is felt as `push_by_feel` feels it: the hand pushing `HELD_FORCE` along the
arc before it has moved `GIVE` ends in FAILURE `still latched`, the hand let go, nothing
forced. Losing the handle (or pushing more than `MAX_HAND_FORCE`) after the door gave way
with the leaf at least `AJAR_ENOUGH` open stops the base and goes on as releasing first: let
go, the arm in front pushes the leaf. Letting go while the base rolls on is
`letting_go.let_go`.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.control import Admittance, AdmittanceGains, CartesianServo, HandForce
from dooropen.estimation import EstimationError, estimate_hinge
from dooropen.kinematics import Configuration
from dooropen.opener import handle, turn
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.frame_guard import FrameGuard, stopping_offset
from dooropen.opener.hold_clear import base_advance, context_points, free_angle
from dooropen.opener.hold_front import straight_until
from dooropen.opener.hold_posture import HOLD_STEP, predict_hold
from dooropen.opener.letting_go import ROLL_SPEED, Rolling
from dooropen.opener.push_feel import FIT_AFTER, GIVE, HELD_FORCE

__all__ = ["drive_holding", "knob_heading"]

log = logging.getLogger(__name__)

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
#: The share of its speed cap the base's reference asks of it while the hand holds the door.
BASE_SHARE = 0.95
#: The hand's speeds on the door's arc tried, over the base's speed cap, fastest first: a
#: door turning ahead of the base is open farther sooner when the hand lets go ...
HAND_SHARES = (1.8, 1.4, 1.1, BASE_SHARE)
#: ... if the arm can follow it (the base behind) to this share of the angle it can follow
#: at the base's pace.
REACH_KEPT = 0.7
#: The hinge is estimated again every time the hand has travelled this much farther [m].
REFIT_EVERY = 0.06
#: Losing the handle (or pushing too hard) once the latch gave way and the leaf is this far
#: ajar [rad] (4.5 cm at a 0.9 m leaf's edge: the bolt well clear of the strike), the hand
#: lets go and the arm in front pushes the leaf on, as when releasing first.
AJAR_ENOUGH = 0.05
#: Holding a knob, the hand turns it back over this much door angle once the leaf is
#: `AJAR_ENOUGH` open [rad] (`knob_heading`).
UNTWIST = 0.15


def _angle_profile(rate: float, acc: float, t: float) -> tuple[float, float]:
    """Door angle and rate at time `t` [s] of a ramp to `rate` at `acc`, then cruising: the
    door is not braked at the hold's end (the base rolls on while the hand lets go)."""
    if t <= 0:
        return 0.0, 0.0
    t_acc = rate / acc
    if t < t_acc:
        return 0.5 * acc * t**2, acc * t
    return 0.5 * acc * t_acc**2 + rate * (t - t_acc), rate


def _profile_time(theta_end: float, rate: float, acc: float) -> float:
    """When `_angle_profile` reaches `theta_end` [s]."""
    t_acc = rate / acc
    if theta_end < 0.5 * acc * t_acc**2:
        return math.sqrt(2.0 * theta_end / acc)
    return t_acc + (theta_end - 0.5 * acc * t_acc**2) / rate


def drive_holding(ctx: OpenerContext, deadline: float) -> str:
    """Base forward while the hand holds the turned handle on the door's arc to `hold_angle`."""
    cfg = ctx.config
    b = ctx.backend
    servo = CartesianServo(b, ctx.robot, ctx.side)
    hand = HandForce(b, ctx.robot, ctx.side)
    T_b_tool0 = turn.take_over(ctx, servo)  # the hand still catching up with the turn's end
    follower = ctx.driver.path_follower()
    # Everything in odom_combined, from the start.
    T_ob0 = b.odometry().T_odom_base
    p_h, k_b = ctx.hinge_axis()
    T_bd = ctx.T_base("doors")
    c = T_ob0.act(p_h)
    k = T_ob0.rotation @ k_b
    R0 = T_ob0.rotation @ T_b_tool0.rotation
    heading = knob_heading(R0, k) if handle.is_knob(ctx) else None
    # The grip on the arc is the knob's axis where the fingers found it (held `knob.ASIDE`
    # off the pads' middle): the hand turns relative to the knob about it, not about the
    # tool frame 4-6 mm beside it, which pressed the knob into one pad and off the other as
    # the hand turned it back (matrix seed 5001: 66 / 0 N, lost at 0.18 rad).
    aside = _tool_from_axis(ctx, T_b_tool0)
    p0 = T_ob0.act(T_b_tool0.translation) - R0 @ aside
    u = T_ob0.rotation @ T_bd.rotation[:, 0]
    u[2] = 0.0
    u /= np.linalg.norm(u)
    r_vec = p0 - c
    radius = float(np.linalg.norm(r_vec - (r_vec @ k) * k))
    # Base geometry in doors: its front's distance from the leaf's robot face, and how far its
    # hinge-side edge is from the hinge along the doorway.
    points = context_points(ctx, T_bd)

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
    acc = min(DOOR_ACC, 0.8 * cfg.drive.max_lin_acc / radius)
    v_base = BASE_SHARE * cfg.drive.max_lin
    a_base = 0.8 * cfg.drive.max_lin_acc

    standing = False  # the base stays where it is (the arm would meet the frame)

    def base_ref(th: float, t: float) -> float:
        """The base's reference along the normal [m]: behind the leaf and the grip, and
        no farther than it can drive from rest within its caps by time `t` [s]."""
        if standing:
            return 0.0
        t_a = v_base / a_base
        reachable = 0.5 * a_base * t * t if t < t_a else v_base * t - 0.5 * v_base * t_a
        return min(advance(th), reachable)

    def reachable_angle(rate: float) -> float:
        """The largest door angle the hand can follow at `rate` with the base behind it."""
        out = 0.0
        for th_k in np.linspace(0.0, cfg.hold_angle, 60):
            grip = c + pin.AngleAxis(float(th_k), k).matrix() @ (p0 - c)
            d_k = base_ref(float(th_k), _profile_time(float(th_k), rate, acc))
            if np.linalg.norm(grip - (shoulder + d_k * u)) > reach:
                break
            out = float(th_k)
        return out

    # The fastest door whose hand the arm can follow about as far as at the base's pace.
    rates = [min(MAX_DOOR_RATE, share * cfg.drive.max_lin / radius) for share in HAND_SHARES]
    ends = [reachable_angle(r) for r in rates]
    pick = next(j for j, e in enumerate(ends) if e >= REACH_KEPT * ends[-1])
    rate, theta_end = rates[pick], ends[pick]
    log.debug("hold: rates %s reach angles %s", np.round(rates, 3), np.round(ends, 3))
    log.debug(
        "hold: radius %.3f reach %.3f theta_end %.3f points %s",
        radius,
        reach,
        theta_end,
        np.round(points, 3).tolist(),
    )
    # The hold ends before the leaf holds the base back (`free_angle`), not above the base
    # pinned behind it: the base lets go at the hand's pace instead of at the few cm/s the
    # leaf's swing leaves its idle arm's elbow (0.04 vs 0.14 m/s at the thesis' caps; 0.5 s
    # more to pass a 1 m door, matrix seeds 0 and 4000).
    free = free_angle(theta_end, radius, advance)
    if free < theta_end:
        log.debug("hold: the leaf holds the base back from %.3f rad: ends there", free)
        theta_end = max(free, min(theta_end, MIN_HOLD_ANGLE))
    if theta_end < MIN_HOLD_ANGLE:
        raise CheckError(
            f"holding the handle while driving: the hand can follow the door only to "
            f"{theta_end:.2f} rad (needs {MIN_HOLD_ANGLE} rad)"
        )
    guard = FrameGuard(ctx)  # nothing planned this move: the arm is watched near the frame
    brake = ctx.driver.profile.max_lin_acc  # how the base stops when the guard says so
    period = _EVERY * b.timestep

    # Where the guard would stop the arm on this hold (`hold_posture`: from the measured
    # joints), the base stays where it is: the hand pushes the leaf ajar (`push_angle`) and
    # lets go, and the arm in front pushes it on, as when releasing first.
    def base_at(th: float) -> tuple[float, float]:
        """The base's reference at door angle `th` [m] and its speed then [m/s]."""
        t_a, t_b = _profile_time(th, rate, acc), _profile_time(th + HOLD_STEP, rate, acc)
        d_a = base_ref(th, t_a)
        return d_a, (base_ref(th + HOLD_STEP, t_b) - d_a) / max(t_b - t_a, 1e-9)

    postures = predict_hold(ctx, T_ob0, T_bd, (c, k, p0, R0), heading, theta_end, base_at, aside)
    stop = guard.foresee(postures, period, brake)
    if stop is None:
        # The hold ends where the arm still comes straight to the front (`hold_front`).
        stops = [
            stopping_offset(float(p.speed[0]), float(p.speed[1]), period, brake) for p in postures
        ]
        straight = straight_until(ctx, postures, stops)
        if straight is not None and straight >= MIN_HOLD_ANGLE:
            log.info("hold: ends at %.3f rad, the arm's way to the front straight", straight)
            theta_end = straight
        elif straight is not None:
            stop = (
                straight,
                (
                    f"the arm's straight way to the front would meet the door frame after "
                    f"{straight:.2f} rad"
                ),
            )
    if stop is not None:
        standing = True
        theta_end = min(theta_end, cfg.push_angle)
        log.warning("hold: %s: the base stands, the hand pushes the leaf ajar", stop[1])
    o0 = b.odometry()
    x0, y0, yaw0 = o0.x, o0.y, o0.yaw
    adm = Admittance(GAINS)
    hand.zero()  # the handle's spring pull is the reference: only changes are felt
    t_end = _profile_time(theta_end, rate, acc)
    t0 = b.time
    t_start = np.cross(k, (p0 - c) - ((p0 - c) @ k) * k)  # the arc's direction at the start
    t_start /= np.linalg.norm(t_start)
    c_frames = c.copy()
    anchor, th_anchor = p0.copy(), 0.0  # the arc turns about c from this point and angle
    path = [p0.copy()]
    fitted_at = -math.inf  # the hand's travel when the hinge was last estimated [m]
    gave = False
    held = 0.0
    f_max = 0.0
    i = 0
    th = 0.0
    d = dd = 0.0
    p_cmd = p0.copy()

    def grip_at(T_ob: pin.SE3) -> np.ndarray:
        """The grip's measured position [m, odom] (the knob's axis between the pads)."""
        T = servo.measured_pose()
        return T_ob.act(T.translation - T.rotation @ aside)

    def released_first(why: str) -> str:
        """Relax, stop the base and go on as releasing first (the latch gave way and the
        leaf is ajar: let go, the arm in front pushes it), else raise."""
        servo.command(servo.measured_pose())  # relax at once
        opened = _angle_about(c, k, p0, grip_at(T_ob))
        if not (gave and opened >= AJAR_ENOUGH):
            raise CheckError(f"holding the handle while driving: {why}")
        for _ in range(60):  # the base stops where it is
            if not any(follower.stop()):
                break
            b.step(_EVERY)
        log.info(
            "hold: %s; the leaf is %.2f rad ajar: letting go, the arm pushes it on", why, opened
        )
        ctx.rolling = None
        ctx.hinge_estimate = (c.copy(), k.copy())
        ctx.hand_on_handle_s += held
        ctx.door_angle = opened
        ctx.refresh_world()
        return "done"

    while True:
        t = b.time - t0
        th, rate_now = _angle_profile(rate, acc, t)
        th = min(th, theta_end)
        d = base_ref(th, t)
        dd = (base_ref(th + rate_now * 0.02, t + 0.02) - d) / 0.02
        follower.step_toward(x0 + d * u[0], y0 + d * u[1], yaw0, dd * u[0], dd * u[1], 0.0)
        o = b.odometry()
        T_ob = o.T_odom_base
        # The hand's target on the arc, with the admittance's offset across it.
        R = pin.AngleAxis(th - th_anchor, k).matrix()
        p_nom = c + R @ (anchor - c)
        radial = R @ (anchor - c)
        radial -= (radial @ k) * k
        radial /= np.linalg.norm(radial)
        tangent = np.cross(k, radial)
        f_odom = T_ob.rotation @ hand.force()
        f_max = max(f_max, float(np.linalg.norm(f_odom)))
        p_hand = grip_at(T_ob)
        travel = float((p_hand - p0) @ t_start)
        if not gave:  # the bolt may still hold (too small a turn): feel it, force nothing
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
        p_cmd = p_nom + off
        # (a knob is turned back only once the latch has given way)
        R_cmd = R0 if heading is None else heading(th if gave else min(th, AJAR_ENOUGH))
        T_target = T_ob.inverse() * pin.SE3(R_cmd, p_cmd + R_cmd @ aside)
        servo.command(T_target)
        b.step(_EVERY)
        i += 1
        if i % 2 == 0:
            path.append(p_hand)
        if gave and travel > FIT_AFTER and travel - fitted_at > REFIT_EVERY and len(path) >= 5:
            # The hinge from the hand's path (the leaf guides the hand): the rest of the arc
            # turns about it from where the hand is commanded now.
            fitted_at = travel
            try:
                est = estimate_hinge(np.array(path), k, c_frames)
                c_new = est.centre + ((c - est.centre) @ k) * k
                anchor, th_anchor, c = p_cmd.copy(), th, c_new
                adm.reset()
                ctx.hinge_estimate = (c.copy(), k.copy())
                shift = T_ob0.rotation.T @ (c - c_frames)
                shift[2] = 0.0
                # The leaf where the hand found it, for the base's clearance (the base's
                # reference moves by the change, which the follower takes up smoothly).
                points = context_points(ctx, pin.SE3(T_bd.rotation, T_bd.translation + shift))
                log.info(
                    "hold: hinge estimated (%s) %.1f cm from the frames', radius %.2f m",
                    est.method,
                    est.moved * 100,
                    est.radius,
                )
            except EstimationError as exc:
                log.info("hold: hinge not estimated yet (%s)", exc)
        if o.speed > 0.01:
            held += _EVERY * b.timestep
        near = guard.look(stopping_offset(o.vx, o.vy, _EVERY * b.timestep, brake))
        if i % 5 == 0 or near:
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
            why = near or ""
            if not why and not gs.in_contact:
                why = (
                    f"lost it at {th:.2f} rad "
                    f"(pad forces {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
                )
            elif not why and f_max > MAX_HAND_FORCE:
                why = f"the hand pushes {f_max:.0f} N at {th:.2f} rad (the door is stuck?)"
            if why:
                return released_first(why)
        if th >= theta_end or t > t_end + 1.0:
            if standing and stop is not None:
                return released_first(stop[1])
            break
        if b.time >= deadline:
            raise CheckError(f"holding the handle while driving: deadline at {th:.2f} rad")
    # The base rolls on (the door is not braked): `let_go` and the arm coming forward
    # keep it going, at most `ROLL_SPEED`.
    o = b.odometry()
    R_end = R0 if heading is None else heading(th)
    ctx.rolling = Rolling(
        np.array([o.x, o.y]),  # from where it is (the base lags its reference)
        min(max(dd, 0.0), ROLL_SPEED),
        u[:2] / np.linalg.norm(u[:2]),
        yaw0,
        b.time,
        follower,
        (c, k, anchor + R_end @ aside, R_end, th_anchor, rate, th),
    )
    ctx.hand_on_handle_s += held
    ctx.door_angle = th
    log.info("held the handle %.2f s while driving; door at %.2f rad, %.0f N", held, th, f_max)
    ctx.refresh_world()
    return "done"


def _tool_from_axis(ctx: OpenerContext, T_b_tool: pin.SE3) -> np.ndarray:
    """The tool frame's offset from a held knob's axis (`ctx.handle_axis_point`), in the
    hand's frame [m]; zero for a lever."""
    if not handle.is_knob(ctx) or ctx.handle_axis_point is None:
        return np.zeros(3)
    return T_b_tool.rotation.T @ (T_b_tool.translation - ctx.handle_axis_point)


def _angle_about(c: np.ndarray, k: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """Angle [rad] from point `a` to point `b` about the axis through `c` along `k`."""
    u, v = a - c, b - c
    u, v = u - (u @ k) * k, v - (v @ k) * k
    return math.atan2(float(np.cross(u, v) @ k), float(u @ v))


def knob_heading(R0: np.ndarray, k: np.ndarray) -> Callable[[float], np.ndarray]:
    """The hand's heading [odom] at door angle θ while it holds a turned knob.

    A knob is held between two flat pads, its axis along them: it may turn between the pads
    about their normal (the closing direction) as a lever's bar does, but its axis must not
    tilt toward a pad: a tenth of a millimetre over the pads' 2 cm unloads one of them (probe
    of matrix seed 4001: 0 / 61 N at 0.036 rad, then the knob slipping back). Kept in the room
    as for a lever, the hand rolled by the knob's turn φ has the door's turn about the vertical
    tilt the knob by sin φ of it; turned wholly with the door, the forearm swings into the
    latch-side jamb. So the hand keeps the knob's axis square to the closing direction: it is
    the hand upright (kept in the room) rolled about the knob's axis, as the door turned it,
    by the knob's turn, and once the bolt is clear of the strike (`AJAR_ENOUGH`) the hand
    turns the knob back (its spring helps) over `UNTWIST` of door angle: the hand upright,
    the knob turning between the pads about the vertical as a lever's bar does.

    Args:
        R0: The hand's heading at the start [odom] (its x along the knob's axis).
        k: The hinge's axis [odom, unit].
    """
    a0 = R0[:, 0]
    kp = k - (k @ a0) * a0  # the vertical across the knob's axis
    kp /= np.linalg.norm(kp)
    y0 = R0[:, 1]
    up = kp if float(y0 @ kp) >= 0 else -kp  # the closing direction upright (or rolled over)
    phi = math.atan2(float(np.cross(up, y0) @ a0), float(up @ y0))  # the knob's turn, signed
    R_up = pin.AngleAxis(-phi, a0).matrix() @ R0
    # Turned back only to `handle.RELEASE_SHORT` before its rest: all the way, the hand
    # pressed the knob into its rest stop and a pad came off it (0 / 63 N at 0.20 rad).
    short = math.copysign(min(abs(phi), handle.RELEASE_SHORT), phi)

    def heading(th: float) -> np.ndarray:
        rho = short + (phi - short) * min(1.0, max(0.0, 1.0 - (th - AJAR_ENOUGH) / UNTWIST))
        a = pin.AngleAxis(th, k).matrix() @ a0  # the knob's axis as the door turned it
        return pin.AngleAxis(rho, a).matrix() @ R_up

    return heading
