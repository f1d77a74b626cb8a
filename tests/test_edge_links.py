"""End to end: a pull door's edge taken too deep, wedged between the fingers' proximal links.

The PR2's proximal finger links stand closer together than a leaf is thick. Taken more than
the pads' length deep (the frames' error along the leaf), the edge's corners wedge between
them and they take most of the squeeze: the pads read half of it or less where a grip on
the pads reads all of it, and soon after chatter to a few newtons.

* Coverage matrix episode 24002 (cell 24, pull/right/lever/latched/noclose, `thesis`): the
  edge arm took the edge 23 mm deep (the pads' centre; `pull.EDGE_IN` is 16 mm), the pads
  read 30/28 N of 60 N, then 3/0 N 0.2 s into the swing: `swinging the door: lost the leaf`.
* Fresh soak episode 82 (`reliability.soak_jobs(120, 21)[82]`: an ajar 0.86 m lever pull
  door, `fast`): the take-over hand took the edge 23 mm deep, the pads read 18/12 N, then
  4/0 N: `handing_over: taking the edge over: the hand lost the leaf`.

Now `pull.close_on_edge` reads pads pressing with less than `edge_grip.LINK_SHARE` of the
squeeze, the fingers the leaf's thickness apart, as the edge on the links
(`edge_grip.on_links`), backs off `pull.EDGE_STEP` and closes again: on the pads. Since the
line onto the edge runs at the arm's speed (`edge_grip.onto_edge`: the hand there 0.3-0.6 s
sooner after the pull or the swing, at the same pose within 1.5 mm) the same grasps, as deep,
read as the leaf past the pads, which backs off the same step (the on-links reading itself:
`tests/test_edge_grip.py`).
"""

from __future__ import annotations

import logging

import pytest
from tests._matrix import assert_passed, matrix_door

from dooropen import open_door
from dooropen.sweeps.spec import EpisodeSpec

#: The too-deep grasp's readings that back off `pull.EDGE_STEP` and close again.
BACKS = ("the edge on the proximal links: back", "the leaf past the pads: back")

SOAK_82 = {
    "index": 82,
    "door": {
        "width": 0.8613766032486793,
        "hinge": "left",
        "opening": "pull",
        "handle_height": 1.0162208621169964,
        "unlatch_angle": 0.9300042620275206,
        "latch": "unlatched",
    },
    "start": [-1.4980148166753757, 0.48627632938598764, -0.6407672871707812],
    "profile": "fast",
    "noise_pos": 0.0005436516481020959,
    "noise_ang": 0.019367234957339982,
    "odometry_noise": True,
    "seed": 82,
}


def test_an_edge_on_the_links_is_taken_again_shallower_before_the_swing(
    caplog: pytest.LogCaptureFixture,
) -> None:
    door = matrix_door(0.979, 1.014, "right", "pull", "lever", "latched", 0.0)
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(
            door,
            start=(-1.8, 1.0, 3.141592653589793),
            profile="thesis",
            noise=(0.01, 0.02),
            seed=24002,
        )
    assert_passed(res)
    messages = caplog.messages
    i_back = next(i for i, m in enumerate(messages) if any(b in m for b in BACKS))
    i_swing = next(i for i, m in enumerate(messages) if m.startswith("swinging the door"))
    assert i_back < i_swing  # the edge arm's own grasp, before the leaf is swung
    assert sum(any(b in m for b in BACKS) for m in messages) == 1
    assert res.door_angle_max_rad > 1.2


def test_a_take_over_on_the_links_is_taken_again_shallower(
    caplog: pytest.LogCaptureFixture,
) -> None:
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(**EpisodeSpec.from_dict(SOAK_82).open_door_kwargs())
    assert_passed(res)
    messages = caplog.messages
    i_over = next(i for i, m in enumerate(messages) if m.startswith("the leaf felt at"))
    i_back = next(i for i, m in enumerate(messages) if any(b in m for b in BACKS))
    assert i_over < i_back  # the take-over hand's grasp, the edge hand still holding
    assert sum(any(b in m for b in BACKS) for m in messages) == 1
