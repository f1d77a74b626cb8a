"""End to end: the hand taking the leaf's edge over at the swing's end closes without striking it.

At the swing's end of a pull door the other hand takes the leaf's edge over (`spring.
hand_over_edge`) while the edge hand still holds it, so the leaf cannot give way, as when the
edge hand first closes on it beside the held handle (`tests/test_edge_close.py`). Closed at
once with the full squeeze (60 N), the nearer finger met the leaf's face and the tendon drove
the other into the far face: the largest robot-on-leaf contact of 10 of the coverage matrix's
80 pull episodes was that close, 700-820 N for a few milliseconds (and 2.1 kN in fresh-soak
episode 186 with the swing's straighter base path). The take-over now closes like the first
grasp of the edge (`pull.close_on_edge(..., gently=True)`: `pull.CLOSE_GENTLY` until the
fingers stop, then the squeeze).
"""

from __future__ import annotations

import math
from typing import Any

import pytest

from dooropen import DoorSpec, open_door

#: Coverage-matrix episodes (`benchmarks/matrix.py`, seed 1000 k + i) whose largest leaf
#: contact was the take-over's close: 745 N (18001) and 765 N (28001) closed at once.
EPISODES: dict[str, dict[str, Any]] = {
    "18001-lever-left-ajar": {
        "door": DoorSpec(
            width=0.946, handle_height=0.914, hinge="left", opening="pull", latch="unlatched"
        ),
        "start": (-1.8, -1.0, -math.pi / 2),
        "seed": 18001,
    },
    "28001-knob-right-latched": {
        "door": DoorSpec(
            width=0.859,
            handle_height=1.016,
            hinge="right",
            opening="pull",
            handle_type="knob",
            handle_backset=0.09,
        ),
        "start": (-1.2, 0.35, -2.4),
        "seed": 28001,
    },
}


@pytest.mark.parametrize("name", sorted(EPISODES))
def test_the_take_over_closes_on_the_held_leaf_without_striking_it(name: str) -> None:
    ep = EPISODES[name]
    res = open_door(
        ep["door"], start=ep["start"], profile="fast", noise=(0.01, 0.02), seed=ep["seed"]
    )
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    windows = [
        (st["t_start_s"], st["t_end_s"]) for st in res.states if st["name"] == "handing_over"
    ]
    assert windows, "no take-over at the swing's end"
    t = res.max_leaf_contact_t_s
    in_take_over = t is not None and any(a <= t <= b for a, b in windows)
    # Whatever the episode's largest leaf contact is, it is not a strike of the take-over
    # hand: either it happened elsewhere, or it is well below the 700-820 N of a strike.
    assert not in_take_over or res.max_leaf_contact_N < 400.0, (
        res.max_leaf_contact_N,
        res.max_leaf_contact_part,
        t,
        windows,
    )
