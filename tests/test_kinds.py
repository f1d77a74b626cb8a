"""Which strategy opens which door: `dooropen.opener.kinds.select_strategy`."""

from __future__ import annotations

import dataclasses

import pytest

from dooropen.messages import DoorDescription, LatchState, PushPull, RotDir
from dooropen.opener import OpenerConfig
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
def test_wide_enough_doorways_keep_the_hand_on_the_handle_when_asked(width: float) -> None:
    hold = dataclasses.replace(OpenerConfig(), hold_handle=True)
    assert select_strategy(_desc(width), hold).name == "push_hold"
    assert select_strategy(_desc(width), OpenerConfig()).name == "push_lever"  # the default
    assert select_strategy(_desc(width, LatchState.UNLATCHED), hold).name == "push_ajar"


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
