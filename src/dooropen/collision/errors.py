"""The collision world's exceptions."""

from __future__ import annotations

from collections.abc import Iterable

from dooropen.exceptions import DoorOpenError

__all__ = ["CollisionError", "UnknownCollisionNameError"]


class CollisionError(DoorOpenError):
    """The collision world was given something it cannot use."""


class UnknownCollisionNameError(CollisionError, KeyError):
    """A robot link or obstacle name is not known; the message lists the known ones."""

    def __init__(self, kind: str, name: str, known: Iterable[str]) -> None:
        self.kind, self.name, self.known = kind, name, tuple(sorted(known))
        super().__init__(f"unknown {kind} {name!r}; available: {list(self.known)}")

    def __str__(self) -> str:  # KeyError would quote the whole message otherwise
        return str(self.args[0])
