"""The working arm comes to its ready pose while the base drives to the staging pose."""

from __future__ import annotations

import logging

import pytest

from dooropen import DoorSpec, open_door


@pytest.mark.parametrize(
    ("profile", "speed", "yaw_rate"), [("fast", 0.5, 1.0), ("thesis", 0.15, 0.75)]
)
def test_arm_and_base_move_at_once_and_the_episode_is_strictly_good(
    caplog: pytest.LogCaptureFixture, profile: str, speed: float, yaw_rate: float
) -> None:
    with caplog.at_level(logging.INFO, logger="dooropen.opener.approach"):
        res = open_door(DoorSpec(), start=(-1.6, 0.2, 0.3), profile=profile)
    assert "arm while driving: True" in caplog.text
    assert res.status == "SUCCESS", res.reason  # the judge's strict test
    assert res.max_frame_contact_N <= 50.0
    # The caps limit the commands; the arm's swing must not push the base past them either.
    assert res.max_base_command_mps <= speed + 1e-9
    assert res.max_base_command_yaw_radps <= yaw_rate + 1e-9
    assert res.max_base_speed_mps <= speed * 1.01
    assert res.max_base_yaw_rate_radps <= yaw_rate * 1.01
    # Preparing no longer waits for the arm: it hands over to approaching at once.
    prep = next(s for s in res.states if s["name"] == "preparing")
    assert prep["t_end_s"] - prep["t_start_s"] < 1.0


def test_the_idle_arm_tucks_while_driving_and_the_working_arm_follows() -> None:
    # Hinge left: the right arm works; the left arm folds from the SRDF tuck first (~2 s).
    res = open_door(DoorSpec(hinge="left", width=0.8), start=(-2.0, 0.5, 3.1), profile="fast")
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
    assert res.max_base_speed_mps <= 0.5 * 1.01
    prep = next(s for s in res.states if s["name"] == "preparing")
    assert prep["t_end_s"] - prep["t_start_s"] < 0.5  # the base no longer waits for the tuck
