"""End to end: a hold ends where the arm still comes straight to the front (`opener.hold_front`).

Soak 11 episode 25 (`benchmarks/reliability.py`'s `soak_jobs(200, 11)`, at the `thesis` caps):
a push door, hinge left, 0.81 m wide, the lever latched 0.90 m up, a 5 N·m/rad closer. Held
to 0.21 rad with the base 9 cm on, the hand let go of the lever beside the latch-side jamb; the
arm's straight move to the front from there swung the upper arm and elbow into the jamb, the
planner's way round took 6.6 s, the base braked for it, the closer swung the leaf back onto
the open hand and the lever pressed the fingers with about 100 N: `the arm is blocked coming
forward`. Now the hold foresees that the straight move would meet the frame past 0.11 rad (less
than the least hold): the base stands, the hand pushes the leaf ajar, lets go, and the arm
comes straight to the front (2.4 s) and pushes it on.
"""

from __future__ import annotations

from typing import Any

import pytest
from tests._matrix import assert_passed

from dooropen import open_door
from dooropen.sweeps.spec import EpisodeSpec

SPEC: dict[str, Any] = {
    "index": 25,
    "door": {
        "width": 0.8144548314591742,
        "hinge": "left",
        "handle_height": 0.9004315556358967,
        "unlatch_angle": 0.7693728564478779,
        "closing_spring": 5.0,
    },
    "start": [-1.9351304797898712, -0.8085581442612644, 0.3406547422559689],
    "profile": "thesis",
    "noise_pos": 0.006241677145870827,
    "noise_ang": 0.014989309356362624,
    "odometry_noise": False,
    "seed": 25,
}


def test_a_hold_whose_end_would_bend_the_arm_round_the_jamb_stands_and_the_arm_comes_straight(
    caplog: pytest.LogCaptureFixture,
) -> None:
    with caplog.at_level("DEBUG", logger="dooropen.opener"):
        res = open_door(**EpisodeSpec.from_dict(SPEC).open_door_kwargs())
    assert_passed(res)
    assert res.latch_released
    assert "the arm's straight way to the front would meet the door frame" in caplog.text
    assert "letting go, the arm pushes it on" in caplog.text  # the base stood, not rolled on
    fronts = [r.getMessage() for r in caplog.records if r.name == "dooropen.opener.front_path"]
    assert fronts and all("0.04 m clear of the frame" in m for m in fronts)
