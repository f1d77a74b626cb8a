"""`StepHooks`: the callables a backend runs around its physics steps.

Hooks run before or after every step, or after every `every`-th step (counted from when they
were added): a backend steps the steps in between without Python (`MuJoCoBackend` in one
`mujoco.rollout`) and runs the hook on its step. A hook added with ``every=0`` paces itself:
it runs after the next step, then after as many steps as it returns each time (a video's
frames fall 41 or 42 steps apart).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from dooropen.exceptions import InvalidSpecError

__all__ = ["StepHook", "StepHooks"]

#: Called with the backend around a physics step (a paced hook returns its next interval).
StepHook = Callable[[Any], Any]


class StepHooks:
    """The hooks of one backend.

    Attributes:
        before: Run before every step.
        after: Run after every step.
        every: [hook, every, steps since it last ran, paced] of the hooks run every few
            steps (`paced`: added with ``every=0``).
    """

    def __init__(self) -> None:
        self.before: list[StepHook] = []
        self.after: list[StepHook] = []
        self.every: list[list[Any]] = []

    def add(self, before: StepHook | None, after: StepHook | None, every: int = 1) -> None:
        """Add `before` and/or `after` (after every `every`-th step from now, >= 1; 0: after
        the next step, then after as many steps as `after` returns, an int >= 1)."""
        every = int(every)
        if every < 0:
            raise InvalidSpecError(
                [f"every must be >= 1 step, or 0 (the hook returns its interval), got {every}"]
            )
        if before is not None:
            self.before.append(before)
        if after is not None:
            if every == 1:
                self.after.append(after)
            else:
                self.every.append([after, max(1, every), 0, every == 0])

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
                steps = h[0](backend)
                if h[3]:  # paced: its next interval
                    h[1] = max(1, int(steps))
