"""Tests of dooropen.kinematics and dooropen.ik: invariants, not examples."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pinocchio as pin
import pytest

from dooropen.ik import JointChain
from dooropen.kinematics import (
    GROUPS,
    TOOL_FRAMES,
    TUCK_LEFT,
    TUCK_RIGHT,
    Configuration,
    IKError,
    RobotModel,
    UnknownKinematicNameError,
    UnreachableError,
    solve_ik,
    srdf_disabled_pairs,
    srdf_group_state,
)

ARMS = ("left_arm", "right_arm")
N_TARGETS = 60


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def planar() -> RobotModel:
    return RobotModel("planar")


def neutral(robot: RobotModel, group: str) -> np.ndarray:
    """Mid-range of the bounded joints, zero for continuous ones (not a target)."""
    lo, hi = robot.limits(group, sampling=True)
    return np.where(robot.continuous(group), 0.0, 0.5 * (lo + hi))


def pose_error(T_a: pin.SE3, T_b: pin.SE3) -> tuple[float, float]:
    """Return (distance [m], angle [rad]) between two poses."""
    d = T_a.actInv(T_b)
    return float(np.linalg.norm(d.translation)), float(np.linalg.norm(pin.log3(d.rotation)))


@pytest.mark.parametrize("group", ARMS)
def test_ik_reaches_fk_targets_within_limits(robot: RobotModel, group: str) -> None:
    rng = np.random.default_rng(2024)
    lo, hi = robot.limits(group)
    cont = robot.continuous(group)
    seed = neutral(robot, group)
    frame = TOOL_FRAMES[group]
    for _ in range(N_TARGETS):
        T = robot.fk(frame, robot.random_configuration(group, rng), group=group)
        res = solve_ik(robot, group, None, T, seed, time_limit_s=None)
        assert res.success
        assert res.position_residual <= 1e-3 and res.rotation_residual <= 0.01
        pos, rot = pose_error(T, robot.fk(frame, res.q, group=group))
        assert pos <= 1e-3 + 1e-12 and rot <= 0.01 + 1e-12
        assert np.all(res.q[~cont] >= lo[~cont]) and np.all(res.q[~cont] <= hi[~cont])
        assert np.all(np.abs(res.q[cont] - seed[cont]) <= math.pi + 1e-12)
        assert not res.q.flags.writeable


def test_continuous_joints_stay_near_a_wound_seed(robot: RobotModel) -> None:
    seed = neutral(robot, "left_arm")
    cont = robot.continuous("left_arm")
    seed[cont] += 4 * math.pi  # a wound-up wrist: the answer must not jump back by 4 pi
    T = robot.fk("l_gripper_tool_frame", seed + 0.05, group="left_arm")
    res = solve_ik(robot, "left_arm", None, T, seed, time_limit_s=None)
    assert np.all(np.abs(res.q[cont] - seed[cont]) <= math.pi)
    assert np.allclose(res.q, seed + 0.05, atol=0.2)


def test_unreachable_target_raises_with_best_residuals(robot: RobotModel) -> None:
    T = pin.SE3(np.eye(3), np.array([3.0, 0.0, 1.0]))
    with pytest.raises(UnreachableError) as info:
        solve_ik(robot, "left_arm", None, T, neutral(robot, "left_arm"), time_limit_s=None)
    err = info.value
    assert isinstance(err, IKError)
    assert err.position_residual > 1e-3 and err.position_residual > 1.5
    assert not err.result.success and err.result.restarts > 0
    lo, hi = robot.limits("left_arm")
    assert np.all(err.q >= lo) and np.all(err.q <= hi)
    res = solve_ik(robot, "left_arm", None, T, None, restarts=2, raise_on_failure=False)
    assert not res.success and res.restarts <= 2


def test_target_in_another_frame_gives_the_same_joints(robot: RobotModel) -> None:
    group, frame = "right_arm", "r_gripper_tool_frame"
    seed = neutral(robot, group)
    T_base_target = robot.fk(frame, robot.random_configuration(group, 7), group=group)
    direct = solve_ik(robot, group, frame, T_base_target, seed, time_limit_s=None)
    T_base_in = pin.SE3(pin.rpy.rpyToMatrix(0.3, -0.2, 1.1), np.array([0.5, -0.4, 0.9]))
    T_in_target = T_base_in.actInv(T_base_target)
    offset = solve_ik(
        robot, group, frame, T_in_target, seed, T_base_in=T_base_in, time_limit_s=None
    )
    assert np.allclose(offset.q, direct.q, atol=1e-6)
    # the same through a frame of the model, given by name
    conf = Configuration(robot, robot.with_group(robot.reference_joints(), group, seed))
    T_torso_target = conf.T_base_frame("torso_lift_link").actInv(T_base_target)
    named = solve_ik(
        robot, group, frame, T_torso_target, conf, in_frame="torso_lift_link", time_limit_s=None
    )
    assert np.allclose(named.q, direct.q, atol=1e-6)


def test_torso_height_is_taken_from_the_seed_configuration(robot: RobotModel) -> None:
    x = robot.joint_vector({"torso_lift_joint": 0.25})
    conf = Configuration(robot, robot.with_group(x, "left_arm", neutral(robot, "left_arm")))
    T = conf.T_base_frame("l_gripper_tool_frame") * pin.SE3(np.eye(3), np.array([0.05, 0, 0]))
    res = solve_ik(robot, "left_arm", None, T, conf, time_limit_s=None)
    conf.update(robot.with_group(conf.q_joint, "left_arm", res.q))
    pos, rot = pose_error(conf.T_base_frame("l_gripper_tool_frame"), T)
    assert pos <= 1e-3 and rot <= 0.01


def test_configuration_is_read_only_and_update_recomputes_fk(robot: RobotModel) -> None:
    conf = Configuration(robot)
    with pytest.raises(ValueError):
        conf.q[0] = 1.0
    with pytest.raises(ValueError):
        conf.q_joint[0] = 1.0
    before = conf.T_base_frame("l_gripper_tool_frame")
    q_new = robot.with_group(conf.q_joint, "left_arm", robot.random_configuration("left_arm", 3))
    conf.update(q_new)
    after = conf.T_base_frame("l_gripper_tool_frame")
    assert pose_error(before, after)[0] > 1e-3
    assert pose_error(after, robot.fk("l_gripper_tool_frame", q_new))[0] < 1e-12
    assert np.array_equal(conf.q_joint, q_new)
    assert np.allclose(robot.to_pin(q_new), conf.q)


@pytest.mark.parametrize("base", ["fixed", "planar"])
@pytest.mark.parametrize("reference", ["local", "world", "local_world_aligned"])
def test_frame_jacobian_matches_finite_differences(base: str, reference: str) -> None:
    robot = RobotModel(base)  # type: ignore[arg-type]
    rng = np.random.default_rng(5)
    x = robot.reference_joints()
    for group in ("left_arm", "right_arm", "torso"):
        x = robot.with_group(x, group, robot.random_configuration(group, rng))
    if base == "planar":
        x[robot.group_indices("base")] = [0.4, -0.3, 0.8]
    frame, h = "l_gripper_tool_frame", 1e-6
    conf = Configuration(robot, x)
    J = conf.frame_jacobian(frame, reference)
    T0 = conf.T_world_frame(frame)
    probe = Configuration(robot, x)
    for i in range(robot.nv):
        dx = np.zeros(robot.nv)
        dx[i] = h
        probe.update(x + dx)
        T1 = probe.T_world_frame(frame)
        v_local = pin.log6(T0.actInv(T1)).vector / h
        if reference == "local":
            expected = v_local
        elif reference == "world":
            expected = T0.toActionMatrix() @ v_local
        else:
            expected = pin.SE3(T0.rotation, np.zeros(3)).toActionMatrix() @ v_local
        np.testing.assert_allclose(J[:, i], expected, atol=1e-5)


def test_planar_base_moves_the_tool_in_odom(planar: RobotModel) -> None:
    assert planar.world_frame == "odom_combined"
    x = planar.joint_vector({"base_yaw": 0.7, "l_elbow_flex_joint": -1.0})
    conf = Configuration(planar, x)
    T0 = conf.get_transform("l_gripper_tool_frame", "odom_combined")
    T_base0 = conf.T_base_frame("l_gripper_tool_frame")
    conf.update({"base_x": 1.0})
    T1 = conf.get_transform("l_gripper_tool_frame", "odom")
    np.testing.assert_allclose(T1.translation - T0.translation, [1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(T1.rotation, T0.rotation, atol=1e-12)
    assert pose_error(conf.T_base_frame("l_gripper_tool_frame"), T_base0)[0] < 1e-12
    T_odom_base = conf.get_transform("base_footprint", "odom_combined")
    np.testing.assert_allclose(T_odom_base.translation, [1.0, 0.0, 0.0], atol=1e-12)


def test_planar_ik_with_target_in_odom(planar: RobotModel) -> None:
    conf = Configuration(planar, {"base_x": -1.5, "base_y": 0.3, "base_yaw": 2.5})
    q_arm = planar.random_configuration("left_arm", 11)
    probe = Configuration(planar, planar.with_group(conf.q_joint, "left_arm", q_arm))
    T_odom_target = probe.get_transform("l_gripper_tool_frame", "odom_combined")
    res = solve_ik(
        planar, "left_arm", None, T_odom_target, conf, in_frame="odom_combined", time_limit_s=None
    )
    conf.update(planar.with_group(conf.q_joint, "left_arm", res.q))
    pos, rot = pose_error(conf.get_transform("l_gripper_tool_frame", "odom"), T_odom_target)
    assert pos <= 1e-3 and rot <= 0.01


def test_joint_space_and_pinocchio_q_round_trip(robot: RobotModel, planar: RobotModel) -> None:
    for model in (robot, planar):
        lo, hi = model.limits(sampling=True)
        x = np.random.default_rng(1).uniform(np.maximum(lo, -2.0), np.minimum(hi, 2.0))
        q = model.to_pin(x)
        assert q.shape == (model.model.nq,)
        np.testing.assert_allclose(model.from_pin(q), x, atol=1e-12)
    i = robot.joint_index("l_forearm_roll_joint")
    joint = robot.model.joints[robot.model.getJointId("l_forearm_roll_joint")]
    x = robot.joint_vector({"l_forearm_roll_joint": 0.5})
    np.testing.assert_allclose(
        robot.to_pin(x)[joint.idx_q : joint.idx_q + 2], [math.cos(0.5), math.sin(0.5)]
    )
    assert x[i] == 0.5
    assert robot.as_dict(x, "left_arm")["l_forearm_roll_joint"] == 0.5
    assert list(robot.as_dict(x, "left_arm")) == list(GROUPS["left_arm"])
    assert Configuration(robot, x).group_values("left_arm")[4] == 0.5


def test_groups_are_serial_chains_in_kinematic_order(robot: RobotModel) -> None:
    m = robot.model
    for group in ARMS:
        ids = [m.getJointId(j) for j in GROUPS[group]]
        assert all(m.parents[b] == a for a, b in itertools.pairwise(ids))
        assert m.names[m.parents[ids[0]]] == "torso_lift_joint"
    assert GROUPS["left_arm"][3] == "l_elbow_flex_joint"
    with pytest.raises(IKError):
        JointChain(m, list(reversed(GROUPS["left_arm"])))


def test_limits_velocity_limits_and_sampling(robot: RobotModel) -> None:
    lo, hi = robot.limits("left_arm")
    cont = robot.continuous("left_arm")
    assert list(np.flatnonzero(cont)) == [4, 6]  # forearm roll, wrist roll
    assert np.all(np.isinf(lo[cont])) and np.all(np.isinf(hi[cont]))
    assert lo[3] == pytest.approx(-2.3213) and hi[3] == 0.0
    np.testing.assert_allclose(
        robot.velocity_limits("left_arm"), [2.088, 2.082, 3.27, 3.3, 3.6, 3.078, 3.6]
    )
    assert robot.velocity_limits("torso")[0] == pytest.approx(0.013)
    slo, shi = robot.limits("left_arm", sampling=True)
    rng = np.random.default_rng(0)
    for _ in range(100):
        q = robot.random_configuration("left_arm", rng)
        assert np.all(q >= slo) and np.all(q <= shi)


def test_srdf_tuck_states_and_disabled_pairs(robot: RobotModel) -> None:
    assert tuple(TUCK_LEFT) == GROUPS["left_arm"]
    assert tuple(TUCK_RIGHT) == GROUPS["right_arm"]
    assert (
        TUCK_LEFT["l_elbow_flex_joint"]
        == srdf_group_state("tuck_left_arm")["l_elbow_flex_joint"]
        == pytest.approx(-1.68339)
    )
    for tuck, group in ((TUCK_LEFT, "left_arm"), (TUCK_RIGHT, "right_arm")):
        lo, hi = robot.limits(group)
        q = np.array(list(tuck.values()))
        assert np.all(q >= lo) and np.all(q <= hi)
    pairs = srdf_disabled_pairs()
    assert ("base_link", "bl_caster_l_wheel_link") in pairs
    assert len(pairs) > 1000 and all(a < b for a, b in pairs)


def test_unknown_names_raise_with_alternatives(robot: RobotModel) -> None:
    with pytest.raises(UnknownKinematicNameError, match="left_arm"):
        robot.group_indices("left_amr")
    with pytest.raises(KeyError):
        robot.frame_id("no_such_frame")
    with pytest.raises(UnknownKinematicNameError):
        srdf_group_state("untuck")
    with pytest.raises(IKError, match="not one of the chain"):
        solve_ik(robot, "left_arm", "r_gripper_tool_frame", pin.SE3.Identity())


def test_target_given_through_the_frame_tree_gives_the_same_joints(robot: RobotModel) -> None:
    from dooropen.frames import FrameTree, planar_se3

    group, frame = "left_arm", "l_gripper_tool_frame"
    seed = neutral(robot, group)
    T_base_target = robot.fk(frame, robot.random_configuration(group, 11), group=group)
    direct = solve_ik(robot, group, frame, T_base_target, seed, time_limit_s=None)
    # A door-like chain: odom -> base_footprint, odom -> doors -> handle_grip (= the target).
    tree = FrameTree()
    T_odom_base = planar_se3(1.2, -0.7, 2.1)
    T_odom_doors = planar_se3(2.0, 0.3, -0.4)
    tree.set_transform("odom_combined", "base_footprint", T_odom_base, 5.0)
    tree.set_transform("odom_combined", "doors", T_odom_doors, 5.0, static=True)
    T_doors_grip = T_odom_doors.actInv(T_odom_base * T_base_target)
    tree.set_transform("doors", "handle_grip", T_doors_grip, 5.0, static=True)
    via_tree = solve_ik(
        robot,
        group,
        frame,
        tree.lookup_transform("base_footprint", "handle_grip"),
        seed,
        time_limit_s=None,
    )
    assert np.allclose(via_tree.q, direct.q, atol=1e-6)


def test_frame_ids_are_pinocchios_and_unknown_frames_still_raise() -> None:
    from dooropen.kinematics import RobotModel, UnknownKinematicNameError

    robot = RobotModel()
    for name in ("l_gripper_tool_frame", "base_footprint", "l_gripper_tool_frame"):
        assert robot.frame_id(name) == robot.model.getFrameId(name)
    with pytest.raises(UnknownKinematicNameError):
        robot.frame_id("no_such_frame")
    with pytest.raises(UnknownKinematicNameError):  # not cached as found
        robot.frame_id("no_such_frame")
