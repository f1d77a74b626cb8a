"""dooropen.collision.checker: one joint group's checks, clearance, lever arms."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from dooropen.collision import CollisionError, CollisionWorld, Obstacle, robot_geometries
from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import GROUPS, TUCK_LEFT, TUCK_RIGHT, RobotModel

GROUP = "left_arm"


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def q_tuck(robot: RobotModel) -> np.ndarray:
    return robot.joint_vector({**TUCK_LEFT, **TUCK_RIGHT})


def _slab(x: float) -> Obstacle:
    """A wall across the robot's front, its near face at x [m] in base_footprint."""
    return Obstacle("slab", "box", pin.SE3(np.eye(3), np.array([x + 0.05, 0.0, 1.0])), (0.05, 2, 1))


def _contact_x(world: CollisionWorld, checker, values: np.ndarray) -> float:
    """Where the slab's near face first touches the group's boxes (bisection, 0.1 mm)."""
    lo, hi = 0.0, 2.0  # lo collides, hi is free
    while hi - lo > 1e-4:
        mid = (lo + hi) / 2
        world.set_obstacles([_slab(mid)])
        lo, hi = (mid, hi) if not checker.is_valid(values) else (lo, mid)
    return hi


def test_the_group_checks_only_the_pairs_it_moves(robot: RobotModel, q_tuck: np.ndarray) -> None:
    world = CollisionWorld(robot)
    whole, left, right = (world.group_checker(g) for g in (None, "left_arm", "right_arm"))
    assert left.n_pairs < whole.n_pairs and right.n_pairs < whole.n_pairs
    # The right arm forward into a slab that the tucked left arm does not reach.
    q = robot.with_group(q_tuck, "right_arm", [-0.3, 0.0, 0.0, -0.15, 0.0, -0.1, 0.0])
    world.set_obstacles([_slab(0.0)])
    world.set_obstacles(
        [_slab(_contact_x(world, right, q[robot.group_indices("right_arm")]) - 0.05)]
    )
    assert not world.is_valid(q)
    assert all(a.startswith("r_") for a, _ in world.collisions(q))
    left.set_fixed(q)
    assert left.is_valid(q[robot.group_indices(GROUP)])  # the right arm is not its business
    assert left.collisions(q[robot.group_indices(GROUP)]) == []


def test_clearance_keeps_the_boxes_that_far_from_the_obstacles(
    robot: RobotModel, q_tuck: np.ndarray
) -> None:
    world = CollisionWorld(robot)
    q = robot.with_group(q_tuck, GROUP, [0.3, 0.0, 0.0, -0.15, 0.0, -0.1, 0.0])
    values = q[robot.group_indices(GROUP)]
    checker = world.group_checker(GROUP)
    checker.set_fixed(q)
    world.set_obstacles([_slab(0.0)])
    x0 = _contact_x(world, checker, values)
    world.set_obstacles([_slab(x0 + 0.02)])  # 2 cm clear
    padded = world.group_checker(GROUP, clearance=0.03)
    padded.set_fixed(q)
    assert checker.is_valid(values) and world.group_checker(GROUP, 0.01).is_valid(values)
    assert not padded.is_valid(values)
    assert world.group_checker(GROUP, 0.03) is padded  # cached per (group, clearance)


def test_first_invalid_follows_the_order(robot: RobotModel, q_tuck: np.ndarray) -> None:
    world = CollisionWorld(robot)
    checker = world.group_checker(GROUP)
    checker.set_fixed(q_tuck)
    free = q_tuck[robot.group_indices(GROUP)]
    reach = np.array([0.3, 0.0, 0.0, -0.15, 0.0, -0.1, 0.0])
    world.set_obstacles([_slab(0.0)])
    world.set_obstacles([_slab(_contact_x(world, checker, reach) - 0.05)])  # reach collides
    rows = np.array([free, reach, free, reach])
    assert checker.first_invalid(rows, [0, 2, 3, 1]) == 3
    assert checker.first_invalid(rows, [0, 2]) == -1


