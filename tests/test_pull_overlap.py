"""End to end: on a pull door the swing starts while the handle arm still retreats.

The coverage matrix's `pull/left/lever/latched/noclose` episode 0 (`benchmarks/matrix.py`,
seed 16000: a 0.96 m leaf, perception noise σ 1 cm / 0.02 rad, `thesis`). Once the handle
arm has let go of the handle, its 12 cm retreat and its raise out of the swing's way are one
move (`handle.let_go`, `spring.release_handle_arm`), and the swing starts as soon as the rest
of it stays clear of the leaf (`swing.clear_of_swing`): 1.46 s in `releasing` before (the
base and the leaf standing during the retreat), 0.84 s after; and with the lever turned back
while the edge arm comes onto the edge (`handle.send_turn_back`, `hook_ahead.take_edge`),
where `releasing` turned it back 0.45 rad before it opened the hand: 0.06 s.

`pull/right/lever/latched/closer5` episode 4 (seed 25004, `thesis`): the handle arm's move
passes near the leaf early on; the swing's start used to be checked against every sample of
the move left when the swing was planned, also those the arm passes before a later start
(where the leaf still stands, as planned): 2.83 s of waiting; now only the samples the arm
may still be at once the leaf moves (lagging by `through.ARM_LAG_S`): 0.30 s.

The default pull door (`fast`): the base stood 0.52 s after the take-over before it set off
into the gap, and 2.7 s of the last 4.8 s fold before it drove through; with the edge hand
sliding further off the edge before each fold (`gap_start.EDGE_LET_GO`, `gap.LET_GO_BACK`) and
the fold's first samples asked only the planner's clearance where the base has not moved
(`gap_start.clearance_at`): 0.00 s and 1.9 s of 4.6 s.
"""

from __future__ import annotations

import logging

import pytest

from dooropen import DoorSpec, open_door
from dooropen.opener import gap_start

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
    # 1.46 s with the retreat run before the raise, 0.84 s turning the lever back here
    assert took["releasing"] < 0.2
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
    # on after 3.6 s; of `pull_through.PASS_FOLD_PLANS` after 3.0 s (2.5 s on fbc7ac2); that
    # route bent towards a sooner start (`fold_refine`): after 1.8 s.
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
    assert len(after) == 1 and after[0] < 2.2  # 2.5 s from 36 routes unbent


def test_the_base_stands_little_before_and_after_the_gap(
    caplog: pytest.LogCaptureFixture,
) -> None:
    # The default pull door (`fast`, 0.9 m, right hinge, lever, no closer, the default start).
    # Into the gap: the base moves onto the centre line, away from the leaf and from the
    # folding edge hand, so it may set off as soon as the fold's samples are the planner's
    # own clearance off the world where it stands (`gap_start.clearance_at`), the hand having
    # slid `gap_start.EDGE_LET_GO` off the edge: within the servo's lag (`gap_start.LAG`; 0.52 s
    # with the full `gap_start.CLEARANCE` from the start and a 0.1 m slide). Out of it: the
    # open hand slides `gap.LET_GO_BACK` off the edge, past where the leaf's edge comes along
    # the flank as the base drives on, so the base goes before half of the last fold has run
    # (2.7 s of 4.8 s with a 0.1 m slide).
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(DoorSpec(opening="pull"), profile="fast")
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    msgs = caplog.messages
    sets_off = [float(m.split("sets off ")[1].split(" s")[0]) for m in msgs if "into the fold" in m]
    assert len(sets_off) == 1 and sets_off[0] <= gap_start.LAG
    last = [m for m in msgs if "drives on after" in m]
    assert len(last) == 1
    fold = float(last[0].split("folding the arm in ")[1].split(" s")[0])
    after = float(last[0].split("drives on after ")[1].split(" s")[0])
    assert after < fold / 2
