"""End to end: knob pull doors of the coverage matrix beyond its 5 episodes a cell (strict success).

`benchmarks/matrix.py --only 'pull/*/knob/*' --n 20` (episodes 0-19) lost three left-hinged
unlatched knob pull doors (`fast`, σ 1 cm / 0.02 rad), each for a cause the robot could sense:

- seeds 23013 (closer) and 22005: the frames put the knob 22-23 mm along the pads from where it
  was, so the pads closed on its round flank (a 32-35 mm chord); the slide along the pads
  towards the knob wedged there (the hand went 1-5 mm of a 6.5 cm slide) and every attempt
  did the same until the grasp gave up. Now a slide whose hand lags its goal by most of the
  way steps over the flank by the pads' length and slides on (`knob_slide`);
- seed 22013 (a 1.19 m leaf, the frames 0.087 rad off in heading): the hinge estimate 113 mm
  off along the handle's arc, and the swing's fit on the true hinge was refused beyond 0.1 m;
  carried about the wrong hinge, the edge slipped out of the hand at 4.0 s of the 4.2 s swing.
  Now a fit within 0.15 m is taken (`carry.FIT_NEAR`).
"""

from __future__ import annotations

import pytest
from tests._matrix import assert_passed, matrix_door

from dooropen import open_door
from dooropen.opener.knob_slide import STALL_FROM, STALL_SHARE, wedged

#: seed -> (width [m], handle height [m], closer [N·m/rad], start pose): `matrix.episode`'s.
EPISODES = {
    23013: (0.996, 1.001, 5.0, (-1.8, 0.35, 0.0)),
    22005: (0.889, 1.083, 0.0, (-1.8, 0.35, 0.0)),
    22013: (1.186, 1.005, 0.0, (-2.4, -1.0, -2.4)),
}


def test_a_slide_is_wedged_only_when_the_hand_stays_behind_most_of_the_way() -> None:
    assert wedged(0.041, 0.004)  # seed 23013: 4 mm of 4.1 cm
    assert not wedged(0.04, 0.019)  # seed 23003: rode up the flank onto the knob's top
    assert not wedged(0.039, 0.0)  # too early to tell: sliding freely the hand lags 1.4-1.7 cm
    assert not wedged(STALL_FROM + 0.01, STALL_SHARE * (STALL_FROM + 0.01))


@pytest.mark.parametrize("seed", sorted(EPISODES))
def test_a_left_knob_pull_door_beyond_the_matrix_episodes_opens(seed: int) -> None:
    width, height, closer, start = EPISODES[seed]
    door = matrix_door(width, height, "left", "pull", "knob", "unlatched", closer)
    res = open_door(door, start=start, profile="fast", noise=(0.01, 0.02), seed=seed)
    assert_passed(res)
    names = [s["name"] for s in res.states]
    assert names.count("grasping") == 1  # the knob held at the first attempt
