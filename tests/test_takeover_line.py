"""End to end: the arm taking a pull door's edge over comes from nearer the edge.

The handle arm sets off for the take-over during the swing (`takeover`) to a pre-hook pose
`spring.TAKE_OUT` beyond the edge (`pull.HOOK_OUT`, 0.12 m, before) and comes onto the edge
along a line at `hooking_edge`'s speed, while the other hand still holds the leaf and the base
stands. A coverage-matrix door (`benchmarks/matrix.py`: pull/left/lever/latched/noclose,
episode 1, seed 16001, `fast`, perception noise) stood 1.34 s in `handing_over` before.
"""

from __future__ import annotations

from typing import Any

import pytest

from dooropen import DoorSpec, open_door
from dooropen.opener import pull, spring

SEED = 16001
#: The matrix's door and start pose of that episode (`matrix.episode`'s draws for the seed).
DOOR = DoorSpec(
    width=0.886,
    handle_height=1.088,
    hinge="left",
    opening="pull",
    handle_type="lever",
    latch="latched",
    closing_spring=0.0,
)
START = (-1.2, 1.0, 0.0)


def test_the_take_over_comes_onto_the_edge_from_nearer(monkeypatch: pytest.MonkeyPatch) -> None:
    lines: list[float] = []
    came = spring._came_ahead

    def spy(*args: Any, **kwargs: Any) -> Any:
        out = came(*args, **kwargs)
        if out is not None:
            lines.append(out[2])
        return out

    monkeypatch.setattr(spring, "_came_ahead", spy)
    res = open_door(DOOR, start=START, profile="fast", noise=(0.01, 0.02), seed=SEED)
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
    assert len(lines) == 1  # the arm came during the swing, onto the edge along a line
    assert lines[0] <= spring.TAKE_OUT + spring.AHEAD_OFF
    assert lines[0] < pull.HOOK_OUT
    (over,) = [s for s in res.states if s["name"] == "handing_over"]
    assert over["t_end_s"] - over["t_start_s"] < 1.25  # 1.34 s from HOOK_OUT
