"""End to end: pull doors of the one-process soak that lost the lever, now opened (strict).

Each is one of `benchmarks/reliability.py`'s soak episodes (`soak_jobs(200, 11)`: its door,
start pose, perception and odometry noise, seed), a few seconds each. They were found while
the detector never saw a pull door's marker after the first look (fixed in the twentieth
session: `DoorDetector.visibility`), so by the grasp the frames had drifted with odometry,
2-8 cm off along the bar and in depth; now the looks at the door correct them, and these
doors check that the grasp still holds:

* episode 11: the grasp by the frames held the bar 0.12 m from its axis, the frames' axis
  35 mm beyond; the first fit of the turn (0.25 rad) took the frames' arc, the lever turned
  0.34 rad less than the wrist rolled and stayed latched, and the pull tore it out of the
  fingers. Now the axis is fitted again as the arc grows and the turn makes up what the
  lever lagged (`turn.REFIT_EVERY`);
* episode 15: the fingertips stopped on the leaf's face, the bar on the fingers' inner links,
  and the pads, pressed on the face, verified the grasp; now the hand draws back off the
  face and puts the pads on the bar the frames' standoff in front of it
  (`touch.FACE_CLEAR`, `touch.bar_standoff`);
* episode 155: a grasp by the frames 33 mm from the lever's axis, the torque taken about the
  frames' axis 52 mm beyond: its spring read as `locked`; now a lock felt through a grasp
  by the frames is felt again through one by touch, about the axis moved with what the
  fingers learnt (`ctx.grip_shift`);
* episode 26: the frames 8 cm off along the bar; the fingers closed round the 60 mm rose at
  the lever's axis on both pads, and the search went up and down; now the lever's axis is
  taken where the hand is and the grip along the bar from there;
* episode 185: the bar 6 mm beyond the fingertips' ends read 18.6 mm for 22 mm and was taken
  for a grasp; now the hand goes deeper (`handle.SHALLOW_GAP`).
"""

from __future__ import annotations

import logging
from typing import Any

import pytest

from dooropen import open_door
from dooropen.episode import EpisodeResult
from dooropen.faults import MarkerOccluded
from dooropen.sweeps.spec import EpisodeSpec

SPECS: dict[int, dict[str, Any]] = {
    26: {
        "index": 26,
        "door": {
            "width": 0.9047147764275256,
            "opening": "pull",
            "handle_height": 0.9430095428139351,
            "unlatch_angle": 1.122506650698781,
        },
        "start": [-1.4141495684428897, 0.7514424262513985, -2.3370438893598577],
        "profile": "fast",
        "noise_pos": 0.00015714535725255051,
        "noise_ang": 0.0039717445893865215,
        "odometry_noise": True,
        "seed": 26,
    },
    11: {
        "index": 11,
        "door": {
            "width": 1.0161454742170621,
            "opening": "pull",
            "handle_height": 0.9534515153925395,
            "unlatch_angle": 1.0528183601454577,
        },
        "start": [-1.9315319596690226, -0.003887364796149373, -1.3457191350906645],
        "profile": "fast",
        "noise_pos": 0.006057829045539176,
        "noise_ang": 0.012050074584187888,
        "odometry_noise": True,
        "seed": 11,
    },
    15: {
        "index": 15,
        "door": {
            "width": 0.9236346918796576,
            "opening": "pull",
            "handle_height": 1.0762670272225479,
            "unlatch_angle": 0.5758116367196601,
            "latch": "unlatched",
            "closing_spring": 5.0,
        },
        "start": [-2.2908449619408655, 0.21479943328236206, -0.28341812101015096],
        "profile": "fast",
        "noise_pos": 0.004283726025327331,
        "noise_ang": 0.01704058082429111,
        "odometry_noise": True,
        "seed": 15,
    },
    155: {
        "index": 155,
        "door": {
            "width": 1.0888499153056326,
            "hinge": "left",
            "opening": "pull",
            "handle_height": 0.9060465880421329,
            "unlatch_angle": 0.6238152805237167,
            "closing_spring": 5.0,
        },
        "start": [-2.186478960132417, -0.3826284204082563, 2.60842734861546],
        "profile": "fast",
        "noise_pos": 0.0032132164797527797,
        "noise_ang": 0.00890431324959426,
        "odometry_noise": True,
        "seed": 155,
    },
    185: {
        "index": 185,
        "door": {
            "width": 1.0873307392189324,
            "hinge": "left",
            "opening": "pull",
            "handle_height": 1.017411836031008,
            "unlatch_angle": 1.1720558682437368,
        },
        "start": [-2.3161007965400966, -0.41930562619470346, -0.4192583846917497],
        "profile": "fast",
        "noise_pos": 0.007634637469598046,
        "noise_ang": 0.009377330270875677,
        "odometry_noise": True,
        "seed": 185,
    },
}


def _run(index: int, caplog: pytest.LogCaptureFixture) -> EpisodeResult:
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        return open_door(
            **EpisodeSpec.from_dict(SPECS[index]).open_door_kwargs(), inject=MarkerOccluded()
        )


def _strict(res: EpisodeResult) -> None:
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    assert res.door_angle_max_rad > 1.2  # pulled, swung and held open by the robot


def test_the_turn_refits_the_lever_axis_and_makes_up_the_lag(
    caplog: pytest.LogCaptureFixture,
) -> None:
    res = _run(11, caplog)
    _strict(res)
    assert res.latch_released
    assert caplog.text.count("handle axis fitted") >= 3  # refitted as the arc grew
    assert res.retries == 0  # the first grasp, by the frames, held


def test_fingertips_on_the_face_put_the_pads_on_the_bar(caplog: pytest.LogCaptureFixture) -> None:
    res = _run(15, caplog)
    _strict(res)
    assert "the face felt; the bar 46 mm in front of it" in caplog.text


def test_a_lock_felt_through_a_grasp_by_the_frames_is_felt_again_by_touch(
    caplog: pytest.LogCaptureFixture,
) -> None:
    res = _run(155, caplog)
    _strict(res)
    assert "felt through a grasp by the frames: grasping by touch" in caplog.text
    assert res.latch_released


def test_a_bar_beyond_the_fingertips_is_taken_deeper(caplog: pytest.LogCaptureFixture) -> None:
    res = _run(185, caplog)
    _strict(res)
    assert "the bar on the fingertips (gap 18.7 mm)" in caplog.text


#: Fresh-process soak (`soak_jobs(200, 13)`) episode 140: the frames 62 mm off along the bar,
#: the fingers round the rose, one pad pressed harder (6 N across), read as a finger on the
#: bar's side: the search went up and down.
FRESH_140: dict[str, Any] = {
    "index": 140,
    "door": {
        "width": 1.059709157851532,
        "opening": "pull",
        "handle_height": 1.0222048852530232,
        "unlatch_angle": 0.8475050770214717,
        "closing_spring": 5.0,
    },
    "start": [-1.5547446658793327, -0.26237057298469946, 2.7068146207203023],
    "profile": "fast",
    "noise_pos": 0.005685277734598944,
    "noise_ang": 0.016029748209872737,
    "odometry_noise": True,
    "seed": 140,
}


@pytest.mark.parametrize("spec", [SPECS[26], FRESH_140], ids=["soak-26", "fresh-140"])
def test_fingers_round_the_rose_take_the_lever_axis_where_the_hand_is(
    spec: dict[str, Any], caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(**EpisodeSpec.from_dict(spec).open_door_kwargs(), inject=MarkerOccluded())
    _strict(res)
    assert "round the rose (gap" in caplog.text
    assert res.latch_released
