"""dooropen.collision.world: padding, obstacle updates, name checks, the allowance scope.

(The checks against the door scene, self-collision and the SRDF pruning as the world applies
them are in test_collision.py.)
"""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from dooropen.collision import (
    GRIPPER_LINKS,
    MIN_MARGIN,
    CollisionWorld,
    Obstacle,
    UnknownCollisionNameError,
)
from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import TUCK_LEFT, TUCK_RIGHT, RobotModel

REACH = [0.3, 0.0, 0.0, -0.15, 0.0, -0.1, 0.0]  # the left arm straight ahead


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def q_reach(robot: RobotModel) -> np.ndarray:
    return robot.with_group(robot.joint_vector({**TUCK_LEFT, **TUCK_RIGHT}), "left_arm", REACH)


def _slab(x: float, name: str = "slab", half_depth: float = 0.05) -> Obstacle:
    """A wall across the robot's front, its near face at x [m] in base_footprint."""
    T = pin.SE3(np.eye(3), np.array([x + half_depth, 0.0, 1.0]))
    return Obstacle(name, "box", T, (half_depth, 2.0, 1.0))


def _contact_x(world: CollisionWorld, q: np.ndarray) -> float:
    lo, hi = 0.0, 2.0
    while hi - lo > 1e-4:
        mid = (lo + hi) / 2
        world.set_obstacles([_slab(mid)])
        lo, hi = (mid, hi) if not world.is_valid(q) else (lo, mid)
    return hi


def test_padding_keeps_the_robot_that_far_from_the_obstacles(
    robot: RobotModel, q_reach: np.ndarray
) -> None:
    bare, padded = CollisionWorld(robot), CollisionWorld(robot, padding=0.03)
    x0 = _contact_x(bare, q_reach)
    for w in (bare, padded):
        w.set_obstacles([_slab(x0 + 0.02)])
    assert bare.is_valid(q_reach) and not padded.is_valid(q_reach)
    assert {b for _, b in padded.collisions(q_reach)} == {"slab"}
    # Padding is for obstacles only: the robot's own pairs keep the minimum margin.
    assert padded.self_collision_pairs() == bare.self_collision_pairs()
    assert MIN_MARGIN == 1e-6


@pytest.mark.parametrize("padding", [-0.01, math.nan, math.inf])
def test_bad_padding_is_refused(robot: RobotModel, padding: float) -> None:
    with pytest.raises(InvalidSpecError, match="padding"):
        CollisionWorld(robot, padding=padding)


def test_moving_obstacles_updates_poses_and_a_new_shape_rebuilds(
    robot: RobotModel, q_reach: np.ndarray
) -> None:
    world = CollisionWorld(robot)
    world.set_obstacles([_slab(2.0)])
    compiled = world.compiled
    world.set_obstacles([_slab(0.2)])  # same name and size: only the pose changes
    assert world.compiled is compiled and not world.is_valid(q_reach)
    world.set_obstacles([_slab(2.0, half_depth=0.5)])  # a new size: the model is rebuilt
    assert world.compiled is not compiled and world.is_valid(q_reach)
    world.set_obstacles([])
    assert world.obstacles == () and world.is_valid(q_reach)


def test_bad_obstacle_lists_are_refused_whole(robot: RobotModel) -> None:
    world = CollisionWorld(robot)
    world.set_obstacles([_slab(2.0)])
    with pytest.raises(InvalidSpecError) as err:
        world.set_obstacles(
            [_slab(1.0, "a"), _slab(1.5, "a"), "wall", _slab(1.0, "torso_lift_link")]
        )  # type: ignore[list-item]
    assert {p.split(" ")[0] for p in err.value.problems} == {"not", "obstacle"}
    assert len(err.value.problems) == 3
    assert [o.name for o in world.obstacles] == ["slab"]  # unchanged


def test_an_allowance_scope_checks_names_and_restores(
    robot: RobotModel, q_reach: np.ndarray
) -> None:
    world = CollisionWorld(robot)
    world.allow(GRIPPER_LINKS["left"], "door_lever")  # one name as a str
    before = world.allowed_pairs
    assert len(before) == 5
    typo = pytest.raises(UnknownCollisionNameError, match="obstacle 'wal_left'")
    with typo, world.allowed(["l_forearm_link"], ["wal_left"]):
        pass
    assert world.allowed_pairs == before
    world.set_obstacles([_slab(_contact_x(world, q_reach) - 0.05)])  # the arm in it, not the base
    arm = [f.name for f in robot.model.frames if f.name.startswith("l_")]
    with world.allowed(arm, ["slab"]) as w:
        assert w is world and w.is_valid(q_reach)
    assert world.allowed_pairs == before and not world.is_valid(q_reach)


def test_checkers_are_made_once_per_group_and_clearance(robot: RobotModel) -> None:
    world = CollisionWorld(robot)
    assert world.group_checker("left_arm") is world.group_checker("left_arm", 0.0)
    assert world.group_checker("left_arm") is not world.group_checker("left_arm", 0.01)
    with pytest.raises(Exception, match="left_leg"):
        world.group_checker("left_leg")
