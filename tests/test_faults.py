"""One episode per fault class: a bounded recovery or FAILURE/BAD_INFO with a specific reason
within the state's deadline; never a hang, never a SUCCESS the ground truth does not confirm."""

from __future__ import annotations

import pytest

from dooropen import DoorSpec, open_door
from dooropen.faults import FAULT_CLASSES, IKFails, PlannerFails, make_fault
from dooropen.opener import OpenerConfig
from dooropen.planning import ArmPlanner

DEADLINES = OpenerConfig.for_profile("fast").deadlines

# What the robot reports for each fault: the status and words of the reason (what it sensed).
EXPECTED = {
    "planner_fails": ("SUCCESS", ""),  # recovered: each query is tried with 3 seeds
    "grip_slips": ("SUCCESS", ""),  # recovered: the lever lost while turning is grasped again
    "stiff_lever": ("FAILURE", "turning the handle"),
    "odometry_jump": ("SUCCESS", ""),  # recovered: the looks on the way re-localise the door
    "base_blocked": ("FAILURE", "stalled"),
    "detector_empty": ("BAD_INFO", "is not in the frame tree"),
    "detector_stale": ("BAD_INFO", "stale"),
    "step_raises": ("FAILURE", "injected fault: the physics step"),
}


def _bounded(res) -> None:  # type: ignore[no-untyped-def]
    assert not (res.machine_status == "SUCCESS" and res.status != "SUCCESS"), res.reason
    assert res.max_frame_contact_N <= 50.0
    for s in res.states:  # every state ended within its deadline (+ one control period)
        name = s["name"]
        limit = {k.value: v for k, v in DEADLINES.items()}.get(name)
        if limit is not None:
            assert s["t_end_s"] - s["t_start_s"] <= limit + 0.05, s


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_each_fault_class_ends_as_specified(name: str) -> None:
    fault = make_fault(name)
    res = open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), profile="fast", inject=fault)
    status, words = EXPECTED[name]
    assert res.status == status and words in res.reason, res.reason
    _bounded(res)
    rep = fault.report()  # every fault fires on this door, and says when
    assert rep.fired and rep.count >= 1 and rep.fired_at_s is not None, rep
    assert 0.0 <= rep.fired_at_s <= res.sim_time_s
    if name in ("planner_fails", "grip_slips"):  # the machine got past it, seen from outside
        assert rep.passed is True, rep
    if name == "step_raises":
        assert rep.passed is None and abs(rep.fired_at_s - 12.0) < 0.1, rep


def test_a_fault_that_never_fires_says_so() -> None:
    """An episode refused before any step: the step failure scheduled at 1 s never fired."""
    from dooropen.faults import StepRaises

    fault = StepRaises(1.0)
    bad = DoorSpec().description().to_dict() | {"width": -1.0}
    res = open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), description=bad, inject=fault)  # type: ignore[arg-type]
    assert res.status == "BAD_INFO", res.reason
    rep = fault.report()
    assert not rep.fired and rep.fired_at_s is None and rep.count == 0, rep


def test_ik_failures_are_recovered_by_planning_to_the_pose() -> None:
    fault = IKFails(1)
    res = open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), profile="fast", inject=fault)
    assert fault.raised == 1
    assert res.status == "SUCCESS", res.reason
    _bounded(res)
    assert fault.report().passed is True  # the pose query after the failure succeeded


def test_a_planner_that_fails_every_attempt_ends_in_failure_before_moving() -> None:
    from dooropen.opener.context import PLAN_ATTEMPTS

    fault = PlannerFails(PLAN_ATTEMPTS)
    res = open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), profile="fast", inject=fault)
    assert fault.raised == PLAN_ATTEMPTS
    assert res.status == "FAILURE" and "injected planner failure 3 of 3" in res.reason
    _bounded(res)
    assert fault.report().passed is False  # no query succeeded after the last failure


def test_every_fault_class_is_tested_and_patches_are_undone() -> None:
    assert set(EXPECTED) | {"ik_fails"} == set(FAULT_CLASSES)
    original = ArmPlanner.plan_to_joints
    fault = make_fault("planner_fails")
    fault.wrap(object())  # type: ignore[arg-type]
    assert ArmPlanner.plan_to_joints is not original
    fault.close()
    assert ArmPlanner.plan_to_joints is original
    with pytest.raises(KeyError, match="available"):
        make_fault("gremlins")


def test_a_stiff_knob_slips_in_the_fingers_and_is_named() -> None:
    """A knob's grip (the pads' friction) gives way below the 3.5 N·m that reads `locked`:
    the wrist feels the torque collapse as the pads slip, the hand grasps again once, and the
    second slip ends in a FAILURE that says so; the knob was never turned."""
    door = DoorSpec(handle_type="knob", handle_backset=0.09, hinge="right", opening="push")
    fault = make_fault("stiff_lever")
    res = open_door(door, start=(-1.6, 0.2, 0.0), profile="fast", inject=fault, hold_handle=False)
    assert res.status == "FAILURE", res.reason
    assert "the knob slips in the fingers" in res.reason and "in 2 grasps" in res.reason
    assert res.reason.startswith("turning_handle")
    assert [s["name"] for s in res.states].count("grasping") == 2  # one grasp again
    assert not res.latch_released and res.handle_angle_max_rad < 0.05  # it never turned
    _bounded(res)
    assert fault.report().fired


def test_a_stiff_knob_held_by_push_hold_is_named_too() -> None:
    """The same stiff knob with the hand kept on the handle (`push_hold`): the slips are
    named, the grasps are bounded by the retries, and the knob never turned."""
    door = DoorSpec(handle_type="knob", handle_backset=0.09, hinge="right", opening="push")
    fault = make_fault("stiff_lever")
    res = open_door(door, start=(-1.6, 0.2, 0.0), profile="fast", inject=fault, hold_handle=True)
    assert res.status == "FAILURE" and res.strategy == "push_hold", res.reason
    assert res.reason.startswith("turning_handle")
    assert "the knob slips in the fingers" in res.reason
    # a pad coming off after the torque collapsed is a slip too: two grasps, as releasing
    # first (it was grasped again as a lost handle, up to 1 + max_retries times)
    assert [s["name"] for s in res.states].count("grasping") == 2
    assert not res.latch_released and res.handle_angle_max_rad < 0.05
    _bounded(res)
    assert fault.report().fired
