"""End to end: on a pull door the edge arm sets off for the gap while the handle is pulled.

The default pull door (`DoorSpec(opening="pull")`, a 0.9 m leaf, no noise, `fast`, from the
optimal pose). The edge arm's move to the pre-hook pose beyond the latch edge (`hook_ahead`)
is planned for the pull's end and sent during the pull, and the closes on the edge end once
both pads press with the squeeze commanded (`pull.CLOSE_PRESSED`). Before: `hooking_edge`
2.32 s (the 1.19 s move after the pull, the line onto the edge in `contact_time`, the
closes); optimal pose -> 0.5 m past 21.66 s.
"""

from __future__ import annotations

import logging

import pytest

from dooropen import DoorSpec, open_door
from dooropen.opener import pull
from dooropen.opener.config import OpenerConfig


def test_the_edge_arm_comes_during_the_pull(caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level(logging.INFO, logger="dooropen.opener.hook_ahead"):
        res = open_door(DoorSpec(opening="pull"), profile="fast")
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    assert any("came during the pull" in m for m in caplog.messages)
    took = {s["name"]: s["t_end_s"] - s["t_start_s"] for s in res.states}
    cfg = OpenerConfig.for_profile("fast")
    # Left for `hooking_edge`: the line onto the edge (`contact_time` for `HOOK_OUT`), the
    # two closes (each at most `CLOSE_LONGEST_S`), the settles, and whatever of the move the
    # pull did not cover (its 1.19 s, the pull's 0.97 s): not the move itself.
    assert took["hooking_edge"] < cfg.contact_time + 2 * pull.CLOSE_LONGEST_S  # 2.32 s
    assert res.time_from_optimal_s is not None and res.time_from_optimal_s < 21.0  # 21.66 s


def test_a_pull_ended_short_takes_the_edge_as_if_the_arm_had_not_set_off(
    caplog: pytest.LogCaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    # The coverage matrix's episode 4 of `pull/left/lever/latched/closer5` (seed 17004,
    # `thesis`, σ 1 cm / 0.02 rad): the arm's reach ended the pull at 0.203 rad of 0.26, so
    # the edge arm came during the pull to a pre-hook pose planned for 0.26 rad. From there
    # (and from the pre-hook pose at 0.203 rad reached from there) the arm is on an elbow the
    # swing's dry run follows 11-12 % of the way from: taken, FAILURE `the arm cannot follow
    # the leaf`. So the grasp is planned again, its IK seeded from where the arm set off: the
    # one it would have chosen without setting off (the swing followed 100 %).
    # The pull's dry run (`pull_reach.within_reach`) now plans that pull 0.231 rad beforehand,
    # so the arm sets off for the right angle; taken out here, the pull ends short as it did
    # (the servo's own stop, `pull.REACH_ENDS`: what a dry run wrong about the reach leaves).
    monkeypatch.setattr(pull, "within_reach", lambda ctx, angle, *_a: angle)
    door = DoorSpec(
        width=1.115, handle_height=0.913, hinge="left", opening="pull", closing_spring=5.0
    )
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(
            door, start=(-1.2, 1.0, 0.0), profile="thesis", noise=(0.01, 0.02), seed=17004
        )
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    assert any("dry run follows" in m and "% from there" in m for m in caplog.messages)
