"""A guarded move: advance along a direction until the hand feels contact, then hold.

The move commands a target that advances at `speed` from `start` along `direction`; every
update gets the hand's measured position and the external force on the hand (world on hand,
in the same frame). When the resistance along the motion, `-F·d`, exceeds `contact_force`,
the move stops: the target is pulled back to the measured position, so the servo stops
pressing. With a stiff arm the force overshoot after detection is about
`stiffness · speed · latency`; `max_force` is the bound the caller's tests check, and a
resistance above it at any update ends the move at once (`overload`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from dooropen.exceptions import InvalidSpecError, range_problems

__all__ = ["GuardLimits", "GuardStep", "GuardedMove"]

GuardState = Literal["moving", "contact", "overload", "exhausted"]


@dataclass(frozen=True)
class GuardLimits:
    """Limits of a guarded move.

    Attributes:
        speed: Approach speed of the target [m/s].
        contact_force: Resistance along the motion that counts as contact [N].
        max_force: Resistance that must never be exceeded [N] (ends the move as `overload`).
        max_travel: Longest advance of the target before giving up (`exhausted`) [m].
    """

    speed: float = 0.01
    contact_force: float = 4.0
    max_force: float = 40.0
    max_travel: float = 0.1

    def __post_init__(self) -> None:
        problems = range_problems(
            ("speed", self.speed, 1e-4, 0.5),
            ("contact_force", self.contact_force, 0.1, 100.0),
            ("max_force", self.max_force, 0.1, 200.0),
            ("max_travel", self.max_travel, 1e-4, 2.0),
        )
        if not problems and self.max_force <= self.contact_force:
            problems.append(
                f"max_force ({self.max_force} N) must exceed contact_force ({self.contact_force} N)"
            )
        if problems:
            raise InvalidSpecError(problems)


@dataclass(frozen=True)
class GuardStep:
    """One update's command.

    Attributes:
        target: The position to command [m], shape (3,).
        state: `moving`, `contact` (stopped on contact), `overload` (resistance above the
            bound) or `exhausted` (travelled `max_travel` without contact).
        resistance: The measured resistance along the motion [N].
        travelled: How far the measured position is from the start along the motion [m].
    """

    target: np.ndarray
    state: GuardState
    resistance: float
    travelled: float

    @property
    def done(self) -> bool:
        """The move has ended (any state but `moving`)."""
        return self.state != "moving"


class GuardedMove:
    """Advance from `start` along `direction` until contact (a pure controller object).

    Args:
        start: Start position [m] (3,).
        direction: Direction of the approach (normalised here).
        limits: Speed and force limits.
        t0: Time of the start [s].
    """

    def __init__(
        self, start: ArrayLike, direction: ArrayLike, limits: GuardLimits, t0: float = 0.0
    ) -> None:
        self.start = np.asarray(start, float).reshape(3)
        d = np.asarray(direction, float).reshape(3)
        n = float(np.linalg.norm(d))
        if not (math.isfinite(n) and n > 1e-9) or not np.all(np.isfinite(self.start)):
            raise InvalidSpecError([f"direction must be a non-zero finite vector, got {d}"])
        self.direction = d / n
        self.limits = limits
        self.t0 = float(t0)
        self.last: GuardStep | None = None

    def update(self, t: float, position: ArrayLike, force: ArrayLike) -> GuardStep:
        """The command for time `t` given the measured hand position and external force.

        Args:
            t: Time [s].
            position: Measured hand position [m] (3,).
            force: External force on the hand (world on hand) [N] (3,), same frame.
        """
        p = np.asarray(position, float).reshape(3)
        resistance = -float(np.asarray(force, float).reshape(3) @ self.direction)
        travelled = float((p - self.start) @ self.direction)
        if self.last is not None and self.last.done:
            step = GuardStep(self.last.target, self.last.state, resistance, travelled)
        elif resistance > self.limits.max_force:
            step = GuardStep(p.copy(), "overload", resistance, travelled)
        elif resistance > self.limits.contact_force:
            step = GuardStep(p.copy(), "contact", resistance, travelled)
        else:
            s = self.limits.speed * max(t - self.t0, 0.0)
            if s >= self.limits.max_travel and travelled >= self.limits.max_travel - 0.005:
                step = GuardStep(p.copy(), "exhausted", resistance, travelled)
            else:
                s = min(s, self.limits.max_travel)
                step = GuardStep(self.start + s * self.direction, "moving", resistance, travelled)
        self.last = step
        return step
