"""End to end: an open fingertip on the knob's face is the knob, beside the fingers.

`benchmarks/matrix.py --only 'pull/*' --first 5` (episodes 5-9 of each cell) lost two
right-hinged unlatched knob pull doors (σ 1 cm / 0.02 rad): the frames put the knob 39 mm off
across the open fingers (the ground truth), so the approach ended with one fingertip's end on
the knob's face, pushing back along the fingers (105 N, seed 30005; 31 N, seed 31008). That
was taken for the leaf or the door frame: the search went no deeper and, nothing between the
fingers, the grasp gave up (`the knob is not where the frames put it`). The wrist tells the
two apart: a push on one fingertip acts 42-44 mm off the fingers' middle, the knob's face on
the palm about on it. Now the next attempt goes `knob_approach.ACROSS` towards that finger
(`knob_approach._push_across`) and the knob is held at the second attempt.
"""

from __future__ import annotations

import pytest
from tests._matrix import assert_passed, matrix_door

from dooropen import open_door
from dooropen.faults import MarkerOccluded

#: seed -> (width [m], handle height [m], closer [N·m/rad], start pose, profile):
#: `matrix.episode`'s for `pull/right/knob/unlatched/*`.
EPISODES = {
    30005: (0.921, 1.096, 0.0, (-2.4, -1.0, -2.4), "fast"),
    31008: (0.978, 1.0, 5.0, (-2.4, 0.35, -1.5707963267948966), "thesis"),
}


@pytest.mark.parametrize("seed", sorted(EPISODES))
def test_a_fingertip_on_the_knobs_face_moves_the_grasp_across(seed: int) -> None:
    width, height, closer, start, profile = EPISODES[seed]
    door = matrix_door(width, height, "right", "pull", "knob", "unlatched", closer)
    # Found while no look after the first saw a pull door's marker: the same frames.
    res = open_door(
        door,
        start=start,
        profile=profile,
        noise=(0.01, 0.02),
        seed=seed,
        inject=MarkerOccluded(),
    )
    assert_passed(res)
    names = [s["name"] for s in res.states]
    assert names.count("grasping") == 2 and res.retries == 1  # on the fingertip, then held
