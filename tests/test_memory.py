"""An episode frees its world when it returns (issue 11's soak: RSS flat over many episodes).

The episode's objects hold each other in reference cycles (the state machine and its model,
the planner and its callbacks), and each holds the MuJoCo model and data (native memory the
cyclic collector does not count). `open_door` collects them as it returns; these tests turn
the automatic collector off so that only that pass can free them.
"""

from __future__ import annotations

import gc
import weakref
from collections.abc import Iterator

import pytest

import dooropen.episode as episode
from dooropen import DoorSpec, open_door
from dooropen.backend import MuJoCoBackend


@pytest.fixture
def built(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[weakref.ref[MuJoCoBackend]]]:
    """Weak references to every backend `open_door` builds, with automatic GC off."""
    refs: list[weakref.ref[MuJoCoBackend]] = []

    class Counted(MuJoCoBackend):
        def __init__(self, *args, **kwargs) -> None:  # type: ignore[no-untyped-def]
            super().__init__(*args, **kwargs)
            refs.append(weakref.ref(self))

    monkeypatch.setattr(episode, "MuJoCoBackend", Counted)
    gc.collect()
    gc.disable()
    try:
        yield refs
    finally:
        gc.enable()


def test_refused_episodes_leave_no_world_behind(built: list[weakref.ref[MuJoCoBackend]]) -> None:
    for w in (0.7, 0.72, 0.74):  # refused by feasibility: the machine was built and ran
        assert open_door(DoorSpec(width=w), profile="fast").status == "BAD_INFO"
    assert len(built) == 3
    assert [r() for r in built] == [None, None, None]


def test_an_episode_that_moves_leaves_no_world_behind(
    built: list[weakref.ref[MuJoCoBackend]],
) -> None:
    # A short run that plans and moves the arm: the planner's OMPL callbacks are in it too.
    from dooropen.faults import StepRaises

    res = open_door(DoorSpec(), profile="fast", inject=StepRaises(at=4.0))
    assert res.status == "FAILURE" and "injected fault" in res.reason
    assert len(built) == 1 and built[0]() is None


def test_the_collector_pass_leaves_the_callers_objects_and_freeze_alone(
    built: list[weakref.ref[MuJoCoBackend]],
) -> None:
    # The pass looks only at the episode's objects (what was alive before is frozen during
    # the call): the world is still freed, nothing stays frozen, and a caller's own freeze
    # (e.g. before forking workers) is kept as it was.
    assert gc.get_freeze_count() == 0
    assert open_door(DoorSpec(width=0.7), profile="fast").status == "BAD_INFO"
    assert gc.get_freeze_count() == 0 and built[0]() is None
    gc.freeze()
    try:
        frozen = gc.get_freeze_count()
        assert open_door(DoorSpec(width=0.72), profile="fast").status == "BAD_INFO"
        # the caller's still frozen (not unfrozen by the call; a few may have been freed)
        assert frozen - 100 < gc.get_freeze_count() <= frozen
        assert built[1]() is None  # and the episode's own cycles still freed
    finally:
        gc.unfreeze()
