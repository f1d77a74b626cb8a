"""Arm planning: joint and pose goals, failures, Cartesian lines and arcs, time parameterisation."""

from __future__ import annotations

import math
import time

import numpy as np
import pinocchio as pin
import pytest

from dooropen.collision import GRIPPER_LINKS, CollisionWorld, door_obstacles
from dooropen.door import DoorSpec
from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import TUCK_LEFT, TUCK_RIGHT, Configuration, RobotModel, solve_ik
from dooropen.planning import (
    ArmPlanner,
    JointPath,
    PlanningError,
    Trajectory,
    time_parameterize,
    validity,
)

GROUP, TOOL = "left_arm", "l_gripper_tool_frame"
RECHECK_STEP = 0.0015  # [rad] per joint: below resolution / 10 in the lever metric (l <= 1.06 m)


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def spec() -> DoorSpec:
    return DoorSpec()  # the thesis' door: hinge right, push, the left arm works


def T_base_doors_at(spec: DoorSpec, before_hinge: float) -> pin.SE3:
    """`doors` in base_footprint with the base on the doorway's centre line."""
    g = spec.geometry
    return pin.SE3(np.eye(3), np.array([before_hinge, -g.sy * spec.width / 2, 0.0]))


def make_world(
    robot: RobotModel, spec: DoorSpec, angle: float, before_hinge: float
) -> CollisionWorld:
    g = spec.geometry
    w = CollisionWorld(robot)
    w.set_obstacles(
        door_obstacles(
            T_base_doors_at(spec, before_hinge),
            spec.description(),
            g.T_hinge_handle_axis,
            g.grip_offset,
            angle,
        )
    )
    return w


@pytest.fixture(scope="module")
def world(robot: RobotModel, spec: DoorSpec) -> CollisionWorld:
    """The closed door, the base where the opener stands (the grip 0.6 m ahead)."""
    grip_x = float(
        (spec.geometry.T_hinge_handle_axis * spec.geometry.T_handle_axis_grip).translation[0]
    )
    return make_world(robot, spec, 0.0, 0.6 - grip_x)


@pytest.fixture(scope="module")
def q_tuck(robot: RobotModel) -> np.ndarray:
    return robot.joint_vector({**TUCK_LEFT, **TUCK_RIGHT})


@pytest.fixture(scope="module")
def planner(robot: RobotModel, world: CollisionWorld) -> ArmPlanner:
    return ArmPlanner(robot, world, GROUP)


def tool_pose(p: np.ndarray) -> pin.SE3:
    x, y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    return pin.SE3(np.column_stack([x, y, np.cross(x, y)]), np.asarray(p, float))


def random_valid(
    robot: RobotModel,
    world: CollisionWorld,
    q_ref: np.ndarray,
    rng: np.random.Generator,
    box: tuple[np.ndarray, np.ndarray] | None = None,
    clearance: bool = False,
) -> np.ndarray:
    """A collision-free random arm configuration (hand inside ``box`` = (lo, hi) if given).

    With ``clearance``, free with the planner's clearance too (no fallback to finer steps).
    """
    checker = ArmPlanner(robot, world, GROUP).checker if clearance else world.group_checker(GROUP)
    checker.set_fixed(q_ref)
    while True:
        v = robot.random_configuration(GROUP, rng)
        if box is not None:
            p = robot.fk(TOOL, v, group=GROUP, reference=q_ref).translation
            if not (np.all(p >= box[0]) and np.all(p <= box[1])):
                continue
        if checker.is_valid(v):
            return v


def recheck(robot: RobotModel, world: CollisionWorld, q_full: np.ndarray, path: JointPath) -> None:
    """Every segment collision-free at steps of RECHECK_STEP, with the whole-robot checker."""
    idx = robot.group_indices(GROUP)
    for a, b in zip(path.positions[:-1], path.positions[1:], strict=True):
        n = max(1, math.ceil(np.abs(b - a).max() / RECHECK_STEP))
        for t in np.linspace(0.0, 1.0, n + 1):
            q = q_full.copy()
            q[idx] = a + t * (b - a)
            assert world.is_valid(q), world.collisions(q)


