"""Rounded corners of a joint path, so that a timed path need not stop at each of them.

:func:`~dooropen.planning.time_parameterize` brings a path to rest wherever its direction
turns by more than 0.1 rad (the only way to follow a sharp corner exactly). A planned path
round an obstacle has several such corners, and each costs a stop and a start: a pull door's
fold (`opener.pull_through.fold_plans`, 5–8 waypoints) took 5.2–9.9 s, of which the base
waited 3.0–7.4 s.

:func:`round_corners` replaces each corner by a quadratic Bézier arc from ``cut`` before the
corner to ``cut`` after it along its legs, in joint space scaled by the velocity limits (the
timer's metric), sampled finely enough that no waypoint of the arc turns by more than
``turn`` (below the timer's 0.1 rad, so it does not stop there). Each arc's segments are
checked by the caller's motion check (as the planner's motions are); an arc that is not
valid is tried with half the cut, then a quarter, else the corner stays sharp. The arc's
segments get a speed cap that keeps the acceleration across the path near ``acc``
(v ≤ √(`NORMAL_SHARE`·a·ℓ/Δθ) for a segment of length ℓ whose direction turns by Δθ at its
ends), which :func:`time_parameterize` takes as ``seg_speed``: on a test path with three
right-angle corners 0.80 of the sharp path's time, the joints' accelerations (sampled every
20 ms) up to 1.16 times the limit against 1.0 stopping at each corner.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from dooropen.kinematics import RobotModel
from dooropen.planning.paths import JointPath

__all__ = ["round_corners"]

#: Fewest points of a rounded arc (its ends included).
_MIN_ARC_POINTS = 3
#: Halvings of a corner's cut tried before it stays sharp.
_HALVINGS = 2
#: Share of the acceleration limit an arc's turn may take (the rest is left to speeding up
#: and slowing down along it, so that the two together stay near the limit).
NORMAL_SHARE = 0.75

SegmentCheck = Callable[[np.ndarray, np.ndarray], bool]


def _turn(u: np.ndarray, v: np.ndarray) -> float:
    """Angle between two direction vectors [rad]."""
    nu, nv = float(np.linalg.norm(u)), float(np.linalg.norm(v))
    if nu < 1e-12 or nv < 1e-12:
        return 0.0
    return math.acos(max(-1.0, min(1.0, float(u @ v) / (nu * nv))))


def _arc(a: np.ndarray, c: np.ndarray, b: np.ndarray, r: float, turn: float) -> np.ndarray:
    """Points of the quadratic Bézier from `r` before corner `c` (towards `a`) to `r` after it
    (towards `b`), tangent to both legs, each of its segments turning by at most `turn`."""
    u0 = (a - c) / float(np.linalg.norm(a - c))
    u1 = (b - c) / float(np.linalg.norm(b - c))
    s0, s1 = c + r * u0, c + r * u1
    n = max(_MIN_ARC_POINTS, math.ceil(2.0 * _turn(-u0, u1) / turn) + 2)
    tau = np.linspace(0.0, 1.0, n)[:, None]
    return (1 - tau) ** 2 * s0 + 2 * tau * (1 - tau) * c + tau**2 * s1


def round_corners(
    path: JointPath,
    robot: RobotModel,
    segment_ok: SegmentCheck,
    *,
    vel_scale: float = 1.0,
    acc: float = 2.0,
    cut: float = 0.25,
    turn: float = 0.08,
) -> tuple[JointPath, np.ndarray]:
    """The path with its corners rounded where the arcs are valid, and each segment's speed
    cap for `time_parameterize(..., seg_speed=...)`.

    Args:
        path: The path (its first and last waypoints are kept exactly).
        robot: The model (URDF velocity limits: the metric of the cut and the turns).
        segment_ok: ``segment_ok(a, b)``: whether the straight segment a -> b of the path's
            joints is valid (e.g. `ArmPlanner.segment_valid` with the rest of the robot).
        vel_scale: Factor on the velocity limits the path will be timed with, in (0, 1].
        acc: Acceleration limit the path will be timed with [rad/s²].
        cut: How far before and after a corner its arc starts and ends [s at the scaled
            velocity limits], at most 0.45 of either leg.
        turn: Largest turn of the rounded path at any of the arc's waypoints [rad].

    Returns:
        (The rounded path, the largest speed on each of its segments [rad/s of joint-space
        arc length; inf: no cap]).
    """
    P = np.asarray(path.positions, dtype=float)
    if len(P) < 3:
        return path, np.full(max(len(P) - 1, 0), math.inf)
    idx = np.array([robot.joint_index(n) for n in path.names], dtype=int)
    vel = np.asarray(robot.velocity_limits(), dtype=float)[idx]
    vel = np.where(np.isfinite(vel) & (vel > 0), vel, 1.0) * vel_scale
    S = P / vel
    rows: list[np.ndarray] = [P[0]]  # in joint space (kept waypoints exactly as given)
    arc_rows: set[int] = set()  # indices into rows of the arcs' inner points and ends
    for j in range(1, len(S) - 1):
        a, c, b = S[j - 1], S[j], S[j + 1]
        la, lb = float(np.linalg.norm(c - a)), float(np.linalg.norm(b - c))
        if la < 1e-9 or lb < 1e-9 or _turn(c - a, b - c) <= turn:
            rows.append(P[j])
            continue
        r = min(cut, 0.45 * la, 0.45 * lb)
        for _ in range(_HALVINGS + 1):
            pts = _arc(a, c, b, r, turn)
            q = pts * vel
            if all(segment_ok(q[k], q[k + 1]) for k in range(len(q) - 1)):
                first = len(rows)
                rows += list(q)
                arc_rows.update(range(first, len(rows)))
                break
            r /= 2
        else:
            rows.append(P[j])
    rows.append(P[-1])
    Q = np.array(rows)
    D = np.diff(Q, axis=0)
    L = np.linalg.norm(D, axis=1)
    caps = np.full(len(D), math.inf)
    for k in range(len(D)):
        if k not in arc_rows and k + 1 not in arc_rows:
            continue
        bend = max(
            _turn(D[k - 1], D[k]) if k > 0 else 0.0,
            _turn(D[k], D[k + 1]) if k + 1 < len(D) else 0.0,
        )
        if bend > 1e-9 and L[k] > 0:
            caps[k] = math.sqrt(NORMAL_SHARE * acc * L[k] / bend)
    keep = np.concatenate([[True], L > 1e-12])
    caps = caps[L > 1e-12]
    return JointPath(path.names, Q[keep]), caps
