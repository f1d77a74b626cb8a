"""A door strategy: one transition table over the shared protocol core.

A `Strategy` names the states of one way to open a kind of door, its own transition table
(`done`/`retry` between its states) and the step each state runs. The protocol's part of the
table (IDLE → VALIDATING → REJECTED or the first state, any state → FAILED on `fail`, the last
→ SUCCEEDED) is added here, the same for every strategy.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from dooropen.opener.config import State
from dooropen.opener.context import OpenerContext

__all__ = ["Step", "Strategy", "Transition"]

S = State
Step = Callable[[OpenerContext, float], str]
Transition = tuple[str, Any, State]


@dataclass(frozen=True)
class Strategy:
    """One way to open one kind of door.

    Attributes:
        name: Short name (`push_lever`, …), reported in the JSON as `door_kind`'s strategy.
        sequence: The states in their nominal order (the first follows STARTING, the last
            ends in SUCCEEDED).
        table: The strategy's own transitions between its states (`done` along the
            sequence, `retry` back), without the protocol's.
        steps: The step each state of `sequence` runs: `(ctx, deadline) -> outcome`.
        summary: One line for the docs.
    """

    name: str
    sequence: tuple[State, ...]
    table: tuple[Transition, ...]
    steps: Mapping[State, Step]
    summary: str = ""

    def __post_init__(self) -> None:
        missing = [s.value for s in self.sequence if s not in self.steps]
        if missing:
            raise ValueError(f"strategy {self.name!r}: no step for {missing}")

    @property
    def transitions(self) -> tuple[Transition, ...]:
        """The whole table, protocol included: (trigger, source, destination)."""
        return (
            ("receive", S.IDLE, S.VALIDATING),
            ("invalid", S.VALIDATING, S.REJECTED),  # -> BAD_INFO, nothing moved
            ("valid", S.VALIDATING, self.sequence[0]),  # -> STARTING
            *self.table,
            ("done", self.sequence[-1], S.SUCCEEDED),  # -> SUCCESS
            ("fail", list(self.sequence), S.FAILED),  # -> FAILURE with the state and reason
        )

    @property
    def states(self) -> list[State]:
        """Every state of the machine, in order."""
        return [S.IDLE, S.VALIDATING, *self.sequence, S.SUCCEEDED, S.FAILED, S.REJECTED]


def along(sequence: tuple[State, ...]) -> tuple[Transition, ...]:
    """`done` from each state of `sequence` to the next."""
    return tuple(("done", a, b) for a, b in itertools.pairwise(sequence))