FRONT = (np.array([0.35, -0.1, 0.75]), np.array([0.6, 0.5, 1.3]))


def test_paths_are_collision_free_at_a_tenth_of_the_resolution(
    robot: RobotModel, spec: DoorSpec, world: CollisionWorld, q_tuck: np.ndarray
) -> None:
    rng = np.random.default_rng(11)
    idx = robot.group_indices(GROUP)
    queries = []
    for _ in range(4):  # in front of the closed door
        a = random_valid(robot, world, q_tuck, rng, FRONT, clearance=True)
        b = random_valid(robot, world, q_tuck, rng, FRONT, clearance=True)
        queries.append((world, robot.with_group(q_tuck, GROUP, a), b))
    # From both arms tucked (a narrow start) to in front of the handle.
    queries.append((world, q_tuck, random_valid(robot, world, q_tuck, rng, FRONT, clearance=True)))
    # Past the half-open leaf: hand before the wall to past its plane (a true detour).
    half = make_world(robot, spec, 0.8, 0.6)
    T_doorway_base = (
        T_base_doors_at(spec, 0.6) * spec.geometry.T_doorway_hinge.inverse()
    ).inverse()
    planner_half = ArmPlanner(robot, half, GROUP)
    methods = []
    while len(queries) < 7:
        a = random_valid(robot, half, q_tuck, rng, clearance=True)
        b = random_valid(robot, half, q_tuck, rng, clearance=True)
        pa = T_doorway_base.act(robot.fk(TOOL, a, group=GROUP, reference=q_tuck).translation)
        pb = T_doorway_base.act(robot.fk(TOOL, b, group=GROUP, reference=q_tuck).translation)
        if not (-0.25 < pa[0] < -0.08 and 0.1 < pb[0] < 0.3 and abs(pb[1]) < 0.3):
            continue
        if planner_half.segment_valid(q_tuck, a, b):
            continue
        queries.append((half, robot.with_group(q_tuck, GROUP, a), b))
    for w, q_full, goal in queries:
        planner = ArmPlanner(robot, w, GROUP)
        path = planner.plan_to_joints(q_full, goal)
        methods.append(planner.last_stats.method)
        assert planner.last_stats.clearance
        assert path.names == robot.groups[GROUP]
        assert np.array_equal(path.positions[0], q_full[idx])  # start and goal match exactly
        assert np.array_equal(path.positions[-1], goal)
        recheck(robot, w, q_full, path)
    assert "RRTConnect" in methods  # the narrow queries went through OMPL


@pytest.fixture(scope="module")
def narrow(
    robot: RobotModel, spec: DoorSpec, world: CollisionWorld, q_tuck: np.ndarray
) -> list[tuple[CollisionWorld, np.ndarray, np.ndarray]]:
    """Queries that need OMPL: from the tuck to in front of the handle, past the open leaf."""
    rng = np.random.default_rng(21)
    idx = robot.group_indices(GROUP)
    tucked = ArmPlanner(robot, world, GROUP)
    queries: list[tuple[CollisionWorld, np.ndarray, np.ndarray]] = []
    while len(queries) < 3:
        goal = random_valid(robot, world, q_tuck, rng, FRONT, clearance=True)
        if not tucked.segment_valid(q_tuck, q_tuck[idx], goal):
            queries.append((world, q_tuck, goal))
    half = make_world(robot, spec, 0.8, 0.6)
    T_doorway_base = (
        T_base_doors_at(spec, 0.6) * spec.geometry.T_doorway_hinge.inverse()
    ).inverse()
    planner_half = ArmPlanner(robot, half, GROUP)
    while len(queries) < 6:
        a = random_valid(robot, half, q_tuck, rng, clearance=True)
        b = random_valid(robot, half, q_tuck, rng, clearance=True)
        pa = T_doorway_base.act(robot.fk(TOOL, a, group=GROUP, reference=q_tuck).translation)
        pb = T_doorway_base.act(robot.fk(TOOL, b, group=GROUP, reference=q_tuck).translation)
        if not (-0.25 < pa[0] < -0.08 and 0.1 < pb[0] < 0.3 and abs(pb[1]) < 0.3):
            continue
        if not planner_half.segment_valid(q_tuck, a, b):
            queries.append((half, robot.with_group(q_tuck, GROUP, a), b))
    return queries


