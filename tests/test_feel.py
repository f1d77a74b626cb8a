"""End to end: the machine survives perception error by looking again and by feel, and feels
a locked door (issue 9's CI tests; the rates are measured in benchmarks/robustness.py)."""

from __future__ import annotations

import pytest

from dooropen import DoorSpec, open_door

START = (-1.8, 0.3, 0.0)


@pytest.mark.parametrize("seed", [1, 2])
def test_success_at_3_cm_and_5_degrees_of_perception_noise(seed: int) -> None:
    res = open_door(DoorSpec(), start=START, profile="fast", noise=(0.03, 0.087), seed=seed)
    assert res.status == "SUCCESS", res.reason
    assert res.observations >= 3  # the first description and the looks on the way
    assert res.max_frame_contact_N <= 50.0


def test_success_with_a_4_cm_handle_bias() -> None:
    res = open_door(DoorSpec(), start=START, profile="fast", handle_bias=(0.0, 0.0, 0.04))
    assert res.status == "SUCCESS", res.reason
    assert res.retries >= 1  # the fingers had to find the bar


def test_a_locked_door_described_as_latched_is_felt_and_let_go() -> None:
    res = open_door(
        DoorSpec(latch="locked"), start=START, profile="fast", described_latch="latched"
    )
    assert res.status == "FAILURE"
    assert "locked" in res.reason and res.reason.startswith("turning_handle")
    turning = next(s for s in res.states if s["name"] == "turning_handle")
    assert turning["t_end_s"] - turning["t_start_s"] <= 5.0
    assert res.max_handle_torque_Nm <= 5.0
    assert res.door_angle_max_rad < 0.02  # nothing moved the door


@pytest.mark.parametrize(("hold", "state"), [(False, "pushing_door"), (True, "driving_holding")])
def test_a_bolt_still_holding_is_felt_by_the_push_and_let_go(hold: bool, state: str) -> None:
    # The description asks too small a turn (0.25 rad of a 0.5 rad unlatch): the bolt holds.
    door = DoorSpec()
    res = open_door(
        door,
        start=START,
        profile="fast",
        description=door.description(handle_rot_angle=0.25),
        hold_handle=hold,
    )
    assert res.status == "FAILURE"
    assert res.reason.startswith(state) and "still latched" in res.reason
    assert res.door_angle_max_rad < 0.01  # felt, not forced
    assert res.max_frame_contact_N <= 50.0
