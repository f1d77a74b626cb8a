"""Knob doors end to end: the knob found by touch although the frames put it off the pads, the
turn about the axis the fingers found, and the arm in front clear of the knob."""

from __future__ import annotations

from dooropen import DoorSpec, open_door


def test_knob_off_the_pads_on_a_spring_closing_push_door() -> None:
    # The handle reported 2 cm along the leaf from the truth: beyond the pads' ±11 mm, the
    # fingers would close with their corners on the knob's side. The closer swings the leaf
    # back onto the arm coming forward once the hand lets go.
    door = DoorSpec(handle_type="knob", handle_backset=0.09, hinge="right", closing_spring=5.0)
    res = open_door(door, start=(-1.6, 0.2, 0.0), profile="fast", handle_bias=(0.0, 0.02, 0.0))
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.latch_released and res.handle_angle_max_rad > door.unlatch_angle
    assert res.max_frame_contact_N <= 50.0
    names = [s["name"] for s in res.states]
    assert names.count("grasping") == 1  # held at the first attempt, centred by touch
    assert "arm_forward" in names and "driving_through" in names


def test_a_locked_knob_described_latched_is_felt_slipping_and_named() -> None:
    # The knob's grip gives way (~3 N·m) before the 3.5 N·m that reads `locked` on a lever:
    # the wrist feels the pads slip (before: `lost the handle ... (after 3 retries)`).
    kw = dict(handle_type="knob", handle_backset=0.09)
    door = DoorSpec(latch="locked", **kw)  # type: ignore[arg-type]
    desc = DoorSpec(latch="latched", **kw).description()  # type: ignore[arg-type]
    res = open_door(door, start=(-1.8, 0.3, 0.0), profile="fast", description=desc)
    assert res.status == "FAILURE" and "the knob slips in the fingers" in res.reason, res.reason
    assert "locked" in res.reason and res.retries == 1
    assert res.max_frame_contact_N <= 50.0
