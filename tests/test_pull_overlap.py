"""End to end: on a pull door the swing starts while the handle arm still retreats.

The coverage matrix's `pull/left/lever/latched/noclose` episode 0 (`benchmarks/matrix.py`,
seed 16000: a 0.96 m leaf, perception noise σ 1 cm / 0.02 rad, `thesis`). Once the handle
arm has let go of the handle, its 12 cm retreat and its raise out of the swing's way are one
move (`handle.let_go`, `spring.release_handle_arm`), and the swing starts as soon as the rest
of it stays clear of the leaf (`swing.clear_of_swing`): 1.46 s in `releasing` before (the
base and the leaf standing during the retreat), 0.84 s after.

`pull/right/lever/latched/closer5` episode 4 (seed 25004, `thesis`): the handle arm's move
passes near the leaf early on; the swing's start used to be checked against every sample of
the move left when the swing was planned, also those the arm passes before a later start
(where the leaf still stands, as planned): 2.83 s of waiting; now only the samples the arm
may still be at once the leaf moves (lagging by `through.ARM_LAG_S`): 0.30 s.
"""

from __future__ import annotations

import logging

import pytest

from dooropen import DoorSpec, open_door

#: The matrix's `pull/left/lever/latched/noclose` episode 0 (seed 16000) and its start pose.
DOOR_16000 = DoorSpec(
    width=0.961,
    handle_height=1.03,
    hinge="left",
    opening="pull",
    handle_type="lever",
    latch="latched",
    closing_spring=0.0,
)
START_16000 = (-1.2, 0.35, 0.7)


def test_the_swing_starts_during_the_handle_arms_retreat() -> None:
    res = open_door(DOOR_16000, start=START_16000, profile="thesis", noise=(0.01, 0.02), seed=16000)
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    took = {s["name"]: s["t_end_s"] - s["t_start_s"] for s in res.states}
    assert took["releasing"] < 1.1  # 1.46 s with the retreat run before the raise
    assert res.time_from_optimal_s is not None and res.time_from_optimal_s < 39.0  # 39.27 s


def test_the_swing_waits_only_for_the_rest_of_the_arms_move(
    caplog: pytest.LogCaptureFixture,
) -> None:
    door = DoorSpec(
        width=0.884,
        handle_height=0.97,
        hinge="right",
        opening="pull",
        handle_type="lever",
        latch="latched",
        closing_spring=5.0,
    )
    with caplog.at_level(logging.INFO, logger="dooropen.opener.swing"):
        res = open_door(
            door, start=(-2.4, -1.0, -2.4), profile="thesis", noise=(0.01, 0.02), seed=25004
        )
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    waits = [float(m.split("waits ")[1].split(" s")[0]) for m in caplog.messages if "waits" in m]
    assert len(waits) == 1 and waits[0] < 1.0  # 2.83 s testing samples already passed
    took = {s["name"]: s["t_end_s"] - s["t_start_s"] for s in res.states}
    assert took["swinging_door"] < 9.5  # 11.02 s


def test_the_last_fold_is_the_route_soonest_within_the_flank(
    caplog: pytest.LogCaptureFixture,
) -> None:
    # Episode 0 of `pull/left/lever/latched/noclose`: of the 12 fold routes planned before
    # (`pull_through.FOLD_PLANS`) the one soonest within the base's flank let the base drive
    # on after 3.6 s; of `pull_through.PASS_FOLD_PLANS` after 3.0 s.
    with caplog.at_level(logging.INFO, logger="dooropen.opener.pull_through"):
        res = open_door(
            DOOR_16000, start=START_16000, profile="thesis", noise=(0.01, 0.02), seed=16000
        )
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
    after = [
        float(m.split("drives on after ")[1].split(" s")[0])
        for m in caplog.messages
        if "drives on after" in m
    ]
    assert len(after) == 1 and after[0] < 3.3  # 3.6 s from 12 routes
