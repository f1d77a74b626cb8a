"""Rounded corners of a joint path (`planning.corners.round_corners`): the timed path need not
stop at each corner, stays where the motion check allows, and keeps its acceleration."""

from __future__ import annotations

import itertools
import math

import numpy as np

from dooropen.kinematics import RobotModel
from dooropen.planning import JointPath, time_parameterize
from dooropen.planning.corners import round_corners

ROBOT = RobotModel()
GROUP = "left_arm"
NAMES = tuple(ROBOT.groups[GROUP])
VEL = ROBOT.velocity_limits(GROUP)
ACC = 6.0


def _zigzag() -> JointPath:
    """A path with three sharp corners (shoulder pan and elbow taking turns, as a path round
    an obstacle does)."""
    q0 = np.array([0.5, 0.0, 0.0, -1.0, 0.0, -0.5, 0.0])
    steps = [(0, 0.8), (3, -0.9), (0, -0.7), (3, 0.6)]
    rows = [q0]
    for j, d in steps:
        q = rows[-1].copy()
        q[j] += d
        rows.append(q)
    return JointPath(NAMES, np.array(rows))


def _turns(P: np.ndarray) -> np.ndarray:
    """Turn at each inner waypoint in the timer's metric (joint space scaled by the velocity
    limits) [rad]."""
    W = np.diff(P, axis=0) / VEL
    W /= np.linalg.norm(W, axis=1)[:, None]
    return np.arccos(np.clip(np.sum(W[:-1] * W[1:], axis=1), -1.0, 1.0))


def _on_legs(p: np.ndarray, path: JointPath) -> bool:
    """Whether `p` lies on one of the path's segments."""
    P = path.positions
    for a, b in itertools.pairwise(P):
        d = b - a
        s = float(np.clip((p - a) @ d / (d @ d), 0.0, 1.0))
        if np.linalg.norm(a + s * d - p) < 1e-9:
            return True
    return False


def test_rounded_corners_are_quicker_and_keep_the_acceleration() -> None:
    path = _zigzag()
    rounded, caps = round_corners(path, ROBOT, lambda a, b: True, vel_scale=1.0, acc=ACC)
    assert np.array_equal(rounded.positions[0], path.positions[0])
    assert np.array_equal(rounded.positions[-1], path.positions[-1])
    assert len(caps) == len(rounded.positions) - 1
    assert np.all(_turns(rounded.positions) <= 0.08 + 1e-9)  # no stop at any waypoint
    sharp = time_parameterize(path, ROBOT, vel_scale=1.0, acc_limit=ACC)
    smooth = time_parameterize(rounded, ROBOT, vel_scale=1.0, acc_limit=ACC, seg_speed=caps)
    assert smooth.duration < 0.85 * sharp.duration
    # Never faster than the limits; the acceleration across the arcs within 1.25 x the limit
    # (the direction changes at each waypoint; sampled every 20 ms).
    assert np.all(np.abs(smooth.velocities) <= VEL * (1 + 1e-6))
    dt = np.diff(smooth.times)
    acc = np.abs(np.diff(smooth.velocities, axis=0)) / dt[:, None]
    assert float(acc.max()) <= 1.25 * ACC
    # The arcs cut the corners by at most `cut` (0.25 s at the velocity limits) per leg.
    for p in rounded.positions:
        near = np.abs(path.positions - p) / VEL
        assert float(near.max(axis=1).min()) <= 0.25 + 1e-9 or _on_legs(p, path)


def test_an_arc_the_check_refuses_is_cut_smaller_or_left_sharp() -> None:
    path = _zigzag()
    corner = path.positions[2]
    asked: list[tuple[np.ndarray, np.ndarray]] = []

    def ok(a: np.ndarray, b: np.ndarray) -> bool:  # an obstacle inside the 2nd corner: its
        asked.append((a, b))  # legs are clear, nothing cut within 0.6 rad of it is
        mid = (a + b) / 2
        return _on_legs(mid, path) or float(np.abs(mid - corner).max()) > 0.6

    rounded, _ = round_corners(path, ROBOT, ok, vel_scale=1.0, acc=ACC)
    P = rounded.positions
    assert any(np.array_equal(p, corner) for p in P)  # that corner stays sharp
    assert len(P) > len(path.positions)  # the others are rounded
    for a, b in itertools.pairwise(P):  # each new segment was checked and passed
        if not (_on_legs(a, path) and _on_legs(b, path) and _on_legs((a + b) / 2, path)):
            assert ok(a, b)
    nothing, caps = round_corners(path, ROBOT, lambda a, b: False)
    assert np.array_equal(nothing.positions, path.positions)
    assert np.all(np.isinf(caps))


def test_short_paths_are_returned_as_they_are() -> None:
    line = JointPath(NAMES, _zigzag().positions[:2])
    asked: list[int] = []
    out, caps = round_corners(line, ROBOT, lambda a, b: bool(asked.append(1)) or True)
    assert out is line and caps.shape == (1,) and math.isinf(float(caps[0]))
    assert not asked  # no corner: nothing asked of the check
