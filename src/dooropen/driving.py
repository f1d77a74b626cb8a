r"""Base driving on odometry: turn, drive, face or reach a target, follow a path.

The thesis drove the base with its own small driver (``RobotDriver``: ``turnOdom``,
``driveOmnidirOdom``, ``faceTarget``, ``driveToTarget``) instead of the ROS navigation stack.
`BaseDriver` does the same on the `Backend` interface, closed-loop on the odometry (the pose of
``base_footprint`` in ``odom_combined``), and adds what the thesis planned but did not build:
the base following a time-parameterised path (a circular arc about a door's hinge, say), either
run to the end by the driver (`BaseDriver.follow_path`, `BaseDriver.follow_arc`) or fed a
reference pose every control step by a caller that steps the backend itself (`PathFollower`,
for coordinated arm and base motion).

Every control tick (``DriveProfile.control_period``, 20 ms by default) the driver reads
``backend.odometry()``, publishes ``odom_combined -> base_footprint`` into its `FrameTree`
(dynamic, stamped with the odometry), computes a command, limits it and sends it with
``backend.set_base_velocity``, then steps the backend for one control period. The limits are
applied to every command, in this order: planar speed :math:`\|(v_x, v_y)\| \le v_{max}`,
:math:`|\omega_z| \le \omega_{max}`, then the rate limits
:math:`\|\Delta(v_x, v_y)\| \le a_{max}\,\Delta t` and :math:`|\Delta\omega_z| \le
\alpha_{max}\,\Delta t` (a convex step between two commands inside the caps stays inside them).
Point-to-point motions slow down near the goal with

.. math:: v = \max\bigl(v_{min},\ \min(v_{max},\ \sqrt{a_{max} d},\ k d)\bigr)

(the same for the yaw rate), which brakes at half the acceleration limit, approaches the goal
exponentially and keeps a floor speed so that it does not stall short of the tolerance.

**Targets in other frames are resolved once**, at the start of the operation, with
``tree.lookup_transform("odom_combined", frame)`` at the latest common time: the goal is then a
fixed point of ``odom_combined``. That is right for the detector's frames (static children of
``odom_combined``) and for targets given relative to the robot (``base_footprint``: "0.5 m ahead
of where I am now"). With ``track=True`` the target is looked up again at every tick instead, so
a re-detection that moves the door's frames moves the goal; a target whose frame hangs below
``base_footprint`` cannot be tracked (it would move with the robot) and is refused. Points may
be given in any frame; poses, angles and paths need an upright frame (z axis within 8° of
vertical, e.g. ``doors`` or ``odom_combined``; not ``ar_code``, whose z is horizontal).

Every operation runs against a deadline in **simulation time** and returns a `DriveResult`
(``reached``, ``reason`` in `REASONS`, the final errors, the duration and the largest commanded
speeds); ``result.check()`` raises `DriveError` unless it reached its goal. Loops are bounded
by the deadline. The driver never reads the backend's ground truth and ignores obstacles, as
the thesis' driver did: a blocked base ends with ``stalled`` (no progress for
``stall_time``), ``diverged`` (a path's tracking error above ``max_path_error``) or
``deadline``.

Units: m, rad, s. Poses in this module are planar (x [m], y [m], yaw [rad]).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, fields
from typing import Literal, NamedTuple

import numpy as np
import numpy.typing as npt

from dooropen.backend.base import Backend, Odometry
from dooropen.exceptions import DoorOpenError, InvalidSpecError
from dooropen.frames import FrameTree

__all__ = [
    "BASE_FRAME",
    "FAST",
    "ODOM_FRAME",
    "PROFILES",
    "REASONS",
    "THESIS",
    "BaseCommand",
    "BaseDriver",
    "DriveError",
    "DriveProfile",
    "DriveResult",
    "PathFollower",
    "TimedPath",
    "arc_path",
    "profile",
    "sampled_path",
]

log = logging.getLogger(__name__)

ODOM_FRAME = "odom_combined"
BASE_FRAME = "base_footprint"
Reason = Literal["reached", "deadline", "stalled", "diverged"]
REASONS: tuple[Reason, ...] = ("reached", "deadline", "stalled", "diverged")
Heading = Literal["rotate", "fixed"]
STALL_RADIUS = 0.3  # [m] a radian of remaining yaw counts as this much remaining distance
DEADLINE_FACTOR = 2.0  # default deadline: this many times the nominal duration ...
DEADLINE_MARGIN = 5.0  # ... plus this [s]
_UPRIGHT_COS = math.cos(math.radians(8.0))
Vec = npt.NDArray[np.float64]


@dataclass(frozen=True)
class DriveProfile:
    """Limits, gains and tolerances of the base driver (make variants with `dataclasses.replace`).

    Attributes:
        name: Name of the profile.
        max_lin: Cap of the planar speed [m/s].
        max_ang: Cap of the yaw rate [rad/s].
        max_lin_acc: Cap of the change of the planar velocity command [m/s²].
        max_ang_acc: Cap of the change of the yaw-rate command [rad/s²].
        k_lin: Slow-down gain near a position goal, v <= k_lin * distance [1/s].
        k_ang: Slow-down gain near a heading goal, and heading-hold gain [1/s].
        min_lin: Floor speed while farther than `pos_tol` from the goal [m/s].
        min_ang: Floor yaw rate while farther than `yaw_tol` from the heading goal [rad/s].
        pos_tol: A position goal is reached within this distance [m].
        yaw_tol: A heading goal is reached within this angle [rad].
        control_period: Time between commands [s] (rounded to whole physics steps).
        near_radius: `drive_to_target` drives omnidirectionally without turning to targets
            closer than this, else it faces them and drives forward [m] (thesis: 0.5).
        stall_time: Stop with `stalled` when the remaining error (distance plus
            `STALL_RADIUS` times the remaining yaw) has not shrunk by `stall_progress` for
            this long [s]; `math.inf` turns stall detection off.
        stall_progress: See `stall_time` [m].
        k_path: Position feedback gain of path following [1/s].
        k_path_yaw: Heading feedback gain of path following [1/s].
        max_path_error: Path following stops with `diverged` beyond this tracking error [m].
        path_speed_fraction: Share of the caps that generated paths (`arc_path`) use, leaving
            the rest to the feedback [fraction in (0, 1]].
    """

    name: str
    max_lin: float
    max_ang: float
    max_lin_acc: float
    max_ang_acc: float
    k_lin: float = 3.0
    k_ang: float = 3.0
    min_lin: float = 0.01
    min_ang: float = 0.02
    pos_tol: float = 0.002
    yaw_tol: float = 0.002
    control_period: float = 0.02
    near_radius: float = 0.5
    stall_time: float = 2.0
    stall_progress: float = 0.005
    k_path: float = 3.0
    k_path_yaw: float = 3.0
    max_path_error: float = 0.1
    path_speed_fraction: float = 0.8

    def __post_init__(self) -> None:
        problems = [] if isinstance(self.name, str) and self.name else ["name must be a word"]
        for f in fields(self)[1:]:
            v = getattr(self, f.name)
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0
            if not ok or not (math.isfinite(v) or (f.name == "stall_time" and v == math.inf)):
                problems.append(f"{f.name} must be a finite number > 0, got {v!r}")
        if not problems:
            if self.min_lin > self.max_lin:
                problems.append(f"min_lin {self.min_lin} must not exceed max_lin {self.max_lin}")
            if self.min_ang > self.max_ang:
                problems.append(f"min_ang {self.min_ang} must not exceed max_ang {self.max_ang}")
            if self.path_speed_fraction > 1.0:
                problems.append(f"path_speed_fraction must be <= 1, got {self.path_speed_fraction}")
        if problems:
            raise InvalidSpecError(problems)


THESIS = DriveProfile("thesis", max_lin=0.15, max_ang=0.75, max_lin_acc=1.0, max_ang_acc=3.0)
FAST = DriveProfile("fast", max_lin=0.5, max_ang=1.0, max_lin_acc=0.8, max_ang_acc=1.5)
PROFILES: dict[str, DriveProfile] = {p.name: p for p in (THESIS, FAST)}


def profile(name: str) -> DriveProfile:
    """The named drive profile.

    Raises:
        InvalidSpecError: Unknown name (the message lists the valid ones).
    """
    if name not in PROFILES:
        raise InvalidSpecError([f"unknown drive profile {name!r}; available: {sorted(PROFILES)}"])
    return PROFILES[name]


class BaseCommand(NamedTuple):
    """A base velocity command in `base_footprint` [m/s, m/s, rad/s]."""

    vx: float
    vy: float
    wz: float


@dataclass(frozen=True)
class DriveResult:
    """How a driving operation ended.

    Attributes:
        operation: Name of the operation (`turn`, `drive`, ...).
        reached: Whether it reached its goal within the tolerances.
        reason: Why it stopped: `reached`, `deadline`, `stalled` or `diverged`.
        position_error: Final distance from the position goal [m], in odometry (for turns:
            the drift from the start position; for paths: from the path's last pose).
        yaw_error: Final absolute heading error [rad], in odometry.
        duration: Simulation time the operation took, braking included [s].
        max_speed: Largest commanded planar speed [m/s].
        max_yaw_rate: Largest commanded absolute yaw rate [rad/s].
        path_error: Largest tracking error along a path [m] (None for point-to-point motions).
    """

    operation: str
    reached: bool
    reason: Reason
    position_error: float
    yaw_error: float
    duration: float
    max_speed: float
    max_yaw_rate: float
    path_error: float | None = None

    def check(self) -> DriveResult:
        """Return self if the goal was reached.

        Raises:
            DriveError: It was not.
        """
        if not self.reached:
            raise DriveError(self)
        return self


class DriveError(DoorOpenError):
    """A driving operation stopped short of its goal; `result` says how and why."""

    def __init__(self, result: DriveResult) -> None:
        self.result = result
        r = result
        super().__init__(
            f"{r.operation} stopped ({r.reason}) after {r.duration:.2f} s with position error "
            f"{r.position_error:.4f} m and yaw error {r.yaw_error:.4f} rad"
        )


@dataclass(frozen=True)
class TimedPath:
    """A time-parameterised planar path: `pose_at(t)` = (x [m], y [m], yaw [rad]).

    Attributes:
        pose_at: The pose at time t [s] from the start, for t in [0, duration].
        duration: Duration of the path [s].
    """

    pose_at: Callable[[float], Sequence[float]]
    duration: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.duration) and self.duration >= 0):
            raise InvalidSpecError([f"duration must be finite and >= 0 s, got {self.duration!r}"])

    def pose(self, t: float) -> Vec:
        """The pose (x, y, yaw) at time `t` [s], clamped to [0, duration]."""
        p = np.asarray(self.pose_at(min(max(t, 0.0), self.duration)), dtype=float)
        if p.shape != (3,) or not np.all(np.isfinite(p)):
            raise InvalidSpecError([f"path pose must be 3 finite numbers, got {p!r}"])
        return p


def sampled_path(times: npt.ArrayLike, poses: npt.ArrayLike) -> TimedPath:
    """A path through sampled poses, linear in between (yaw unwrapped).

    Args:
        times: Increasing sample times (n,) [s]; the path starts at `times[0]`.
        poses: (n, 3) poses (x [m], y [m], yaw [rad]).

    Raises:
        InvalidSpecError: Shapes, order or finiteness wrong.
    """
    t = np.asarray(times, dtype=float)
    q = np.asarray(poses, dtype=float)
    if t.ndim != 1 or len(t) < 1 or q.shape != (len(t), 3):
        raise InvalidSpecError([f"need n times and (n, 3) poses, got {t.shape} and {q.shape}"])
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(q)) and np.all(np.diff(t) > 0)):
        raise InvalidSpecError(["times must be finite and increasing, poses finite"])
    t = t - t[0]
    q = q.copy()
    q[:, 2] = np.unwrap(q[:, 2])

    def pose_at(s: float) -> tuple[float, float, float]:
        x, y, yaw = (float(np.interp(s, t, q[:, k])) for k in range(3))
        return x, y, yaw

    return TimedPath(pose_at, float(t[-1]))


def _trapezoid(distance: float, vmax: float, amax: float) -> tuple[float, Callable[[float], float]]:
    """Duration [s] and s(t) of a rest-to-rest trapezoidal profile over `distance` >= 0."""
    if distance <= 0.0:
        return 0.0, lambda t: 0.0
    ta = vmax / amax
    if amax * ta * ta >= distance:  # triangle: the top speed is never reached
        ta = math.sqrt(distance / amax)
        vmax = amax * ta
    T = 2 * ta + (distance - amax * ta * ta) / vmax

    def s(t: float) -> float:
        if t <= 0.0:
            return 0.0
        if t < ta:
            return 0.5 * amax * t * t
        if t < T - ta:
            return 0.5 * amax * ta * ta + vmax * (t - ta)
        if t < T:
            return distance - 0.5 * amax * (T - t) ** 2
        return distance

    return T, s


def arc_path(
    center: Sequence[float] | Vec,
    radius: float,
    start_angle: float,
    sweep: float,
    start_yaw: float,
    limits: DriveProfile = THESIS,
    heading: Heading = "rotate",
    speed: float | None = None,
) -> TimedPath:
    r"""A circular arc timed with a trapezoidal profile inside a profile's caps.

    The base's position is :math:`c + r(\cos\theta, \sin\theta)` with :math:`\theta` going from
    `start_angle` to `start_angle + sweep`. With `heading="rotate"` the base turns with the arc,
    yaw = start_yaw + (theta - start_angle) (a rigid rotation about the centre, what a hand
    holding a door's handle needs); with `"fixed"` it keeps `start_yaw`. The angular rate and
    acceleration use `limits.path_speed_fraction` of the caps, the centripetal acceleration
    included.

    Args:
        center: Centre (x, y) [m].
        radius: Radius [m], > 0.
        start_angle: Angle of the start point about the centre [rad].
        sweep: Signed angle to travel, positive counter-clockwise seen from above [rad].
        start_yaw: Heading of the base at the start [rad].
        limits: The profile whose caps time the arc.
        heading: `rotate` or `fixed`.
        speed: Optional lower cruise speed along the arc [m/s].

    Raises:
        InvalidSpecError: Bad values.
    """
    cx, cy = (float(v) for v in center[:2])
    problems = [
        f"{n} must be finite, got {v!r}"
        for n, v in (
            ("center", cx + cy),
            ("start_angle", start_angle),
            ("sweep", sweep),
            ("start_yaw", start_yaw),
        )
        if not math.isfinite(v)
    ]
    if not (math.isfinite(radius) and radius > 0):
        problems.append(f"radius must be finite and > 0 m, got {radius!r}")
    if heading not in ("rotate", "fixed"):
        problems.append(f"heading must be one of ['fixed', 'rotate'], got {heading!r}")
    if speed is not None and not (math.isfinite(speed) and speed > 0):
        problems.append(f"speed must be finite and > 0 m/s, got {speed!r}")
    if problems:
        raise InvalidSpecError(problems)
    f, p = limits.path_speed_fraction, limits
    w_max = f * p.max_lin / radius
    a_max = 0.5 * f * p.max_lin_acc / radius
    if heading == "rotate":
        w_max, a_max = min(w_max, f * p.max_ang), min(a_max, f * p.max_ang_acc)
    else:  # the base-frame velocity turns with the arc: keep r w^2 below the acceleration cap
        w_max = min(w_max, math.sqrt(0.5 * f * p.max_lin_acc / radius))
    if speed is not None:
        w_max = min(w_max, speed / radius)
    T, s = _trapezoid(abs(sweep), w_max, a_max)
    sign = 1.0 if sweep >= 0 else -1.0
    rotate = heading == "rotate"

    def pose_at(t: float) -> tuple[float, float, float]:
        d = sign * s(t)
        th = start_angle + d
        return cx + radius * math.cos(th), cy + radius * math.sin(th), start_yaw + rotate * d

    return TimedPath(pose_at, T)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def _to_base(v: Vec, yaw: float) -> Vec:
    """An odom-frame planar vector expressed in a base frame at heading `yaw`."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c * v[0] + s * v[1], -s * v[0] + c * v[1]])


def _approach(err: float, vmax: float, acc: float, k: float, vmin: float, tol: float) -> float:
    """Speed toward a goal `err` away: braking at acc / 2, exponential near it, a floor."""
    if err <= tol:
        return 0.0
    return max(min(vmin, vmax), min(vmax, math.sqrt(acc * err), k * err))


def _track_command(
    o: Odometry,
    ref: Vec,
    ff: Vec,
    kp: float,
    ky: float,
    dt: float,
) -> tuple[Vec, float, float]:
    """Feed-forward plus proportional feedback toward `ref`; (command, position err, yaw err)."""
    e = ref[:2] - np.array([o.x, o.y])
    ey = _wrap(float(ref[2]) - o.yaw)
    wz = float(ff[2]) + ky * ey
    v = _to_base(ff[:2] + kp * e, o.yaw + 0.5 * wz * dt)
    return np.array([v[0], v[1], wz]), float(np.linalg.norm(e)), abs(ey)


class _Tick(NamedTuple):
    cmd: Vec
    pos_err: float
    yaw_err: float
    done: bool
    abort: Reason | None = None


class _Limiter:
    """Caps and rate limits of the commands, with the last command sent."""

    def __init__(self, p: DriveProfile) -> None:
        self.p = p
        self.last = np.zeros(3)
        self.stamp: float | None = None

    def _caps(self, cmd: Vec) -> Vec:
        out = np.array(cmd, dtype=float)
        n = math.hypot(out[0], out[1])
        if n > self.p.max_lin:
            out[:2] *= self.p.max_lin / n
        out[2] = min(max(out[2], -self.p.max_ang), self.p.max_ang)
        return out

    def start(self, o: Odometry) -> None:
        """Start from the last command if it is still fresh, else from the measured velocity.

        A command sent within the last two control periods is what the base is executing; an
        older one may have been replaced or timed out, and the base may be moving on someone
        else's command, so the measured velocity is the better starting point then.
        """
        if self.stamp is not None and o.stamp - self.stamp <= 2 * self.p.control_period:
            return
        self.last = self._caps(np.array([o.vx, o.vy, o.wz]))
        self.stamp = o.stamp

    def __call__(self, cmd: Vec, stamp: float) -> Vec:
        p = self.p
        out = self._caps(cmd)
        dt = 0.0 if self.stamp is None else max(stamp - self.stamp, 0.0)
        dv = out[:2] - self.last[:2]
        n, lim = float(np.linalg.norm(dv)), p.max_lin_acc * dt
        if n > lim:
            out[:2] = self.last[:2] + dv * (lim / n)
        dw, lim_w = out[2] - self.last[2], p.max_ang_acc * dt
        out[2] = self.last[2] + min(max(dw, -lim_w), lim_w)
        out = self._caps(out)  # guards against rounding only
        self.last, self.stamp = out, stamp
        return out


class _TurnBy:
    """Remaining turn of a relative rotation, integrating the odometry's (wrapped) yaw."""

    def __init__(self, angle: float, yaw0: float) -> None:
        self.angle, self.prev, self.turned = angle, yaw0, 0.0

    def __call__(self, o: Odometry) -> float:
        self.turned += _wrap(o.yaw - self.prev)
        self.prev = o.yaw
        return self.angle - self.turned


class _Turn:
    """Turn until `remaining(odom)` is zero, holding the position `hold` (odom)."""

    def __init__(
        self, p: DriveProfile, dt: float, remaining: Callable[[Odometry], float], hold: Vec
    ) -> None:
        self.p, self.dt, self.remaining, self.hold = p, dt, remaining, hold

    def update(self, o: Odometry) -> _Tick:
        p = self.p
        rem = self.remaining(o)
        wz = math.copysign(
            _approach(abs(rem), p.max_ang, p.max_ang_acc, p.k_ang, p.min_ang, p.yaw_tol), rem
        )
        e = self.hold - np.array([o.x, o.y])
        v = _to_base(p.k_lin * e, o.yaw + 0.5 * wz * self.dt)
        return _Tick(
            np.array([v[0], v[1], wz]), float(np.linalg.norm(e)), abs(rem), abs(rem) <= p.yaw_tol
        )


class _GoTo:
    """Drive omnidirectionally to `goal()` (odom) while holding the heading `hold_yaw`."""

    def __init__(
        self, p: DriveProfile, dt: float, goal: Callable[[], Vec], hold_yaw: float
    ) -> None:
        self.p, self.dt, self.goal, self.hold_yaw = p, dt, goal, hold_yaw

    def update(self, o: Odometry) -> _Tick:
        p = self.p
        e = self.goal() - np.array([o.x, o.y])
        d = float(np.linalg.norm(e))
        speed = _approach(d, p.max_lin, p.max_lin_acc, p.k_lin, p.min_lin, p.pos_tol)
        ey = _wrap(self.hold_yaw - o.yaw)
        wz = p.k_ang * ey
        v = _to_base(e * (speed / d) if d > 0 else e, o.yaw + 0.5 * wz * self.dt)
        done = d <= p.pos_tol and abs(ey) <= p.yaw_tol
        return _Tick(np.array([v[0], v[1], wz]), d, abs(ey), done)


class _Track:
    """Follow a `TimedPath` in odom that started at `t0`, then settle on its last pose."""

    def __init__(self, p: DriveProfile, dt: float, path: TimedPath, t0: float) -> None:
        self.p, self.dt, self.path, self.t0 = p, dt, path, t0
        self.max_error = 0.0

    def update(self, o: Odometry) -> _Tick:
        p, dt = self.p, self.dt
        tau = o.stamp - self.t0
        ref = self.path.pose(tau)
        nxt = self.path.pose(tau + dt)
        ff = np.array([*(nxt[:2] - ref[:2]), _wrap(float(nxt[2] - ref[2]))]) / dt
        cmd, ep, ey = _track_command(o, ref, ff, p.k_path, p.k_path_yaw, dt)
        self.max_error = max(self.max_error, ep)
        done = tau >= self.path.duration and ep <= p.pos_tol and ey <= p.yaw_tol
        abort: Reason | None = "diverged" if ep > p.max_path_error else None
        return _Tick(cmd, ep, ey, done, abort)


def _finite(**values: float) -> None:
    bad = [
        f"{k} must be a finite number, got {v!r}"
        for k, v in values.items()
        if not (isinstance(v, (int, float)) and math.isfinite(v))
    ]
    if bad:
        raise InvalidSpecError(bad)


class BaseDriver:
    """Drives the base closed-loop on odometry (see the module docstring).

    Args:
        backend: The robot (only its robot side is used: odometry and base commands).
        tree: The frame tree to resolve targets in and publish `odom_combined ->
            base_footprint` into; a new one if None.
        profile: The limits, a `DriveProfile` or the name of one (`thesis`, `fast`).

    Attributes:
        steps_per_tick: Physics steps per control period.
        period: The control period actually used [s] (a whole number of physics steps).
    """

    def __init__(
        self,
        backend: Backend,
        tree: FrameTree | None = None,
        profile: DriveProfile | str = THESIS,
    ) -> None:
        self.backend = backend
        self.tree = tree if tree is not None else FrameTree()
        self.profile = _as_profile(profile)
        self.steps_per_tick = max(1, round(self.profile.control_period / backend.timestep))
        self.period = self.steps_per_tick * backend.timestep
        self._limiter = _Limiter(self.profile)
        self._peak = [0.0, 0.0]

    # -- plumbing ---------------------------------------------------------------------------
    def _observe(self) -> Odometry:
        o = self.backend.odometry()
        self.tree.set_transform(ODOM_FRAME, BASE_FRAME, o.T_odom_base, o.stamp)
        return o

    def _send(self, cmd: Vec, stamp: float) -> BaseCommand:
        out = self._limiter(cmd, stamp)
        self.backend.set_base_velocity(float(out[0]), float(out[1]), float(out[2]))
        self._peak[0] = max(self._peak[0], math.hypot(out[0], out[1]))
        self._peak[1] = max(self._peak[1], abs(float(out[2])))
        return BaseCommand(float(out[0]), float(out[1]), float(out[2]))

    def stop(self) -> None:
        """Brake to a standstill at the acceleration limits (steps the backend, bounded)."""
        p = self.profile
        ticks = (
            math.ceil(max(p.max_lin / p.max_lin_acc, p.max_ang / p.max_ang_acc) / self.period) + 2
        )
        for _ in range(ticks):
            o = self._observe()
            if self._limiter.stamp is None:
                self._limiter.start(o)
            if not any(self._send(np.zeros(3), o.stamp)):
                return
            self.backend.step(self.steps_per_tick)

    def _deadline(self, deadline: float | None, dist: float, angle: float) -> float:
        """Absolute deadline [s]: `deadline` from now, or a default from the nominal time."""
        if deadline is None:
            p = self.profile
            deadline = DEADLINE_FACTOR * (dist / p.max_lin + angle / p.max_ang) + DEADLINE_MARGIN
        elif not (math.isfinite(deadline) and deadline > 0):
            raise InvalidSpecError([f"deadline must be finite and > 0 s, got {deadline!r}"])
        return self.backend.time + deadline

    def _run(self, op: str, ctrl: _Turn | _GoTo | _Track, deadline: float) -> DriveResult:
        p = self.profile
        o = self._observe()
        t0 = o.stamp
        self._limiter.start(o)
        self._peak = [0.0, 0.0]
        best, best_t = math.inf, t0
        reason: Reason = "deadline"
        for _ in range(max(0, math.ceil((deadline - t0) / self.period)) + 2):
            tick = ctrl.update(o)
            if tick.done:
                reason = "reached"
                break
            if tick.abort is not None:
                reason = tick.abort
                break
            if o.stamp >= deadline - 1e-9:
                break
            metric = tick.pos_err + STALL_RADIUS * tick.yaw_err
            if metric < best - p.stall_progress:
                best, best_t = metric, o.stamp
            elif o.stamp - best_t >= p.stall_time and not isinstance(ctrl, _Track):
                reason = "stalled"
                break
            self._send(tick.cmd, o.stamp)
            self.backend.step(self.steps_per_tick)
            o = self._observe()
        self.stop()
        o = self._observe()
        tick = ctrl.update(o)
        res = DriveResult(
            op,
            reason == "reached",
            reason,
            tick.pos_err,
            tick.yaw_err,
            o.stamp - t0,
            self._peak[0],
            self._peak[1],
            ctrl.max_error if isinstance(ctrl, _Track) else None,
        )
        log.log(logging.DEBUG if res.reached else logging.INFO, "%s", res)
        return res

    def _point_in_odom(self, point: Sequence[float], frame: str) -> Callable[[], Vec]:
        return lambda: self.tree.transform_point(ODOM_FRAME, frame, _point3(point))[:2]

    def _resolver(self, point: Sequence[float], frame: str, track: bool) -> Callable[[], Vec]:
        """The goal (x, y) in odom: looked up now (fixed), or at every call if `track`."""
        self._observe()
        get = self._point_in_odom(point, frame)
        if track:
            self._check_trackable(frame)
            return get
        fixed = get()
        return lambda: fixed

    def _check_trackable(self, frame: str) -> None:
        f: str | None = frame
        while f is not None:
            if f == BASE_FRAME:
                raise InvalidSpecError(
                    [
                        f"cannot track a target in {frame!r}: it moves with {BASE_FRAME!r}; "
                        "use track=False (resolved once at the start)"
                    ]
                )
            f = self.tree.parent_of(f)

    def _pose_in_odom(self, x: float, y: float, yaw: float, frame: str) -> Vec:
        T = self.tree.lookup_transform(ODOM_FRAME, frame)
        R = T.rotation
        if R[2, 2] < _UPRIGHT_COS:
            raise InvalidSpecError(
                [
                    f"frame {frame!r} is not upright (its z axis is "
                    f"{math.degrees(math.acos(min(1.0, max(-1.0, R[2, 2])))):.0f}° from vertical); "
                    f"give poses, angles and paths in an upright frame such as 'doors' or "
                    f"{ODOM_FRAME!r}"
                ]
            )
        pos = T.act(np.array([x, y, 0.0]))
        h = R @ np.array([math.cos(yaw), math.sin(yaw), 0.0])
        return np.array([pos[0], pos[1], math.atan2(h[1], h[0])])

    # -- operations -------------------------------------------------------------------------
    def turn(self, angle: float, deadline: float | None = None) -> DriveResult:
        """Turn in place by `angle` [rad] (positive counter-clockwise; beyond ±π allowed).

        Args:
            angle: Relative rotation [rad].
            deadline: Longest duration [s of simulation time]; default from the caps.
        """
        _finite(angle=angle)
        o = self._observe()
        dl = self._deadline(deadline, 0.0, abs(angle))
        ctrl = _Turn(self.profile, self.period, _TurnBy(angle, o.yaw), np.array([o.x, o.y]))
        return self._run("turn", ctrl, dl)

    def drive(self, dx: float, dy: float, deadline: float | None = None) -> DriveResult:
        """Drive omnidirectionally by (dx, dy) [m] in the base frame at the start, not turning.

        Args:
            dx: Forward distance [m].
            dy: Leftward distance [m].
            deadline: Longest duration [s of simulation time]; default from the caps.
        """
        _finite(dx=dx, dy=dy)
        o = self._observe()
        c, s = math.cos(o.yaw), math.sin(o.yaw)
        goal = np.array([o.x + c * dx - s * dy, o.y + s * dx + c * dy])
        dl = self._deadline(deadline, math.hypot(dx, dy), 0.0)
        return self._run("drive", _GoTo(self.profile, self.period, lambda: goal, o.yaw), dl)

    def face_target(
        self,
        point: Sequence[float],
        frame: str = ODOM_FRAME,
        deadline: float | None = None,
        track: bool = False,
    ) -> DriveResult:
        """Turn in place until the base's x axis points at `point`.

        Args:
            point: (x, y) or (x, y, z) [m] in `frame` (any frame; z is dropped in odom).
            frame: Frame of `point`.
            deadline: Longest duration [s of simulation time]; default from the caps.
            track: Look the target up at every tick instead of once at the start.

        Raises:
            InvalidSpecError: The target is at the base (no bearing), or cannot be tracked.
            TransformError: `frame` cannot be looked up.
        """
        goal = self._resolver(point, frame, track)
        o = self._observe()
        e = goal() - np.array([o.x, o.y])
        if np.linalg.norm(e) < self.profile.pos_tol:
            raise InvalidSpecError([f"target {tuple(point)} in {frame!r} is at the base"])
        dl = self._deadline(deadline, 0.0, math.pi)
        return self._run("face_target", self._facing(goal, o, track), dl)

    def _facing(self, goal: Callable[[], Vec], o: Odometry, track: bool) -> _Turn:
        def bearing(od: Odometry) -> float:
            e = goal() - np.array([od.x, od.y])
            return math.atan2(e[1], e[0])

        rem: Callable[[Odometry], float] = _TurnBy(_wrap(bearing(o) - o.yaw), o.yaw)
        if track:  # re-aim at the (moving) target every tick
            rem = lambda od: _wrap(bearing(od) - od.yaw)  # noqa: E731
        return _Turn(self.profile, self.period, rem, np.array([o.x, o.y]))

    def drive_to_target(
        self,
        point: Sequence[float],
        frame: str = ODOM_FRAME,
        deadline: float | None = None,
        track: bool = False,
    ) -> DriveResult:
        """Drive to `point` as the thesis did.

        Closer than `near_radius` (0.5 m): omnidirectionally, without turning. Farther: face it,
        then drive forward to it (holding the facing heading, correcting sideways).

        Args:
            point: (x, y) or (x, y, z) [m] in `frame` (any frame; z is dropped in odom).
            frame: Frame of `point`.
            deadline: Longest duration of the whole motion [s of simulation time].
            track: Look the target up at every tick instead of once at the start.
        """
        return self._reach("drive_to_target", point, frame, None, deadline, track)

    def go_to_pose(
        self,
        x: float,
        y: float,
        yaw: float,
        frame: str = ODOM_FRAME,
        deadline: float | None = None,
        track: bool = False,
    ) -> DriveResult:
        """Drive to (x, y) as `drive_to_target` does, then turn to the heading `yaw`.

        Args:
            x: Position [m] in `frame`. y: Position [m] in `frame`.
            yaw: Heading [rad] in `frame` (which must be upright).
            frame: Frame of the pose, e.g. `doors` to stand in front of a door facing it.
            deadline: Longest duration of the whole motion [s of simulation time].
            track: Look the pose up at every tick instead of once at the start.
        """
        _finite(x=x, y=y, yaw=yaw)
        self._observe()
        self._pose_in_odom(x, y, yaw, frame)  # checks that the frame is upright
        return self._reach("go_to_pose", (x, y, 0.0), frame, yaw, deadline, track)

    def _reach(
        self,
        op: str,
        point: Sequence[float],
        frame: str,
        yaw: float | None,
        deadline: float | None,
        track: bool,
    ) -> DriveResult:
        goal = self._resolver(point, frame, track)
        if yaw is None:
            goal_yaw = None
        elif track:
            goal_yaw = lambda: float(self._pose_in_odom(0.0, 0.0, yaw, frame)[2])  # noqa: E731
        else:
            fixed_yaw = float(self._pose_in_odom(0.0, 0.0, yaw, frame)[2])
            goal_yaw = lambda: fixed_yaw  # noqa: E731
        o = self._observe()
        e = goal() - np.array([o.x, o.y])
        dist = float(np.linalg.norm(e))
        far = dist >= self.profile.near_radius
        face = _wrap(math.atan2(e[1], e[0]) - o.yaw) if far else 0.0
        t_end = self._deadline(deadline, dist, abs(face) + (math.pi if yaw is not None else 0.0))
        parts: list[DriveResult] = []
        hold = o.yaw
        if far:
            parts.append(self._run(op, self._facing(goal, o, track), t_end))
            o = self._observe()
            e = goal() - np.array([o.x, o.y])
            hold = math.atan2(e[1], e[0])
        if not parts or parts[-1].reached:
            parts.append(self._run(op, _GoTo(self.profile, self.period, goal, hold), t_end))
        if goal_yaw is not None and parts[-1].reached:
            o = self._observe()
            rem: Callable[[Odometry], float] = _TurnBy(_wrap(goal_yaw() - o.yaw), o.yaw)
            if track:
                rem = lambda od: _wrap(goal_yaw() - od.yaw)  # noqa: E731
            here = goal()  # hold the goal position while turning
            parts.append(self._run(op, _Turn(self.profile, self.period, rem, here), t_end))
        o = self._observe()
        last = parts[-1]
        final_yaw = goal_yaw() if goal_yaw is not None else hold
        return DriveResult(
            op,
            all(r.reached for r in parts),
            last.reason,
            float(np.linalg.norm(goal() - np.array([o.x, o.y]))),
            abs(_wrap(final_yaw - o.yaw)),
            sum(r.duration for r in parts),
            max(r.max_speed for r in parts),
            max(r.max_yaw_rate for r in parts),
        )

    def follow_path(
        self, path: TimedPath, frame: str = ODOM_FRAME, deadline: float | None = None
    ) -> DriveResult:
        """Follow a time-parameterised path: feed-forward velocity plus feedback on the error.

        The path's t = 0 is now; after its end the base settles on its last pose. The path is
        mapped into odometry once, at the start.

        Args:
            path: Poses (x [m], y [m], yaw [rad]) in `frame` over time.
            frame: An upright frame.
            deadline: Longest duration [s of simulation time]; default the path's duration
                plus `DEADLINE_MARGIN`.

        Raises:
            InvalidSpecError: The base is farther than `max_path_error` from the path's start.
        """
        return self._follow("follow_path", path, frame, deadline)

    def _follow(self, op: str, path: TimedPath, frame: str, deadline: float | None) -> DriveResult:
        o = self._observe()
        T = self._pose_in_odom(0.0, 0.0, 0.0, frame)
        c, s = math.cos(T[2]), math.sin(T[2])

        def in_odom(t: float) -> tuple[float, float, float]:
            px, py, pyaw = path.pose(t)
            return T[0] + c * px - s * py, T[1] + s * px + c * py, T[2] + pyaw

        odom_path = TimedPath(in_odom, path.duration)
        start = odom_path.pose(0.0)
        off = math.hypot(start[0] - o.x, start[1] - o.y)
        if off > self.profile.max_path_error:
            raise InvalidSpecError(
                [
                    f"the base is {off:.3f} m from the path's start (more than max_path_error "
                    f"{self.profile.max_path_error} m); drive there first (go_to_pose)"
                ]
            )
        if deadline is None:
            deadline = path.duration + DEADLINE_MARGIN
        dl = self._deadline(deadline, 0.0, 0.0)
        return self._run(op, _Track(self.profile, self.period, odom_path, o.stamp), dl)

    def follow_arc(
        self,
        center: Sequence[float],
        radius: float | None,
        start_angle: float | None,
        sweep: float,
        *,
        frame: str = ODOM_FRAME,
        heading: Heading = "rotate",
        speed: float | None = None,
        deadline: float | None = None,
    ) -> DriveResult:
        """Follow a circular arc about `center` (see `arc_path` for the timing and heading).

        Args:
            center: Centre (x, y) or (x, y, z) [m] in `frame`.
            radius: Radius [m]; None for the base's current distance from the centre.
            start_angle: Angle of the start point about the centre in `frame` [rad] (needs an
                upright frame); None for the base's current angle.
            sweep: Signed angle to travel, counter-clockwise positive seen from above [rad].
            frame: Frame of the centre.
            heading: `rotate` (turn with the arc) or `fixed` (keep the start heading).
            speed: Optional cruise speed along the arc below the profile's [m/s].
            deadline: Longest duration [s of simulation time]; default the arc's duration
                plus `DEADLINE_MARGIN`.

        Raises:
            InvalidSpecError: Bad arc values, a non-upright frame with `start_angle`, or the
                base farther than `max_path_error` from the arc's start.
        """
        o = self._observe()
        c = self.tree.transform_point(ODOM_FRAME, frame, _point3(center))[:2]
        rel = np.array([o.x, o.y]) - c
        r = float(np.linalg.norm(rel)) if radius is None else radius
        if start_angle is None:
            th0 = math.atan2(rel[1], rel[0])
        else:
            _finite(start_angle=start_angle)
            th0 = start_angle + float(self._pose_in_odom(0.0, 0.0, 0.0, frame)[2])
        path = arc_path(c, r, th0, sweep, o.yaw, self.profile, heading, speed)
        return self._follow("follow_arc", path, ODOM_FRAME, deadline)

    def path_follower(self) -> PathFollower:
        """A `PathFollower` sharing this driver's limits, tree and last command."""
        return PathFollower(self)


class PathFollower:
    """Tracks a reference pose fed by the caller every control step; the caller steps the sim.

    For coordinated motion (the hand on the handle while the base pulls the door): each step
    the caller computes the base's reference pose and velocity, calls `step_toward`, commands
    the arm, and steps the backend by about one control period. The command is the reference
    velocity plus proportional feedback on the pose error, limited like every other command
    (the rate limits use the simulation time elapsed since the previous command).

    Args:
        driver: The driver whose limits, frame tree and command channel are used.

    Attributes:
        position_error: Tracking error at the last call [m] (odometry).
        yaw_error: Absolute heading error at the last call [rad].
        max_position_error: Largest `position_error` so far [m].
    """

    def __init__(self, driver: BaseDriver) -> None:
        self.driver = driver
        self.position_error = 0.0
        self.yaw_error = 0.0
        self.max_position_error = 0.0

    def step_toward(
        self,
        x: float,
        y: float,
        yaw: float,
        vx_ff: float = 0.0,
        vy_ff: float = 0.0,
        wz_ff: float = 0.0,
    ) -> BaseCommand:
        """Send the command toward a reference pose and return it.

        Args:
            x: Reference position [m] in `odom_combined`. y: Likewise [m].
            yaw: Reference heading [rad] in `odom_combined`.
            vx_ff: Reference velocity along odom x [m/s]. vy_ff: Along odom y [m/s].
            wz_ff: Reference yaw rate [rad/s].

        Returns:
            The command sent (base frame, within the caps).
        """
        _finite(x=x, y=y, yaw=yaw, vx_ff=vx_ff, vy_ff=vy_ff, wz_ff=wz_ff)
        d = self.driver
        o = d._observe()
        d._limiter.start(o)  # keeps the last command if fresh, else starts from the measurement
        p = d.profile
        cmd, ep, ey = _track_command(
            o,
            np.array([x, y, yaw]),
            np.array([vx_ff, vy_ff, wz_ff]),
            p.k_path,
            p.k_path_yaw,
            d.period,
        )
        self.position_error, self.yaw_error = ep, ey
        self.max_position_error = max(self.max_position_error, ep)
        return d._send(cmd, o.stamp)

    def stop(self) -> BaseCommand:
        """Send one rate-limited step toward standstill; call each step until it is all zero."""
        d = self.driver
        o = d._observe()
        d._limiter.start(o)  # keeps the last command if fresh, else starts from the measurement
        return d._send(np.zeros(3), o.stamp)


def _as_profile(p: DriveProfile | str) -> DriveProfile:
    if isinstance(p, DriveProfile):
        return p
    return profile(p)


def _point3(point: Sequence[float]) -> Vec:
    pt = np.asarray(point, dtype=float)
    if pt.shape == (2,):
        pt = np.append(pt, 0.0)
    if pt.shape != (3,) or not np.all(np.isfinite(pt)):
        raise InvalidSpecError([f"point must be 2 or 3 finite numbers [m], got {point!r}"])
    return pt
