"""The base's route from the doorway, once through, round the open leaf's edge to the start of
the close-behind sweep, and a follower that drives it without stopping on the way.

The route, in the `doors` frame (on the hinge axis, x through the doorway): straight away from
the leaf to beyond its widest reach (`leave`, the heading kept: a closer swings the leaf back
onto the base's side, and turning there the torso caught a knob), then on an arc about the
hinge at least `AROUND` beyond the leaf's reach (the base's half-diagonal is 0.47 m) to the
line through the sweep's start parallel to the leaf at its widest, and along that line onto
the start. On the arc the base turns to the sweep's heading. About 3 m where the earlier
route (straight out, sideways to the start's line far beyond the edge, back along it, with a
stop between) drove 4.2 m.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence

import numpy as np

from dooropen.backend.base import Backend
from dooropen.driving import DriveProfile
from dooropen.driving.follower import PathFollower
from dooropen.opener.config import CheckError
from dooropen.opener.context import ODOM, OpenerContext

__all__ = ["AROUND", "come_to_rest", "follow_route", "route_round", "timed"]

log = logging.getLogger(__name__)

AROUND = 0.55  # the base's centre passes this far beyond the leaf's widest reach [m]
#: A base further than this behind its reference is held by something [m].
BLOCKED = 0.2
SPEED = 0.95  # share of the profile's speed cap on the route
ACC = 0.8  # share of the profile's acceleration cap
YAW_RATE = 0.7  # share of the profile's yaw-rate cap
ARC_STEP = 0.1  # spacing of the arc's points [m]
ROUND = 0.2  # scale of the route's rounded corners [m]
A_LAT = 0.5  # largest sideways acceleration on the route's bends [m/s²]
_EVERY = 10


def wrap_angle(a: float) -> float:
    """`a` [rad] in [-pi, pi]."""
    return math.remainder(a, math.tau)


def route_round(
    here: np.ndarray, leave: np.ndarray, start: np.ndarray, theta: float, sigma: float, reach: float
) -> tuple[np.ndarray, float, float]:
    """The route's points (doors, (n, 2)) from `here` to `start`, and the stretch of it (from,
    to, [m] along it) over which the base turns.

    Args:
        here: The base's position now (x, y) [m].
        leave: Where the base is beyond the leaf's reach, away from it (x, y) [m].
        start: The sweep's start (x, y) [m].
        theta: The door angle of the leaf at its widest, as the sweep assumes it [rad].
        sigma: +1 if the doorway's centre is at +y of the hinge, else -1.
        reach: The leaf's reach from the hinge plus `AROUND` [m].
    """
    u = np.array([math.sin(theta), sigma * math.cos(theta)])  # along the leaf
    n = np.array([-u[1], u[0]])
    if float(np.dot(start, n)) < 0:  # n: from the leaf's line toward the start's side
        n = -n
    off = float(np.dot(start, n))
    # Where the arc meets the start's line (the start's distance off the leaf's line).
    corner = math.sqrt(max(reach**2 - off**2, 0.0)) * u + off * n
    if float(np.dot(corner, u)) <= float(np.dot(start, u)):
        corner = start.copy()
    a0, a1 = math.atan2(leave[1], leave[0]), math.atan2(corner[1], corner[0])
    r0, r1 = float(np.hypot(*leave)), float(np.hypot(*corner))
    span = wrap_angle(a1 - a0)
    k = max(2, math.ceil(abs(span) * max(r0, r1) / ARC_STEP))
    f = np.linspace(0.0, 1.0, k + 1)
    arc = np.stack(
        [
            (r0 + (r1 - r0) * f) * np.cos(a0 + span * f),
            (r0 + (r1 - r0) * f) * np.sin(a0 + span * f),
        ],
        axis=1,
    )
    pts = np.vstack([here[None, :], arc, start[None, :]])
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    return _smooth(pts), float(s[1]), float(s[-2])


def _smooth(pts: np.ndarray) -> np.ndarray:
    """`pts` with its corners rounded: resampled every `ROUND` m, then three rounds of
    Chaikin's corner cutting (the ends kept). A corner moves inward by about `ROUND` / 4."""
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    grid = np.linspace(0.0, s[-1], max(2, math.ceil(s[-1] / ROUND) + 1))
    p = np.stack([np.interp(grid, s, pts[:, 0]), np.interp(grid, s, pts[:, 1])], axis=1)
    for _ in range(3):
        q = np.empty((2 * (len(p) - 1), 2))
        q[0::2] = 0.75 * p[:-1] + 0.25 * p[1:]
        q[1::2] = 0.25 * p[:-1] + 0.75 * p[1:]
        p = np.vstack([p[:1], q[1:-1], p[-1:]])
    return p


