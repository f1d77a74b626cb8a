"""dooropen.collision.errors: the collision world's exceptions."""

from __future__ import annotations

from dooropen.collision import CollisionError, UnknownCollisionNameError
from dooropen.exceptions import DoorOpenError


def test_an_unknown_name_lists_the_known_ones_sorted() -> None:
    err = UnknownCollisionNameError("obstacle", "door_levr", ["wall_left", "door_lever"])
    assert str(err) == "unknown obstacle 'door_levr'; available: ['door_lever', 'wall_left']"
    assert (err.kind, err.name, err.known) == ("obstacle", "door_levr", ("door_lever", "wall_left"))
    assert isinstance(err, KeyError) and isinstance(err, CollisionError)
    assert issubclass(CollisionError, DoorOpenError)
