r"""The control laws of the driver: one command per control tick from the odometry.

Each controller (`Turn`, `GoTo`, `Track`) turns an `Odometry` into a `Tick`: the command
(before the limiter), the remaining errors and whether it is done or must abort. Point-to-point
motions slow down near the goal with

.. math:: v = \max\bigl(v_{min},\ \min(v_{max},\ \sqrt{a_{max} d},\ k d)\bigr)

(the same for the yaw rate), which brakes at half the acceleration limit, approaches the goal
exponentially and keeps a floor speed so that it does not stall short of the tolerance. Paths
are tracked with their feed-forward velocity plus proportional feedback on the pose error.

Units: m, rad, s; commands in `base_footprint`, poses and errors in `odom_combined`.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import numpy.typing as npt

from dooropen.backend.base import Odometry
from dooropen.driving.paths import TimedPath
from dooropen.driving.profiles import DriveProfile
from dooropen.driving.results import Reason
from dooropen.vec import norm

__all__ = [
    "Controller",
    "GoTo",
    "GoToPose",
    "GoVia",
    "Tick",
    "Track",
    "Turn",
    "TurnBy",
    "approach_speed",
    "to_base",
    "track_command",
    "wrap_angle",
]

Vec = npt.NDArray[np.float64]


def wrap_angle(a: float) -> float:
    """`a` [rad] wrapped into [-π, π)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def to_base(v: Vec, yaw: float) -> Vec:
    """An odom-frame planar vector expressed in a base frame at heading `yaw`."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c * v[0] + s * v[1], -s * v[0] + c * v[1]])


def approach_speed(err: float, vmax: float, acc: float, k: float, vmin: float, tol: float) -> float:
    """Speed toward a goal `err` away: braking at acc / 2, exponential near it, a floor."""
    if err <= tol:
        return 0.0
    return max(min(vmin, vmax), min(vmax, math.sqrt(acc * err), k * err))


def track_command(
    o: Odometry,
    ref: Vec,
    ff: Vec,
    kp: float,
    ky: float,
    dt: float,
) -> tuple[Vec, float, float]:
    """Feed-forward plus proportional feedback toward `ref`; (command, position err, yaw err)."""
    e = ref[:2] - np.array([o.x, o.y])
    ey = wrap_angle(float(ref[2]) - o.yaw)
    wz = float(ff[2]) + ky * ey
    v = to_base(ff[:2] + kp * e, o.yaw + 0.5 * wz * dt)
    return np.array([v[0], v[1], wz]), norm(e), abs(ey)


class Tick(NamedTuple):
    """One controller step: the command (vx, vy, wz) in the base frame, errors, end flags."""

    cmd: Vec
    pos_err: float
    yaw_err: float
    done: bool
    abort: Reason | None = None


class TurnBy:
    """Remaining turn of a relative rotation, integrating the odometry's (wrapped) yaw."""

    def __init__(self, angle: float, yaw0: float) -> None:
        self.angle, self.prev, self.turned = angle, yaw0, 0.0

    def __call__(self, o: Odometry) -> float:
        self.turned += wrap_angle(o.yaw - self.prev)
        self.prev = o.yaw
        return self.angle - self.turned


class Turn:
    """Turn until `remaining(odom)` is zero, holding the position `hold` (odom)."""

    def __init__(
        self, p: DriveProfile, dt: float, remaining: Callable[[Odometry], float], hold: Vec
    ) -> None:
        self.p, self.dt, self.remaining, self.hold = p, dt, remaining, hold

    def update(self, o: Odometry) -> Tick:
        p = self.p
        rem = self.remaining(o)
        wz = math.copysign(
            approach_speed(abs(rem), p.max_ang, p.max_ang_acc, p.k_ang, p.min_ang, p.yaw_tol), rem
        )
        e = self.hold - np.array([o.x, o.y])
        v = to_base(p.k_lin * e, o.yaw + 0.5 * wz * self.dt)
        return Tick(np.array([v[0], v[1], wz]), norm(e), abs(rem), abs(rem) <= p.yaw_tol)


class GoTo:
    """Drive omnidirectionally to `goal()` (odom) while holding the heading `hold_yaw`."""

    def __init__(
        self, p: DriveProfile, dt: float, goal: Callable[[], Vec], hold_yaw: float
    ) -> None:
        self.p, self.dt, self.goal, self.hold_yaw = p, dt, goal, hold_yaw

    def update(self, o: Odometry) -> Tick:
        p = self.p
        e = self.goal() - np.array([o.x, o.y])
        d = norm(e)
        speed = approach_speed(d, p.max_lin, p.max_lin_acc, p.k_lin, p.min_lin, p.pos_tol)
        ey = wrap_angle(self.hold_yaw - o.yaw)
        wz = p.k_ang * ey
        v = to_base(e * (speed / d) if d > 0 else e, o.yaw + 0.5 * wz * self.dt)
        done = d <= p.pos_tol and abs(ey) <= p.yaw_tol
        return Tick(np.array([v[0], v[1], wz]), d, abs(ey), done)


