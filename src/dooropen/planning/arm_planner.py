"""The arm planner: joint and pose goals of one joint group, on OMPL, with lazy edge repair.

:class:`ArmPlanner` plans for one joint group (an arm) with the rest of the robot fixed, in a
:class:`~dooropen.collision.CollisionWorld`:

* :meth:`~ArmPlanner.plan_to_joints` first tries the straight joint-space segment; if it is
  valid (:class:`~dooropen.planning.validity.MotionChecker`) the two-point path is returned
  at once (a "direct hit", reported in :attr:`ArmPlanner.last_stats`). Otherwise OMPL plans
  (:class:`~dooropen.planning.ompl_planner.OmplSolver`, RRTConnect by default) and the path is
  simplified (:mod:`dooropen.planning.simplify`) within its own time cap.
* :meth:`~ArmPlanner.plan_to_pose` makes a goal region of several collision-free IK solutions
  (an ``ob.GoalStates``; ``GoalLazySamples`` would call Python from OMPL's sampling thread),
  tries the direct segment to each, nearest first, then plans to all of them at once.
* :meth:`~ArmPlanner.cartesian_line` and :meth:`~ArmPlanner.cartesian_arc` come from
  :class:`~dooropen.planning.cartesian.CartesianPaths`.

**Reproducible.** A query is bounded by counts, not by time: OMPL's solves by ``max_checks``
collision checks, the simplification by ``simplify_checks``, each IK goal by its restarts; OMPL
is seeded before each solve from ``seed`` and the solve's number in the query, the random IK
starts and shortcuts from numpy generators seeded by it. The same query with the same seed
thus gives the same path, whatever the machine's load. The wall-clock limits that remain
(``time_limit``, ``simplify_time``) are safety nets: when one fires it is logged and reported
(``PlanStats.wall_capped``).

**Lazy edges.** OMPL's motions are checked coarsely. The simplification's first pass then
checks in full every edge of OMPL's path that it keeps (the coarse states come from the
cache); an edge that collides is planned around (OMPL between its two ends, every motion
checked in full), and if that fails the whole query is planned again in full
(``PlanStats.n_repairs``, ``PlanStats.replanned``). Every segment of a returned path has thus
been checked in full, at the resolution, like the direct segment and the shortcuts.

**Continuous joints** (forearm and wrist roll) stay unwrapped along every path: their state-space
bounds are the start and goal values -+ pi, IK solutions are taken within pi of the start, and
Cartesian steps within pi of the previous step.

Poses are ``pin.SE3`` in ``base_footprint``. No MuJoCo here.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin

from dooropen.collision import CollisionWorld, GroupChecker
from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import BASE_JOINTS, TOOL_FRAMES, RobotModel
from dooropen.planning.cartesian import CartesianPaths
from dooropen.planning.goal_region import ik_goals, nearest_first
from dooropen.planning.ompl_planner import PLANNERS, OmplSolver
from dooropen.planning.paths import JointPath, PlanningError, PlanStats
from dooropen.planning.simplify import simplify
from dooropen.planning.validity import MotionChecker, Query, thinnest_half_extent

__all__ = ["ArmPlanner"]

_LOG = logging.getLogger(__name__)
_LOG.addHandler(logging.NullHandler())

_MIN_LEVER = 0.05  # [m] floor of a joint's lever arm in the motion metric


class ArmPlanner(CartesianPaths):
    """Plans collision-free motions of one joint group, the other joints fixed.

    Cheap to construct (the collision checker is cached by the world).

    Args:
        robot: The kinematic model.
        world: The collision world (obstacles and allowances as set when a query runs).
        group: Joint group, e.g. ``"left_arm"``.
        planner: OMPL planner name, one of :data:`~dooropen.planning.PLANNERS`.
        resolution: Largest displacement [m] of a box point by one joint between two checked
            states of a motion (a joint's step times its lever arm); motions are checked with
            a clearance of half of it (see :mod:`dooropen.planning.validity`).
        simplify_time: Wall-clock safety net of the path simplification [s] (None: none);
            the simplification is bounded by ``simplify_checks``.
        seed: Seed of OMPL's and the planner's random numbers (see the module docstring).
        max_checks: Collision checks that OMPL's solves of a query may use in all (its
            budget; about 19 µs each).
        simplify_checks: Collision checks that a simplification may use (lazy edges'
            full checks and repairs aside).

    Raises:
        InvalidSpecError: If an argument is invalid (the message lists valid names).
    """

    def __init__(
        self,
        robot: RobotModel,
        world: CollisionWorld,
        group: str,
        *,
        planner: str = "RRTConnect",
        resolution: float = 0.02,
        simplify_time: float | None = None,
        seed: int = 0,
        max_checks: int = 20_000,
        simplify_checks: int = 1_000,
    ) -> None:
        problems = []
        if group not in robot.groups or any(j in BASE_JOINTS for j in robot.groups[group]):
            valid = sorted(g for g in robot.groups if g != "base")
            problems.append(f"group {group!r} cannot be planned; valid groups: {valid}")
        if planner not in PLANNERS:
            problems.append(f"planner {planner!r} unknown; valid planners: {sorted(PLANNERS)}")
        if not (math.isfinite(resolution) and resolution > 0):
            problems.append(f"resolution must be finite and > 0 m, got {resolution!r}")
        if simplify_time is not None and not (math.isfinite(simplify_time) and simplify_time >= 0):
            problems.append(f"simplify_time must be None or finite >= 0 s, got {simplify_time!r}")
        for name, value in (
            ("seed", seed),
            ("max_checks", max_checks),
            ("simplify_checks", simplify_checks),
        ):
            if not isinstance(value, (int, np.integer)) or isinstance(value, bool) or value < 0:
                problems.append(f"{name} must be an integer >= 0, got {value!r}")
        if world.robot is not robot:
            problems.append("the world was built for another RobotModel")
        if problems:
            raise InvalidSpecError(problems)
        self.robot = robot
        self.world = world
        self.group = group
        self.planner = planner
        self.resolution = float(resolution)
        self.simplify_time = None if simplify_time is None else float(simplify_time)
        self.seed = int(seed)
        self.max_checks = int(max_checks)
        self.simplify_checks = int(simplify_checks)
        self.names: tuple[str, ...] = tuple(robot.groups[group])
        self.idx = robot.group_indices(group)
        self.tool_frame = TOOL_FRAMES.get(group)
        truth = world.group_checker(group)
        self._clear = world.group_checker(group, clearance=self.resolution / 2)
        lever = np.maximum(truth.lever_arms(), _MIN_LEVER)
        self._lever = lever.tolist()
        self._motion = MotionChecker(
            truth,
            self._clear,
            self.resolution,
            self._lever,
            group,
            link_step=thinnest_half_extent(robot, group),
        )
        lo, hi = robot.limits(group)
        self._lo, self._hi = lo, hi
        self._continuous = robot.continuous(group)
        self._ompl_solver = OmplSolver(
            planner,
            lever,
            lo,
            hi,
            self._continuous,
            self._motion.valid,
            lambda a, b, coarse: self._motion.motion_ok(a, b, coarse=coarse),
            self._record,
        )
        self.last_stats: PlanStats | None = None

    @property
    def checker(self) -> GroupChecker:
        """The group's collision checker with the planner's clearance (see the module doc)."""
        return self._clear

    @property
    def _q(self) -> Query:
        """The current query's bookkeeping."""
        return self._motion.query

    def segment_valid(self, q_full: np.ndarray, a: np.ndarray, b: np.ndarray) -> bool:
        """Return whether the straight joint-space segment a -> b of the group is valid.

        Checked as the planner checks motions (``a`` and ``b`` without the clearance, the
        states between with it, at the resolution), the other joints from ``q_full``.
        """
        motion = self._motion
        motion.reset()
        motion.begin(self._full(q_full))
        va, vb = self._values(a, "a"), self._values(b, "b")
        if not (motion.valid(va) and motion.valid(vb)):
            return False
        motion.use_clearance([va, vb])
        return motion.motion_ok(va, vb)

    # -- helpers ------------------------------------------------------------------------------
    def _full(self, q_full: np.ndarray) -> np.ndarray:
        x = np.array(q_full, dtype=float)
        if x.shape != (self.robot.nv,) or not np.all(np.isfinite(x)):
            raise InvalidSpecError([f"q_full must be a finite vector of shape ({self.robot.nv},)"])
        return x

    def _values(self, values: np.ndarray, what: str) -> np.ndarray:
        v = np.array(values, dtype=float).reshape(-1)
        if v.shape != (len(self.names),) or not np.all(np.isfinite(v)):
            raise InvalidSpecError([f"{what} must be {len(self.names)} finite joint values"])
        return v

    def _record(self, exc: BaseException) -> None:
        """Remember the first exception raised in an OMPL callback (as text, no traceback)."""
        if self._q.error is None:
            self._q.error = f"{type(exc).__name__}: {exc}"
            _LOG.error("collision check raised %s", self._q.error)

    def _require_valid(self, values: np.ndarray, status: str, what: str) -> None:
        if not self._motion.valid(values):
            raise PlanningError(
                status,
                f"the {what} of {self.group} is in collision",
                collisions=self._motion.checker.collisions(values),
                elapsed_s=time.perf_counter() - self._q.t0,
            )

    def _in_limits(self, values: np.ndarray) -> bool:
        return bool(np.all(values >= self._lo - 1e-9) and np.all(values <= self._hi + 1e-9))

    def _stats(self, method: str, status: str, n_waypoints: int, **kw: Any) -> None:
        self.last_stats = PlanStats(
            method=method,
            status=status,
            total_s=time.perf_counter() - self._q.t0,
            n_checks=self._q.n_checks,
            n_waypoints=n_waypoints,
            clearance=self._q.clearance,
            n_repairs=self._q.n_repairs,
            replanned=self._q.n_replans > 0,
            wall_capped=self._q.wall_capped,
            **kw,
        )

    def _path(self, rows: Sequence[np.ndarray] | Sequence[list[float]]) -> JointPath:
        return JointPath(self.names, np.array(rows, dtype=float))

    # -- joint and pose goals --------------------------------------------------------------------
    def plan_to_joints(
        self, q_full: np.ndarray, goal: np.ndarray, *, time_limit: float = 5.0
    ) -> JointPath:
        """Plan from the current configuration to joint values of the group.

        Args:
            q_full: The whole robot's current joint-space vector (the other joints stay fixed).
            goal: The group's goal values [rad] / [m], in group order (continuous joints taken
                literally: the path turns them by ``goal - start``).
            time_limit: Wall-clock safety net [s] (the query is bounded by ``max_checks``).

        Returns:
            The path from the start (first row, exactly the current values) to the goal (last
            row, exactly ``goal``).

        Raises:
            PlanningError: ``INVALID_START`` or ``INVALID_GOAL`` (in collision or outside the
                limits, with the colliding pairs), or OMPL's status if it found no exact
                solution in time.
        """
        motion = self._motion
        query = motion.reset()
        query.wall_deadline = query.t0 + time_limit
        x = self._full(q_full)
        g = self._values(goal, "goal")
        start = x[self.idx]
        motion.begin(x)
        self._require_valid(start, "INVALID_START", "start")
        if not self._in_limits(g):
            raise PlanningError(
                "INVALID_GOAL",
                f"goal {np.round(g, 4).tolist()} is outside the joint limits of {self.group}",
            )
        self._require_valid(g, "INVALID_GOAL", "goal")
        motion.use_clearance([start, g])
        if float(np.abs(g - start).max()) < 1e-9:
            self._stats("trivial", "EXACT_SOLUTION", 2)
            return self._path([start, g])
        if motion.motion_ok(start, g):
            self._stats("direct", "EXACT_SOLUTION", 2)
            return self._path([start, g])
        return self._ompl(start, [g], 0.0)

    def plan_to_pose(
        self,
        q_full: np.ndarray,
        T_base_target: pin.SE3,
        *,
        frame: str | None = None,
        time_limit: float = 5.0,
        n_goals: int = 4,
        rng: np.random.Generator | int | None = None,
        seed: np.ndarray | None = None,
    ) -> JointPath:
        """Plan to put a frame at a pose: a goal region of collision-free IK solutions.

        The first IK solve starts from the current values, the others from random ones; the
        solutions (continuous joints within pi of the start) that are distinct, within the
        limits and collision-free make the goal region.

        Args:
            q_full: The whole robot's current joint-space vector.
            T_base_target: Target pose of ``frame`` in ``base_footprint``.
            frame: Frame to place (default: the group's tool frame).
            time_limit: Wall-clock safety net [s], IK included.
            n_goals: Number of IK goals wanted (the search stops at this many).
            rng: Seeds of the random IK starts (a Generator or a seed; default: the
                planner's seed).
            seed: A posture asked for (e.g. the elbow in): the first IK solve starts from
                it, the goals nearest it first (default: from and nearest the current values).

        Raises:
            PlanningError: ``INVALID_START``; ``INVALID_GOAL`` if no collision-free IK
                solution was found (with the colliding pairs of the best one); or OMPL's status.
        """
        motion = self._motion
        query = motion.reset()
        query.wall_deadline = query.t0 + time_limit
        x = self._full(q_full)
        if frame is None:
            if self.tool_frame is None:
                raise InvalidSpecError([f"group {self.group!r} has no tool frame; pass frame"])
            frame = self.tool_frame
        if n_goals < 1:
            raise InvalidSpecError([f"n_goals must be >= 1, got {n_goals!r}"])
        start = x[self.idx]
        motion.begin(x)
        self._require_valid(start, "INVALID_START", "start")
        gen = (
            rng
            if isinstance(rng, np.random.Generator)
            else np.random.default_rng(self.seed if rng is None else rng)
        )
        goals, colliding = ik_goals(
            self.robot,
            self.group,
            x,
            T_base_target,
            frame,
            n_goals,
            gen,
            self._in_limits,
            motion.valid,
            lambda: self._q.past_wall_deadline("the IK goals"),
            seed,
        )
        ik_s = time.perf_counter() - self._q.t0
        if not goals:
            msg = f"no collision-free IK solution for {frame} of {self.group}"
            if colliding is None:
                msg = f"no IK solution for {frame} of {self.group} within the limits"
            raise PlanningError(
                "INVALID_GOAL",
                msg,
                collisions=[] if colliding is None else motion.checker.collisions(colliding),
                elapsed_s=ik_s,
            )
        goals = nearest_first(goals, start, seed, self.robot.continuous(self.group))
        clear = [g for g in goals if self._clear.is_valid(g)]
        if clear and self._clear.is_valid(start):
            goals = clear
        motion.use_clearance([start, *goals])
        if seed is not None and not motion.motion_ok(start, goals[0]):
            try:  # the posture asked for (nearest the seed) first, by OMPL
                return self._ompl(start, goals[:1], ik_s)
            except PlanningError as exc:
                _LOG.info("no plan to the IK goal nearest the seed (%s); to any goal", exc)
        for g in goals:
            if motion.motion_ok(start, g):
                self._stats("direct", "EXACT_SOLUTION", 2, ik_s=ik_s, n_goals=len(goals))
                return self._path([start, g])
        return self._ompl(start, goals, ik_s)

    def _ompl(self, start: np.ndarray, goals: list[np.ndarray], ik_s: float) -> JointPath:
        """Plan with OMPL from ``start`` to any of ``goals``, then simplify the path.

        Lazily: most edges of OMPL's trees end up off the path, so OMPL's motions are checked
        coarsely; the simplification's first pass then checks in full the edges of OMPL's path
        that it keeps (the states already checked are cached). An edge that collides is
        planned again (OMPL, every motion checked in full); if that fails too, so is the whole
        query. OMPL's solves share a budget of ``max_checks`` collision checks.
        """
        q = self._q
        limit = q.n_checks + self.max_checks
        t_solve = time.perf_counter()
        name, text, rows = self._solve(start, goals, limit, lazy=True)
        solve_s = time.perf_counter() - t_solve
        path = None
        t_simp = time.perf_counter()
        if rows is not None and q.error is None:
            path = self._simplify(rows, q.n_checks + self.simplify_checks, limit)
            if path is None and q.error is None:
                q.n_replans += 1
                _LOG.debug("%s: a lazy OMPL path collides; planning again in full", self.group)
                t_solve = time.perf_counter()
                name, text, rows = self._solve(start, goals, limit, lazy=False)
                solve_s += time.perf_counter() - t_solve
                t_simp = time.perf_counter()
                if rows is not None:
                    path = self._simplify(rows, q.n_checks + self.simplify_checks, None)
        simplify_s = time.perf_counter() - t_simp
        if q.error is not None:
            raise PlanningError("CRASH", f"a collision check raised {q.error}")
        if path is None:
            self._stats(self.planner, name, 0, ik_s=ik_s, solve_s=solve_s, n_goals=len(goals))
            why = (
                "the wall-clock safety net fired"
                if q.wall_capped
                else (f"{q.n_checks} collision checks, budget {self.max_checks}")
            )
            raise PlanningError(
                name,
                f"{self.planner} found no path for {self.group} in {solve_s:.3f} s ({text}; {why})",
                elapsed_s=time.perf_counter() - q.t0,
            )
        self._stats(
            self.planner,
            name,
            len(path),
            ik_s=ik_s,
            solve_s=solve_s,
            simplify_s=simplify_s,
            n_goals=len(goals),
        )
        return self._path(path)

    def _repair(self, a: list[float], b: list[float], limit: float) -> list[list[float]] | None:
        """Check a lazy OMPL edge in full; return it, or a path around it (OMPL, within the
        check count ``limit``), or None."""
        if self._motion.motion_ok(a, b):
            return [a, b]
        self._q.n_repairs += 1
        _, _, rows = self._solve(np.array(a), [np.array(b)], limit, lazy=False)
        return rows

    def _solve(
        self,
        start: np.ndarray,
        goals: list[np.ndarray],
        limit: float,
        lazy: bool,
        simplify_checks: int | None = None,
    ) -> tuple[str, str, list[list[float]] | None]:
        """Run OMPL (see :meth:`~dooropen.planning.ompl_planner.OmplSolver.solve`) until the
        query's check count reaches ``limit`` (or the wall-clock safety net fires), seeded
        from the planner's seed and the solve's number in the query; with
        ``simplify_checks``, OMPL's ``PathSimplifier`` then spends at most that many checks."""
        q = self._q
        seed = self.seed * 7919 + q.n_solves
        q.n_solves += 1

        def done() -> bool:
            return q.n_checks >= limit or q.past_wall_deadline("OMPL's solve")

        simplified = None
        if simplify_checks is not None:  # OMPL's PathSimplifier (compared in the benchmark)
            budget = simplify_checks
            first: list[int] = []

            def simplified() -> bool:
                if not first:
                    first.append(q.n_checks)
                spent = q.n_checks - first[0] >= budget
                return spent or q.past_wall_deadline("OMPL's simplifier")

        return self._ompl_solver.solve(start, goals, done, lazy, seed, simplified)

    def _simplify(
        self, rows: list[list[float]], limit: float, lazy_until: float | None
    ) -> list[list[float]] | None:
        """Shorten a path within the check count ``limit``
        (:func:`~dooropen.planning.simplify.simplify`); ``simplify_time`` is a safety net.

        With ``lazy_until`` (a check count), ``rows`` is a lazy OMPL path: the first pass checks
        in full every edge of it that it keeps, whatever the limit, and plans around one that
        collides (until ``lazy_until``); None if that fails.
        """
        q, motion = self._q, self._motion
        cap = math.inf if self.simplify_time is None else time.perf_counter() + self.simplify_time

        def exhausted() -> bool:
            if q.n_checks > limit:
                return True
            if time.perf_counter() > cap:
                if not q.wall_capped:
                    q.wall_capped = True
                    _LOG.warning("%s: the simplification's safety net fired", self.group)
                return True
            return False

        repair = None
        if lazy_until is not None:
            until = lazy_until

            def repair(a: list[float], b: list[float]) -> list[list[float]] | None:
                return self._repair(a, b, until)

        return simplify(
            rows, lambda a, b: motion.motion_ok(a, b, limit), self._lever, exhausted, repair,
            self.seed,
        )  # fmt: skip
