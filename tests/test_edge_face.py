"""End to end: pull doors of the one-process soak whose fingertip met the leaf's edge face.

Episodes 63 and 161 of `benchmarks/reliability.py`'s soak (`soak_jobs(200, 11)`: its door,
start pose, perception and odometry noise, seed), with the edge arm setting off for the gap
during the pull (`hook_ahead`). The frames' across error at the latch edge (33 mm: the
odometry drifted since the look, and the felt hinge shifts the frames without turning them)
is more than the 25 mm the 9 cm opening leaves each side of the 4 cm leaf, so the line onto
the edge put one fingertip on the edge face (the fingers did not close: gap 92 mm, one pad
119-130 N). Squeezed, the tip slid off the face's corner: in 63 both fingers closed beside the
leaf, 40 mm in front of its face, and three corrections deeper never met it; in 161 both tips
closed on the edge face. (Without `hook_ahead` the same stop on 63 ended round the corner by
luck.) Now the hand is not squeezed there: it backs off, moves across towards that finger by
half the opening less half the leaf, comes in deeper and closes gently
(`edge_grip.on_edge_face`), and the edge is held.
"""

from __future__ import annotations

import logging
from typing import Any

import pytest
from tests._matrix import assert_passed

from dooropen import open_door
from dooropen.faults import MarkerOccluded
from dooropen.sweeps.spec import EpisodeSpec

SPECS: dict[int, dict[str, Any]] = {
    63: {
        "index": 63,
        "door": {
            "width": 0.9552118036107788,
            "hinge": "left",
            "opening": "pull",
            "handle_height": 1.019637102762398,
            "unlatch_angle": 0.9819490782141087,
        },
        "start": [-2.0959785731326908, -0.3119393407330372, 0.6746488273073283],
        "profile": "fast",
        "noise_pos": 0.004143846642083219,
        "noise_ang": 0.0062252353055418635,
        "odometry_noise": True,
        "seed": 63,
    },
    161: {
        "index": 161,
        "door": {
            "width": 0.8556145186294628,
            "opening": "pull",
            "handle_height": 0.9324862848964525,
            "unlatch_angle": 0.7380010013752052,
        },
        "start": [-2.0415805405534138, 0.6912998279432147, -0.480625400001609],
        "profile": "fast",
        "noise_pos": 0.0012530498050575289,
        "noise_ang": 0.013310831144615145,
        "odometry_noise": True,
        "seed": 161,
    },
}


@pytest.mark.parametrize("index", sorted(SPECS))
def test_a_fingertip_on_the_edge_face_moves_across_and_takes_the_edge(
    index: int, caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        # Found while no look after the first saw a pull door's marker: the same drift.
        kwargs = EpisodeSpec.from_dict(SPECS[index]).open_door_kwargs()
        res = open_door(**kwargs, inject=MarkerOccluded())
    assert_passed(res)
    messages = caplog.messages
    assert any("came during the pull" in m for m in messages)
    assert any("a fingertip on the edge face" in m for m in messages)
