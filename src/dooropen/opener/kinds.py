"""Which strategy opens which kind of door.

`select_strategy` maps a valid door description to the strategy that opens it, or names what
is not supported; the machine answers that with `FAILURE: unsupported: …` before anything
moves.
"""

from __future__ import annotations

from dooropen.messages import DoorDescription, LatchState, PushPull
from dooropen.opener.closing import with_close_behind
from dooropen.opener.config import OpenerConfig
from dooropen.opener.pull_ajar import PULL_AJAR
from dooropen.opener.pull_lever import PULL_LEVER
from dooropen.opener.pull_spring import PULL_SPRING, PULL_SPRING_AJAR
from dooropen.opener.push_ajar import PUSH_AJAR
from dooropen.opener.push_hold import PUSH_HOLD
from dooropen.opener.push_lever import PUSH_LEVER
from dooropen.opener.strategy import Strategy

__all__ = ["DEFAULT_STRATEGY", "STRATEGIES", "select_strategy", "unsupported"]

#: Every strategy, by name (each has its diagram in docs/state-machine.md).
STRATEGIES: dict[str, Strategy] = {
    s.name: s
    for s in (
        PUSH_LEVER,
        PUSH_AJAR,
        PULL_LEVER,
        PULL_AJAR,
        PULL_SPRING,
        PULL_SPRING_AJAR,
        PUSH_HOLD,
    )
}
#: The push strategies followed by closing the door behind (`OpenerConfig.close_behind`).
STRATEGIES.update(
    {c.name: c for c in (with_close_behind(s) for s in (PUSH_LEVER, PUSH_AJAR, PUSH_HOLD))}
)
DEFAULT_STRATEGY = PUSH_LEVER


def unsupported(d: DoorDescription, config: OpenerConfig | None = None) -> list[str]:
    """What about this (valid) door no strategy can do yet (empty if it can be opened)."""
    out = []
    if config is not None and config.close_behind and d.push_pull is PushPull.PULL:
        out.append("closing a pull door behind")
    if d.latch_state is LatchState.LOCKED:
        out.append("locked door")
    return out


def select_strategy(d: DoorDescription, config: OpenerConfig | None = None) -> Strategy:
    """The strategy for a (valid, supported) door (`config.hold_handle` picks `push_hold`)."""
    if d.push_pull is PushPull.PULL:
        if config is not None and not config.pull_prop:
            return PULL_AJAR if d.latch_state is LatchState.UNLATCHED else PULL_LEVER
        return PULL_SPRING_AJAR if d.latch_state is LatchState.UNLATCHED else PULL_SPRING
    s = PUSH_LEVER
    if d.latch_state is LatchState.UNLATCHED:
        s = PUSH_AJAR
    elif config is not None and config.hold_handle:
        s = PUSH_HOLD
    if config is not None and config.close_behind:
        s = STRATEGIES[f"{s.name}+close"]
    return s
