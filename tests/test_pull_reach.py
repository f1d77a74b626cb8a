"""End to end: a wide leaf's pull ends within the arm's reach, the lever still held.

`benchmarks/matrix.py --only 'pull/*' --first 5` (episodes 5-9 of each cell) lost a 1.19 m
right-hinged latched lever pull door (seed 24009, `fast`, σ 1 cm / 0.02 rad) at the pull's
end: the handle arm's elbow flex reached its limit at 0.23 rad of the 0.26 rad pull (the
ground truth), the hand fell 1, 8, 10, 12 mm behind the leaf 20-40 ms apart, and the lever
slipped out of one fingertip (pads 0/24 N) before the servo's residual passed
`pull.REACH_ENDS` and stopped the pull. Now a dry run of the pull's servo shortens the pull
beforehand to where the arm still follows (`pull_reach.within_reach`: 0.231 rad), the
profile brings the leaf to rest there with the lever held, and the door is opened.
"""

from __future__ import annotations

import logging

import pytest
from tests._matrix import assert_passed, matrix_door

from dooropen import open_door


def test_a_wide_leafs_pull_ends_within_the_arms_reach(caplog: pytest.LogCaptureFixture) -> None:
    door = matrix_door(1.192, 1.032, "right", "pull", "lever", "latched", 0.0)
    with caplog.at_level(logging.INFO, logger="dooropen.opener.pull_reach"):
        res = open_door(
            door, start=(-1.2, -1.0, 0.0), profile="fast", noise=(0.01, 0.02), seed=24009
        )
    assert_passed(res)
    assert any("the arm reaches" in r.getMessage() for r in caplog.records)  # shortened
