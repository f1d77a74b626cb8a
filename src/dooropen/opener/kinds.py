"""Which strategy opens which kind of door.

`select_strategy` maps a valid door description to the strategy that opens it, or names what
is not supported; the machine answers that with `FAILURE: unsupported: …` before anything
moves. Latched push doors keep the hand on the handle (`push_hold`, the default) where the
doorway is wide enough and the held hand clears the latch-side jamb as the detector's frames
place the handle (`hold_reach.hold_problem`); the others release first (`push_lever`).
"""

from __future__ import annotations

import logging
import math

from dooropen.messages import DoorDescription, LatchState, PushPull
from dooropen.opener.closing import with_close_behind
from dooropen.opener.config import OpenerConfig
from dooropen.opener.gap import HALF_BASE, MIN_MARGIN, leaf_room, pass_angle
from dooropen.opener.hold_reach import HandleSeen, hold_problem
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
log = logging.getLogger(__name__)

DEFAULT_STRATEGY = PUSH_LEVER

#: Narrowest doorway [m] on which the hand is kept on the handle while the base drives in
#: (`push_hold`). Held, the working arm's upper arm stands out beside the base on the latch
#: side: on doorways of 0.75-0.78 m (the PR2's base is 0.668 m wide) it met the latch-side
#: wall at 630-770 N as the base drove in; 0.8 m, the narrowest door of the coverage matrix,
#: is the narrowest on which it has been measured to keep the frame at 0 N. Narrower
#: doorways release first.
HOLD_MIN_WIDTH = 0.8


def unsupported(d: DoorDescription, config: OpenerConfig | None = None) -> list[str]:
    """What about this (valid) door no strategy can do yet (empty if it can be opened)."""
    out = []
    if config is not None and config.close_behind and d.push_pull is PushPull.PULL:
        out.append("closing a pull door behind")
    if d.latch_state is LatchState.LOCKED:
        out.append("locked door")
    pulled = d.push_pull is PushPull.PULL and (config is None or config.pull_prop)
    if pulled and leaf_room(d.width, d.leaf_thickness) / 2 < MIN_MARGIN:
        need = 2 * (HALF_BASE + d.leaf_thickness + 2 * MIN_MARGIN)
        out.append(
            f"a {d.width:.2f} m pull doorway leaves no room for the leaf beside the base"
            f" ({100 * leaf_room(d.width, d.leaf_thickness):.1f} cm; pull_spring needs"
            f" more than {need:.2f} m with a {100 * d.leaf_thickness:.0f} cm leaf)"
        )
    stop = pass_angle(d.width, d.leaf_thickness)
    if d.push_pull is PushPull.PULL and d.max_open_angle < stop:
        out.append(
            f"a pull door that stops at {math.degrees(d.max_open_angle):.0f}° (max_open_angle"
            f" {d.max_open_angle:.2f} rad): the base passes a {d.width:.2f} m doorway's leaf"
            f" from {math.degrees(stop):.0f}° ({stop:.2f} rad) on"
        )
    return out


def select_strategy(
    d: DoorDescription,
    config: OpenerConfig | None = None,
    handle: HandleSeen | None = None,
) -> Strategy:
    """The strategy for a (valid, supported) door.

    A latched push door keeps the hand on the handle (`push_hold`) when `config.hold_handle`
    (the default) asks for it, the doorway is at least `HOLD_MIN_WIDTH` wide and, if the
    detector's `handle` is given (the opener gives it), the held hand clears the latch-side
    jamb (`hold_reach.hold_problem`); else it releases first
    (`push_lever`).
    """
    if d.push_pull is PushPull.PULL:
        if config is not None and not config.pull_prop:
            return PULL_AJAR if d.latch_state is LatchState.UNLATCHED else PULL_LEVER
        return PULL_SPRING_AJAR if d.latch_state is LatchState.UNLATCHED else PULL_SPRING
    s = PUSH_LEVER
    cfg = config or OpenerConfig()
    if d.latch_state is LatchState.UNLATCHED:
        s = PUSH_AJAR
    elif cfg.hold_handle:
        why = None
        if d.width < HOLD_MIN_WIDTH - 1e-9:
            why = f"a {d.width:.2f} m doorway is narrower than the {HOLD_MIN_WIDTH:.2f} m"
            why += " the hand is kept on the handle through"
        elif handle is not None:
            why = hold_problem(d, handle, cfg.hold_angle)
        if why is None:
            s = PUSH_HOLD
        else:
            log.warning("%s: releasing it first (push_lever)", why)
    if cfg.close_behind:
        s = STRATEGIES[f"{s.name}+close"]
    return s
