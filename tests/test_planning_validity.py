"""The motion checks of the planner (dooropen.planning.validity) on a world made of intervals.

The fake checkers see the robot as one point moved by every joint with its lever arm
(p = sum of lever * q [m]), so what a check at a resolution can miss is exact arithmetic.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pytest

from dooropen.kinematics import RobotModel
from dooropen.planning.validity import MotionChecker, thinnest_half_extent


class Intervals:
    """A checker: invalid where p lies in one of the open intervals [m]."""

    def __init__(self, *intervals: tuple[float, float]) -> None:
        self.intervals = intervals
        self.calls = 0

    def set_fixed(self, q: np.ndarray) -> None:
        pass

    def is_valid(self, values: Sequence[float] | np.ndarray) -> bool:
        self.calls += 1
        p = float(np.sum(values))  # lever arms of 1 m
        return not any(lo < p < hi for lo, hi in self.intervals)


CLEARANCE = 0.01  # resolution / 2


def checker(grain: tuple[float, float]) -> MotionChecker:
    """Three joints of lever 1 m; a thin obstacle and one just behind the start (p = 0)."""
    behind = (-0.02, -0.004)  # the start is within the clearance of it: the fallback mode
    truth = Intervals(behind, grain)
    clear = Intervals(*((lo - CLEARANCE, hi + CLEARANCE) for lo, hi in (behind, grain)))
    return MotionChecker(truth, clear, 0.02, [1.0, 1.0, 1.0], "fake", link_step=0.006)  # type: ignore[arg-type]


@pytest.mark.parametrize("centre", np.linspace(0.1, 0.8, 36))
def test_a_thin_obstacle_between_two_clear_states_is_seen_in_the_fallback_mode(
    centre: float,
) -> None:
    # All three joints move 0.3 rad: 15 steps of 0.02 rad each, but the point moves 6 cm per
    # step, more than the obstacle with its clearance on both sides (3.3 cm): two neighbouring
    # checked states can both have the clearance around it. The obstacle is 13 mm wide, as
    # a 1 mm grain seen by a 12 mm thick fingertip.
    motion = checker((centre - 0.0065, centre + 0.0065))
    a, b = np.zeros(3), np.full(3, 0.3)
    motion.reset()
    motion.begin(a)
    motion.use_clearance([a, b])
    assert not motion.query.clearance  # the fallback mode
    assert not motion.motion_ok(a, b)


def test_a_free_segment_passes_in_the_fallback_mode_and_costs_checks_by_its_sweep() -> None:
    motion = checker((2.0, 2.1))  # beyond the segment's end (p = 0.9)
    a, b = np.zeros(3), np.full(3, 0.3)
    motion.reset()
    motion.begin(a)
    motion.use_clearance([a, b])
    assert motion.motion_ok(a, b)
    # 15 coarse states with the clearance, then the whole sweep (0.9 m) every 6 mm without it.
    assert motion.query.n_checks == pytest.approx(15 + 150, abs=2)


def test_the_link_step_is_half_the_thinnest_box_of_the_group() -> None:
    robot = RobotModel()
    assert thinnest_half_extent(robot, "left_arm") == pytest.approx(0.006, abs=1e-4)
