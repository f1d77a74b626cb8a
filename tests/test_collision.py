"""The planning world: robot boxes from the MJCF, door obstacles, self-collision, allowances."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from dooropen.collision import (
    DOOR_OBSTACLE_NAMES,
    GRIPPER_LINKS,
    CollisionWorld,
    Obstacle,
    UnknownCollisionNameError,
    door_obstacles,
    robot_collision_boxes,
)
from dooropen.door import DoorSpec
from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import TUCK_LEFT, TUCK_RIGHT, Configuration, RobotModel, solve_ik

GROUP = "left_arm"


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def spec() -> DoorSpec:
    return DoorSpec()  # the thesis' door: hinge right, push, handle on the left


def obstacles_for(spec: DoorSpec, T_base_doorway: pin.SE3, angle: float = 0.0) -> list[Obstacle]:
    """The door's obstacles from its description and the frames a perfect detector gives."""
    g = spec.geometry
    return door_obstacles(
        T_base_doorway * g.T_doorway_hinge,
        spec.description(),
        g.T_hinge_handle_axis,
        g.grip_offset,
        angle,
        leaf_thickness=spec.thickness,
        wall_thickness=spec.wall_thickness,
    )


@pytest.fixture(scope="module")
def world(robot: RobotModel, spec: DoorSpec) -> CollisionWorld:
    """The door 0.6 m ahead of the base (the `doors` frame at x = 0.6 m)."""
    w = CollisionWorld(robot)
    g = spec.geometry
    T_base_doors = pin.SE3(np.eye(3), np.array([0.6, 0.0, 0.0]))
    w.set_obstacles(obstacles_for(spec, T_base_doors * g.T_doorway_hinge.inverse()))
    return w


@pytest.fixture(scope="module")
def q_tuck(robot: RobotModel) -> np.ndarray:
    return robot.joint_vector({**TUCK_LEFT, **TUCK_RIGHT})


def inside(obstacle: Obstacle, p: np.ndarray) -> bool:
    """Whether a point [m] in base_footprint lies inside a box obstacle."""
    local = obstacle.T_base.actInv(p)
    return bool(np.all(np.abs(local) < np.array(obstacle.size)))


def box_centre(robot: RobotModel, q: np.ndarray, link: str) -> np.ndarray:
    box = next(b for b in robot_collision_boxes() if b.link == link)
    return (Configuration(robot, q).T_base_frame(link) * box.T_link_box).translation


