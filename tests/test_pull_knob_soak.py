"""End to end: the soaks' knob pull doors whose frames had drifted by the grasp (strict success).

Found while the detector never saw a pull door's marker after the first look (fixed in the
twentieth session, `DoorDetector.visibility`), so by the grasp the frames had drifted with
odometry by 2-8 cm. Three episodes of the fresh-process soak
(`benchmarks/reliability.py`'s `soak_jobs(200, 13)`: knob pull doors, perception noise,
`fast`) that failed before the robot used what it sensed:

- 3: the frames 21 mm off across the fingers; one open fingertip came down on the knob's rim
  (one pad 160 N) and stopped the approach short, three times over; now the next attempt goes
  across the fingers towards that fingertip (`knob_approach.ACROSS`);
- 125: the knob 3 cm deeper between the open fingers than the frames put it, its face on the
  palm (14 N along the fingers, no pad pressed), and 27 mm off along the pads: drawn back 2 cm
  it lay on the fingers' inner links and the grasp never verified (pads 0 / 0 N); now the hand
  draws back past the palm's reach (`knob_approach.PALM_BACK`) and the slides centre it;
- 86: the knob held centred, one pad read 0 N at one of the pull's checks while the pull
  turned it back (the gap 0.4 mm less), and the leaf counted as lost; now a knob still
  between the fingers at the gap they closed to, a pad pressing, is held (`pull.knob_held`).

And one of the one-process soak (`soak_jobs(200, 11)`), 102: the knob 63 mm off along the
pads; the search 2.5 cm along them closed the fingers' links on its side (31 mm, pads 0 / 0 N),
and four grasps never held it; now a step further along the pads puts it on them (`knob_pads`)
and the first grasp holds it. It was then lost in `handing_over`: the frames' knob 64 mm
from where the hand held it, the hinge from the handle in the hand (`pull.felt_hinge`) turned
that error with the knob's 1.2 rad turn and left the hinge 48 mm off along the leaf, so the
edge hand took the edge with its pads' ends at its corner (28 mm further out than planned),
the leaf slipped out of the pads as the swing began, the fingertips hooked its corner through
the swing, and the leaf's angle felt through them put the other hand 57 mm across the leaf,
onto its face; now a knob's turn moves nothing in that estimate and the episode succeeds.
"""

from __future__ import annotations

from typing import Any

import pytest

from dooropen import open_door
from dooropen.faults import MarkerOccluded
from dooropen.sweeps.spec import EpisodeSpec

SPECS: dict[int, dict[str, Any]] = {
    3: {
        "index": 3,
        "door": {
            "width": 1.0854639117944265,
            "hinge": "left",
            "opening": "pull",
            "handle_height": 0.9911565920158532,
            "unlatch_angle": 1.0128560267930236,
            "handle_type": "knob",
            "handle_backset": 0.09,
            "closing_spring": 5.0,
        },
        "start": [-2.2503344000329064, 0.1882437984672195, 1.5515473146148944],
        "profile": "fast",
        "noise_pos": 0.0074414682883326925,
        "noise_ang": 0.011031348025276897,
        "odometry_noise": False,
        "seed": 3,
    },
    86: {
        "index": 86,
        "door": {
            "width": 0.977953919294713,
            "opening": "pull",
            "handle_height": 0.9624335739136402,
            "unlatch_angle": 1.1959057534265072,
            "handle_type": "knob",
            "handle_backset": 0.09,
        },
        "start": [-1.527507376867451, -0.06293838849437017, -0.9325524454421878],
        "profile": "fast",
        "noise_pos": 0.001242648066992491,
        "noise_ang": 0.012783248683965154,
        "odometry_noise": False,
        "seed": 86,
    },
    125: {
        "index": 125,
        "door": {
            "width": 1.0238660545948344,
            "hinge": "left",
            "opening": "pull",
            "handle_height": 0.9668120200098987,
            "unlatch_angle": 1.0613067694826728,
            "handle_type": "knob",
            "handle_backset": 0.09,
            "closing_spring": 5.0,
        },
        "start": [-1.8684996172905888, -0.008051310087814234, -0.7446190177093102],
        "profile": "fast",
        "noise_pos": 0.003910976565799201,
        "noise_ang": 0.018267981047008348,
        "odometry_noise": True,
        "seed": 125,
    },
}


SPEC_SOAK_102: dict[str, Any] = {
    "index": 102,
    "door": {
        "width": 0.9552784844069471,
        "hinge": "left",
        "opening": "pull",
        "handle_height": 0.9250866184727294,
        "unlatch_angle": 1.0531102525444145,
        "handle_type": "knob",
        "handle_backset": 0.09,
        "closing_spring": 5.0,
    },
    "start": [-1.2395293333454707, -0.8794151036122074, -2.647749953728807],
    "profile": "fast",
    "noise_pos": 0.006201355386522062,
    "noise_ang": 0.0051441761840029555,
    "odometry_noise": True,
    "seed": 102,
}


@pytest.mark.parametrize("index", sorted(SPECS))
def test_a_drifted_knob_pull_door_is_grasped_and_opened(index: int) -> None:
    res = open_door(
        **EpisodeSpec.from_dict(SPECS[index]).open_door_kwargs(), inject=MarkerOccluded()
    )
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    names = [s["name"] for s in res.states]
    assert names.count("grasping") <= 2  # held at the first or second attempt
    assert "pulling_door" in names and "swinging_door" in names


def test_a_knob_on_the_fingers_links_is_stepped_onto_the_pads_and_held() -> None:
    res = open_door(
        **EpisodeSpec.from_dict(SPEC_SOAK_102).open_door_kwargs(), inject=MarkerOccluded()
    )
    assert "grasping" not in res.reason, res.reason
    assert res.max_frame_contact_N <= 50.0
    names = [s["name"] for s in res.states]
    assert names.count("grasping") == 1  # held at the first attempt
    assert "turning_handle" in names and "pulling_door" in names
    assert res.latch_released


def test_a_turned_knob_leaves_the_hinge_estimate_where_the_hand_felt_it() -> None:
    res = open_door(
        **EpisodeSpec.from_dict(SPEC_SOAK_102).open_door_kwargs(), inject=MarkerOccluded()
    )
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    names = [s["name"] for s in res.states]
    assert names.count("hooking_edge") == 1 and names.count("handing_over") == 1
