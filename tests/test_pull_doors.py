"""End to end: pull doors (issue 10), each SUCCESS with the strict (ground-truth) checks.

The leaf opens towards the robot: a hand unlatches and pulls it ajar by the handle, the other
takes its edge, swings it past 90° with the arm and the base moving together, the first takes
the edge over, the base enters the gap and the leaf is let down onto its flank while it drives
through (`pull_spring`, the default); or one hand changes from the handle to the edge and lets
go before the base passes (`pull_lever`). Short episodes: the fast profile from the staging
pose.
"""

from __future__ import annotations

import dataclasses
import logging

import pytest

from dooropen import DoorSpec, open_door
from dooropen.episode import EpisodeResult
from dooropen.opener.config import OpenerConfig

STAGING = (-1.25, 0.0, 0.0)  # the approach's staging pose before a 0.9 m door's optimal pose


def _strict(res: EpisodeResult) -> None:
    assert res.status == "SUCCESS", res.reason
    assert res.machine_status == "SUCCESS"
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.latch_released
    assert res.max_frame_contact_N <= 50.0
    assert [p["status"] for p in res.progress] == ["STARTING", "SUCCESS"]


@pytest.mark.parametrize("hinge", ["right", "left"])
def test_latched_pull_door_with_a_closer_is_never_let_go_of(
    hinge: str, caplog: pytest.LogCaptureFixture
) -> None:
    # The default for pull doors (`pull_spring`): a 5 N·m/rad closer shuts the leaf the moment
    # nothing holds it, so the arms and the base take turns holding it: the hinge-side arm on
    # the handle while the other takes the edge, the swing, the first arm taking the edge over,
    # the base entering the gap, the leaf let down onto the base's flank.
    door = DoorSpec(opening="pull", hinge=hinge, closing_spring=5.0)  # type: ignore[arg-type]
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(door, start=STAGING, profile="fast")
    _strict(res)
    assert res.strategy == "pull_spring"
    # The arm taking the edge over set off during the swing and came onto the edge from there
    # (`takeover`), not after it with the base standing.
    assert "the arm came during the swing" in caplog.text
    names = [s["name"] for s in res.states]
    for step in ("turning_handle", "hooking_edge", "swinging_door", "handing_over"):
        assert step in names
    # Past 90° against the closer: it moved only because the robot held it.
    assert res.door_angle_max_rad > 1.5
    assert res.handle_angle_max_rad > door.unlatch_angle


def test_pull_lever_lets_go_of_a_pull_door_without_a_closer() -> None:
    # `pull_lever` (`pull_prop=False`): one arm, the hand changes from the handle to the edge.
    door = DoorSpec(opening="pull", hinge="right")
    cfg = dataclasses.replace(OpenerConfig.for_profile("fast"), pull_prop=False)
    res = open_door(door, start=STAGING, profile="fast", config=cfg)
    _strict(res)
    assert res.strategy == "pull_lever"
    names = [s["name"] for s in res.states]
    for step in ("pulling_door", "releasing", "hooking_edge", "letting_go"):
        assert step in names
    assert res.door_angle_max_rad > 1.5


def test_a_partial_swing_where_the_strategy_has_no_retry_is_a_named_failure(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The swing's dry run says the arm follows only part of it (`swing.swing_reach`): it carries
    # the leaf that far, lets go and asks to take the edge again; `pull_spring` has no such
    # retry (the other hand no longer holds the handle), so the protocol ends in a FAILURE
    # naming the step instead of raising out of the state machine.
    from dooropen.opener import swing

    monkeypatch.setattr(swing, "swing_reach", lambda *a, **k: 0.6)
    door = DoorSpec(opening="pull", closing_spring=5.0)
    res = open_door(door, start=STAGING, profile="fast")
    assert res.status == "FAILURE" and res.machine_status == "FAILURE"
    assert res.strategy == "pull_spring"
    assert "swinging_door" in res.reason and "no retry from swinging_door" in res.reason
    assert [p["status"] for p in res.progress] == ["STARTING", "FAILURE"]


def test_thesis_pull_door_keeps_the_drive_caps_with_the_leaf_in_hand() -> None:
    # With the thesis profile the base sets the swing's and the gap's pace: its reference runs
    # at `swing.SPEED_SHARE` (0.95) of the 0.15 m/s cap, leaving the path follower 5 % to
    # correct with the leaf in hand; the episode must still succeed strictly, with the
    # commands never past the caps (0.15 m/s, 0.75 rad/s).
    door = DoorSpec(opening="pull", hinge="right", closing_spring=5.0)
    res = open_door(door, start=STAGING, profile="thesis")
    _strict(res)
    assert res.strategy == "pull_spring"
    assert res.max_base_command_mps <= 0.15 + 1e-9
    assert res.max_base_command_yaw_radps <= 0.75 + 1e-9
    assert res.door_angle_max_rad > 1.4
