"""Turning the handle by feel: a compliant arc that follows the lever, and a locked door felt.

The hand turns about the handle's axis as the frames give it, through a Cartesian servo with
an admittance: stiff along the arc's tangent (the hand drives the lever), soft across it
(radially and along the axis), so a wrong axis costs a few newtons, not the grip. As the hand
moves, the lever's axis is fitted to the hand's measured path (`fit_circle`, with the door's
normal as the known axis direction: Jain & Kemp 2010) and the rest of the arc follows the
fitted centre; it is fitted again to the whole path every `REFIT_EVERY` of the turn once a
later fit disagrees with the first by `REFIT_MOVES`, and the turn goes on until the hand has
turned the lever the described angle about the last fit (a grasp far along the bar from
where the frames put it turned the lever 0.34 rad short about a wrong first fit). Before any
fit the arc of a grasp by touch is about the frames' axis moved by what the fingers learnt
of the frames' error (`ctx.grip_shift`). A lock felt through a grasp the
frames alone placed is felt again through one by touch (`handle.turn_handle`). Every
control period (10 ms) the torque the hand applies about the axis is
computed from the wrist's force; beyond `TAU_LOCK` before `LOCK_FRACTION` of the unlatch angle
the door is locked (pr2_doors: 3.5 N·m before 30°): the hand relaxes, lets go and backs off,
and the machine fails with `locked`.

A knob is held by the pads' friction, not by form closure: its grip transmits about 3 N·m (two
pads of ~60 N, friction 1.2, on a 2 cm radius), less than `TAU_LOCK`, so a knob stiffer than
that is never felt as `locked`: the fingers slip round it while the wrist rolls on, and the
knob stays where it was. The wrist feels the slip: the torque about the axis builds up to the
grip's limit and collapses as the pads break loose, again and again (a knob that turns with the
hand gives a torque that rises smoothly with its spring). `SLIP_COUNT` collapses in one turn
are a slip (`KnobSlipError`): the hand lets go and grasps again, centred by touch (a grip on
the pads' corners slips too); a knob that slips in a second grasp is stiffer than the grip can
turn: the hand lets go and the machine fails with `the knob slips in the fingers`. On a knob
the angle turned is the wrist's roll about the axis (the hand stays on the axis: its position
says nothing of the angle).
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pinocchio as pin

from dooropen.control import Admittance, AdmittanceGains, CartesianServo, HandForce
from dooropen.control.arc import arc_step, cross3
from dooropen.estimation import EstimationError, fit_circle
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.vec import norm

__all__ = [
    "LOCK_ANGLE",
    "LOCK_FRACTION",
    "SLIP_COUNT",
    "SLIP_DROP",
    "SLIP_MIN",
    "TAU_LOCK",
    "KnobSlipError",
    "LockedError",
    "LostGripError",
    "let_go",
    "take_over",
    "turn_by_feel",
]

log = logging.getLogger(__name__)

#: Torque on the lever that means "locked" before `LOCK_FRACTION` of the unlatch angle, and
#: never past `LOCK_ANGLE` (pr2_doors: 3.5 N·m before 30°) [N·m]. A locked handle stops within
#: its free play (under a third of the unlatch angle); a stiff lever's spring may pass 3.5 N·m
#: further on, as the door's lever of a 1.2 rad unlatch angle does at 0.8 rad.
TAU_LOCK = 3.5
LOCK_FRACTION = 0.6
LOCK_ANGLE = math.radians(30.0)
#: A lever that turned at least this far [rad] while its torque rose from half `TAU_LOCK` to
#: `TAU_LOCK` is a return spring stiffer than the hand may turn, not a lock (a locked handle
#: does not move: its torque rises at the angle it was grasped at); the reason says which.
SPRING_TURN = 0.05
#: Radial / tangential / axial stiffness of the hand on the arc [N/m].
GAINS = AdmittanceGains(
    stiffness=(150.0, 3000.0, 300.0),
    damping=(300.0, 300.0, 300.0),
    max_offset=0.05,
    max_speed=0.1,
    deadband=2.0,
)
#: Physics steps per control period: the loop senses, checks and commands once a period
#: (100 Hz at 2 ms; the physics in between runs in one batch), but for the few steps the hand
#: may reach `FIT_ANGLE` or the lever's torque `TAU_LOCK`.
_EVERY = 5
_GRIP_EVERY = 5  # control periods between checks of the fingers' contact
FIT_ANGLE = 0.25  # the lever's axis is fitted once the hand has turned this far [rad] ...
FIT_WINDOW = 0.05  # ... watched every step from this much before [rad] (< 0.01 a period)
#: ... and fitted again to the whole path every time the hand has turned this much more
#: [rad]. The first fit's short arc (0.25 rad, the lever's free play in it) may take a wrong
#: centre within the rms limit (soak episode 11: 0.083 m about the frames' axis, where the
#: hand held the bar 0.12 m from its true axis, 35 mm away): the arc went on about it, the
#: lever turned 0.34 rad less than the wrist rolled and stayed latched (the bar rolling
#: between the pads), and the pull tore it out of the fingers. The whole path of 0.6 rad
#: and more fits within a few millimetres.
REFIT_EVERY = 0.2
#: A later fit is taken only if its centre is this far from the one the arc turns about
#: [m] (the first fit was wrong: episode 11, 41 mm), and then every later one; refits
#: within it turn the lever no better (refits 6 mm apart left a lever held 57 mm from its
#: axis 0.14 rad short of its unlatch angle: fresh-soak episode 64).
REFIT_MOVES = 0.015
#: The lock is watched every step from this much below `TAU_LOCK` [N·m] (a locked lever's
#: torque rises by about 0.3 N·m a period).
LOCK_WINDOW = 1.5
#: A knob's grip slips: the torque about the axis falls by more than `SLIP_DROP` [N·m] within
#: one control period from above `SLIP_MIN` [N·m] while the hand turns on, `SLIP_COUNT` times
#: in one turn. A knob turning with the hand changes its torque by ~0.02 N·m a period (its
#: spring, 1.5 N·m/rad, turned at most 1.7 rad/s); slipping pads let it fall by 0.6-2.8 N·m
#: (measured on a knob 30x stiffer than described: 2.3-3.1 N·m held, 0.2-0.3 N·m as a pad
#: broke loose);
#: the wrist torque's noise is 0.02 N·m (σ).
SLIP_MIN = 1.0
SLIP_DROP = 0.5
SLIP_COUNT = 2
#: A servo takes the arm over from the joints the turn commanded last (`take_over`) only if
#: nothing has moved since and the arm lags them by less than this, joint by joint [rad].
TAKE_OVER = 0.15
#: After the commanded arc's end the hand is given this long to catch up with it [s] (the
#: arm lags the command by 0.04-0.07 rad at the end of a 1 s turn: `turn_by_feel`'s `settle`).
SETTLE = 0.15
#: ... or, where the next step's servo goes on from the turn's last command (`take_over`),
#: until it is this close to the arc's end [rad] (`turn_by_feel`'s `caught_up`): then at
#: once after a 1 s turn of 0.65 rad, but a `fast` turn of a lever turned 1.0 rad lags 0.13
#: rad, and the hold taken over that far behind lost the lever (soak episode 135: a pad
#: came off at 0.20 rad): it waits, at most `SETTLE`, as every turn did.
CAUGHT_UP = 0.07


class LostGripError(Exception):
    """The fingers lost the lever while turning (both pads went slack)."""


class LockedError(CheckError):
    """The lever resisted `TAU_LOCK` early in the turn (`locked`); the hand has let go."""


class KnobSlipError(LostGripError):
    """The knob slipped in the fingers while turning: the wrist rolled on, the knob did not
    follow (`SLIP_COUNT` torque collapses). The hand grasps it again."""


def turn_by_feel(
    ctx: OpenerContext,
    angle: float,
    deadline: float,
    duration: float,
    centre: np.ndarray | None = None,
    settle: float = SETTLE,
    caught_up: float | None = None,
) -> float:
    """Turn the held lever by `angle` [rad] over `duration` [s]; return the angle turned.

    `centre`: a point of the handle's axis found by touch [m, base_footprint] (a knob centred
    between the fingers), else the frames' `handle_axis`. `settle`: how long the hand is
    given after the commanded arc's end to catch up with it [s]; `caught_up`: the turn ends
    as soon as the hand is this close to the arc's end [rad] (None: after `settle`). The
    joints last commanded are left in `ctx.arm_command`: a servo that takes the arm over
    next goes on from them (`take_over`), the hand still catching up.

    Raises:
        CheckError: The handle is locked (reason contains `locked`), a knob slipped in the
            fingers in a second grasp too (`the knob slips in the fingers`; `ctx.knob_slips`
            counts the slips of the episode), or the deadline passed.
        KnobSlipError: A knob slipped in the fingers (the first time: grasp it again).
        LostGripError: The fingers lost the handle.
    """
    b = ctx.backend
    servo = CartesianServo(b, ctx.robot, ctx.side)
    hand = HandForce(b, ctx.robot, ctx.side)
    servo.sync()
    servo.command(servo.measured_pose())  # the servos take over where the arm is ...
    ctx.wait(0.06, deadline)
    hand.zero()  # ... and the sensor is zeroed once that hand-over has settled
    T_ax = ctx.T_base("handle_axis")
    c, k = T_ax.translation.copy(), T_ax.rotation[:, 0].copy()
    c_frames = c.copy()
    if centre is not None:
        c = np.asarray(centre, dtype=float).copy()
    elif ctx.grasp_attempts > 1:
        # What the fingers learnt of the frames' error by touch (`ctx.grip_shift`: the bar
        # found across and along it) moves the axis too, the door's parts keep their places
        # (soak episode 155: the bar held 33 mm from its axis, the frames' 52 mm beyond it;
        # about their axis the wrist read the lever's 2 N·m spring as 3.5: `locked`). (A
        # first grasp's few millimetres of centring do not: soak episode 76 lost the lever
        # at the turn's start about an axis moved 6 mm.)
        shift = ctx.grip_shift - float(ctx.grip_shift @ k) * k
        c = c + shift
    T0 = servo.measured_pose()
    p0, R0 = T0.translation.copy(), T0.rotation.copy()
    adm = Admittance(GAINS)
    omega = angle / duration
    t0, th0 = b.time, 0.0
    path = [p0.copy()]
    p_start = p0.copy()
    fitted_at, tried = -math.inf, 0  # the angle felt at the last fit taken; the path's length
    doubted = False  # a later fit moved the centre by more than `REFIT_MOVES`
    tau_max = th_meas = 0.0
    half: tuple[float, float] | None = None  # where the torque first passed TAU_LOCK / 2
    lock_before = min(LOCK_FRACTION * angle, LOCK_ANGLE)
    knob = centre is not None
    tau_period, slips = 0.0, 0  # a knob's torque at the last control period; its collapses
    i = 0  # physics steps
    while b.time < deadline:
        th = min(th0 + omega * (b.time - t0), angle)
        pose = servo.measured_poses()  # one encoder reading and one wrist reading
        felt = hand.felt(pose.palm)
        p, f = pose.tool.translation, felt.force
        r = p - c
        # what the hand applies to the lever, about the lever's axis
        tau = float((cross3(felt.origin - c, -f) + felt.moment) @ k)
        tau_max = max(tau_max, tau)
        if knob:  # the wrist's roll about the axis
            th_meas = float((R0 @ pin.log3(R0.T @ pose.tool.rotation)) @ k)
        else:
            th_meas = math.atan2(float(cross3(p0 - c, r) @ k), float((p0 - c) @ r)) + th0
        if half is None and tau > TAU_LOCK / 2:
            half = (th_meas, tau)
        if tau > TAU_LOCK and th_meas < lock_before:
            servo.command(pin.SE3(pose.tool.rotation, p))  # relax at once
            let_go(ctx, servo, deadline)
            raise LockedError(
                f"turning the handle: locked: it resists {tau:.1f} N·m at {th_meas:.2f} rad "
                f"(limit {TAU_LOCK} N·m before {lock_before:.2f} rad); "
                + locked_why(half, (th_meas, tau), angle)
            )
        if knob and i % _EVERY == 0:
            if tau_period > SLIP_MIN and tau < tau_period - SLIP_DROP and th < angle:
                slips += 1
                log.info("turn: the knob's torque fell %.1f -> %.1f N·m", tau_period, tau)
            tau_period = tau
            if slips >= SLIP_COUNT:
                servo.command(pin.SE3(pose.tool.rotation, p))  # relax at once
                _knob_slipped(ctx, servo, tau_max, th_meas, deadline)
        if i % (_GRIP_EVERY * _EVERY) == 0 and i > 0:
            gs = b.gripper_state(ctx.side)
            if not gs.in_contact:
                servo.command(pin.SE3(pose.tool.rotation, p))
                pads = f"pad forces {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N"
                if knob and slips:  # the torque collapsed, then a pad came off: a slip too
                    _knob_slipped(ctx, servo, tau_max, th_meas, deadline, slips, pads)
                raise LostGripError(
                    f"turning the handle: lost the handle at {th_meas:.2f} rad ({pads})"
                )
            log.debug("turn: %.3f rad commanded, %.3f rad felt, %.2f N·m", th, th_meas, tau)
        if i % _EVERY == 0:
            tangent = cross3(k, r)
            tangent /= max(norm(tangent), 1e-9)
            radial = r / max(norm(r), 1e-9)
            # Only the across-arc part of the force moves the hand off the nominal arc.
            commanded = arc_step(
                adm,
                servo,
                radial=radial,
                tangent=tangent,
                force=f,
                dt=_EVERY * b.timestep,
                p0=p0,
                R0=R0,
                centre=c,
                axis=k,
                angle=th - th0,
            )
            if i % (2 * _EVERY) == 0:
                path.append(p.copy())
        # (a path that did not fit does not fit again: try once more when it has grown)
        fit_from = max(FIT_ANGLE, fitted_at + REFIT_EVERY)
        can_fit = not knob and len(path) >= 8 and len(path) != tried
        if can_fit and th_meas > fit_from and th < angle:
            tried = len(path)
            try:
                fit = fit_circle(np.array(path), axis=k)
                moved = fit.centre - c
                moved -= float(moved @ k) * k
                first = fitted_at == -math.inf
                if (
                    fit.rms < 0.004
                    and 0.03 < fit.radius < 0.2
                    and (first or doubted or norm(moved) > REFIT_MOVES)
                ):
                    doubted = not first  # a wrong first fit: every later one is taken
                    off = fit.centre - c_frames
                    log.info(
                        "handle axis fitted: %.1f mm from the frames', radius %.3f m",
                        1000 * np.linalg.norm(off - (off @ k) * k),
                        fit.radius,
                    )
                    ctx.handle_axis_point = fit.centre
                    # The lever has turned as far as the hand's position did about the new
                    # centre, not the old: the rest of the turn makes up the difference.
                    R0 = pin.AngleAxis(th - th0, k).matrix() @ R0
                    th_new = _turned(p_start, p, fit.centre, k)
                    back = 0.0 if first else th_meas - th_new  # (the first as it was)
                    c, p0, th0, t0 = fit.centre, commanded, th - back, b.time
                    adm.reset()
                    fitted_at = th_new
                elif not first:  # agrees with the arc's centre: try again `REFIT_EVERY` on
                    fitted_at = th_meas
            except EstimationError as exc:
                log.info("handle axis not fitted yet (%s)", exc)
        # To the next control period, or to the end of the turn and its settle; step by step
        # while the hand may pass `FIT_ANGLE` with a path to fit (the fit re-centres the arc
        # the step it succeeds) and while the lever's torque nears `TAU_LOCK` early in the turn
        # (a locked door felt at the step it resists).
        t_end = t0 + (angle - th0) / omega + settle
        near_fit = can_fit and th_meas > fit_from - FIT_WINDOW and th < angle
        near_lock = th_meas < lock_before and tau > TAU_LOCK - LOCK_WINDOW
        n = 1 if near_fit or near_lock else _EVERY - i % _EVERY
        n = max(1, min(n, math.floor((t_end - b.time) / b.timestep) + 1))
        b.step(n)
        i += n
        if th >= angle and b.time > t_end:
            break
        if th >= angle and caught_up is not None and angle - th_meas < caught_up:
            break
    if b.time >= deadline:
        raise CheckError("turning the handle: deadline passed")
    ctx.arm_command = (b.time, servo.commanded_joints())
    log.info("handle turned: felt at most %.1f N·m (%.3f rad felt)", tau_max, th_meas)
    return angle


def take_over(ctx: OpenerContext, servo: CartesianServo) -> pin.SE3:
    """Let `servo` take the working arm over from the joints the turn commanded last
    (`ctx.arm_command`, consumed), the hand still catching up with the arc's end, and return
    the tool pose it goes on toward: the turn's end [base_footprint]. From the measured
    joints (and their pose) if there is no such command, if the simulation has stepped since
    it was left, or if the arm lags it by `TAKE_OVER` or more."""
    left, ctx.arm_command = ctx.arm_command, None
    servo.sync()
    if left is not None and left[0] == ctx.backend.time:
        idx = ctx.robot.group_indices(servo.group)
        lag = float(np.max(np.abs(left[1][idx] - servo.measured_joints()[idx])))
        if lag < TAKE_OVER:
            servo.sync(left[1])
            return servo.commanded_pose()
        log.info("take-over: the arm lags the turn's last command by %.2f rad", lag)
    return servo.measured_pose()


def locked_why(half: tuple[float, float] | None, at: tuple[float, float], angle: float) -> str:
    """What a lever that resisted `TAU_LOCK` is, from how it turned: the angle [rad] and
    torque [N·m] where its torque first passed half `TAU_LOCK` (`half`) and where it passed
    `TAU_LOCK` (`at`); `angle` is the turn the unlatching needs [rad].

    A lever that turned `SPRING_TURN` or more between the two is a return spring stiffer than
    the hand may turn (its rate, and the torque it would take at `angle`, extrapolated); one
    that did not is a locked latch or a spring preloaded beyond `TAU_LOCK` (the hand cannot
    tell them apart: neither moves)."""
    if half is not None and at[0] - half[0] >= SPRING_TURN:
        rate = (at[1] - half[1]) / (at[0] - half[0])
        need = at[1] + rate * (angle - at[0])
        return (
            f"it turned {at[0] - half[0]:.2f} rad as its torque rose {rate:.1f} N·m/rad: a "
            f"handle spring stiffer than the hand may turn (roughly {need:.0f} N·m at the "
            f"{angle:.2f} rad unlatching turn, the hand {TAU_LOCK} N·m at most)"
        )
    return (
        f"it did not turn: a locked latch, or a handle spring preloaded beyond the "
        f"{TAU_LOCK} N·m the hand may turn"
    )


def _turned(p_start: np.ndarray, p: np.ndarray, c: np.ndarray, k: np.ndarray) -> float:
    """The angle [rad] a point moved from `p_start` to `p` [m] about the axis through `c`
    along `k` (positive about `k`)."""
    u, v = p_start - c, p - c
    return math.atan2(float(cross3(u, v) @ k), float(u @ v))


def _knob_slipped(
    ctx: OpenerContext,
    servo: CartesianServo,
    tau_max: float,
    roll: float,
    deadline: float,
    count: int = SLIP_COUNT,
    lost: str = "",
) -> None:
    """The knob slipped in the fingers (`SLIP_COUNT` torque collapses, or `count` and then a
    pad came off it: `lost` says how): raise `KnobSlipError` (grasp again) the first time in
    an episode, else let go and fail."""
    ctx.knob_slips += 1
    what = (
        f"the knob slips in the fingers: the wrist felt {tau_max:.1f} N·m give way "
        f"{count} time{'s' if count > 1 else ''} by {roll:.2f} rad of roll"
        + (f", then a pad came off it ({lost})" if lost else "")
    )
    if ctx.knob_slips < 2:
        raise KnobSlipError(f"turning the handle: {what}; grasping it again")
    let_go(ctx, servo, deadline)
    raise CheckError(
        f"turning the handle: {what}, in {ctx.knob_slips} grasps: the knob is stiffer than "
        f"the grip can turn (stiffer than described, or locked)"
    )


def let_go(ctx: OpenerContext, servo: CartesianServo, deadline: float) -> None:
    """Open the hand and back off 10 cm along the fingers."""
    b = ctx.backend
    b.set_gripper(ctx.side, 0.08, ctx.config.gripper_effort)
    ctx.wait(0.3, deadline + 3.0)
    T = servo.measured_pose()
    for a in np.linspace(0.0, 1.0, 20)[1:]:
        servo.command(pin.SE3(T.rotation, T.translation - a * 0.1 * T.rotation[:, 0]))
        b.step(10)
