"""`StepHooks`: the callables a backend runs around its physics steps.

Hooks run before or after every step, or after every `every`-th step (counted from when they
were added): a backend steps the steps in between without Python (`MuJoCoBackend` in one
`mujoco.rollout`) and runs the hook on its step.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from dooropen.exceptions import InvalidSpecError

__all__ = ["StepHook", "StepHooks"]

#: Called with the backend around a physics step.
StepHook = Callable[[Any], None]


class StepHooks:
    """The hooks of one backend.

    Attributes:
        before: Run before every step.
        after: Run after every step.
        every: [hook, every, steps since it last ran] of the hooks run every few steps.
    """

    def __init__(self) -> None:
        self.before: list[StepHook] = []
        self.after: list[StepHook] = []
        self.every: list[list[Any]] = []

    def add(self, before: StepHook | None, after: StepHook | None, every: int = 1) -> None:
        """Add `before` and/or `after` (after every `every`-th step from now, >= 1)."""
        every = int(every)
        if every < 1:
            raise InvalidSpecError([f"every must be >= 1 step, got {every}"])
        if before is not None:
            self.before.append(before)
        if after is not None:
            if every == 1:
                self.after.append(after)
            else:
                self.every.append([after, every, 0])

    def remove(self, hook: StepHook) -> None:
        """Remove `hook` wherever it was added (a no-op if nowhere)."""
        for lst in (self.before, self.after):
            if hook in lst:
                lst.remove(hook)
        self.every[:] = [h for h in self.every if h[0] is not hook]

    def due(self) -> int | None:
        """Steps until the next hook run every few steps is due (None without one)."""
        return min(h[1] - h[2] for h in self.every) if self.every else None

    def count(self, backend: Any, k: int) -> None:
        """Count `k` steps taken for the hooks run every few steps; run those now due."""
        for h in list(self.every):
            h[2] += k
            if h[2] >= h[1]:
                h[2] = 0
                h[0](backend)
