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

from dooropen import DoorSpec, OpenerConfig, open_door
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

    closes: list[float] = []
    close = pull.close_on_edge

    def close_spy(ctx: Any, deadline: float, gently: bool = False) -> None:
        closes.append(ctx.backend.time)  # the hand on the edge: it closes
        close(ctx, deadline, gently)

    monkeypatch.setattr(spring, "_came_ahead", spy)
    monkeypatch.setattr(pull, "close_on_edge", close_spy)
    res = open_door(DOOR, start=START, profile="fast", noise=(0.01, 0.02), seed=SEED)
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
    assert len(lines) == 1  # the arm came during the swing, onto the edge along a line
    assert lines[0] <= spring.TAKE_OUT + spring.AHEAD_OFF
    assert lines[0] < pull.HOOK_OUT
    (over,) = [s for s in res.states if s["name"] == "handing_over"]
    # On the edge and closing 0.76 s into the state; along a line from `pull.HOOK_OUT` instead
    # of `spring.TAKE_OUT` it is `contact_time` x (HOOK_OUT - TAKE_OUT) / HOOK_OUT = 0.23 s
    # longer (the whole state lasted 1.34 s from there, the fingers closing at once; they now
    # close gently, `pull.CLOSE_GENTLY`, 0.14 s longer).
    (t_close,) = [t for t in closes if over["t_start_s"] <= t <= over["t_end_s"]]
    cfg = OpenerConfig.for_profile("fast")
    longer = cfg.contact_time * (pull.HOOK_OUT - spring.TAKE_OUT) / pull.HOOK_OUT
    assert t_close - over["t_start_s"] < 0.76 + longer / 2
