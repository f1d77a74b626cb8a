"""dooropen.collision.obstacles: validated primitive obstacles and their coal shapes."""

from __future__ import annotations

import dataclasses
import math

import coal
import numpy as np
import pinocchio as pin
import pytest

from dooropen.collision import Obstacle
from dooropen.exceptions import InvalidSpecError

POSE = pin.SE3(pin.rpy.rpyToMatrix(0.1, 0.2, 0.3), np.array([1.0, 2.0, 0.5]))


def test_sizes_are_normalised_and_the_pose_is_copied() -> None:
    pose = pin.SE3(POSE)
    box = Obstacle("b", "box", pose, np.array([0.1, 0.2, 0.3]))  # type: ignore[arg-type]
    assert box.size == (0.1, 0.2, 0.3) and all(type(s) is float for s in box.size)
    pose.translation = np.zeros(3)  # the caller's pose is not shared
    assert box.T_base.translation == pytest.approx([1.0, 2.0, 0.5])
    with pytest.raises(dataclasses.FrozenInstanceError):
        box.name = "c"  # type: ignore[misc]


def test_the_coal_shapes_have_the_full_lengths() -> None:
    box = Obstacle("b", "box", POSE, (0.1, 0.2, 0.3)).geometry()
    assert isinstance(box, coal.Box)
    assert np.asarray(box.halfSide) == pytest.approx([0.1, 0.2, 0.3])
    cap = Obstacle("c", "capsule", POSE, (0.011, 0.1)).geometry()
    assert isinstance(cap, coal.Capsule)
    assert (cap.radius, cap.halfLength) == pytest.approx((0.011, 0.1))


def test_a_point_inside_collides_and_one_outside_does_not() -> None:
    box = Obstacle("b", "box", POSE, (0.1, 0.2, 0.3))
    probe = coal.Sphere(0.001)
    req, res = coal.CollisionRequest(), coal.CollisionResult()
    for local, hit in (
        ([0.09, 0.0, 0.0], True),
        ([0.0, 0.19, 0.29], True),
        ([0.0, 0.0, 0.32], False),
    ):
        res.clear()
        at = coal.Transform3s(np.eye(3), POSE.act(np.array(local)))
        T = coal.Transform3s(POSE.rotation, POSE.translation)
        assert coal.collide(box.geometry(), T, probe, at, req, res) == hit, local


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"name": ""}, "non-empty str"),
        ({"name": 3}, "non-empty str"),
        ({"shape": "sphere"}, "'box' or 'capsule'"),
        ({"size": (0.1, 0.2)}, "needs 3 finite sizes"),
        ({"size": (0.1, math.nan, 0.2)}, "needs 3 finite sizes"),
        ({"size": (0.1, 0.0, 0.2)}, "must be > 0 m"),
        ({"size": (0.1, -0.1, 0.2)}, "must be > 0 m"),
        ({"shape": "capsule", "size": (0.0, 0.1)}, "radius > 0 m"),
        ({"shape": "capsule", "size": (0.1, 0.1, 0.1)}, "needs 2 finite sizes"),
        ({"T_base": np.eye(4)}, "must be a pin.SE3"),
        ({"T_base": pin.SE3(np.eye(3), np.array([0.0, math.inf, 0.0]))}, "not finite"),
    ],
)
def test_bad_obstacles_are_refused_with_the_reason(kwargs: dict, message: str) -> None:
    args = {"name": "b", "shape": "box", "T_base": POSE, "size": (0.1, 0.2, 0.3)} | kwargs
    with pytest.raises(InvalidSpecError, match=message):
        Obstacle(**args)


def test_a_capsule_may_be_a_sphere() -> None:
    assert Obstacle("s", "capsule", POSE, (0.05, 0.0)).size == (0.05, 0.0)


def test_sizes_of_any_sequence_shape_are_flattened_to_floats() -> None:
    for size in ((0.1, 0.2, 0.3), [0.1, 0.2, 0.3], np.array([0.1, 0.2, 0.3]), ((0.1, 0.2, 0.3),)):
        box = Obstacle("b", "box", POSE, size)  # type: ignore[arg-type]
        assert box.size == (0.1, 0.2, 0.3)
        assert all(type(s) is float for s in box.size)
