"""`opener.fold_refine.refine` on a toy: two joints, the base waits while joint b is high."""

from __future__ import annotations

import math
from itertools import pairwise

import numpy as np

from dooropen.opener.fold_refine import refine, segment_memo
from dooropen.planning import JointPath, Trajectory

NAMES = ("a", "b")
#: A disk the route must not cross (centre, radius) [rad].
DISK = (np.array([1.5, 1.0]), 0.3)


def _ok(p: np.ndarray, q: np.ndarray) -> bool:
    """Whether segment p -> q keeps off `DISK`."""
    c, r = DISK
    d = q - p
    s = float(np.clip((c - p) @ d / max(float(d @ d), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p + s * d - c)) > r


def _timed(path: JointPath) -> Trajectory:
    """At 1 rad/s along the route, sampled every 0.02 rad."""
    pts = [path.positions[0]]
    for p, q in pairwise(path.positions):
        n = max(1, math.ceil(float(np.linalg.norm(q - p)) / 0.02))
        pts += [p + (q - p) * k / n for k in range(1, n + 1)]
    x = np.array(pts)
    t = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(x, axis=0), axis=1))])
    return Trajectory(NAMES, t, x, np.zeros_like(x))


def _start(traj: Trajectory, beat: float, why: list[float]) -> float:
    """The base may go once joint b stays below 1 (`math.inf` if later than `beat`)."""
    high = np.flatnonzero(traj.positions[:, 1] >= 1.0)
    if not len(high):
        return 0.0
    t = float(traj.times[high[-1]])
    why.append(t)
    return t if t <= beat else math.inf


def test_refine_bends_the_route_towards_a_sooner_start_and_keeps_it_valid() -> None:
    route = JointPath(NAMES, np.array([[0.0, 2.0], [2.5, 2.0], [2.5, 0.0], [3.0, 0.0]]))
    traj = _timed(route)
    key = (_start(traj, math.inf, []), traj.duration)
    speed, limits = np.ones(2), (np.full(2, -5.0), np.full(2, 5.0))
    new_key, bent, new_traj = refine(route, traj, key, _ok, _timed, _start, speed, limits)
    assert new_key < key and new_key[0] < key[0] - 0.5
    assert np.array_equal(bent.positions[0], route.positions[0])
    assert np.array_equal(bent.positions[-1], route.positions[-1])
    assert all(_ok(p, q) for p, q in pairwise(bent.positions))
    assert new_key == (_start(new_traj, math.inf, []), new_traj.duration)
    # Deterministic: the same route again.
    again = refine(route, traj, key, _ok, _timed, _start, speed, limits)
    assert again[0] == new_key and np.array_equal(again[1].positions, bent.positions)


def test_segment_memo_answers_as_the_check_and_asks_it_once_a_segment() -> None:
    asked: list[tuple[float, ...]] = []

    def ok(p: np.ndarray, q: np.ndarray) -> bool:
        asked.append((*p, *q))
        return _ok(p, q)

    memo = segment_memo(ok)
    rng = np.random.default_rng(3)
    pairs = [(rng.uniform(0, 3, 2), rng.uniform(0, 3, 2)) for _ in range(40)]
    for p, q in pairs + pairs[::-1]:
        assert memo(p, q) == _ok(p, q)
        assert memo(q, p) == _ok(q, p)  # each direction its own segment
    assert len(asked) == 80
    # Refining with the memo gives the same route.
    route = JointPath(NAMES, np.array([[0.0, 2.0], [2.5, 2.0], [2.5, 0.0], [3.0, 0.0]]))
    traj = _timed(route)
    key = (_start(traj, math.inf, []), traj.duration)
    speed, limits = np.ones(2), (np.full(2, -5.0), np.full(2, 5.0))
    plain = refine(route, traj, key, _ok, _timed, _start, speed, limits)
    memoised = refine(route, traj, key, segment_memo(_ok), _timed, _start, speed, limits)
    assert plain[0] == memoised[0] and np.array_equal(plain[1].positions, memoised[1].positions)
