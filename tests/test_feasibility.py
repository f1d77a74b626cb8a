"""Feasibility before motion: doors the robot cannot do are refused with the reason, unmoved."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from dooropen import DoorSpec, open_door
from dooropen.backend import MuJoCoBackend
from dooropen.detector import DoorDetector
from dooropen.feasibility import BASE_HALF_WIDTH, clear_width, feasibility_problems
from dooropen.frames import FrameTree
from dooropen.kinematics import RobotModel
from dooropen.opener import DoorOpener, OpenerConfig

ROBOT = RobotModel()


def _refusal(door: DoorSpec, start=(-1.8, 0.3, 0.0), edit=None) -> tuple[str, str, int, float]:  # type: ignore[no-untyped-def]
    sim = MuJoCoBackend(door, start=start)
    tree = FrameTree()
    desc = DoorDetector(sim, door).detect(tree)
    if edit is not None:
        edit(tree)
    out = DoorOpener(sim, tree, OpenerConfig.for_profile("fast"), robot=ROBOT).run(desc)
    return out.status.value, out.reason, sim.commands_sent, sim.time


def test_the_07_m_doorway_is_refused_before_moving() -> None:
    status, reason, commands, t = _refusal(DoorSpec(width=0.7))
    assert status == "BAD_INFO" and commands == 0 and t == 0.0
    assert "clear width" in reason and "0.668 m" in reason
    res = open_door(DoorSpec(width=0.7), profile="fast")
    assert res.status == "BAD_INFO" and res.sim_time_s == 0.0 and res.max_frame_contact_N == 0.0


@pytest.mark.parametrize("hinge", ["left", "right"])
def test_narrow_doorways_are_refused_and_the_first_wide_enough_one_is_not(hinge: str) -> None:
    widths = [round(0.6 + 0.01 * k, 2) for k in range(16)]  # 0.60 ... 0.75 m
    ok = []
    for w in widths:
        g = DoorSpec(width=float(w), hinge=hinge).geometry  # type: ignore[arg-type]
        c = clear_width(w, hinge == "right", True, g.T_hinge_handle_axis, g.grip_offset, 0.04, 1.9)
        ok.append(c >= 2 * BASE_HALF_WIDTH + 0.04)
    assert not any(ok[:-1]) and ok[-1]  # 0.60-0.74 m refused, 0.75 m accepted
    status, _, commands, _ = _refusal(DoorSpec(width=0.74, hinge=hinge))  # type: ignore[arg-type]
    assert status == "BAD_INFO" and commands == 0


def test_the_handle_at_right_angles_narrows_the_doorway_more_than_the_leaf_past_it() -> None:
    g = DoorSpec().geometry
    at_90 = clear_width(0.9, True, True, g.T_hinge_handle_axis, g.grip_offset, 0.04, np.pi / 2)
    at_109 = clear_width(0.9, True, True, g.T_hinge_handle_axis, g.grip_offset, 0.04, 1.9)
    # At 90° the leaf (4 cm) and the handle (6 cm stand-off + bar) stand in the doorway.
    assert at_90 == pytest.approx(0.9 - 0.04 - 0.06 - 0.012, abs=0.005)
    assert at_90 < at_109 < 0.9


def test_the_075_m_doorway_is_driven_through_without_pushing_the_frame() -> None:
    res = open_door(DoorSpec(width=0.75, hinge="left"), start=(-1.8, -0.3, 0.0), profile="fast")
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0


def test_a_handle_out_of_reach_is_refused() -> None:
    def lift(tree: FrameTree) -> None:
        T = tree.lookup_transform("doors", "handle_axis")
        p = T.translation.copy()
        p[2] = 1.75
        tree.set_transform("doors", "handle_axis", pin.SE3(T.rotation, p), 0.0, static=True)

    status, reason, commands, _ = _refusal(DoorSpec(), edit=lift)
    assert status == "BAD_INFO" and commands == 0
    assert "out of the left arm's reach" in reason and "1.75 m height" in reason


def test_a_start_pose_inside_the_wall_is_refused() -> None:
    status, reason, commands, _ = _refusal(DoorSpec(), start=(-0.46, 0.0, 0.785))
    assert status == "BAD_INFO" and commands == 0
    assert "into the wall" in reason
    sim = MuJoCoBackend(DoorSpec(), start=(-0.46, 0.0, 0.0))  # square to the wall: clear
    tree = FrameTree()
    desc = DoorDetector(sim, DoorSpec()).detect(tree)
    js = sim.joint_state()
    q = ROBOT.joint_vector(dict(zip(js.names, js.position.tolist(), strict=True)))
    assert feasibility_problems(desc, tree, ROBOT, sim.odometry().T_odom_base, q, 0.68) == []
