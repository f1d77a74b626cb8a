"""Knob grasps beside the door frame: a search deeper than the frames feels its way and stops
on what is not the knob; letting go of a held knob beside the jamb stays off it."""

from __future__ import annotations

import math

from dooropen import DoorSpec, open_door
from dooropen.faults import MarkerOccluded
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
    # The pull door's episode was found while no look after the first saw its marker.
    pull = s.door_spec().opening == "pull"
    return open_door(**s.open_door_kwargs(), inject=MarkerOccluded() if pull else None)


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
    # c867c87 (the hold foreseen, ending 0.08 s sooner) the hand lets go clear of it. Centred
    # on the knob within a millimetre (one slide, `knob_sweep`) the hand pushing the leaf
    # ajar, the base standing, came 9.7 mm from the perceived jamb and the frame guard stopped
    # it (FAILURE); held `knob.ASIDE` towards the hinge, 12.4 mm.
    res = _run(EPISODE_132)
    assert res.status == "SUCCESS", res.reason
    assert res.strategy == "push_hold"
    assert res.max_frame_contact_N < 5.0


def test_a_knob_let_go_after_a_hold_cut_short_does_not_catch_the_fingers() -> None:
    # The coverage matrix's push/right/knob/latched/noclose seed 12001 (`fast`): the hold is
    # foreseen to come within 1 cm of the frame, the base stands, the hand pushes the leaf
    # ajar and lets go. With the fingers opened only 2 cm wider than the knob (e851c86) they
    # caught it as the arm came forward: the wrist's safety stop at 710 N in driving_through.
    # (Held `knob.ASIDE` towards the hinge, this hold is driven now; episode 132's still
    # stands and lets go, above.)
    door = DoorSpec(
        width=0.943, handle_height=1.017, hinge="right", handle_type="knob", handle_backset=0.09
    )
    res = open_door(
        door, start=(-2.4, 0.35, math.pi), profile="fast", noise=(0.01, 0.02), seed=12001
    )
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
