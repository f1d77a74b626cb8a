"""Letting go of a held lever, the fingers open only as wide as stays clear of the jamb.

Fresh sample `soak_jobs(120, 23)` (`benchmarks/reliability.py`), episodes 58 and 80: latched
push levers turned about 1.05 rad, a 5 N·m/rad closer, `fast`. The hold ended after 0.6 s
with the leaf 0.11 rad open; opened in full (8 cm), the latch-side finger link swung into the
jamb beside it: 14.4 and 19.9 N for 0.2 s. The planning world foresees it
(`fingers.release_gap`); the fingers now open to where they stay clear, and nothing touches
the frame. A lever held far from the jamb (the default door) still opens them in full.

A knob released first beside a 0.24 m wall (sample of thick walls, `soak_jobs(30, 242)` with
the wall redrawn, episode 22): its turn back stopped short (the forearm would meet the deep
jamb), the fingers opened in full put the finger link 6 N into the jamb, and the arm's way to
the front was planned from a start in the perceived jamb: FAILURE `INVALID_START`. Now the
fingers keep off it and the open hand steps out toward the doorway's centre first.
"""

from __future__ import annotations

import itertools
from typing import Any

import numpy as np
import pytest
from tests._matrix import assert_passed

from dooropen import open_door
from dooropen.opener.fingers import NARROWEST_RELEASE, RELEASE_GAPS, finger_angle
from dooropen.opener.letting_go import FULL_OPEN
from dooropen.sweeps.spec import EpisodeSpec

SPECS: dict[int, dict[str, Any]] = {
    58: {
        "index": 58,
        "door": {
            "width": 1.0767550193677091,
            "handle_height": 0.9854517408406988,
            "unlatch_angle": 1.0513289059476905,
            "closing_spring": 5.0,
        },
        "start": [-1.8096650291198548, -0.090533872378461, 2.65856017539066],
        "profile": "fast",
        "noise_pos": 0.006102121586954738,
        "noise_ang": 0.0017237729941430757,
        "odometry_noise": False,
        "seed": 58,
    },
    80: {
        "index": 80,
        "door": {
            "width": 1.0158223472273105,
            "hinge": "left",
            "handle_height": 1.004914192932912,
            "unlatch_angle": 1.0512993461185431,
            "closing_spring": 5.0,
        },
        "start": [-1.2264424844301673, 0.15042894422576192, -2.005327860360002],
        "profile": "fast",
        "noise_pos": 0.009517341346861554,
        "noise_ang": 0.002552560517239477,
        "odometry_noise": False,
        "seed": 80,
    },
}


KNOB_DEEP_JAMB: dict[str, Any] = {
    "index": 22,
    "door": {
        "width": 0.9184233952606348,
        "handle_height": 0.9556874883120483,
        "unlatch_angle": 0.8603040872272079,
        "handle_type": "knob",
        "handle_backset": 0.09,
        "wall_thickness": 0.23957479545547616,
    },
    "start": [-2.105845174012737, 0.8023491514638502, -1.4244549596174878],
    "profile": "fast",
    "noise_pos": 0.005024193112099408,
    "noise_ang": 0.007091992842013934,
    "odometry_noise": False,
    "seed": 22,
}


def test_the_finger_angle_grows_with_the_gap() -> None:
    gaps = (NARROWEST_RELEASE, *sorted(RELEASE_GAPS))
    angles = [finger_angle("left", g) for g in gaps]
    assert all(b > a for a, b in itertools.pairwise(angles))
    assert RELEASE_GAPS[0] == FULL_OPEN
    assert finger_angle("left", 0.05) == pytest.approx(finger_angle("right", 0.05), abs=1e-6)
    assert 0.0 < angles[0] < angles[-1] < 0.548  # within the finger joint's range


@pytest.mark.parametrize("index", [58, 80])
def test_a_lever_let_go_beside_the_jamb_does_not_touch_it(
    index: int, caplog: pytest.LogCaptureFixture
) -> None:
    spec = SPECS[index]
    with caplog.at_level("INFO", logger="dooropen.opener.fingers"):
        res = open_door(**EpisodeSpec.from_dict(spec).open_door_kwargs())
    assert_passed(res)
    assert res.strategy == "push_hold"
    assert "fingers open to" in caplog.text  # narrower than in full, foreseen
    assert res.max_frame_contact_N < 1.0  # 14.4 / 19.9 N opened in full


def test_a_lever_held_far_from_the_jamb_is_let_go_in_full(
    caplog: pytest.LogCaptureFixture,
) -> None:
    with caplog.at_level("INFO", logger="dooropen.opener.fingers"):
        res = open_door(profile="fast", seed=3)
    assert_passed(res)
    assert res.strategy == "push_hold"
    assert "fingers open to" not in caplog.text
    assert np.isclose(res.max_frame_contact_N, 0.0)


def test_a_knob_let_go_beside_a_deep_jamb_steps_out_of_it(caplog: pytest.LogCaptureFixture) -> None:
    with caplog.at_level("INFO", logger="dooropen.opener"):
        res = open_door(**EpisodeSpec.from_dict(KNOB_DEEP_JAMB).open_door_kwargs())
    assert_passed(res)
    assert res.strategy == "push_lever"  # released first: held, it would near the jamb
    assert "fingers open to" in caplog.text
    assert "in the perceived frame" in caplog.text
    assert res.max_frame_contact_N < 1.0  # 6.0 N opened in full