def check_path(
    robot: RobotModel,
    planner: ArmPlanner,
    w: CollisionWorld,
    q_full: np.ndarray,
    goal: np.ndarray,
    path: JointPath,
) -> None:
    """An OMPL path with the clearance, from the start to the goal exactly, collision-free."""
    idx = robot.group_indices(GROUP)
    stats = planner.last_stats
    assert stats is not None and stats.method == "RRTConnect" and stats.clearance
    assert np.array_equal(path.positions[0], q_full[idx])
    assert np.array_equal(path.positions[-1], goal)
    recheck(robot, w, q_full, path)


def test_the_check_order_and_its_coarse_prefix() -> None:
    for n in (1, 2, 3, 7, 8, 9, 16, 50, 101):
        order, coarse = validity._check_order(n)
        assert sorted(order) == list(range(1, n + 1)) and order[0] == n
        checked = sorted({0, *order[:coarse]})
        assert 1 <= coarse <= n
        assert max(np.diff(checked), default=n) <= validity._LAZY_SPAN
        assert coarse == 1 or max(np.diff(sorted({0, *order[: coarse - 1]}))) > 1


def test_lazy_edges_are_checked_in_full_and_repaired(
    robot: RobotModel,
    narrow: list[tuple[CollisionWorld, np.ndarray, np.ndarray]],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # OMPL's edges checked at their end state only: many collide when checked in full.
    monkeypatch.setattr(validity, "_LAZY_SPAN", 10**6)
    validity._check_order.cache_clear()
    try:
        repairs = 0
        for w, q_full, goal in narrow:
            planner = ArmPlanner(robot, w, GROUP)
            path = planner.plan_to_joints(q_full, goal)
            assert planner.last_stats is not None
            repairs += planner.last_stats.n_repairs
            check_path(robot, planner, w, q_full, goal, path)
        assert repairs > 0
    finally:
        monkeypatch.undo()
        validity._check_order.cache_clear()


def test_a_failed_repair_plans_the_whole_query_again(
    robot: RobotModel,
    narrow: list[tuple[CollisionWorld, np.ndarray, np.ndarray]],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    original = ArmPlanner._repair
    calls = []

    def fails_first(
        self: ArmPlanner, a: list[float], b: list[float], deadline: float
    ) -> list[list[float]] | None:
        calls.append(self._q.n_replans)
        return None if self._q.n_replans == 0 else original(self, a, b, deadline)

    monkeypatch.setattr(ArmPlanner, "_repair", fails_first)
    for w, q_full, goal in narrow:
        calls.clear()
        planner = ArmPlanner(robot, w, GROUP)
        path = planner.plan_to_joints(q_full, goal)
        # A lazy path whose edges were all replaced by shortcuts needs no repair.
        assert planner.last_stats is not None
        assert planner.last_stats.replanned == bool(calls)
        check_path(robot, planner, w, q_full, goal, path)


def test_no_simplification_time_still_returns_checked_paths(
    robot: RobotModel, narrow: list[tuple[CollisionWorld, np.ndarray, np.ndarray]]
) -> None:
    for w, q_full, goal in narrow:
        planner = ArmPlanner(robot, w, GROUP, simplify_time=0.0)
        path = planner.plan_to_joints(q_full, goal)
        check_path(robot, planner, w, q_full, goal, path)


def test_the_fallback_mode_near_an_obstacle(
    robot: RobotModel, world: CollisionWorld, q_tuck: np.ndarray
) -> None:
    """A goal within the clearance of something: its query runs in the fallback mode."""
    rng = np.random.default_rng(3)
    idx = robot.group_indices(GROUP)
    planner = ArmPlanner(robot, world, GROUP)
    found = 0
    while found < 3:
        goal = random_valid(robot, world, q_tuck, rng, FRONT)
        planner.checker.set_fixed(q_tuck)
        if planner.checker.is_valid(goal):
            continue  # it has the clearance
        found += 1
        path = planner.plan_to_joints(q_tuck, goal)
        assert planner.last_stats is not None and not planner.last_stats.clearance
        assert np.array_equal(path.positions[0], q_tuck[idx])
        assert np.array_equal(path.positions[-1], goal)
        for row in path.positions:
            assert world.is_valid(robot.with_group(q_tuck, GROUP, row))
        # Every segment is checked without the clearance at the fingertips' half thickness.
        recheck(robot, world, q_tuck, path)


def test_an_impossible_goal_fails_quickly_with_the_error(
    robot: RobotModel, world: CollisionWorld, planner: ArmPlanner, q_tuck: np.ndarray
) -> None:
    # A goal with the arm in the wall.
    goal = np.array([0.5, 0.0, 0.0, -0.1, 0.0, -0.1, 0.0])
    with pytest.raises(PlanningError) as err:
        planner.plan_to_joints(q_tuck, goal)
    assert planner._q.n_checks == 2  # quickly: the start and the goal (counts, not the clock)
    assert err.value.status == "INVALID_GOAL"
    assert any(b.startswith(("wall", "frame", "door")) for _, b in err.value.collisions)
    # Outside the joint limits.
    with pytest.raises(PlanningError, match="limits") as err:
        planner.plan_to_joints(q_tuck, np.array([3.0, 0.0, 0.0, -0.1, 0.0, -0.1, 0.0]))
    assert err.value.status == "INVALID_GOAL"
    # A pose 3 m away: no IK solution.
    with pytest.raises(PlanningError) as err:
        planner.plan_to_pose(q_tuck, tool_pose(np.array([3.0, 0.0, 1.0])))
    assert err.value.status == "INVALID_GOAL"
    assert planner._q.n_checks == 1  # quickly: IK gave up after 4 misses, only the start checked
    # A start in collision.
    bad = robot.with_group(q_tuck, GROUP, goal)
    with pytest.raises(PlanningError) as err:
        planner.plan_to_joints(bad, q_tuck[robot.group_indices(GROUP)])
    assert err.value.status == "INVALID_START" and err.value.collisions
    # No time to solve a detour: OMPL's own status (one lucky first iteration may solve one).
    rng = np.random.default_rng(2)
    statuses = []
    while len(statuses) < 3:
        goal = random_valid(robot, world, q_tuck, rng, FRONT)
        if planner.segment_valid(q_tuck, q_tuck[robot.group_indices(GROUP)], goal):
            continue
        t0 = time.perf_counter()
        try:
            planner.plan_to_joints(q_tuck, goal, time_limit=1e-4)
            statuses.append("EXACT_SOLUTION")
        except PlanningError as exc:
            statuses.append(exc.status)
        assert time.perf_counter() - t0 < 2.0  # the wall-clock safety net fired (loaded machine)
    assert set(statuses) <= {"TIMEOUT", "APPROXIMATE_SOLUTION", "EXACT_SOLUTION"}
    assert statuses.count("EXACT_SOLUTION") < 3, statuses


def test_a_thousand_queries_in_a_loop(
    robot: RobotModel, world: CollisionWorld, q_tuck: np.ndarray
) -> None:
    rng = np.random.default_rng(5)
    configs = [random_valid(robot, world, q_tuck, rng, FRONT) for _ in range(20)]
    wall = np.array([0.5, 0.0, 0.0, -0.1, 0.0, -0.1, 0.0])
    solved = failed = 0
    for k in range(1000):
        a, b = configs[k % 20], configs[(7 * k + 3) % 20]
        goal = wall if k % 25 == 0 else b
        planner = ArmPlanner(robot, world, GROUP, simplify_time=0.005)
        try:
            path = planner.plan_to_joints(robot.with_group(q_tuck, GROUP, a), goal)
        except PlanningError as exc:
            failed += 1
            assert exc.status == "INVALID_GOAL"
            continue
        solved += 1
        assert np.array_equal(path.positions[-1], goal)
    assert solved == 960 and failed == 40


def test_plan_to_pose_reaches_the_pose(
    robot: RobotModel,
    spec: DoorSpec,
    world: CollisionWorld,
    planner: ArmPlanner,
    q_tuck: np.ndarray,
) -> None:
    g = spec.geometry
    grip_x = float((g.T_hinge_handle_axis * g.T_handle_axis_grip).translation[0])
    T_base_grip = T_base_doors_at(spec, 0.6 - grip_x) * g.T_hinge_handle_axis * g.T_handle_axis_grip
    T_pre = tool_pose(T_base_grip.translation - np.array([0.12, 0.0, 0.0]))
    path = planner.plan_to_pose(q_tuck, T_pre, rng=3)
    q_end = robot.with_group(q_tuck, GROUP, path.positions[-1])
    T = Configuration(robot, q_end).T_base_frame(TOOL)
    assert np.linalg.norm(T.translation - T_pre.translation) < 1e-3
    assert np.linalg.norm(pin.log3(T.rotation.T @ T_pre.rotation)) < 0.01
    cont = robot.continuous(GROUP)
    assert np.all(np.abs(path.positions[-1][cont] - path.positions[0][cont]) <= math.pi)
    recheck(robot, world, q_tuck, path)


def grasp(robot: RobotModel, spec: DoorSpec, q_tuck: np.ndarray, world: CollisionWorld):
    """The hand on the lever's grip point (fingers forward) and the handle_axis frame."""
    g = spec.geometry
    grip_x = float((g.T_hinge_handle_axis * g.T_handle_axis_grip).translation[0])
    T_axis = T_base_doors_at(spec, 0.6 - grip_x) * g.T_hinge_handle_axis
    T_grip = T_axis * g.T_handle_axis_grip
    res = solve_ik(robot, GROUP, None, tool_pose(T_grip.translation), q_tuck, rng=1,
                   time_limit_s=None, restarts=30)  # fmt: skip
    q = robot.with_group(q_tuck, GROUP, res.q)
    with world.allowed(GRIPPER_LINKS["left"], ["door_lever"]):
        assert world.is_valid(q)
    return q, T_axis


def test_arc_about_the_handle_axis_stays_on_the_circle(
    robot: RobotModel,
    spec: DoorSpec,
    world: CollisionWorld,
    planner: ArmPlanner,
    q_tuck: np.ndarray,
) -> None:
    q, T_axis = grasp(robot, spec, q_tuck, world)
    c, u = T_axis.translation, T_axis.rotation[:, 0]
    with world.allowed(GRIPPER_LINKS["left"], ["door_lever"]):
        arc = planner.cartesian_arc(q, c, u, 0.8)
    assert arc.fraction == 1.0 and arc.reason == "complete"
    P = arc.path.positions
    assert np.array_equal(P[0], q[robot.group_indices(GROUP)])
    steps = np.abs(np.diff(P, axis=0)).max(axis=1)
    assert steps.max() == pytest.approx(arc.max_joint_step)
    assert steps.max() < 0.05  # no joint jump (the bound is 0.15 rad)
    T0 = Configuration(robot, q).T_base_frame(TOOL)

    def on_circle(row: np.ndarray) -> tuple[float, float]:
        p = Configuration(robot, robot.with_group(q, GROUP, row)).T_base_frame(TOOL).translation
        d, d0 = p - c, T0.translation - c
        radial = np.linalg.norm(d - (d @ u) * u) - np.linalg.norm(d0 - (d0 @ u) * u)
        return abs(radial), abs(d @ u - d0 @ u)

    mids = (P[:-1] + P[1:]) / 2
    worst = max(max(on_circle(row)) for row in np.vstack([P, mids]))
    assert worst < 0.002
    # The end: the start pose turned 0.8 rad about the axis.
    T_end = Configuration(robot, robot.with_group(q, GROUP, P[-1])).T_base_frame(TOOL)
    R = pin.AngleAxis(0.8, u).matrix()
    expected = pin.SE3(R, c - R @ c) * T0
    assert np.linalg.norm(T_end.translation - expected.translation) < 1e-3
    assert np.linalg.norm(pin.log3(T_end.rotation.T @ expected.rotation)) < 0.01


def test_cartesian_line_and_its_blocked_fraction(
    robot: RobotModel,
    spec: DoorSpec,
    world: CollisionWorld,
    planner: ArmPlanner,
    q_tuck: np.ndarray,
) -> None:
    q, _ = grasp(robot, spec, q_tuck, world)
    T0 = Configuration(robot, q).T_base_frame(TOOL)
    back = pin.SE3(T0.rotation, T0.translation - np.array([0.15, 0.0, 0.0]))
    with world.allowed(GRIPPER_LINKS["left"], ["door_lever"]):
        line = planner.cartesian_line(q, back)
    assert line.fraction == 1.0
    for row in line.path.positions:
        p = Configuration(robot, robot.with_group(q, GROUP, row)).T_base_frame(TOOL).translation
        assert abs(p[1] - T0.translation[1]) < 1e-3 and abs(p[2] - T0.translation[2]) < 1e-3
    # Without the allowance the start (fingers on the lever) is in collision: nothing done.
    blocked = planner.cartesian_line(q, back)
    assert blocked.fraction == 0.0 and "collision" in blocked.reason
    # Pushing 20 cm into the door stops at the leaf.
    start = robot.with_group(q, GROUP, line.path.positions[-1])
    T1 = Configuration(robot, start).T_base_frame(TOOL)
    into = pin.SE3(T1.rotation, T1.translation + np.array([0.35, -0.2, 0.0]))
    res = planner.cartesian_line(start, into)
    assert 0.0 < res.fraction < 1.0 and "collision" in res.reason
    assert res.path.positions.shape[1] == 7


def test_continuous_joints_stay_unwrapped(
    robot: RobotModel, world: CollisionWorld, planner: ArmPlanner, q_tuck: np.ndarray
) -> None:
    rng = np.random.default_rng(8)
    a = random_valid(robot, world, q_tuck, rng, FRONT)
    goal = a.copy()
    goal[robot.continuous(GROUP)] += 4.0  # more than pi: taken literally
    path = planner.plan_to_joints(robot.with_group(q_tuck, GROUP, a), goal)
    assert np.array_equal(path.positions[-1], goal)
    roll = path.positions[:, robot.continuous(GROUP)]
    assert np.all(np.diff(roll, axis=0) >= -1e-9)  # monotonic: no 2 pi jump back


def test_time_parameterisation_respects_the_limits(
    robot: RobotModel, world: CollisionWorld, planner: ArmPlanner, q_tuck: np.ndarray
) -> None:
    rng = np.random.default_rng(4)
    rows = [q_tuck[robot.group_indices(GROUP)]]
    rows += [random_valid(robot, world, q_tuck, rng, FRONT) for _ in range(3)]
    path = JointPath(robot.groups[GROUP], np.array(rows))
    traj = time_parameterize(path, robot, vel_scale=0.5, acc_limit=2.0)
    assert isinstance(traj, Trajectory)
    assert traj.times[0] == 0.0 and np.all(np.diff(traj.times) > 0)
    assert np.all(np.diff(traj.times) <= 0.02 + 1e-9)
    vmax = robot.velocity_limits(GROUP) * 0.5
    assert np.all(np.abs(traj.velocities) <= vmax * (1 + 1e-6))
    acc = np.diff(traj.velocities, axis=0) / np.diff(traj.times)[:, None]
    assert np.all(np.abs(acc) <= 2.0 + 1e-6)
    assert np.allclose(traj.velocities[0], 0) and np.allclose(traj.velocities[-1], 0)
    for row in rows:  # every waypoint is a sample (it stops at these corners)
        assert np.min(np.abs(traj.positions - row).max(axis=1)) < 1e-12
    # Samples lie on the path (each between two consecutive waypoints).
    dq = np.diff(traj.positions, axis=0) / np.diff(traj.times)[:, None]
    assert np.all(np.abs(dq) <= vmax * (1 + 1e-6))
    slow = time_parameterize(path, robot, min_duration=2 * traj.duration)
    assert slow.duration == pytest.approx(2 * traj.duration)
    with pytest.raises(InvalidSpecError):
        time_parameterize(path, robot, vel_scale=0.0)
    single = time_parameterize(JointPath(path.names, path.positions[:1]), robot)
    assert single.duration == 0.0 and len(single.times) == 1


def test_arguments_are_checked(robot: RobotModel, world: CollisionWorld) -> None:
    with pytest.raises(InvalidSpecError, match="RRTConnect"):
        ArmPlanner(robot, world, GROUP, planner="RRTconnect")
    with pytest.raises(InvalidSpecError, match="left_arm"):
        ArmPlanner(robot, world, "left_leg")
    with pytest.raises(InvalidSpecError):
        ArmPlanner(robot, world, GROUP, resolution=0.0)


def test_the_same_query_and_seed_give_the_same_path(
    robot: RobotModel, narrow: list[tuple[CollisionWorld, np.ndarray, np.ndarray]]
) -> None:
    """Planning is bounded by counts and seeded: no dependence on the wall clock or history."""
    w, q_full, goal = narrow[0]
    first = ArmPlanner(robot, w, GROUP, seed=5).plan_to_joints(q_full, goal)
    for other_w, other_q, other_goal in narrow[1:3]:  # OMPL draws numbers in between
        ArmPlanner(robot, other_w, GROUP, seed=9).plan_to_joints(other_q, other_goal)
    planner = ArmPlanner(robot, w, GROUP, seed=5)
    again = planner.plan_to_joints(q_full, goal)
    assert planner.last_stats is not None and planner.last_stats.method == "RRTConnect"
    assert not planner.last_stats.wall_capped
    assert np.array_equal(first.positions, again.positions)
    # The seed matters: other seeds give other paths.
    others = [
        ArmPlanner(robot, w, GROUP, seed=s).plan_to_joints(q_full, goal).positions
        for s in (6, 7, 8)
    ]
    assert any(p.shape != first.positions.shape or not np.array_equal(p, first.positions)
               for p in others)  # fmt: skip


def test_a_spent_check_budget_ends_the_query(
    robot: RobotModel, narrow: list[tuple[CollisionWorld, np.ndarray, np.ndarray]]
) -> None:
    w, q_full, goal = narrow[0]
    planner = ArmPlanner(robot, w, GROUP, max_checks=1)
    with pytest.raises(PlanningError, match="budget 1") as err:
        planner.plan_to_joints(q_full, goal)
    assert err.value.status == "TIMEOUT"
    assert planner.last_stats is not None and not planner.last_stats.wall_capped


def test_segment_speed_caps_slow_only_their_segments_without_stopping(robot: RobotModel) -> None:
    names = robot.groups[GROUP]
    a, b = np.zeros(7), np.full(7, 0.6)
    rows = np.linspace(a, b, 31)  # a straight line: no corners
    free = time_parameterize(JointPath(names, rows), robot, vel_scale=1.0, acc_limit=5.0)
    cap = np.full(30, np.inf)
    cap[10:20] = 0.1  # [rad/s of joint-space arc length] on the middle third
    capped = time_parameterize(
        JointPath(names, rows), robot, vel_scale=1.0, acc_limit=5.0, seg_speed=cap
    )
    speed = np.linalg.norm(np.diff(capped.positions, axis=0), axis=1) / np.diff(capped.times)
    arc = np.linalg.norm(capped.positions[1:] - a, axis=1)
    mid = (arc > np.linalg.norm(rows[10] - a) + 1e-9) & (arc <= np.linalg.norm(rows[20] - a))
    assert speed[mid].max() <= 0.1 * (1 + 1e-6)
    assert speed[~mid].max() > 0.3  # fast before and after it
    # It never comes to rest inside the path (only at its ends).
    inner = np.linalg.norm(capped.velocities[1:-1], axis=1)
    assert inner.min() > 0.05
    assert capped.duration > free.duration + 0.5 * np.linalg.norm(rows[20] - rows[10]) / 0.1
    with pytest.raises(InvalidSpecError, match="seg_speed"):
        time_parameterize(JointPath(names, rows), robot, seg_speed=np.ones(3))