def _profile(
    pts: np.ndarray, s_k: np.ndarray, drive: DriveProfile, knots: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The speed along the route: distance [m], time [s] and speed [m/s] on a 1 cm grid.

    Under the profile's caps (`SPEED`, `ACC`, the yaw rate `YAW_RATE` where the base turns
    along the heading `knots`), from rest to rest, and on the bends no faster than a sideways
    acceleration of `A_LAT`.
    """
    grid = np.linspace(0.0, float(s_k[-1]), max(2, math.ceil(float(s_k[-1]) / 0.01) + 1))
    v = np.full(len(grid), SPEED * drive.max_lin)
    per_m = np.abs(np.gradient(np.interp(grid, knots[:, 0], knots[:, 1]), grid))
    turning = per_m > 1e-6
    v[turning] = np.minimum(v[turning], YAW_RATE * drive.max_ang / per_m[turning])
    d = np.diff(pts, axis=0)
    d /= np.maximum(np.linalg.norm(d, axis=1), 1e-9)[:, None]
    seg = np.diff(s_k)
    for k in range(1, len(pts) - 1):
        bend = math.acos(float(np.clip(np.dot(d[k - 1], d[k]), -1.0, 1.0)))
        if bend > 1e-3:
            j = int(np.argmin(np.abs(grid - s_k[k])))
            v[j] = min(v[j], math.sqrt(A_LAT * min(seg[k - 1], seg[k]) / bend))
    t, v = timed(grid, v, ACC * drive.max_lin_acc)
    return grid, t, v


def timed(grid: np.ndarray, v_max: np.ndarray, acc: float) -> tuple[np.ndarray, np.ndarray]:
    """The fastest motion along an evenly spaced `grid` (of distance or angle) from rest to
    rest under the speed limits `v_max` (one per grid point) and the acceleration `acc`:
    the time at each grid point and the speed there (a forward and a backward pass)."""
    v = np.array(v_max, dtype=float)
    v[0] = v[-1] = 0.0
    step = float(grid[1] - grid[0])
    for j in range(1, len(v)):  # accelerate no faster than `acc` ...
        v[j] = min(v[j], math.sqrt(v[j - 1] ** 2 + 2 * acc * step))
    for j in range(len(v) - 2, -1, -1):  # ... and brake no harder
        v[j] = min(v[j], math.sqrt(v[j + 1] ** 2 + 2 * acc * step))
    t = np.concatenate([[0.0], np.cumsum(step / np.maximum(0.5 * (v[1:] + v[:-1]), 1e-3))])
    return t, v


def come_to_rest(b: Backend, follower: PathFollower, every: int = _EVERY) -> None:
    """Bring a path follower's base to a standstill, rate-limited (at most 40 control periods).

    Args:
        b: The backend, stepped `every` physics steps a period.
        follower: The driver's path follower (`stop()` returns the commands still non-zero).
        every: Physics steps per control period.
    """
    for _ in range(40):
        if not any(follower.stop()):
            break
        b.step(every)


def follow_route(
    ctx: OpenerContext,
    pts: np.ndarray,
    headings: Sequence[tuple[float, float]],
    deadline: float,
    what: str = "going round the leaf",
) -> None:
    """Drive the base along `pts` (doors) without stopping on the way, its heading (doors)
    interpolated between the `headings` knots (distance along the route [m], heading [rad];
    each turn the shorter way from the one before), and stop; `what` names the move in errors.

    Raises:
        CheckError: The base fell `BLOCKED` behind (held by the leaf), or the deadline.
    """
    b, drive = ctx.backend, ctx.config.drive
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    s_k = np.concatenate([[0.0], np.cumsum(seg)])
    length = float(s_k[-1])
    knots = np.array(headings, dtype=float).reshape(-1, 2)
    for k in range(1, len(knots)):  # unwrapped: each the shorter way from the one before
        knots[k, 1] = knots[k - 1, 1] + wrap_angle(knots[k, 1] - knots[k - 1, 1])
    grid_s, grid_t, grid_v = _profile(pts, s_k, drive, knots)
    dur = float(grid_t[-1])

    def along(t: float) -> tuple[float, float]:
        """Distance along the route [m] and its rate [m/s] at `t` [s]."""
        return float(np.interp(t, grid_t, grid_s)), float(np.interp(t, grid_t, grid_v))

    def heading(s: float) -> tuple[float, float]:
        """Heading [rad] at `s` [m] and its rate of change along the route [rad/m]."""
        yaw = float(np.interp(s, knots[:, 0], knots[:, 1]))
        k = int(np.searchsorted(knots[:, 0], s, side="right"))
        if k <= 0 or k >= len(knots):
            return yaw, 0.0
        ds = knots[k, 0] - knots[k - 1, 0]
        return yaw, float((knots[k, 1] - knots[k - 1, 1]) / ds) if ds > 0 else 0.0

    follower = ctx.driver.path_follower()
    ctx.publish_odometry()
    T_od = ctx.tree.lookup_transform(ODOM, "doors")
    yaw_od = math.atan2(T_od.rotation[1, 0], T_od.rotation[0, 0])
    t0 = b.time
    while True:
        t = b.time - t0
        s, ds = along(t)
        k = min(int(np.searchsorted(s_k, s, side="right")) - 1, len(seg) - 1)
        tangent = (pts[k + 1] - pts[k]) / max(seg[k], 1e-9)
        p = pts[k] + tangent * (s - s_k[k])
        yaw, dy = heading(s)
        p_od = T_od.act(np.array([p[0], p[1], 0.0]))
        v_od = T_od.rotation @ np.array([tangent[0] * ds, tangent[1] * ds, 0.0])
        follower.step_toward(
            float(p_od[0]), float(p_od[1]), yaw + yaw_od, v_od[0], v_od[1], dy * ds
        )
        b.step(_EVERY)
        if follower.position_error > BLOCKED:
            raise CheckError(
                f"closing behind: {what}: held {follower.position_error:.2f} m behind the route"
                f" ({s:.1f} of {length:.1f} m)"
            )
        if t > dur:
            break
        if b.time >= deadline:
            raise CheckError(f"closing behind: deadline {what}")
    come_to_rest(b, follower)
    log.debug("closing behind: %s (%.1f m in %.1f s)", what, length, b.time - t0)
