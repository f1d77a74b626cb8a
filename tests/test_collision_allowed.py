"""dooropen.collision.allowed: the allowed-collision list and the grippers' touch links."""

from __future__ import annotations

import pytest

from dooropen.collision import GRIPPER_LINKS, AllowedCollisions
from dooropen.kinematics import RobotModel


def test_the_version_changes_with_the_set_and_only_then() -> None:
    acm = AllowedCollisions()
    assert acm.version == 0 and len(acm) == 0
    acm.allow(["a", "b"], ["leaf"])
    assert acm.version == 1 and acm.pairs == {("a", "leaf"), ("b", "leaf")}
    assert ("a", "leaf") in acm and ("leaf", "a") not in acm
    acm.allow(["a"], ["leaf"])  # nothing new
    acm.allow([], ["leaf"])
    assert acm.version == 1
    acm.allow(["a"], iter(["lever", "leaf"]))  # iterables are read once
    assert acm.version == 2 and ("a", "lever") in acm
    acm.clear()
    assert acm.version == 3 and not acm.pairs
    acm.clear()
    acm.restore([])
    assert acm.version == 3


def test_a_scope_restores_the_list_even_after_an_error() -> None:
    acm = AllowedCollisions()
    acm.allow(["a"], ["leaf"])
    with acm.scoped(["b"], ["lever"]):
        assert acm.pairs == {("a", "leaf"), ("b", "lever")}
    assert acm.pairs == {("a", "leaf")}
    with pytest.raises(RuntimeError), acm.scoped(["c"], ["leaf"]):
        raise RuntimeError("planner failed")
    assert acm.pairs == {("a", "leaf")}
    with acm.scoped(["a"], ["leaf"]):  # already allowed: nothing changes
        pass
    assert acm.version == 5  # allow, (scope in, out) twice


def test_pairs_are_a_snapshot() -> None:
    acm = AllowedCollisions()
    snap = acm.pairs
    acm.allow(["a"], ["leaf"])
    assert snap == frozenset()


def test_the_touch_links_are_the_grippers_links_of_the_model() -> None:
    frames = {f.name for f in RobotModel().model.frames}
    for side, prefix in (("left", "l_gripper_"), ("right", "r_gripper_")):
        links = GRIPPER_LINKS[side]
        assert len(links) == 5 and all(link.startswith(prefix) for link in links)
        assert set(links) <= frames
    with pytest.raises(TypeError):
        GRIPPER_LINKS["left"] = ()  # type: ignore[index]


def test_iterating_gives_the_allowed_pairs() -> None:
    acm = AllowedCollisions()
    acm.allow(["a", "b"], ["leaf"])
    assert sorted(acm) == [("a", "leaf"), ("b", "leaf")]
