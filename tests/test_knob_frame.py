"""Knob grasps beside the door frame: a search deeper than the frames feels its way and stops
on what is not the knob; letting go of a held knob opens the fingers only as wide as needed."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from dooropen import open_door
from dooropen.opener.letting_go import FULL_OPEN, KNOB_RELEASE, release_gap
from dooropen.sweeps.spec import EpisodeSpec

#: Fresh soak episode 405: an ajar pull door, a knob 9 cm from its latch edge, the marker on
#: the far face (unseen after the first look), so the frames drift with odometry: 9 cm along
#: the leaf towards the latch-side jamb and 3.4 cm too deep by the grasp.
EPISODE_405 = {
    "index": 405,
    "door": {
        "width": 0.9965874090952804,
        "hinge": "left",
        "opening": "pull",
        "handle_height": 1.013272127491667,
        "unlatch_angle": 1.1440834357369551,
        "handle_type": "knob",
        "handle_backset": 0.09,
        "latch": "unlatched",
    },
    "start": [-1.5915161202068024, -0.8563013114945719, -3.1351738811527743],
    "profile": "fast",
    "noise_pos": 0.008254757683930351,
    "noise_ang": 0.0017140414507313363,
    "odometry_noise": True,
    "seed": 405,
}
#: Soak episode 132: a 0.87 m latched knob push door (hinge right) held while the base drove.
EPISODE_132 = {
    "index": 132,
    "door": {
        "width": 0.8719281894077064,
        "handle_height": 1.0013615455520086,
        "unlatch_angle": 0.731133155369851,
        "handle_type": "knob",
        "handle_backset": 0.09,
    },
    "start": [-1.852292885741969, -0.8839974847412149, -3.0460885434192777],
    "profile": "fast",
    "noise_pos": 0.005068934562894211,
    "noise_ang": 0.016340449376227854,
    "odometry_noise": False,
    "seed": 132,
}


def _run(spec: dict[str, object]):  # type: ignore[no-untyped-def]
    s = EpisodeSpec.from_dict(spec)
    return open_door(
        s.door_spec(),
        start=s.start,
        profile=s.profile,
        noise=(s.noise_pos, s.noise_ang),
        odometry_noise=s.odometry_noise,
        seed=s.seed,
    )


def test_a_knob_far_from_drifted_frames_is_not_searched_for_in_the_jamb() -> None:
    # Before: the search went 2 cm deeper each attempt at the approach's pace, pressed the
    # fingertips on the jamb's face (73 N), took the jamb for the knob (the fingers held
    # apart) and squeezed, centred and slid on it for 3000 steps (144 N), then
    # `the grasp did not verify (after 3 retries)`.
    res = _run(EPISODE_405)
    assert res.max_frame_contact_N <= 50.0
    assert res.status == "FAILURE"
    assert "grasping: knob by touch" in res.reason
    assert "the knob is not where the frames put it" in res.reason, res.reason
    assert res.retries <= 2  # named as soon as the search has nowhere left to go


def test_letting_go_of_a_held_knob_keeps_the_fingers_off_the_jamb() -> None:
    # On 45eedd1 the fingers opened in full with the wrist rolled by the knob's turn, and the
    # latch-side finger's outer side grazed the jamb beside the knob (16.2 N for 30 ms). Since
    # c867c87 (the hold ends 0.08 s sooner) this episode stays clear even opening in full:
    # `test_the_release_gap` pins the narrower opening itself.
    res = _run(EPISODE_132)
    assert res.status == "SUCCESS", res.reason
    assert res.strategy == "push_hold"
    assert res.max_frame_contact_N < 5.0


def _ctx(grip_along: float, gap: float) -> SimpleNamespace:
    T = pin.SE3(np.eye(3), np.array([0.0, grip_along, 0.0]))
    return SimpleNamespace(
        tree=SimpleNamespace(lookup_transform=lambda parent, child: T),
        backend=SimpleNamespace(gripper_state=lambda side: SimpleNamespace(gap=gap)),
        side="left",
    )


@pytest.mark.parametrize(
    ("grip_along", "gap", "want"),
    [
        (0.0, 0.042, 0.042 + KNOB_RELEASE),  # a knob: just clear of it
        (0.0, 0.07, FULL_OPEN),  # never wider than the fingers open
        (0.10, 0.02, FULL_OPEN),  # a lever: the hand slides off its bar, open in full
    ],
)
def test_the_release_gap(grip_along: float, gap: float, want: float) -> None:
    assert release_gap(_ctx(grip_along, gap)) == pytest.approx(want)  # type: ignore[arg-type]