class GoToPose:
    """Drive omnidirectionally to `goal()` (odom) and turn to `goal_yaw()` at the same time.

    The position and the heading each follow `approach_speed` under their own caps, so the
    turn no longer waits for the drive (the PR2's base is holonomic).
    """

    def __init__(
        self,
        p: DriveProfile,
        dt: float,
        goal: Callable[[], Vec],
        goal_yaw: Callable[[], float],
    ) -> None:
        self.p, self.dt, self.goal, self.goal_yaw = p, dt, goal, goal_yaw

    def update(self, o: Odometry) -> Tick:
        p = self.p
        e = self.goal() - np.array([o.x, o.y])
        d = norm(e)
        speed = approach_speed(d, p.max_lin, p.max_lin_acc, p.k_lin, p.min_lin, p.pos_tol)
        ey = wrap_angle(self.goal_yaw() - o.yaw)
        wz = math.copysign(
            approach_speed(abs(ey), p.max_ang, p.max_ang_acc, p.k_ang, p.min_ang, p.yaw_tol), ey
        )
        v = to_base(e * (speed / d) if d > 0 else e, o.yaw + 0.5 * wz * self.dt)
        done = d <= p.pos_tol and abs(ey) <= p.yaw_tol
        return Tick(np.array([v[0], v[1], wz]), d, abs(ey), done)


class GoVia:
    """Drive to `goal()` through `via()` without stopping there, turning to `goal_yaw()` on
    the way; the turn ends by the via point (slowing down if it must) and the base passes it
    only once `gate()` allows (it waits on the via point until then).

    Args:
        p: The limits. dt: The control period [s].
        via: The via point (x, y) in odom. goal: The goal (x, y) in odom.
        goal_yaw: The heading to turn to [rad, odom].
        gate: Whether the base may pass the via point now (e.g. the arm is ready).
        on_via: Called once when the base passes the via point.
        on_tick: Called with every odometry reading (e.g. to keep the head on a target).
        pass_radius: The via point counts as passed this close [m] ...
        pass_yaw: ... with the heading this close [rad].

    Attributes:
        waiting: The base holds on the via point for `gate` (no progress expected).
    """

    def __init__(
        self,
        p: DriveProfile,
        dt: float,
        via: Callable[[], Vec],
        goal: Callable[[], Vec],
        goal_yaw: Callable[[], float],
        gate: Callable[[], bool] = lambda: True,
        on_via: Callable[[], None] = lambda: None,
        on_tick: Callable[[Odometry], None] = lambda o: None,
        pass_radius: float = 0.03,
        pass_yaw: float = 0.05,
    ) -> None:
        self.p, self.dt = p, dt
        self.via, self.goal, self.goal_yaw = via, goal, goal_yaw
        self.gate, self.on_via, self.on_tick = gate, on_via, on_tick
        self.pass_radius, self.pass_yaw = pass_radius, pass_yaw
        self.passed = False
        self.waiting = False

    def update(self, o: Odometry) -> Tick:
        p = self.p
        self.on_tick(o)
        here = np.array([o.x, o.y])
        ey = wrap_angle(self.goal_yaw() - o.yaw)
        wz = math.copysign(
            approach_speed(abs(ey), p.max_ang, p.max_ang_acc, p.k_ang, p.min_ang, p.yaw_tol), ey
        )
        goal = self.goal()
        self.waiting = False
        if not self.passed:
            ev = self.via() - here
            dv = norm(ev)
            if dv <= self.pass_radius and abs(ey) <= self.pass_yaw and self.gate():
                self.passed = True
                self.on_via()
                goal = self.goal()  # (a look on the way may have moved it)
        if not self.passed:
            rest = norm(goal - self.via())
            d = dv + rest
            speed = approach_speed(d, p.max_lin, p.max_lin_acc, p.k_lin, p.min_lin, p.pos_tol)
            t_turn = max(0.0, abs(ey) - self.pass_yaw) / p.max_ang
            if t_turn > 0.0:  # the turn must be over by the via point
                speed = min(speed, max(p.min_lin, dv / t_turn))
            # Brake onto the via point when it may not be passed yet.
            gated = dv <= self.pass_radius or t_turn > 0.0 or not self.gate()
            if gated:
                speed = min(
                    speed,
                    approach_speed(dv, p.max_lin, p.max_lin_acc, p.k_lin, p.min_lin, p.pos_tol),
                )
            self.waiting = dv <= self.pass_radius
            e = ev
        else:
            e = goal - here
            d = norm(e)
            speed = approach_speed(d, p.max_lin, p.max_lin_acc, p.k_lin, p.min_lin, p.pos_tol)
        n = norm(e)
        v = to_base(e * (speed / n) if n > 0 else e, o.yaw + 0.5 * wz * self.dt)
        done = self.passed and d <= p.pos_tol and abs(ey) <= p.yaw_tol
        return Tick(np.array([v[0], v[1], wz]), d, abs(ey), done)


class Track:
    """Follow a `TimedPath` in odom that started at `t0`, then settle on its last pose."""

    def __init__(self, p: DriveProfile, dt: float, path: TimedPath, t0: float) -> None:
        self.p, self.dt, self.path, self.t0 = p, dt, path, t0
        self.max_error = 0.0

    def update(self, o: Odometry) -> Tick:
        p, dt = self.p, self.dt
        tau = o.stamp - self.t0
        ref = self.path.pose(tau)
        nxt = self.path.pose(tau + dt)
        ff = np.array([*(nxt[:2] - ref[:2]), wrap_angle(float(nxt[2] - ref[2]))]) / dt
        cmd, ep, ey = track_command(o, ref, ff, p.k_path, p.k_path_yaw, dt)
        self.max_error = max(self.max_error, ep)
        done = tau >= self.path.duration and ep <= p.pos_tol and ey <= p.yaw_tol
        abort: Reason | None = "diverged" if ep > p.max_path_error else None
        return Tick(cmd, ep, ey, done, abort)


Controller = Turn | GoTo | GoToPose | GoVia | Track
