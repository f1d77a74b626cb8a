"""Which strategy opens which door: `dooropen.opener.kinds.select_strategy`."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from dooropen import DoorSpec
from dooropen.messages import DoorDescription, LatchState, PushPull, RotDir
from dooropen.opener import OpenerConfig
from dooropen.opener.frame_guard import CLEARANCES
from dooropen.opener.hold_reach import HandleSeen, hold_problem, jamb_clearance
from dooropen.opener.kinds import HOLD_MIN_WIDTH, select_strategy


def _desc(width: float, latch: LatchState = LatchState.LATCHED) -> DoorDescription:
    return DoorDescription(width, 2.0, latch, 0.5, RotDir.COUNTERCLOCKWISE, PushPull.PUSH)


@pytest.mark.parametrize("width", [0.75, 0.78, HOLD_MIN_WIDTH - 0.005])
def test_narrow_doorways_release_first_even_when_hold_is_asked(width: float) -> None:
    # Held, the arm beside the base met the latch-side wall at 630-770 N on 0.75-0.78 m.
    hold = dataclasses.replace(OpenerConfig(), hold_handle=True)
    assert select_strategy(_desc(width), hold).name == "push_lever"
    close = dataclasses.replace(hold, close_behind=True)
    assert select_strategy(_desc(width), close).name == "push_lever+close"


@pytest.mark.parametrize("width", [HOLD_MIN_WIDTH, 0.9, 1.2])
def test_wide_enough_doorways_keep_the_hand_on_the_handle_by_default(width: float) -> None:
    assert select_strategy(_desc(width), OpenerConfig()).name == "push_hold"  # the default
    release = dataclasses.replace(OpenerConfig(), hold_handle=False)  # `--push release`
    assert select_strategy(_desc(width), release).name == "push_lever"
    assert select_strategy(_desc(width, LatchState.UNLATCHED), OpenerConfig()).name == "push_ajar"


def _seen(spec: DoorSpec) -> tuple[DoorDescription, HandleSeen]:
    g = spec.geometry
    return spec.description(), HandleSeen(g.T_hinge_handle_axis, g.grip_offset)


@pytest.mark.parametrize(
    ("spec", "held"),
    [
        (DoorSpec(), True),  # a lever: its grip 8.5 cm nearer the hinge than its axis
        (DoorSpec(hinge="left", width=0.8), True),
        (DoorSpec(handle_type="knob", handle_backset=0.09), True),  # the matrix' knobs
        (DoorSpec(handle_type="knob", handle_backset=0.09, width=1.2, hinge="left"), True),
        (DoorSpec(handle_type="knob"), False),  # DoorSpec's 6.5 cm backset
        (DoorSpec(handle_type="knob", handle_backset=0.07, hinge="left"), False),
        # turned 1.35 rad the lever's grip swings 5 cm toward the latch edge: held it put a
        # finger on the jamb at 351 N (episode.py's `fast` variant door, no noise); turned
        # 1.15 rad held, 0 N
        (DoorSpec(unlatch_angle=1.2), False),
        (DoorSpec(unlatch_angle=1.0), True),
    ],
)
def test_the_hand_is_kept_only_on_handles_it_holds_clear_of_the_latch_side_jamb(
    spec: DoorSpec, held: bool
) -> None:
    d, seen = _seen(spec)
    clearance = jamb_clearance(d, seen.T_doors_handle_axis, seen.grip_offset, 0.5)
    assert (clearance >= CLEARANCES[0]) is held, clearance
    name = select_strategy(d, OpenerConfig(), seen).name
    assert name == ("push_hold" if held else "push_lever")
    why = hold_problem(d, seen, OpenerConfig().hold_angle)
    assert (why is None) is held
    if not held:
        assert "of the latch-side jamb" in str(why) and "frame guard keeps 1 cm" in str(why)


def test_the_held_hand_reaches_farther_toward_the_jamb_the_smaller_the_backset() -> None:
    # Geometry, not a table: the clearance falls by the backset lost, the hand's reach fixed.
    gaps = []
    for backset in (0.06, 0.08, 0.10, 0.12):
        d, seen = _seen(DoorSpec(handle_type="knob", handle_backset=backset))
        gaps.append(jamb_clearance(d, seen.T_doors_handle_axis, seen.grip_offset, 0.5))
    steps = np.diff(gaps)
    assert np.all(steps > 0) and np.allclose(steps, 0.02, atol=0.004), gaps


def test_a_pull_doorway_too_narrow_for_the_leaf_beside_the_base_is_refused_before_moving() -> None:
    from dooropen.opener.kinds import unsupported

    def pull(width: float) -> DoorDescription:
        return DoorDescription(
            width, 2.0, LatchState.LATCHED, 0.5, RotDir.COUNTERCLOCKWISE, PushPull.PULL
        )

    (why,) = unsupported(pull(0.76), OpenerConfig())
    assert "0.76 m pull doorway leaves no room for the leaf" in why and "more than 0.78 m" in why
    assert unsupported(pull(0.8), OpenerConfig()) == []
    assert unsupported(_desc(0.76), OpenerConfig()) == []  # a push door passes beside no leaf
    assert unsupported(pull(0.76), dataclasses.replace(OpenerConfig(), pull_prop=False)) == []


def test_after_a_hold_cut_short_the_arm_comes_forward_as_after_releasing_first(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    from types import SimpleNamespace

    from dooropen.opener import leaf, push_hold, through

    calls: list[str] = []
    monkeypatch.setattr(leaf, "arm_forward_released", lambda ctx, dl: calls.append("capped"))
    monkeypatch.setattr(through, "arm_forward", lambda ctx, dl: calls.append("full"))
    push_hold.arm_forward_held(SimpleNamespace(rolling=None), 1.0)  # type: ignore[arg-type]
    push_hold.arm_forward_held(SimpleNamespace(rolling=object()), 1.0)  # type: ignore[arg-type]
    assert calls == ["capped", "full"]
