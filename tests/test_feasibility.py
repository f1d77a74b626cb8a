"""Feasibility before motion: doors the robot cannot do are refused with the reason, unmoved."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from dooropen import DoorSpec, open_door
from dooropen.backend import MuJoCoBackend
from dooropen.detector import DoorDetector
from dooropen.feasibility import (
    BASE_HALF_WIDTH,
    clear_width,
    corridor_intrusion,
    feasibility_problems,
)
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


def _problems(door: DoorSpec, start=(-1.8, 0.3, 0.0), drive=None) -> list[str]:  # type: ignore[no-untyped-def]
    sim = MuJoCoBackend(door, start=start)
    tree = FrameTree()
    desc = DoorDetector(sim, door).detect(tree)
    js = sim.joint_state()
    q = ROBOT.joint_vector(dict(zip(js.names, js.position.tolist(), strict=True)))
    T = sim.odometry().T_odom_base
    return feasibility_problems(desc, tree, ROBOT, T, q, 0.68, drive=drive)


def test_a_start_farther_than_the_approach_can_drive_in_time_is_refused_unmoved() -> None:
    """`--start=-30,0,0` drove at 0.15 m/s until the approach's 90 s deadline passed."""
    res = open_door(DoorSpec(), start=(-30.0, 0.0, 0.0), profile="thesis")
    assert res.status == "BAD_INFO" and res.sim_time_s == 0.0
    assert "29.3 m from the optimal pose" in res.reason and "90 s deadline" in res.reason
    assert "start within 13.5 m" in res.reason
    # The bound is the speed cap times the deadline: 12.3 m at 0.15 m/s is in time (it is
    # driven: `open --start=-13,0,0` succeeds), and the fast profile's 0.5 m/s reaches 45 m.
    assert _problems(DoorSpec(), start=(-13.0, 0.0, 0.0), drive=(0.15, 90.0)) == []
    assert _problems(DoorSpec(), start=(-30.0, 0.0, 0.0), drive=(0.5, 90.0)) == []
    (why,) = _problems(DoorSpec(), start=(-14.5, 0.0, 0.0), drive=(0.15, 90.0))
    assert "13.8 m from the optimal pose" in why


def test_a_push_leaf_at_its_stop_in_the_base_s_way_is_refused_and_one_beside_it_is_not() -> None:
    """The base drives on the doorway's centre line: a 1.2 m leaf stopped at 74° slants 7 mm
    into it 0.83 m beyond the wall (the base stalled there against it, 600 N on the leaf)
    though the clear width passes; at 77° the leaf is 3.8 cm beside it, and the door opens."""
    into = corridor_intrusion(1.2, True, 0.04, 1.3, 0.834)
    # The leaf's robot-side face at the base's front: t / sin θ + depth · cot θ.
    assert into == pytest.approx(0.04 / np.sin(1.3) + 0.834 / np.tan(1.3), abs=0.003)
    (why,) = _problems(DoorSpec(width=1.2, max_open_angle=1.3))
    assert "the leaf at its stop (74°) reaches 0.273 m" in why and "leaves 0.266 m" in why
    assert _problems(DoorSpec(width=1.2, max_open_angle=1.35)) == []
    res = open_door(DoorSpec(width=1.2, max_open_angle=1.3), profile="fast")
    assert res.status == "BAD_INFO" and res.sim_time_s == 0.0 and res.door_angle_max_rad < 0.01
    # An 8 cm leaf at the default stop stands 9 mm in a 0.8 m doorway's way by the hinge (the
    # base stalled against its corner), a 6 cm one stopped at 97° 7 mm beside it (opens).
    (why,) = _problems(DoorSpec(width=0.8, thickness=0.08))
    assert "reaches 0.075 m" in why
    assert _problems(DoorSpec(width=0.8, thickness=0.06, max_open_angle=1.7)) == []
    assert _problems(DoorSpec(width=0.75)) == []  # its 4 cm leaf 4 mm beside the way
    # A stop beyond what the base pushes the leaf to is no stop in its way.
    assert _problems(DoorSpec(width=0.8, thickness=0.08, max_open_angle=2.2)) == []
    # The handle is above the base: a 0.9 m doorway's knob at 85° stands 4 cm inside the
    # base's width 0.8 m beyond the wall, the leaf 2.8 cm beside it (the wide sample's
    # seed-2 episode 0 opens it).
    knob = DoorSpec(handle_type="knob", handle_backset=0.09, thickness=0.02, max_open_angle=1.4889)
    assert _problems(knob) == []
