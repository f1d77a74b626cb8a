"""The door-opening state machines: one protocol core, one strategy per kind of door.

* `core`: `DoorOpener`, the thesis' protocol (validate → BAD_INFO/STARTING → … →
  SUCCESS/FAILURE), deadlines on simulation time, bounded counted retries, exclusive control
  of the backend, progress messages;
* `strategy`: what a door strategy is (its states, its transition table, its steps);
  `kinds`: which strategy opens which door;
* one module per strategy (`push_lever`, …), each with its own transition table;
* the steps they share, written once: `approach` (prepare, drive to the optimal pose),
  `handle` (pre-grasp, grasp, turn, release), `through` (arm in front, drive through);
* `context`: the robot, the frames and the helpers every step uses; `config`: the states,
  `OpenerConfig` and `OpenerResult`.

`TRANSITIONS` and `SEQUENCE` are those of the default strategy, the thesis' push door.
"""

from __future__ import annotations

from dooropen.opener.approach import idle_tuck
from dooropen.opener.config import (
    TERMINAL,
    CheckError,
    OpenerConfig,
    OpenerResult,
    State,
    StateRecord,
)
from dooropen.opener.core import REQUIRED_FRAMES, DoorOpener
from dooropen.opener.kinds import DEFAULT_STRATEGY, STRATEGIES, select_strategy
from dooropen.opener.strategy import Strategy

TRANSITIONS = DEFAULT_STRATEGY.transitions
SEQUENCE = DEFAULT_STRATEGY.sequence

__all__ = [
    "DEFAULT_STRATEGY",
    "REQUIRED_FRAMES",
    "SEQUENCE",
    "STRATEGIES",
    "TERMINAL",
    "TRANSITIONS",
    "CheckError",
    "DoorOpener",
    "OpenerConfig",
    "OpenerResult",
    "State",
    "StateRecord",
    "Strategy",
    "idle_tuck",
    "select_strategy",
]
