"""Allowed-collision data: the (robot link, obstacle) pairs that may touch (MoveIt's ACM).

The planner does not special-case contacts: it reads this list. A grasp allows the gripper's
links (:data:`GRIPPER_LINKS`, MoveIt's touch links) against the lever; a push allows an arm
against the leaf. :class:`AllowedCollisions` is the list with a version number that checkers
compare to follow its changes; :class:`~dooropen.collision.world.CollisionWorld` validates
the names and owns one.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from types import MappingProxyType
from typing import Final

__all__ = ["GRIPPER_LINKS", "AllowedCollisions"]

#: The links of each gripper that may touch what they grasp: palm, fingers, fingertips.
GRIPPER_LINKS: Final[Mapping[str, tuple[str, ...]]] = MappingProxyType(
    {
        side: tuple(
            f"{s}_gripper_{part}_link"
            for part in ("palm", "l_finger", "l_finger_tip", "r_finger", "r_finger_tip")
        )
        for side, s in (("left", "l"), ("right", "r"))
    }
)


class AllowedCollisions:
    """A set of allowed (robot link, obstacle name) pairs with a change counter.

    Names are not checked here (the world does). ``version`` grows by one with every change
    of the set, never otherwise, so a checker that saw the same version sees the same set.
    """

    def __init__(self) -> None:
        self._pairs: set[tuple[str, str]] = set()
        self.version = 0

    def __contains__(self, pair: object) -> bool:
        return pair in self._pairs

    def __iter__(self) -> Iterator[tuple[str, str]]:
        return iter(self._pairs)

    def __len__(self) -> int:
        return len(self._pairs)

    @property
    def pairs(self) -> frozenset[tuple[str, str]]:
        """The allowed (robot link, obstacle) pairs."""
        return frozenset(self._pairs)

    def allow(self, links: Iterable[str], obstacles: Iterable[str]) -> None:
        """Allow every pair of ``links`` × ``obstacles``."""
        obstacles = tuple(obstacles)
        new = {(a, b) for a in links for b in obstacles} - self._pairs
        if new:
            self._pairs |= new
            self.version += 1

    def clear(self) -> None:
        """Allow nothing."""
        self.restore(frozenset())

    def restore(self, pairs: Iterable[tuple[str, str]]) -> None:
        """Replace the set (e.g. by an earlier :attr:`pairs`)."""
        pairs = set(pairs)
        if pairs != self._pairs:
            self._pairs = pairs
            self.version += 1

    @contextmanager
    def scoped(self, links: Iterable[str], obstacles: Iterable[str]) -> Iterator[None]:
        """Allow pairs for the duration of a ``with`` block (the previous set is restored)."""
        before = self.pairs
        self.allow(links, obstacles)
        try:
            yield
        finally:
            self.restore(before)
