"""Which strategy opens which kind of door.

`select_strategy` maps a valid door description to the strategy that opens it, or names what
is not supported; the machine answers that with `FAILURE: unsupported: …` before anything
moves.
"""

from __future__ import annotations

from dooropen.messages import DoorDescription, LatchState, PushPull
from dooropen.opener.push_ajar import PUSH_AJAR
from dooropen.opener.push_lever import PUSH_LEVER
from dooropen.opener.strategy import Strategy

__all__ = ["DEFAULT_STRATEGY", "STRATEGIES", "select_strategy", "unsupported"]

#: Every strategy, by name (each has its diagram in docs/state-machine.md).
STRATEGIES: dict[str, Strategy] = {s.name: s for s in (PUSH_LEVER, PUSH_AJAR)}
DEFAULT_STRATEGY = PUSH_LEVER


def unsupported(d: DoorDescription) -> list[str]:
    """What about this (valid) door no strategy can do yet (empty if it can be opened)."""
    out = []
    if d.push_pull is PushPull.PULL:
        out.append("pull door")
    if d.latch_state is LatchState.LOCKED:
        out.append("locked door")
    if d.latch_state is LatchState.UNLATCHED and d.push_pull is PushPull.PULL:
        out.append("unlatched pull door")
    return out


def select_strategy(d: DoorDescription) -> Strategy:
    """The strategy for a (valid, supported) door."""
    if d.latch_state is LatchState.UNLATCHED:
        return PUSH_AJAR
    return PUSH_LEVER
