"""Exception hierarchy of dooropen.

Every failure has its own class; messages name the valid alternatives where there are any.
"""

from __future__ import annotations

import math


class DoorOpenError(Exception):
    """Base class of every error raised by dooropen."""


class InvalidSpecError(DoorOpenError, ValueError):
    """A value object (door spec, description, option) was built from invalid values.

    Attributes:
        problems: Every problem found, one specific message each.
    """

    def __init__(self, problems: list[str] | tuple[str, ...]) -> None:
        self.problems: tuple[str, ...] = tuple(problems)
        super().__init__("; ".join(self.problems))


class BackendError(DoorOpenError):
    """The simulation backend was asked for something it cannot do."""


class UnknownNameError(BackendError, KeyError):
    """A joint, body, camera or group name is not known; the message lists the known ones."""

    def __init__(self, kind: str, name: str, known: list[str] | tuple[str, ...]) -> None:
        self.kind = kind
        self.name = name
        self.known = tuple(known)
        super().__init__(f"unknown {kind} {name!r}; available: {sorted(self.known)}")

    def __str__(self) -> str:  # KeyError would quote the whole message otherwise
        return str(self.args[0])


def range_problems(*fields: tuple[str, object, float, float]) -> list[str]:
    """Messages for the fields `(name, value, low, high)` that are not finite numbers in range."""
    return [
        f"{name} must be a finite number in [{lo}, {hi}], got {v!r}"
        for name, v, lo, hi in fields
        if isinstance(v, bool)
        or not isinstance(v, (int, float))
        or not (_finite(v) and lo <= v <= hi)
    ]


def _finite(v: float) -> bool:
    try:
        return math.isfinite(v)
    except OverflowError:  # an int beyond the float range
        return False
