"""The pull door's take-over planned ahead (`takeover`) and the folds' goals (`pull_through`).

Kinematics only: the edge arm's joints along the swing interpolated from the servo's dry
run, and a fold's goal turned to the nearest whole turn of its continuous joints.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from dooropen.kinematics import RobotModel
from dooropen.opener.approach import idle_tuck
from dooropen.opener.pull_through import nearest_turns
from dooropen.opener.swing import track_at

ROBOT = RobotModel()


def _ctx(q_arm: np.ndarray) -> SimpleNamespace:
    q = ROBOT.with_group(ROBOT.reference_joints(), "left_arm", q_arm)
    return SimpleNamespace(robot=ROBOT, group="left_arm", q_full=lambda: q.copy())


def test_a_folds_goal_is_the_same_pose_a_whole_turn_nearer() -> None:
    tuck = idle_tuck(ROBOT, "left", folded=True)
    cont = ROBOT.continuous("left_arm")
    assert cont.sum() == 2  # forearm and wrist roll
    # The forearm rolled -4.3 rad (an edge taken with the hand rolled): the goal's 0 becomes
    # -2 pi, 2.0 rad away instead of 4.3; the wrist roll within pi stays.
    q = tuck.copy()
    q[cont] = [-4.3, -0.74]
    goal = nearest_turns(_ctx(q), tuck)
    assert np.allclose(goal[~cont], tuck[~cont])  # the other joints as they were
    assert np.allclose(goal[cont], [tuck[cont][0] - 2 * math.pi, tuck[cont][1]])
    assert np.all(np.abs(goal[cont] - q[cont]) <= math.pi)
    # Turns differ by whole turns only: the same pose.
    assert np.allclose(np.remainder(goal[cont] - tuck[cont], 2 * math.pi), 0.0)
    assert np.allclose(nearest_turns(_ctx(tuck), tuck), tuck)  # already nearest: unchanged


def test_the_edge_arm_along_the_swing_is_interpolated_by_share() -> None:
    a, b = np.zeros(7), np.arange(7.0)
    track = [(0.0, a), (0.5, b), (1.0, 2 * b)]
    assert np.allclose(track_at(track, 0.25), 0.5 * b)
    assert np.allclose(track_at(track, 0.75), 1.5 * b)
    assert np.allclose(track_at(track, 1.0), 2 * b)
    assert np.allclose(track_at(track, 1.5), 2 * b)  # held at the ends
