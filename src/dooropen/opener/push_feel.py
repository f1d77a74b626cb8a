"""Pushing the door by feel: a compliant arc about the hinge, the unlatch felt, the hinge fitted.

The hand holds the turned lever and pushes the leaf open along an arc about the hinge as the
frames give it, through a Cartesian servo with an admittance: stiff along the arc's tangent
(the hand drives the door), soft across it (radially and vertically), so a hinge the frames got
wrong costs a few newtons, not the grip. The wrist feels the unlatch: while the bolt still
holds, the hand's push along the arc rises without the hand moving; past `HELD_FORCE` with less
than `GIVE` of travel the door is still latched (FAILURE, nothing forced). Once it gives way
the hand's measured path gives the hinge (`estimate_hinge`: the path's direction and the
described radius, or the circle once the arc is long enough), and the rest of the arc turns
about that estimate; the machine keeps it for the steps that follow.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from dooropen.control import Admittance, AdmittanceGains, CartesianServo, HandForce
from dooropen.control.arc import arc_step, cross3
from dooropen.estimation import EstimationError, estimate_hinge
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.turn import LostGripError, let_go
from dooropen.vec import norm

__all__ = ["GIVE", "HELD_FORCE", "PushFelt", "push_by_feel"]

log = logging.getLogger(__name__)

#: The door has not given way: the hand pushes this hard along the arc [N] ...
HELD_FORCE = 45.0
#: ... and has travelled less than this [m].
GIVE = 0.006
#: The hinge is estimated from the hand's path once it is this long [m] ...
FIT_AFTER = 0.025
#: ... watched every step from this much before [m] (the hand moves < 6 mm a period).
FIT_WINDOW = 0.015
#: Radial / tangential / vertical stiffness of the hand on the arc [N/m].
GAINS = AdmittanceGains(
    stiffness=(150.0, 4000.0, 300.0),
    damping=(300.0, 300.0, 300.0),
    max_offset=0.05,
    max_speed=0.1,
    deadband=2.0,
)
#: Physics steps per control period: once the door has given way the loop senses, checks and
#: commands once a period (100 Hz at 2 ms; the physics in between runs in one batch), but for
#: the few steps the hand may reach `FIT_AFTER`.
_EVERY = 5
RAMP = 0.15  # the arc's speed builds up over this long [s]


@dataclass(frozen=True)
class PushFelt:
    """What the hand felt while pushing.

    Attributes:
        angle: How far the door turned, measured from the hand's path about the hinge
            estimate [rad].
        gave_way_N: The push along the arc when the door gave way [N].
        hinge: The hinge estimate (a point, base_footprint) [m], None if not estimated.
        hinge_moved: How far the estimate is from the frames' hinge [m].
        method: How the hinge was estimated (`circle`, `tangent` or ``).
    """

    angle: float
    gave_way_N: float
    hinge: np.ndarray | None
    hinge_moved: float
    method: str


def _angle(p0: np.ndarray, p: np.ndarray, c: np.ndarray, k: np.ndarray) -> float:
    a, b = p0 - c, p - c
    a, b = a - (a @ k) * k, b - (b @ k) * k
    return math.atan2(float(cross3(a, b) @ k), float(a @ b))


def push_by_feel(
    ctx: OpenerContext,
    hinge: np.ndarray,
    axis: np.ndarray,
    angle: float,
    deadline: float,
    duration: float,
) -> PushFelt:
    """Push the held door open by `angle` [rad] about the hinge over `duration` [s].

    Args:
        ctx: The machine's context (the hand holds the turned lever).
        hinge: A point of the hinge axis (the frames') [m, base_footprint].
        axis: The hinge's direction, positive opening.
        angle: How far to push [rad] (as far as the planner found the arc free).
        deadline: Simulation time limit [s].
        duration: Time for the whole arc [s].

    Raises:
        LostGripError: The fingers lost the lever (the door may still be latched).
        CheckError: The door does not give way (`still latched`), or the deadline passed.
    """
    b = ctx.backend
    servo = CartesianServo(b, ctx.robot, ctx.side)
    hand = HandForce(b, ctx.robot, ctx.side)
    servo.sync()
    servo.command(servo.measured_pose())
    ctx.wait(0.04, deadline)
    hand.zero()  # the lever's spring on the held hand is part of the zero: the door's push is not
    k = axis / np.linalg.norm(axis)
    c0 = np.asarray(hinge, float)
    c = c0.copy()
    T0 = servo.measured_pose()
    p_start, R_start = T0.translation.copy(), T0.rotation.copy()
    r_start = p_start - c0
    t_start = cross3(k, r_start - (r_start @ k) * k)
    t_start /= max(np.linalg.norm(t_start), 1e-9)
    p0, R0 = p_start.copy(), R_start.copy()
    adm = Admittance(GAINS)
    omega = angle / duration
    t0, th0 = b.time, 0.0
    path = [p_start.copy()]
    gave, gave_f, est, i = False, 0.0, None, 0  # i: physics steps
    tried = 0  # the path's length when the hinge was last tried (a path not fitted, not again)
    f_t_max = 0.0
    done_at: float | None = None

    def arc_angle(t: float) -> float:
        """The arc's nominal angle at time `t` [rad]."""
        tau = t - t0
        if th0 == 0.0:  # start gently: the leaf at rest, the bolt perhaps still on the lip
            tau = tau * tau / (2 * RAMP) if tau < RAMP else tau - RAMP / 2
        return min(th0 + omega * tau, angle)

    while b.time < deadline:
        th = arc_angle(b.time)
        if th >= angle and done_at is None:
            done_at = b.time
        pose = servo.measured_poses()  # one encoder reading and one wrist reading
        p, f = pose.tool.translation, hand.felt(pose.palm).force
        r = p - c
        r = r - (r @ k) * k
        tangent = cross3(k, r)
        tangent /= max(norm(tangent), 1e-9)
        push = -float(f @ tangent)  # the door's resistance to the hand along the arc
        f_t_max = max(f_t_max, push)
        travel = float((p - p_start) @ t_start)  # along the arc as it started
        if i % (2 * _EVERY) == 0 and not b.gripper_state(ctx.side).in_contact:
            gs = b.gripper_state(ctx.side)
            servo.command(pin.SE3(pose.tool.rotation, p))
            raise LostGripError(
                f"pushing the door: lost the handle {travel * 1000:.0f} mm along the arc "
                f"(pad forces {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
            )
        if i % (4 * _EVERY) == 0:
            log.debug(
                "push: th %.3f travel %.1f mm push %.0f N f %s gap %.1f mm",
                th,
                travel * 1e3,
                push,
                np.round(f, 0),
                b.gripper_state(ctx.side).gap * 1e3,
            )
        if not gave:
            if travel > GIVE:
                gave, gave_f = True, f_t_max
                log.info("the door gave way: %.0f N along the arc, %.1f mm", f_t_max, travel * 1e3)
            elif push > HELD_FORCE:
                servo.command(pin.SE3(pose.tool.rotation, p))  # relax at once
                let_go(ctx, servo, deadline)
                raise CheckError(
                    f"pushing the door: still latched: it does not give way ({push:.0f} N "
                    f"along the arc, the hand moved {travel * 1000:.1f} mm)"
                )
        if i % _EVERY == 0:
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
        can_fit = est is None and gave and len(path) >= 5 and len(path) != tried
        if can_fit and travel > FIT_AFTER:
            tried = len(path)
            try:
                est = estimate_hinge(np.array(path), k, c0)
                log.info(
                    "hinge estimated (%s) %.1f cm from the frames', radius %.2f m",
                    est.method,
                    est.moved * 100,
                    est.radius,
                )
                R0 = pin.AngleAxis(th - th0, k).matrix() @ R0
                p0 = commanded
                c = est.centre + ((c0 - est.centre) @ k) * k
                th0, t0 = th, b.time
                adm.reset()
            except EstimationError as exc:
                log.info("hinge not estimated yet (%s)", exc)
                est = None
        # To the next control period; step by step while the door has not given way (the
        # unlatch felt at every step) and while the hand may pass `FIT_AFTER` (the estimate
        # re-centres the arc the step it succeeds); on the arc's end and its settle exactly.
        exact = not gave or (can_fit and travel > FIT_AFTER - FIT_WINDOW)
        n = 1 if exact else _EVERY - i % _EVERY
        dt = b.timestep
        if done_at is None:
            n = next((j for j in range(1, n) if arc_angle(b.time + j * dt) >= angle), n)
        else:
            n = max(1, min(n, math.floor((done_at + 0.1 - b.time) / dt) + 1))
        b.step(n)
        i += n
        if done_at is not None and b.time > done_at + 0.1:
            break
    if b.time >= deadline:
        raise CheckError("pushing the door: deadline passed")
    p_end = servo.measured_pose().translation
    if not gave:
        raise CheckError(
            f"pushing the door: still latched: the hand moved "
            f"{np.linalg.norm(p_end - p_start) * 1000:.1f} mm ({f_t_max:.0f} N along the arc)"
        )
    felt = _angle(p_start, p_end, c, k)
    hinge_est = None if est is None else c
    moved = 0.0 if est is None else est.moved
    return PushFelt(felt, gave_f, hinge_est, moved, "" if est is None else est.method)
