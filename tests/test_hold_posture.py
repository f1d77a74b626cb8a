"""The held arm's posture predicted before the base moves (`hold_posture`): the damped
least-squares steps of the Cartesian servo, from the measured joints, give the joints the
servo ends the hold with; the hold's samples follow the hand with the base advanced."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from dooropen.kinematics import TOOL_FRAMES, Configuration, RobotModel
from dooropen.opener.hold_posture import follow, held_postures

#: The arm's joints at the first and the last look of the frame guard over two holds (matrix
#: episodes with noise, no odometry noise, on 45eedd1): push/right/knob/latched/closer5 seed
#: 13001 (`fast`, the left arm on a knob, turned back over the hold) and
#: push/left/lever/latched/noclose seed 0 (`thesis`, the right arm on a lever).
HOLDS = [
    (
        "left_arm",
        [0.0718, 0.0105, -0.3383, -1.4136, 3.0738, -1.4253, -0.5834],
        [-0.0197, -0.0298, -0.5217, -1.3936, 3.1521, -1.3737, -0.9049],
    ),
    (
        "right_arm",
        [-0.1845, 0.4601, 0.3006, -1.6313, -2.8068, -1.2478, 3.6789],
        [-0.169, 0.4271, 0.29, -1.5043, -2.8163, -1.1431, 3.6617],
    ),
]


def _full(robot: RobotModel, group: str, values: list[float]) -> np.ndarray:
    return robot.with_group(np.array(robot.reference_joints(), dtype=float), group, values)


@pytest.mark.parametrize(("group", "start", "end"), HOLDS)
def test_the_predicted_arm_is_the_one_the_servo_holds_the_handle_with(
    group: str, start: list[float], end: list[float]
) -> None:
    robot = RobotModel()
    idx = robot.group_indices(group)
    q0, q1 = _full(robot, group, start), _full(robot, group, end)
    tool = TOOL_FRAMES[group]
    T0 = Configuration(robot, q0).T_base_frame(tool)
    T1 = Configuration(robot, q1).T_base_frame(tool)
    q = q0
    for s in np.linspace(0.0, 1.0, 41)[1:]:  # the hand's way over the hold, in the base
        R = pin.exp3(s * pin.log3(T1.rotation @ T0.rotation.T)) @ T0.rotation
        q = follow(
            robot, group, q, pin.SE3(R, T0.translation + s * (T1.translation - T0.translation))
        )
    # The joints moved 0.13-0.32 rad over the hold (a 7-joint arm: many postures put the
    # hand there); the prediction is the servo's to 2 mrad.
    assert np.abs(q1[idx] - q0[idx]).max() > 0.1
    assert np.abs(q[idx] - q1[idx]).max() < 0.002
    # The same hand pose reached from another posture is another posture: the start counts.
    other = follow(robot, group, _full(robot, group, [0.0] * 7), T1, 400)
    assert np.abs(other[idx] - q1[idx]).max() > 0.3


def test_the_held_arm_follows_the_hand_from_where_the_base_will_stand() -> None:
    robot = RobotModel()
    group, start, _ = HOLDS[1]
    q0 = _full(robot, group, start)
    tool = TOOL_FRAMES[group]
    yaw = 0.1  # the base a little askew to the door: it advances along the door's normal
    T_db0 = pin.SE3(pin.utils.rotate("z", yaw), np.array([-0.78, -0.41, 0.0]))
    T_dt0 = T_db0 * Configuration(robot, q0).T_base_frame(tool)
    k = np.array([0.0, 0.0, 1.0])  # about the hinge at the origin of `doors`

    def hand_at(th: float) -> pin.SE3:
        R = pin.AngleAxis(th, k).matrix()
        return pin.SE3(T_dt0.rotation, R @ T_dt0.translation)

    def base_at(th: float) -> tuple[float, float]:
        return 0.4 * th, 0.3

    out = held_postures(robot, "right", q0, T_db0, np.linspace(0.0, 0.2, 11), hand_at, base_at)
    assert [p.theta for p in out] == pytest.approx(np.linspace(0.0, 0.2, 11))
    way = np.array([np.cos(yaw), -np.sin(yaw)])  # doors x in the base at the start
    for p in out:
        assert p.ahead == pytest.approx(0.4 * p.theta * way)
        assert p.speed == pytest.approx(0.3 * way)
        T_db = T_db0 * pin.SE3(np.eye(3), np.array([*p.ahead, 0.0]))
        T = T_db * Configuration(robot, p.q).T_base_frame(tool)
        assert np.linalg.norm(T.translation - hand_at(p.theta).translation) < 1e-4
        assert np.linalg.norm(pin.log3(T.rotation.T @ hand_at(p.theta).rotation)) < 1e-3
