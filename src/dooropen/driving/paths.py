"""Time-parameterised planar paths for the base: `TimedPath`, sampled paths, circular arcs.

Poses are planar (x [m], y [m], yaw [rad]); times in s.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from dooropen.driving.profiles import THESIS, DriveProfile
from dooropen.exceptions import InvalidSpecError

__all__ = ["Heading", "TimedPath", "arc_path", "sampled_path", "trapezoid"]

Heading = Literal["rotate", "fixed"]
Vec = npt.NDArray[np.float64]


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


def trapezoid(distance: float, vmax: float, amax: float) -> tuple[float, Callable[[float], float]]:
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
    T, s = trapezoid(abs(sweep), w_max, a_max)
    sign = 1.0 if sweep >= 0 else -1.0
    rotate = heading == "rotate"

    def pose_at(t: float) -> tuple[float, float, float]:
        d = sign * s(t)
        th = start_angle + d
        return cx + radius * math.cos(th), cy + radius * math.sin(th), start_yaw + rotate * d

    return TimedPath(pose_at, T)
