"""End to end: pull doors that failed in the coverage matrix, now opened (each SUCCESS, strict).

Each is one of `benchmarks/matrix.py`'s own episodes (its door, start pose, profile, noise
and seed), each a few seconds:

* episode 3 of `pull/left/lever/unlatched/noclose`: the perceived handle 8 mm too near, the
  fingers closed on the bar at their tips (gap 15.5 mm for a 22 mm bar) and the bar slid out
  of them as soon as the pull began (`pulling_door: lost the leaf`); now the hand feels the
  thin gap and takes the bar deeper (`handle.DEEPER_STEP`);
* episode 3 of `pull/left/knob/latched/closer5`: the knob held turned by the pads' friction
  crept back and slipped out of the fingers near the end of the pull; now the hand turns it
  back once the bolt is out of the strike (`pull.EASE_FROM`);
* episode 0 of `pull/left/knob/unlatched/closer5` (`thesis`): the edge hand, let go after
  the take-over, stood within the planner's clearance of the other arm and its fold was
  refused (`handing_over: INVALID_START`); now it first moves straight off
  (`spring.FREE_MOVE`). The take-over that ended there came from a pre-hook pose 12 cm
  beyond the edge; from `spring.TAKE_OUT`'s 8 cm its arm ends in another posture, clear of
  the edge hand, in this episode and in every other pull episode of the matrix (80, and 24
  more of its knob doors, searched by the log), so the test sets the pre-hook pose back to
  12 cm to put the arms where they were (the move-off is kept: where the take-over's IK
  puts the arm is not chosen for its distance to the hand that lets go).
"""

from __future__ import annotations

import logging

import pytest

from dooropen import DoorSpec, open_door
from dooropen.episode import EpisodeResult
from dooropen.faults import MarkerOccluded
from dooropen.opener import spring

NOISE = (0.01, 0.02)  # the matrix's perception noise (σ position [m], σ angle [rad])


def _found(
    door: DoorSpec, start: tuple[float, float, float], profile: str, seed: int
) -> EpisodeResult:
    """The matrix episode as it was found: its noise and seed, and no look after the first
    seeing the marker (`faults.MarkerOccluded`: the frames drift as they did then)."""
    return open_door(
        door, start=start, profile=profile, noise=NOISE, seed=seed, inject=MarkerOccluded()
    )


def _strict(res: EpisodeResult) -> None:
    assert res.status == "SUCCESS", res.reason
    assert res.machine_status == "SUCCESS"
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    assert [p["status"] for p in res.progress] == ["STARTING", "SUCCESS"]


def test_a_lever_taken_on_the_fingertips_is_taken_deeper(caplog: pytest.LogCaptureFixture) -> None:
    door = DoorSpec(
        width=0.846, handle_height=1.074, hinge="left", opening="pull", latch="unlatched"
    )
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = _found(door, (-1.8, -0.35, 0.7), "fast", 18003)
    _strict(res)
    assert "the bar on the fingertips" in caplog.text
    assert res.door_angle_max_rad > 1.2


def test_a_held_knob_is_turned_back_while_the_leaf_is_pulled(
    caplog: pytest.LogCaptureFixture,
) -> None:
    door = DoorSpec(
        width=1.018,
        handle_height=0.938,
        hinge="left",
        opening="pull",
        handle_type="knob",
        handle_backset=0.09,
        closing_spring=5.0,
    )
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = _found(door, (-2.4, -0.35, 0.0), "fast", 21003)
    _strict(res)
    assert res.latch_released
    assert "the knob turned back" in caplog.text


def test_the_edge_hand_moves_off_the_other_arm_before_it_folds(
    caplog: pytest.LogCaptureFixture, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(spring, "TAKE_OUT", 0.12)  # (`pull.HOOK_OUT`, the pose before)
    door = DoorSpec(
        width=1.093,
        handle_height=1.095,
        hinge="left",
        opening="pull",
        handle_type="knob",
        handle_backset=0.09,
        latch="unlatched",
        closing_spring=5.0,
    )
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = _found(door, (-1.8, 0.35, 0.0), "thesis", 23000)
    _strict(res)
    assert "folding: the hand first" in caplog.text
    # Past 90° against the closer: it moved only because the robot held it.
    assert res.door_angle_max_rad > 1.2
