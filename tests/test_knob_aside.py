"""A knob held off the pads' middle towards the hinge (`knob.ASIDE`), and the hand turned
about the knob's axis while it holds it (`hold.drive_holding`), not about the tool frame."""

from __future__ import annotations

import logging
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from dooropen import DoorSpec, open_door
from dooropen.messages import PushPull
from dooropen.opener import hold
from dooropen.opener.knob import ASIDE, aside


def _ctx(hinge_right: bool, yaw: float = 0.0) -> SimpleNamespace:
    """What `aside` asks of the opener's context: `doors` in base_footprint, the hinge side."""
    T_bd = pin.SE3(pin.utils.rotate("z", yaw), np.array([0.6, 0.1, 0.0]))
    return SimpleNamespace(
        T_base=lambda frame: T_bd,
        hinge_right=lambda: hinge_right,
        description=SimpleNamespace(push_pull=PushPull.PUSH),
    )


@pytest.mark.parametrize("yaw", [0.0, 0.3, -2.8])
def test_the_hand_is_held_aside_towards_the_hinge(yaw: float) -> None:
    # `doors` y points from the doorway's hinge side to the latch side for a right hinge
    # (the latch side's y is +1 there, -1 for a left hinge): the hand goes the other way.
    y = pin.utils.rotate("z", yaw)[:, 1]
    for hinge_right, latch in ((True, y), (False, -y)):
        ctx = _ctx(hinge_right, yaw)
        assert aside(ctx, latch) == -ASIDE  # type: ignore[arg-type]
        assert aside(ctx, -latch) == ASIDE  # type: ignore[arg-type]
        ctx.description = SimpleNamespace(push_pull=PushPull.PULL)  # a pull door: centred
        assert aside(ctx, latch) == 0.0  # type: ignore[arg-type]


def test_the_tool_frame_is_known_from_the_knobs_axis(monkeypatch: pytest.MonkeyPatch) -> None:
    R = pin.utils.rotate("x", 0.7) @ pin.utils.rotate("z", 0.4)
    tool = pin.SE3(R, np.array([0.5, -0.2, 1.0]))
    ctx = SimpleNamespace(handle_axis_point=tool.translation - R @ np.array([0.0, 0.0, ASIDE]))
    monkeypatch.setattr(hold.handle, "is_knob", lambda c: True)
    got = hold._tool_from_axis(ctx, tool)  # type: ignore[arg-type]
    assert got == pytest.approx(np.array([0.0, 0.0, ASIDE]), abs=1e-12)
    # A lever's fitted axis (`turn`) is not where the fingers hold it: the tool frame is.
    monkeypatch.setattr(hold.handle, "is_knob", lambda c: False)
    assert not np.any(hold._tool_from_axis(ctx, tool))  # type: ignore[arg-type]


def test_a_knob_held_aside_is_not_lost_as_the_hand_turns_it_back(
    caplog: pytest.LogCaptureFixture,
) -> None:
    # The coverage matrix's push/left/knob/latched/closer5 seed 5001 (`fast`, held): with the
    # hand turned about the tool frame, 4-6 mm beside the knob's axis, turning the knob back
    # over the hold pressed it into one pad and off the other (66 / 0 N, lost at 0.18 rad,
    # the hinge estimated 8.8 cm off from the hand's skewed path; 1.8 s slower).
    door = DoorSpec(
        width=0.893,
        handle_height=1.054,
        hinge="left",
        handle_type="knob",
        handle_backset=0.09,
        closing_spring=5.0,
    )
    with caplog.at_level(logging.INFO, logger="dooropen.opener.hold"):
        res = open_door(
            door, start=(-2.4, -1.0, -2.4), profile="fast", noise=(0.01, 0.02), seed=5001
        )
    assert res.status == "SUCCESS", res.reason
    assert res.strategy == "push_hold"
    assert res.max_frame_contact_N <= 50.0
    assert not [m for m in caplog.messages if "lost it" in m], caplog.messages
    assert [m for m in caplog.messages if "held the handle" in m]
    assert res.time_from_optimal_s is not None and res.time_from_optimal_s < 8.0
