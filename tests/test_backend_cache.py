"""Backends of the same door share the compiled scene's values, never the model itself."""

from __future__ import annotations

import numpy as np

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend


def test_backends_of_one_door_get_equal_but_separate_models() -> None:
    a = MuJoCoBackend(DoorSpec(width=0.85))
    b = MuJoCoBackend(DoorSpec(width=0.85))
    assert a.model is not b.model
    assert np.array_equal(a.model.geom_size, b.model.geom_size)
    a.model.geom_friction[:] = 0.0  # a change to one episode's world stays there
    assert b.model.geom_friction.max() > 0.0
    c = MuJoCoBackend(DoorSpec(width=0.85))
    assert c.model.geom_friction.max() > 0.0
    other = MuJoCoBackend(DoorSpec(width=1.0))
    assert not np.array_equal(other.model.geom_size, c.model.geom_size)
    for sim in (a, b, c, other):
        sim.close()


def test_the_scene_cache_keeps_only_the_last_doors() -> None:
    """Random doors never repeat: the cache must not keep one ~7 MB scene per door seen."""
    from dooropen.backend import mujoco_backend as mb

    doors = [DoorSpec(width=w) for w in (0.81, 0.82, 0.83)]
    for d in (doors[0], doors[1], doors[0], doors[2]):  # doors[0] used again: kept
        MuJoCoBackend(d).close()
    assert len(mb._COMPILED) <= mb._COMPILED_MAX == 2
    assert list(mb._COMPILED)[-2:] == [doors[0], doors[2]]
