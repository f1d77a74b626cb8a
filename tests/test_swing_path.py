"""The swing's base path and timing: a straighter base path where the base sets the pace.

Under `thesis` the base's speed cap sets the swing's pace (the leaf turns at ~0.18 rad/s of
its 0.45 cap), so the swing lasts the base path's length at the cap: the arm taking up part
of the bow of the path (`swing_path.hand_rel`) shortens it with the same ends, and the ramps are
timed by the base's and the leaf's own peak rates, never above the caps.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dooropen.driving.profiles import FAST, THESIS
from dooropen.opener import swing, swing_path
from dooropen.opener.carry import ACC_SHARE, profile, ramp_time, rotation_about, timing

# A right-hinged leaf 0.9 m wide pulled to 0.3 rad, the edge hand 0.5 m in front of the base
# (the base's frame at the start; the hinge axis points down: positive opens).
P = np.array([0.3, 0.85, 1.0])
K = np.array([0.0, 0.0, -1.0])
SWEEP = 1.31
REL0 = np.array([0.49, -0.13])
REL1 = np.array([0.55, -0.28])
HAND0 = np.array([REL0[0], REL0[1], 1.0])


def _base_path(straight: float) -> np.ndarray:
    rel = swing_path.hand_rel(HAND0, REL0, REL1, P, K, SWEEP, straight)
    return swing_path.base_plan(HAND0, rel, P, K, SWEEP, 0.0, n=200)


def _length(path: np.ndarray) -> float:
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


def test_the_ends_stay_and_the_path_shortens_with_the_arm_taking_up_the_bow() -> None:
    bowed, half, flat = (_base_path(s) for s in (0.0, 0.5, 1.0))
    for path in (half, flat):
        assert np.allclose(path[0], bowed[0], atol=1e-9)
        assert np.allclose(path[-1], bowed[-1], atol=1e-9)
    chord = float(np.linalg.norm(bowed[-1] - bowed[0]))
    assert _length(flat) == pytest.approx(chord, rel=1e-6)  # a straight line
    assert _length(bowed) > _length(half) > _length(flat)
    # The hand still goes round the leaf's arc: the base plus the hand in front of it.
    rel = swing_path.hand_rel(HAND0, REL0, REL1, P, K, SWEEP, 0.5)
    for u, xy in zip(np.linspace(0.0, 1.0, 200), half, strict=True):
        hand = rotation_about(P, K, u * SWEEP).act(HAND0)[:2]
        assert np.allclose(xy + rel(float(u)), hand, atol=1e-9)


def test_straight_zero_is_the_linear_hand_path() -> None:
    rel = swing_path.hand_rel(HAND0, REL0, REL1, P, K, SWEEP, 0.0)
    for u in (0.0, 0.3, 1.0):
        assert np.allclose(rel(u), (1 - u) * REL0 + u * REL1)


def _peaks(duration: float, ramp: float, amount: float) -> tuple[float, float]:
    """The profile's peak rate and acceleration for `amount` over `duration`."""
    t = np.linspace(0.0, duration, 20001)
    x = np.array([profile(s / duration, ramp) for s in t]) * amount
    v = np.gradient(x, t)
    return float(np.max(v)), float(np.max(np.abs(np.gradient(v, t))))


def test_thesis_swing_is_shorter_and_within_every_cap() -> None:
    length = _length(_base_path(0.5))
    v_max = swing.SPEED_SHARE * THESIS.max_lin
    duration, ramp = swing_path.swing_timing(
        length, SWEEP, v_max, swing.MAX_RATE, THESIS.max_lin_acc
    )
    before, _ = timing(((length, v_max), (SWEEP, swing.MAX_RATE)), ramp_time(v_max, 1.0), 1.0)
    assert duration < before - 0.1
    v, a = _peaks(duration, ramp, length)
    assert v <= v_max * 1.001 and a <= ACC_SHARE * THESIS.max_lin_acc * 1.01
    w, alpha = _peaks(duration, ramp, SWEEP)
    assert w <= swing.MAX_RATE and alpha <= swing_path.MAX_LEAF_ACC * 1.01


def test_where_the_leaf_sets_the_pace_its_acceleration_bounds_the_ramps() -> None:
    length = 1.1
    v_max = swing.SPEED_SHARE * FAST.max_lin
    duration, ramp = swing_path.swing_timing(length, SWEEP, v_max, swing.MAX_RATE, FAST.max_lin_acc)
    w, alpha = _peaks(duration, ramp, SWEEP)
    assert w == pytest.approx(swing.MAX_RATE, rel=0.01)
    assert alpha <= swing_path.MAX_LEAF_ACC * 1.01
    assert math.pi / 2 * swing.MAX_RATE / (ramp * duration) == pytest.approx(
        swing_path.MAX_LEAF_ACC, rel=0.01
    )
