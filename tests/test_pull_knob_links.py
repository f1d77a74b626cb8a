"""A knob too deep between the fingers, on their inner links: the depth found by touch.

`benchmarks/matrix.py --only 'pull/*' --first 5` (episodes 5-9 of each cell, σ 1 cm / 0.02 rad,
`thesis`) lost seed 21006 (`pull/left/knob/latched/closer5`, a 1.19 m leaf) and took four
grasps of seed 29006 (`pull/right/knob/latched/closer5`). On a pull door the marker is unseen
at the grasp and the frames drift (so it was until the twentieth session, which found the
detector took that marker for facing away; the episodes replay those conditions with
`faults.MarkerOccluded`, the marker unseen after the first look); the fingers first closed with
the knob 11 mm (21006) and 22 mm (29006) deeper than a grasp holds it (the ground truth), its
front face on the fingers' inner links, which are 55 mm tall along the pads (the pads 22 mm)
and held the fingers 39-45 mm apart: pads 0 / 0 N. Sliding back along the fingers, the gap fell
3 mm as the face came off the links 9-12 mm back; that was taken for the fingertips passing the
face, and the hand went 17-20 mm deeper, onto the links for good, at every attempt (21006: the
knob also 24 mm off the pads' middle along them, so the slides along the pads rode the links
and never felt its sides). Past the face the fingers close on nothing (the gap 20-22 mm at the
fall, 0 mm 0.02 s later); off the links they still hold a knob's size. Now the fall off the
links is told apart (`knob_depth.off_links`): 21006's hand stays there and the slides along the
pads then centre it; 29006's, centred already, slides on to the face. Both held at the first
grasp.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest
from tests._matrix import assert_passed, matrix_door

from dooropen import open_door
from dooropen.faults import MarkerOccluded
from dooropen.opener.knob import MIN_KNOB
from dooropen.opener.knob_depth import LINKS_WAIT, off_links

#: seed -> (hinge, width [m], handle height [m], start pose): `matrix.episode`'s.
EPISODES = {
    21006: ("left", 1.188, 1.01, (-2.4, -1.0, -2.4)),
    29006: ("right", 0.988, 1.094, (-2.4, 1.0, 0.7)),
}


class _Fingers:
    """The fingers' gap [m] after each step, a stopped hand's servo, the time [s]."""

    def __init__(self, gaps: list[float]) -> None:
        self.gaps, self.time, self.timestep = gaps, 0.0, 0.002
        self.commands: list[pin.SE3] = []

    def gripper_state(self, side: str) -> SimpleNamespace:
        return SimpleNamespace(gap=self.gaps[0])

    def step(self, n: int) -> None:
        self.time += n * self.timestep
        if len(self.gaps) > 1:
            self.gaps.pop(0)

    def commanded_pose(self) -> pin.SE3:
        return pin.SE3(np.eye(3), np.array([0.5, 0.0, 1.0]))

    def measured_pose(self) -> pin.SE3:
        return pin.SE3(np.eye(3), np.array([0.49, 0.0, 1.0]))

    def command(self, T: pin.SE3) -> None:
        self.commands.append(T)


def _off(gaps: list[float]) -> tuple[bool, _Fingers]:
    f = _Fingers(gaps)
    ctx = SimpleNamespace(backend=f, side="r")
    return off_links(ctx, f, 100.0, MIN_KNOB), f  # type: ignore[arg-type]


def test_past_the_face_the_fingers_already_close_on_nothing() -> None:
    off, f = _off([0.0199, -0.0056])  # seed 21000's fall
    assert not off and f.time == 0.0 and not f.commands  # no time spent, the hand untouched


def test_off_the_links_the_fingers_still_hold_a_knobs_size() -> None:
    off, f = _off([0.0351, 0.0344, 0.0343])  # seed 21006's fall
    assert off and f.time >= LINKS_WAIT
    assert np.allclose(f.commands[0].translation, [0.49, 0.0, 1.0])  # stopped where it is


def test_a_slower_fall_past_the_face_is_still_the_face() -> None:
    off, f = _off([MIN_KNOB + 0.002, MIN_KNOB - 0.005])
    assert not off and f.time < LINKS_WAIT


@pytest.mark.parametrize("seed", sorted(EPISODES))
def test_a_knob_on_the_inner_links_is_held_at_the_first_grasp(seed: int) -> None:
    hinge, width, height, start = EPISODES[seed]
    door = matrix_door(width, height, hinge, "pull", "knob", "latched", 5.0)
    res = open_door(
        door,
        start=start,
        profile="thesis",
        noise=(0.01, 0.02),
        seed=seed,
        inject=MarkerOccluded(),
    )
    assert_passed(res)
    names = [s["name"] for s in res.states]
    assert names.count("grasping") == 1 and res.retries == 0