def find(robot: RobotModel, q_ref: np.ndarray, accept, seed: int = 3, n: int = 20000) -> np.ndarray:
    """The first uniform random left-arm configuration (seeded) that ``accept`` takes."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        q = robot.with_group(q_ref, GROUP, robot.random_configuration(GROUP, rng))
        if accept(q):
            return q
    raise AssertionError("no configuration found")


def test_robot_boxes_come_from_the_mjcf() -> None:
    boxes = {b.link: b for b in robot_collision_boxes()}
    assert len(boxes) == 28  # base, torso and 13 per arm
    palm = boxes["l_gripper_palm_link"]
    assert palm.half_extents == pytest.approx((0.0479764, 0.0504542, 0.0242396))
    assert palm.T_link_box.translation == pytest.approx([0.0774239, 0.000188971, 4.88128e-06])
    upper = boxes[
        "l_upper_arm_link"
    ]  # MJCF quat w x y z = -0.00972705 -0.00504716 -0.696837 0.717146
    expected = pin.Quaternion(-0.00972705, -0.00504716, -0.696837, 0.717146).normalized().matrix()
    assert upper.T_link_box.rotation == pytest.approx(expected, abs=1e-9)


def test_forearm_inside_the_wall_is_invalid(
    robot: RobotModel, world: CollisionWorld, q_tuck: np.ndarray
) -> None:
    walls = [o for o in world.obstacles if o.name.startswith("wall_")]
    others = ("l_shoulder_pan_link", "l_upper_arm_link", "l_elbow_flex_link")

    def forearm_in_wall(q: np.ndarray) -> bool:
        c = box_centre(robot, q, "l_forearm_link")
        if not any(inside(w, c) for w in walls):
            return False
        boxes = [o for o in world.obstacles if o.shape == "box"]
        return not any(inside(o, box_centre(robot, q, link)) for o in boxes for link in others)

    q = find(robot, q_tuck, forearm_in_wall)
    assert not world.is_valid(q)
    pairs = world.collisions(q)
    assert any(a == "l_forearm_link" and b.startswith("wall_") for a, b in pairs), pairs
    checker = world.group_checker(GROUP)  # the arm's pairs only, the other joints fixed
    checker.set_fixed(q)
    arm_pairs = checker.collisions(q[robot.group_indices(GROUP)])
    assert ("l_forearm_link", next(b for a, b in pairs if a == "l_forearm_link")) in arm_pairs
    assert set(arm_pairs) <= set(pairs)


def test_fingers_on_the_handle_are_valid_only_with_the_allowance(
    robot: RobotModel, spec: DoorSpec, world: CollisionWorld, q_tuck: np.ndarray
) -> None:
    g = spec.geometry
    lever = next(o for o in world.obstacles if o.name == "door_lever")
    T_base_doors = pin.SE3(np.eye(3), np.array([0.6, 0.0, 0.0]))
    T_base_grip = T_base_doors * g.T_hinge_handle_axis * g.T_handle_axis_grip
    assert inside_capsule(lever, T_base_grip.translation)
    # Fingers forward (into the door), closing vertically around the horizontal lever.
    x, y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    T_tool = pin.SE3(np.column_stack([x, y, np.cross(x, y)]), T_base_grip.translation)
    res = solve_ik(robot, GROUP, None, T_tool, q_tuck, rng=1, time_limit_s=None, restarts=30)
    q = robot.with_group(q_tuck, GROUP, res.q)
    pairs = world.collisions(q)
    assert pairs, "the fingers must touch the lever"
    assert {b for _, b in pairs} == {"door_lever"}
    assert {a for a, _ in pairs} <= set(GRIPPER_LINKS["left"])
    assert not world.is_valid(q)
    checker = world.group_checker(GROUP)
    checker.set_fixed(q)
    with world.allowed(GRIPPER_LINKS["left"], ["door_lever"]):
        assert world.is_valid(q)
        assert checker.is_valid(q[robot.group_indices(GROUP)])
    assert not world.is_valid(q)  # the context restored the list
    world.allow(GRIPPER_LINKS["left"], ["door_lever"])
    assert world.is_valid(q)
    world.disallow_all()
    assert not world.is_valid(q)


def inside_capsule(capsule: Obstacle, p: np.ndarray) -> bool:
    local = capsule.T_base.actInv(p)
    radius, half = capsule.size
    z = np.clip(local[2], -half, half)
    return bool(np.linalg.norm(local - np.array([0.0, 0.0, z])) < radius)


def test_self_collision_is_caught(robot: RobotModel, q_tuck: np.ndarray) -> None:
    w = CollisionWorld(robot)  # no obstacles: only the robot itself
    boxes = {b.link: b for b in robot_collision_boxes()}

    def forearm_in_body(q: np.ndarray) -> bool:
        c = box_centre(robot, q, "l_forearm_link")
        for link in ("torso_lift_link", "r_upper_arm_link", "r_forearm_link"):
            T = Configuration(robot, q).T_base_frame(link) * boxes[link].T_link_box
            if np.all(np.abs(T.actInv(c)) < np.array(boxes[link].half_extents)):
                return True
        return False

    q = find(robot, q_tuck, forearm_in_body, seed=5)
    assert not w.is_valid(q)
    pairs = w.collisions(q)
    assert any(a == "l_forearm_link" or b == "l_forearm_link" for a, b in pairs), pairs
    assert all(a in w.links and b in w.links for a, b in pairs)


def test_srdf_pruning_keeps_the_tuck_poses_valid(robot: RobotModel, q_tuck: np.ndarray) -> None:
    pruned = CollisionWorld(robot)
    home = robot.joint_vector(
        {
            "torso_lift_joint": 0.15,
            "l_shoulder_pan_joint": 0.3,
            "l_elbow_flex_joint": -1.2,
            "l_wrist_flex_joint": -0.6,
            "r_shoulder_pan_joint": -0.3,
            "r_elbow_flex_joint": -1.2,
            "r_wrist_flex_joint": -0.6,
        }
    )  # the MJCF's "home" keyframe
    for q in (q_tuck, home):
        assert pruned.is_valid(q), pruned.collisions(q)
    # The right arm tucked, the left in front (the other way round, the right shoulder's box,
    # panned to "home", reaches the tucked left fingertips: the box is that coarse).
    assert pruned.is_valid(robot.joint_vector({**TUCK_RIGHT}, reference=home))
    # Without pruning, the boxes of the tuck pose (and of adjacent links) overlap.
    unpruned = CollisionWorld(robot, srdf_pruning=False)
    assert not unpruned.is_valid(q_tuck)
    assert len(unpruned.collisions(q_tuck)) > 50
    assert pruned.n_tuck_allowances > 0 and pruned.n_tuck_disabled > 0
    assert len(pruned.self_collision_pairs()) < len(unpruned.self_collision_pairs())


@pytest.mark.parametrize("hinge", ["left", "right"])
@pytest.mark.parametrize("opening", ["push", "pull"])
@pytest.mark.parametrize("angle", [0.0, 0.7])
def test_door_obstacles_agree_with_the_door_geometry(
    hinge: str, opening: str, angle: float
) -> None:
    """Built from description + frames, the door lies where DoorGeometry (the scene) puts it."""
    spec = DoorSpec(hinge=hinge, opening=opening)  # type: ignore[arg-type]
    g = spec.geometry
    T_base_doorway = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, 0.3), np.array([1.5, 0.2, 0.0]))
    obs = {o.name: o for o in obstacles_for(spec, T_base_doorway, angle)}
    assert tuple(obs) == DOOR_OBSTACLE_NAMES
    # The leaf box equals the scene's leaf (up to the 3 mm gaps and the floor/top clearances).
    leaf = obs["door_leaf"]
    T_leaf = T_base_doorway * g.T_doorway_leaf(angle)
    centre = np.array([np.mean(g.leaf_x), np.mean(g.leaf_y), np.mean(g.leaf_z)])
    assert leaf.T_base.translation == pytest.approx(T_leaf.act(centre), abs=0.01)
    assert leaf.T_base.rotation == pytest.approx(T_leaf.rotation, abs=1e-9)
    assert leaf.size[0] == pytest.approx(spec.thickness / 2)
    assert leaf.size[1] == pytest.approx(spec.width / 2)
    # The grip point (turned with the leaf) is on the lever's axis, inside the capsule.
    grip = (T_base_doorway * g.T_doorway_grip(angle)).translation
    lever = obs["door_lever"]
    assert inside_capsule(lever, grip)
    axis_point = lever.T_base.act(np.array([0.0, 0.0, -lever.size[1]]))
    assert (
        np.linalg.norm(
            axis_point
            - (T_base_doorway * g.T_doorway_leaf(angle) * g.T_hinge_handle_axis).translation
        )
        < 1e-9
    )
    # Jambs on both sides of the clear width, the wall around them.
    for side, sign in (("left", 1.0), ("right", -1.0)):
        jamb = T_base_doorway.actInv(obs[f"frame_jamb_{side}"].T_base.translation)
        assert jamb[1] == pytest.approx(sign * (spec.width / 2 + 0.03))
        wall = T_base_doorway.actInv(obs[f"wall_{side}"].T_base.translation)
        assert abs(wall[0]) < 1e-9 and sign * wall[1] > spec.width / 2


def test_names_are_checked(world: CollisionWorld) -> None:
    with pytest.raises(UnknownCollisionNameError, match="available"):
        world.allow(["l_gripper_plam_link"], ["door_lever"])
    with pytest.raises(UnknownCollisionNameError, match="door_lever"):
        world.allow(GRIPPER_LINKS["left"], ["door_levr"])
    world.allow(["l_wrist_roll_link"], ["door_leaf"])  # a link without a box: accepted
    world.disallow_all()
    with pytest.raises(InvalidSpecError):
        Obstacle("x", "sphere", pin.SE3.Identity(), (0.1,))  # type: ignore[arg-type]
    with pytest.raises(InvalidSpecError):
        world.set_obstacles([Obstacle("base_link", "box", pin.SE3.Identity(), (1, 1, 1))])


def test_moving_obstacles_updates_the_checks(
    robot: RobotModel, spec: DoorSpec, q_tuck: np.ndarray
) -> None:
    """Same names and sizes: poses are updated in place, and every checker sees them."""
    w = CollisionWorld(robot)
    far = pin.SE3(np.eye(3), np.array([3.0, 0.0, 0.0]))
    near = pin.SE3(np.eye(3), np.array([0.2, 0.0, 0.0]))  # the wall through the robot
    w.set_obstacles(obstacles_for(spec, far))
    checker = w.group_checker(GROUP)
    checker.set_fixed(q_tuck)
    assert w.is_valid(q_tuck)
    w.set_obstacles(obstacles_for(spec, near))
    assert not w.is_valid(q_tuck)
    assert not checker.is_valid(q_tuck[robot.group_indices(GROUP)])
    w.set_obstacles(obstacles_for(spec, far))
    assert w.is_valid(q_tuck) and checker.is_valid(q_tuck[robot.group_indices(GROUP)])