def test_lever_arms_bound_how_far_a_joint_step_moves_the_boxes(robot: RobotModel) -> None:
    world = CollisionWorld(robot)
    checker = world.group_checker(GROUP)
    lever = checker.lever_arms()
    assert lever.shape == (7,) and np.all(lever > 0) and not lever.flags.writeable
    assert lever[0] > 0.8 and lever[-1] < 0.2  # the shoulder carries the arm, the roll the hand
    assert world.group_checker(GROUP, 0.02).lever_arms() is lever  # cached per robot
    # A step of s on joint k moves no corner of a box farther than lever[k] * s.
    geoms = robot_geometries(robot)
    signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
    data = robot.model.createData()

    def corners(q: np.ndarray) -> np.ndarray:
        pin.forwardKinematics(robot.model, data, robot.to_pin(q))
        out = []
        for g in geoms:
            T = data.oMi[g.parentJoint] * g.placement
            out.append(T.translation + (signs * np.asarray(g.geometry.halfSide)) @ T.rotation.T)
        return np.vstack(out)

    rng = np.random.default_rng(7)
    ref, s = robot.reference_joints(), 0.01
    idx = robot.group_indices(GROUP)
    for _ in range(30):
        q = robot.with_group(ref, GROUP, robot.random_configuration(GROUP, rng))
        c0 = corners(q)
        for k in range(7):
            q1 = q.copy()
            q1[idx[k]] += s
            moved = np.linalg.norm(corners(q1) - c0, axis=1).max()
            assert moved <= lever[k] * s, (GROUPS[GROUP][k], moved / s, lever[k])


def test_a_planar_base_is_ignored(q_tuck: np.ndarray) -> None:
    """The world is in base_footprint: the whole robot's check ignores the base values."""
    planar = RobotModel(base="planar")
    world = CollisionWorld(planar)
    world.set_obstacles([_slab(0.5)])
    q = planar.joint_vector({**TUCK_LEFT, **TUCK_RIGHT})
    reach = planar.with_group(q, GROUP, [0.3, 0.0, 0.0, -0.15, 0.0, -0.1, 0.0])
    for x in (0.0, -3.0):  # driving 3 m back does not move the world away
        q[planar.joint_index("base_x")] = reach[planar.joint_index("base_x")] = x
        assert world.is_valid(q) and not world.is_valid(reach)
    with pytest.raises(CollisionError, match="base joints"):
        world.group_checker("base")


def test_what_a_checker_refuses(robot: RobotModel) -> None:
    world = CollisionWorld(robot)
    with pytest.raises(CollisionError, match="joint group"):
        world.group_checker(None).lever_arms()
    with pytest.raises(InvalidSpecError, match="shape"):
        world.group_checker(None).set_fixed(np.zeros(3))
    with pytest.raises(InvalidSpecError, match="clearance"):
        world.group_checker(GROUP, clearance=-0.01)


def test_valid_rows_agree_with_is_valid_row_by_row(robot: RobotModel, q_tuck: np.ndarray) -> None:
    world = CollisionWorld(robot)
    checker = world.group_checker(GROUP)
    checker.set_fixed(q_tuck)
    rng = np.random.default_rng(3)
    rows = np.array([robot.random_configuration(GROUP, rng) for _ in range(200)])
    world.set_obstacles([_slab(0.45)])
    ok = checker.valid_rows(rows)
    assert ok.dtype == bool and 0 < ok.sum() < len(rows)  # both kinds among them
    assert ok.tolist() == [checker.is_valid(r) for r in rows]
    with world.allowed(list(world.links), ["slab"]):  # the allowances are followed too
        assert checker.valid_rows(rows).tolist() == [checker.is_valid(r) for r in rows]
    assert checker.valid_rows(rows[:0]).shape == (0,)


def test_a_world_back_at_earlier_shapes_checks_as_a_new_one(
    robot: RobotModel, q_tuck: np.ndarray
) -> None:
    world = CollisionWorld(robot)
    checker = world.group_checker(GROUP)
    checker.set_fixed(q_tuck)
    rng = np.random.default_rng(4)
    rows = np.array([robot.random_configuration(GROUP, rng) for _ in range(100)])
    thin = Obstacle("post", "box", pin.SE3(np.eye(3), np.array([0.5, 0.3, 0.9])), (0.05, 0.05, 1))
    world.set_obstacles([_slab(0.6)])
    first = world.compiled
    assert not all(checker.valid_rows(rows))  # the checker made the slab's data
    world.set_obstacles([_slab(0.6), thin])  # other shapes: another geometry
    assert world.compiled is not first
    assert not all(checker.valid_rows(rows))
    with world.allowed(["l_forearm_link"], ["slab"]):
        world.set_obstacles([_slab(0.4)])  # the slab's shapes again, moved, other allowances
        assert world.compiled is first
        fresh = CollisionWorld(robot)
        fresh.set_obstacles([_slab(0.4)])
        fresh.allow(["l_forearm_link"], ["slab"])
        other = fresh.group_checker(GROUP)
        other.set_fixed(q_tuck)
        assert [checker.is_valid(r) for r in rows] == [other.is_valid(r) for r in rows]
        assert checker.n_pairs == other.n_pairs
    assert checker.n_pairs > other.n_pairs  # the allowance left with the block
