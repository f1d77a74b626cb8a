r"""Arm motion planning on OMPL 2: joint and pose goals, Cartesian lines and arcs, timing.

:class:`ArmPlanner` plans for one joint group (an arm) with the rest of the robot fixed, in a
:class:`~dooropen.collision.CollisionWorld`:

* :meth:`~ArmPlanner.plan_to_joints` first tries the straight joint-space segment; if it is
  collision-free at the planning resolution the two-point path is returned at once (a
  "direct hit", reported in :attr:`ArmPlanner.last_stats`). Otherwise OMPL plans
  (RRTConnect by default) in a ``RealVectorStateSpace`` bounded by the joint limits, and the
  path is simplified within its own time cap (``simplify_time``).
* :meth:`~ArmPlanner.plan_to_pose` makes a goal region of several collision-free IK solutions
  (an ``ob.GoalStates``; ``GoalLazySamples`` would call Python from OMPL's sampling thread),
  tries the direct segment to each, nearest first, then plans to all of them at once.
* :meth:`~ArmPlanner.cartesian_line` and :meth:`~ArmPlanner.cartesian_arc` follow a straight
  line or a rigid rotation about an axis (the handle's turn, the door's swing) by dense IK,
  each step seeded by the previous one, checking joint continuity and collisions, and return
  the fraction achieved (MoveIt's ``computeCartesianPath`` contract).

**Resolution and metric.** Each joint has a lever arm :math:`l_i` [m], the largest distance
from its axis of a point of the boxes it carries
(:meth:`~dooropen.collision.GroupChecker.lever_arms`: about 1.0 m for the shoulder pan, 0.06 m
for the wrist roll). A motion between two states is valid if every state of the straight
joint-space segment is valid at steps where :math:`\max_i l_i |\Delta q_i| \le`
``resolution`` [m]: no joint moves a box point more than 2 cm (by default) between two checked
states. The end state is checked first, then the others by bisection, so collisions are found
early; a query caches the states it checked (by their values) and the segments found in
collision. OMPL plans in the scaled coordinates :math:`y_i = l_i q_i` (metres), so that its
distance, range and nearest neighbours weigh each joint by how far it moves the arm (a turn
of the wrist roll is nearly free, one of the shoulder is not); RRTConnect's range there is
0.5 m (:data:`_RRT_RANGE`; OMPL's default, a fifth of the space's extent, is 1 m).

**Lazy edges.** Most edges of OMPL's trees end up off the path. Our
:class:`ompl.base.MotionValidator` therefore checks them coarsely: the end state and the
bisection states down to gaps of :data:`_LAZY_SPAN` (8) steps. The simplification's first
pass then checks in full every edge of OMPL's path that it keeps (the coarse states come from
the cache); an edge that collides is planned around (OMPL between its two ends, every motion
checked in full), and if that fails the whole query is planned again in full
(``PlanStats.n_repairs``, ``PlanStats.replanned``). Every segment of a returned path has thus
been checked in full, at the resolution, like the direct segment and the shortcuts.

**Clearance.** Checking states at a resolution cannot see a box grazing an obstacle between
two of them: without a margin, 5 of the benchmark's 192 paths (2.6 %) collided somewhere when
re-checked every 0.0015 rad (a tenth of the resolution). Motions are therefore checked with an
extra security margin of ``resolution / 2`` on every checked pair, which covers what a box
point does between two checked states in most motions; the start and goal themselves are
checked without it (a start may touch, e.g. near the handle). If one of them is closer than
the margin to something, the query runs in the fallback mode (``PlanStats.clearance`` is then
False): a state that has the clearance is checked as usual, one that is only collision-free
without it is valid too, but both steps next to it are checked again without the clearance
at a quarter of the resolution. (Before, such a query checked every motion without the
clearance at a quarter of the resolution: four times the checks, also far from the endpoint.)
Re-checked so, 1 of 384 benchmark paths collided, in such a query (the collision was narrower
than a quarter step, between two states without the clearance); of 200 paths planned in this
mode, 2 collided (4 with the earlier fallback).

**Simplification.** OMPL's ``PathSimplifier`` ran 2-3 times past its time cap here (its
B-spline smoothing and final checks are not bounded by it), so we simplify ourselves, with
the same motion checks and a hard deadline: a greedy pass that links each kept waypoint to
the farthest later one it reaches in a straight line, then random shortcuts, each tried only
if it would shorten the path by 1 % (:data:`_MIN_GAIN`), until 4 in a row fail or 12 were
tried. The full checks of OMPL's lazy edges (above) are not cut by the deadline.

**Continuous joints** (forearm and wrist roll) stay unwrapped along every path: their state-space
bounds are the start and goal values -+ pi, IK solutions are taken within pi of the start, and
Cartesian steps within pi of the previous step.

:func:`time_parameterize` times a path under the URDF velocity limits and an acceleration limit:
the path is cut at its corners (where it must stop to be followed exactly), and each piece gets
a time-optimal trapezoidal speed profile along its arc length, all joints synchronised, so the
trajectory stays on the checked path.

Poses are ``pin.SE3`` in ``base_footprint``. No MuJoCo here. OMPL objects live only inside a
query (nanobind reports objects still alive at exit as leaks, so none are kept).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cache
from typing import Any, Final

import numpy as np
import pinocchio as pin
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

from dooropen.collision import CollisionWorld, GroupChecker
from dooropen.exceptions import DoorOpenError, InvalidSpecError
from dooropen.kinematics import BASE_JOINTS, TOOL_FRAMES, Configuration, RobotModel, solve_ik

__all__ = [
    "PLANNERS",
    "ArmPlanner",
    "CartesianResult",
    "JointPath",
    "PlanStats",
    "PlanningError",
    "Trajectory",
    "time_parameterize",
]

_LOG = logging.getLogger(__name__)
_LOG.addHandler(logging.NullHandler())
ou.setLogLevel(ou.LOG_WARN)

#: OMPL geometric planners that may be selected by name (all run crash-free with our motion
#: validator; RRTConnect was the fastest in the door scene, RRTstar and InformedRRTstar keep
#: optimising until the time limit).
PLANNERS: Final[dict[str, Callable[[ob.SpaceInformation], ob.Planner]]] = {
    "RRTConnect": og.RRTConnect,
    "RRT": og.RRT,
    "RRTstar": og.RRTstar,
    "InformedRRTstar": og.InformedRRTstar,
    "PRM": og.PRM,
    "KPIECE1": og.KPIECE1,
    "BKPIECE1": og.BKPIECE1,
    "LBKPIECE1": og.LBKPIECE1,
}
_ROT_LENGTH = 0.1  # [m/rad]: a Cartesian line step of `step` m turns at most step/0.1 rad
_IK_TIME = 0.005  # [s] budget of each IK solve for a pose goal
_GOAL_DISTINCT = 0.05  # [rad] IK goals closer than this (max-norm) count as one
_CORNER = 0.1  # [rad] direction change above which a timed path stops at the waypoint
_DEFAULT_VMAX = 1.0  # [rad/s] for joints without a URDF velocity limit
_FALLBACK_REFINE = 4  # resolution divisor when an endpoint is within the clearance
_MIN_LEVER = 0.05  # [m] floor of a joint's lever arm in the motion metric
_SHORTCUT_FAILURES = 4  # random shortcuts failing in a row that end the simplification
_SHORTCUT_TRIES = 12  # at most this many random shortcuts
_MIN_GAIN = 0.01  # shortcuts shortening the path by less than this share of it are not tried
_LAZY_SPAN = 8  # OMPL's lazy edge checks leave gaps of at most this many resolution steps
_RRT_RANGE = 0.5  # [m] RRTConnect's range in the scaled space (OMPL's default: 1 m here)


class PlanningError(DoorOpenError):
    """A planning query failed.

    Attributes:
        status: OMPL's status name (``INVALID_START``, ``INVALID_GOAL``, ``TIMEOUT``,
            ``APPROXIMATE_SOLUTION``, ``CRASH``, ...); our own checks use the same names.
        collisions: Colliding pairs of the start or goal, when that is the reason.
        elapsed_s: Wall time spent on the query [s].
    """

    def __init__(
        self,
        status: str,
        message: str,
        *,
        collisions: Sequence[tuple[str, str]] = (),
        elapsed_s: float = 0.0,
    ) -> None:
        self.status = status
        self.collisions = tuple(collisions)
        self.elapsed_s = elapsed_s
        text = f"{status}: {message}"
        if self.collisions:
            text += "; colliding: " + ", ".join(f"{a}-{b}" for a, b in self.collisions)
        super().__init__(text)


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


@dataclass(frozen=True)
class JointPath:
    """A piecewise-linear path in joint space.

    Attributes:
        names: Joint names (the group's, in group order).
        positions: (n, k) joint values [rad] / [m], one waypoint per row (read-only).
    """

    names: tuple[str, ...]
    positions: np.ndarray

    def __post_init__(self) -> None:
        pos = _readonly(self.positions)
        if pos.ndim != 2 or pos.shape[1] != len(self.names) or len(pos) == 0:
            raise InvalidSpecError(
                [f"positions must be (n >= 1, {len(self.names)}), got {pos.shape}"]
            )
        if not np.all(np.isfinite(pos)):
            raise InvalidSpecError(["path positions must be finite"])
        object.__setattr__(self, "names", tuple(self.names))
        object.__setattr__(self, "positions", pos)

    def __len__(self) -> int:
        return len(self.positions)

    @property
    def length(self) -> float:
        """Sum of the segments' max-norm lengths [rad]."""
        return float(np.abs(np.diff(self.positions, axis=0)).max(axis=1, initial=0.0).sum())


@dataclass(frozen=True)
class Trajectory:
    """A timed joint trajectory (piecewise linear between samples).

    Attributes:
        names: Joint names.
        times: (n,) increasing times from the start [s], ``times[0] == 0``.
        positions: (n, k) joint values [rad] / [m].
        velocities: (n, k) joint velocities [rad/s] / [m/s].
    """

    names: tuple[str, ...]
    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray

    def __post_init__(self) -> None:
        for name in ("times", "positions", "velocities"):
            object.__setattr__(self, name, _readonly(getattr(self, name)))
        object.__setattr__(self, "names", tuple(self.names))

    @property
    def duration(self) -> float:
        """Duration [s]."""
        return float(self.times[-1])


@dataclass(frozen=True)
class CartesianResult:
    """The outcome of a Cartesian path.

    Attributes:
        path: The joint path achieved (its first row is the start).
        fraction: Share of the requested steps achieved, in [0, 1].
        max_joint_step: Largest joint change between consecutive waypoints [rad].
        reason: ``"complete"``, or why the path stopped.
    """

    path: JointPath
    fraction: float
    max_joint_step: float
    reason: str


@dataclass(frozen=True)
class PlanStats:
    """How the last query of an :class:`ArmPlanner` went.

    Attributes:
        method: ``"direct"`` (straight segment), ``"trivial"`` (start = goal) or the planner.
        status: OMPL's status name (``EXACT_SOLUTION`` for direct hits too).
        total_s: Wall time of the query [s].
        ik_s: Time spent on IK goals [s].
        solve_s: Time spent in OMPL's solve [s].
        simplify_s: Time spent simplifying [s].
        n_goals: Number of goal configurations.
        n_checks: Collision checks made.
        n_waypoints: Waypoints of the returned path.
        clearance: Whether motions were checked with the clearance (``resolution / 2``): False
            when the start or goal was closer than that to something (the fallback mode).
        n_repairs: Edges of OMPL's lazily checked path that collided when checked in full and
            were planned around.
        replanned: Whether a repair failed and OMPL planned the whole query again in full.
    """

    method: str
    status: str
    total_s: float
    ik_s: float = 0.0
    solve_s: float = 0.0
    simplify_s: float = 0.0
    n_goals: int = 1
    n_checks: int = 0
    n_waypoints: int = 0
    clearance: bool = True
    n_repairs: int = 0
    replanned: bool = False


@cache
def _check_order(n: int) -> tuple[tuple[int, ...], int]:
    """Return the states 1..n of an n-step segment in checking order (n, then bisection), and
    how many of them come first that leave no gap of more than :data:`_LAZY_SPAN` steps."""
    order = [n]
    queue = [(0, n)]
    coarse = 1 if n <= _LAZY_SPAN else 0
    while queue:
        nxt = []
        for lo, hi in queue:
            if hi - lo > 1:
                mid = (lo + hi) // 2
                order.append(mid)
                nxt += [(lo, mid), (mid, hi)]
        queue = nxt
        if not coarse and max((hi - lo for lo, hi in nxt), default=1) <= _LAZY_SPAN:
            coarse = len(order)
    return tuple(order), coarse


class _MotionValidator(ob.MotionValidator):
    """OMPL motion validator that checks the straight segment at the planner's resolution."""

    def __init__(
        self, si: ob.SpaceInformation, check: Callable[[Sequence[float], Sequence[float]], bool]
    ) -> None:
        super().__init__(si)
        self._check = check
        self._dim = si.getStateDimension()

    def checkMotion(self, s1: ob.State, s2: ob.State) -> bool:
        n = self._dim
        return self._check(s1[0:n], s2[0:n])


@dataclass
class _Query:
    """Per-query bookkeeping.

    Attributes:
        n_checks: Collision checks made.
        error: The first exception raised inside an OMPL callback (as text).
        clearance: Whether motions are checked with the clearance (see ``_use_clearance``).
        t0: Start time (``time.perf_counter()``).
        levels: Validity level of the states the motion checks met (see
            :meth:`ArmPlanner._level`), by their values: the full checks of OMPL's lazy edges
            reuse the coarse ones, OMPL checks a tree node again as the end of the next motion
            of the goal tree.
        blocked: Segments (start values, end values) found in collision (the direct segment
            is not tried again by the simplification).
        n_replans: Whole queries planned again in full (a lazy edge could not be repaired).
        n_repairs: Lazy OMPL edges that collided when checked in full.
    """

    n_checks: int = 0
    error: str | None = None
    clearance: bool = True
    t0: float = field(default_factory=time.perf_counter)
    levels: dict[tuple[float, ...], int] = field(default_factory=dict)
    blocked: set[tuple[tuple[float, ...], tuple[float, ...]]] = field(default_factory=set)
    n_replans: int = 0
    n_repairs: int = 0


class ArmPlanner:
    """Plans collision-free motions of one joint group, the other joints fixed.

    Cheap to construct (the collision checker is cached by the world).

    Args:
        robot: The kinematic model.
        world: The collision world (obstacles and allowances as set when a query runs).
        group: Joint group, e.g. ``"left_arm"``.
        planner: OMPL planner name, one of :data:`PLANNERS`.
        resolution: Largest displacement [m] of a box point by one joint between two checked
            states of a motion (a joint's step times its lever arm); motions are checked with
            a clearance of half of it (see the module docstring).
        simplify_time: Time cap of the path simplification [s] (0: none).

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
        simplify_time: float = 0.02,
    ) -> None:
        problems = []
        if group not in robot.groups or any(j in BASE_JOINTS for j in robot.groups[group]):
            valid = sorted(g for g in robot.groups if g != "base")
            problems.append(f"group {group!r} cannot be planned; valid groups: {valid}")
        if planner not in PLANNERS:
            problems.append(f"planner {planner!r} unknown; valid planners: {sorted(PLANNERS)}")
        if not (math.isfinite(resolution) and resolution > 0):
            problems.append(f"resolution must be finite and > 0 m, got {resolution!r}")
        if not (math.isfinite(simplify_time) and simplify_time >= 0):
            problems.append(f"simplify_time must be finite and >= 0 s, got {simplify_time!r}")
        if world.robot is not robot:
            problems.append("the world was built for another RobotModel")
        if problems:
            raise InvalidSpecError(problems)
        self.robot = robot
        self.world = world
        self.group = group
        self.planner = planner
        self.resolution = float(resolution)
        self.simplify_time = float(simplify_time)
        self.names: tuple[str, ...] = tuple(robot.groups[group])
        self.idx = robot.group_indices(group)
        self.tool_frame = TOOL_FRAMES.get(group)
        self._truth = world.group_checker(group)
        self._clear = world.group_checker(group, clearance=self.resolution / 2)
        self._checker = self._clear
        self._need = 2  # level a state needs to be valid (see _level); 0: before the motions
        self._fine = False  # the fallback mode (see _use_clearance)
        self._lazy = False  # OMPL's motions checked coarsely (see _ompl)
        self._exact: dict[tuple[float, ...], list[float]] = {}  # OMPL start/goals -> values
        lever = np.maximum(self._truth.lever_arms(), _MIN_LEVER)
        self._lever = lever.tolist()
        self._scale = lever
        self._inv_scale = (1.0 / lever).tolist()
        lo, hi = robot.limits(group)
        self._lo, self._hi = lo, hi
        self._continuous = robot.continuous(group)
        self.last_stats: PlanStats | None = None
        self._q: _Query = _Query()

    @property
    def checker(self) -> GroupChecker:
        """The group's collision checker with the planner's clearance (see the module doc)."""
        return self._clear

    def segment_valid(self, q_full: np.ndarray, a: np.ndarray, b: np.ndarray) -> bool:
        """Return whether the straight joint-space segment a -> b of the group is valid.

        Checked as the planner checks motions (``a`` and ``b`` without the clearance, the
        states between with it, at the resolution), the other joints from ``q_full``.
        """
        self._q = _Query()
        self._begin(self._full(q_full))
        va, vb = self._values(a, "a"), self._values(b, "b")
        if not (self._valid(va) and self._valid(vb)):
            return False
        self._use_clearance([va, vb])
        return self._motion_ok(va, vb)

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

    def _valid(self, values: Sequence[float] | np.ndarray) -> bool:
        """Return whether a state is valid: without the clearance before
        :meth:`_use_clearance`, then as the motion checks see it (:meth:`_level`)."""
        if self._need:
            v = values.tolist() if isinstance(values, np.ndarray) else list(values)
            return self._level(v) >= self._need
        self._q.n_checks += 1
        return self._truth.is_valid(values)

    def _level(self, values: list[float]) -> int:
        """Return a state's validity level (cached per query): 2 if it is free with the
        clearance, 1 if only without it (tested in the fallback mode only, else 0), 0 if in
        collision."""
        key = tuple(values)
        query = self._q
        level = query.levels.get(key)
        if level is None:
            query.n_checks += 1
            if self._clear.is_valid(values):
                level = 2
            elif self._fine:
                query.n_checks += 1
                level = 1 if self._truth.is_valid(values) else 0
            else:
                level = 0
            query.levels[key] = level
        return level

    def _motion_ok(
        self,
        a: Sequence[float] | np.ndarray,
        b: Sequence[float] | np.ndarray,
        deadline: float = math.inf,
        coarse: bool = False,
    ) -> bool:
        """Return whether the straight segment a -> b is valid (``a`` is assumed valid).

        The segment is cut into n steps such that no joint moves a box point more than the
        resolution [m] per step (its change times its lever arm); the end state is checked
        first, then the others by bisection, each with the clearance. In the fallback mode
        (see :meth:`_use_clearance`) a state without the clearance may still be valid, but
        then both steps next to it are checked again without it at a quarter of the
        resolution. Past ``deadline`` (``time.perf_counter()``) the motion counts as invalid.

        With ``coarse`` (OMPL's lazy edges, see :meth:`_ompl`) only the states of the bisection
        order that leave no gap of more than :data:`_LAZY_SPAN` steps are checked, with the
        clearance; a True is then provisional (the full check reuses the cached states).
        """
        a = a.tolist() if isinstance(a, np.ndarray) else list(a)
        b = b.tolist() if isinstance(b, np.ndarray) else list(b)
        query = self._q
        key = (tuple(a), tuple(b))
        if key in query.blocked:
            return False
        d = [bi - ai for ai, bi in zip(a, b, strict=True)]
        sweep = max(abs(di) * li for di, li in zip(d, self._lever, strict=True))
        n = max(1, math.ceil(sweep / self.resolution - 1e-9))
        if self._segment_ok(a, d, n, deadline, coarse):
            return True
        if deadline == math.inf or time.perf_counter() <= deadline:
            query.blocked.add(key)
        return False

    def _segment_ok(
        self, a: list[float], d: list[float], n: int, deadline: float, coarse: bool
    ) -> bool:
        """The checks of :meth:`_motion_ok`: the states a + d k / n, k = n, then bisection."""
        level, need = self._level, self._need
        order, n_coarse = _check_order(n)
        if coarse:
            order = order[:n_coarse]
        weak = []  # states valid without the clearance only (the fallback mode)
        for m, k in enumerate(order):
            f = k / n
            lv = level([ai + f * di for ai, di in zip(a, d, strict=True)])
            if lv < need:
                return False
            if lv == 1:
                weak.append(k)
            if m % 16 == 15 and time.perf_counter() > deadline:
                return False
        if coarse or not self._fine:
            return True
        start = level(a)
        if start < need:
            return False
        if start == 1:
            weak.append(0)
        steps = sorted({s for k in weak for s in (k - 1, k) if 0 <= s < n})
        check, query, fine = self._truth.is_valid, self._q, _FALLBACK_REFINE
        for s in steps:
            for j in range(1, fine):
                f = (s + j / fine) / n
                query.n_checks += 1
                if not check([ai + f * di for ai, di in zip(a, d, strict=True)]):
                    return False
        return True

    def _unscale(self, y: Sequence[float]) -> list[float]:
        """Joint values of an OMPL state (scaled coordinates); the start and goals exactly."""
        exact = self._exact.get(tuple(y))
        if exact is not None:
            return exact
        return [x * w for x, w in zip(y, self._inv_scale, strict=True)]

    def _motion_ok_scaled(self, a: Sequence[float], b: Sequence[float]) -> bool:
        """OMPL's motion check: states in scaled coordinates (see :meth:`_solve`)."""
        try:
            return self._motion_ok(self._unscale(a), self._unscale(b), coarse=self._lazy)
        except BaseException as exc:  # never let an exception cross into OMPL
            self._record(exc)
            return False

    def _state_ok_scaled(self, state: ob.State) -> bool:
        """OMPL's state check: a state in scaled coordinates."""
        try:
            return self._valid(self._unscale(state[0 : len(self._inv_scale)]))
        except BaseException as exc:
            self._record(exc)
            return False

    def _record(self, exc: BaseException) -> None:
        """Remember the first exception raised in an OMPL callback (as text, no traceback)."""
        if self._q.error is None:
            self._q.error = f"{type(exc).__name__}: {exc}"
            _LOG.error("collision check raised %s", self._q.error)

    def _begin(self, x: np.ndarray) -> None:
        """Start a query: fix the other joints, check endpoints without the clearance."""
        self._truth.set_fixed(x)
        self._clear.set_fixed(x)
        self._checker, self._need, self._fine = self._truth, 0, False

    def _use_clearance(self, ends: Sequence[np.ndarray]) -> None:
        """Check motions with the clearance if every endpoint has it, else in the fallback
        mode: states without the clearance are valid too, but the steps next to them are
        checked without it at a quarter of the resolution (see :meth:`_motion_ok`)."""
        levels = self._q.levels
        clear = True
        for e in ends:
            if self._clear.is_valid(e):
                levels[tuple(e.tolist())] = 2
            else:
                clear = False
        if clear:
            self._checker, self._need, self._fine = self._clear, 2, False
        else:
            self._checker, self._need, self._fine = self._truth, 1, True
            self._q.clearance = False
            _LOG.debug("%s: an endpoint is within the clearance; checking without it", self.group)

    def _require_valid(self, values: np.ndarray, status: str, what: str) -> None:
        if not self._valid(values):
            raise PlanningError(
                status,
                f"the {what} of {self.group} is in collision",
                collisions=self._checker.collisions(values),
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
            **kw,
        )

    def _path(self, rows: Sequence[np.ndarray] | Sequence[list[float]]) -> JointPath:
        return JointPath(self.names, np.array(rows, dtype=float))

    # -- joint and pose goals --------------------------------------------------------------------
    def plan_to_joints(
        self, q_full: np.ndarray, goal: np.ndarray, *, time_limit: float = 1.0
    ) -> JointPath:
        """Plan from the current configuration to joint values of the group.

        Args:
            q_full: The whole robot's current joint-space vector (the other joints stay fixed).
            goal: The group's goal values [rad] / [m], in group order (continuous joints taken
                literally: the path turns them by ``goal - start``).
            time_limit: Wall-time budget [s].

        Returns:
            The path from the start (first row, exactly the current values) to the goal (last
            row, exactly ``goal``).

        Raises:
            PlanningError: ``INVALID_START`` or ``INVALID_GOAL`` (in collision or outside the
                limits, with the colliding pairs), or OMPL's status if it found no exact
                solution in time.
        """
        self._q = _Query()
        x = self._full(q_full)
        g = self._values(goal, "goal")
        start = x[self.idx]
        self._begin(x)
        self._require_valid(start, "INVALID_START", "start")
        if not self._in_limits(g):
            raise PlanningError(
                "INVALID_GOAL",
                f"goal {np.round(g, 4).tolist()} is outside the joint limits of {self.group}",
            )
        self._require_valid(g, "INVALID_GOAL", "goal")
        self._use_clearance([start, g])
        if float(np.abs(g - start).max()) < 1e-9:
            self._stats("trivial", "EXACT_SOLUTION", 2)
            return self._path([start, g])
        if self._motion_ok(start, g):
            self._stats("direct", "EXACT_SOLUTION", 2)
            return self._path([start, g])
        return self._ompl(start, [g], time_limit - (time.perf_counter() - self._q.t0), 0.0)

    def plan_to_pose(
        self,
        q_full: np.ndarray,
        T_base_target: pin.SE3,
        *,
        frame: str | None = None,
        time_limit: float = 1.0,
        n_goals: int = 4,
        rng: np.random.Generator | int | None = None,
    ) -> JointPath:
        """Plan to put a frame at a pose: a goal region of collision-free IK solutions.

        The first IK solve starts from the current values, the others from random ones; the
        solutions (continuous joints within pi of the start) that are distinct, within the
        limits and collision-free make the goal region.

        Args:
            q_full: The whole robot's current joint-space vector.
            T_base_target: Target pose of ``frame`` in ``base_footprint``.
            frame: Frame to place (default: the group's tool frame).
            time_limit: Wall-time budget [s], IK included.
            n_goals: Number of IK goals wanted (the search stops at this many).
            rng: Seeds of the random IK starts (a Generator or a seed; default seed 0).

        Raises:
            PlanningError: ``INVALID_START``; ``INVALID_GOAL`` if no collision-free IK
                solution was found (with the colliding pairs of the best one); or OMPL's status.
        """
        self._q = _Query()
        x = self._full(q_full)
        if frame is None:
            if self.tool_frame is None:
                raise InvalidSpecError([f"group {self.group!r} has no tool frame; pass frame"])
            frame = self.tool_frame
        if n_goals < 1:
            raise InvalidSpecError([f"n_goals must be >= 1, got {n_goals!r}"])
        start = x[self.idx]
        self._begin(x)
        self._require_valid(start, "INVALID_START", "start")
        gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(rng or 0)
        goals, colliding = self._ik_goals(x, start, T_base_target, frame, n_goals, gen, time_limit)
        ik_s = time.perf_counter() - self._q.t0
        if not goals:
            msg = f"no collision-free IK solution for {frame} of {self.group}"
            if colliding is None:
                msg = f"no IK solution for {frame} of {self.group} within the limits"
            raise PlanningError(
                "INVALID_GOAL",
                msg,
                collisions=[] if colliding is None else self._checker.collisions(colliding),
                elapsed_s=ik_s,
            )
        goals.sort(key=lambda g: float(np.abs(g - start).max()))
        clear = [g for g in goals if self._clear.is_valid(g)]
        if clear and self._clear.is_valid(start):
            goals = clear
        self._use_clearance([start, *goals])
        for g in goals:
            if self._motion_ok(start, g):
                self._stats("direct", "EXACT_SOLUTION", 2, ik_s=ik_s, n_goals=len(goals))
                return self._path([start, g])
        remaining = time_limit - (time.perf_counter() - self._q.t0)
        return self._ompl(start, goals, remaining, ik_s)

    def _ik_goals(
        self,
        x: np.ndarray,
        start: np.ndarray,
        T_target: pin.SE3,
        frame: str,
        n_goals: int,
        rng: np.random.Generator,
        time_limit: float,
    ) -> tuple[list[np.ndarray], np.ndarray | None]:
        """Return (distinct valid IK goals, a colliding solution or None)."""
        goals: list[np.ndarray] = []
        colliding: np.ndarray | None = None
        deadline = self._q.t0 + 0.5 * time_limit
        for attempt in range(3 * n_goals):
            remaining = deadline - time.perf_counter()
            if len(goals) >= n_goals or (remaining <= 0 and attempt > 0):
                break
            seed = start if attempt == 0 else self.robot.random_configuration(self.group, rng)
            res = solve_ik(
                self.robot,
                self.group,
                frame,
                T_target,
                self.robot.with_group(x, self.group, seed),
                rng=rng,
                time_limit_s=max(min(_IK_TIME, remaining), 1e-3),
                raise_on_failure=False,
            )
            if not res.success:
                continue
            g = np.array(res.q)
            cont = self._continuous
            g[cont] = start[cont] + (
                np.remainder(g[cont] - start[cont] + math.pi, 2 * math.pi) - math.pi
            )
            if not self._in_limits(g):
                continue
            if any(float(np.abs(g - h).max()) < _GOAL_DISTINCT for h in goals):
                continue
            if self._valid(g):
                goals.append(g)
            elif colliding is None:
                colliding = g
        return goals, colliding

    def _ompl(
        self, start: np.ndarray, goals: list[np.ndarray], time_limit: float, ik_s: float
    ) -> JointPath:
        """Plan with OMPL from ``start`` to any of ``goals``, then simplify the path.

        Lazily: most edges of OMPL's trees end up off the path, so OMPL's motions are checked
        coarsely (see :meth:`_motion_ok`); the simplification's first pass then checks in full
        the edges of OMPL's path that it keeps (the states already checked are cached). An edge
        that collides is planned again (OMPL, every motion checked in full); if that fails
        too, so is the whole query.
        """
        t_solve = time.perf_counter()
        deadline = t_solve + time_limit
        name, text, rows = self._solve(start, goals, max(time_limit, 1e-4), lazy=True)
        solve_s = time.perf_counter() - t_solve
        path = None
        t_simp = time.perf_counter()
        if rows is not None and self._q.error is None:
            path = self._simplify(rows, t_simp + self.simplify_time, deadline)
            if path is None and self._q.error is None:
                self._q.n_replans += 1
                _LOG.debug("%s: a lazy OMPL path collides; planning again in full", self.group)
                t_solve = time.perf_counter()
                name, text, rows = self._solve(
                    start, goals, max(deadline - t_solve, 1e-4), lazy=False
                )
                solve_s += time.perf_counter() - t_solve
                t_simp = time.perf_counter()
                if rows is not None:
                    path = self._simplify(rows, t_simp + self.simplify_time, None)
        simplify_s = time.perf_counter() - t_simp
        if self._q.error is not None:
            raise PlanningError("CRASH", f"a collision check raised {self._q.error}")
        if path is None:
            self._stats(self.planner, name, 0, ik_s=ik_s, solve_s=solve_s, n_goals=len(goals))
            raise PlanningError(
                name,
                f"{self.planner} found no path for {self.group} in {solve_s:.3f} s ({text})",
                elapsed_s=time.perf_counter() - self._q.t0,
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

    def _repair(self, a: list[float], b: list[float], deadline: float) -> list[list[float]] | None:
        """Check a lazy OMPL edge in full; return it, or a path around it, or None."""
        if self._motion_ok(a, b):
            return [a, b]
        self._q.n_repairs += 1
        t = time.perf_counter()
        _, _, rows = self._solve(np.array(a), [np.array(b)], max(deadline - t, 1e-4), lazy=False)
        return rows

    def _solve(
        self, start: np.ndarray, goals: list[np.ndarray], time_limit: float, lazy: bool
    ) -> tuple[str, str, list[list[float]] | None]:
        """Run OMPL; return (status name, status text, path or None).

        The path starts exactly at ``start`` and ends exactly at one of ``goals``. With
        ``lazy``, OMPL's motions are checked coarsely (see :meth:`_motion_ok`).

        The OMPL objects live in this frame only (an exception's traceback that kept them
        alive to the interpreter's exit would make nanobind report leaks). OMPL works in
        scaled coordinates ``y = lever * q`` [m], so that its distance, range and nearest
        neighbours weigh each joint by how far it moves the arm.
        """
        dim = len(self.names)
        scale = self._scale
        lo, hi = self._lo.copy(), self._hi.copy()
        ends = np.vstack([start, *goals])
        cont = self._continuous
        lo[cont] = ends[:, cont].min(axis=0) - math.pi
        hi[cont] = ends[:, cont].max(axis=0) + math.pi
        lo, hi = np.minimum(lo, start) * scale, np.maximum(hi, start) * scale
        space = ob.RealVectorStateSpace(dim)
        bounds = ob.RealVectorBounds(dim)
        for i in range(dim):
            bounds.setLow(i, float(lo[i]))
            bounds.setHigh(i, float(hi[i]))
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        si.setStateValidityChecker(self._state_ok_scaled)
        validator = _MotionValidator(si, self._motion_ok_scaled)
        si.setMotionValidator(validator)
        si.setup()
        ss = og.SimpleSetup(si)
        self._exact = {}
        ompl_states = []
        for values in (start, *goals):
            state = si.allocState()
            y = (values * scale).tolist()
            state[0:dim] = y
            self._exact[tuple(state[0:dim])] = values.tolist()
            ompl_states.append(state)
        s, states = ompl_states[0], ompl_states[1:]
        if len(states) == 1:
            ss.setStartAndGoalStates(s, states[0])
        else:
            region = ob.GoalStates(si)
            for gs in states:
                region.addState(gs)
            ss.setStartState(s)
            ss.setGoal(region)
        ss.setPlanner(self._make_planner(si))
        self._lazy = lazy
        try:
            status = ss.solve(time_limit)
        finally:
            self._lazy = False
        name, text = status.getStatus().name, status.asString()
        if name != "EXACT_SOLUTION" or not ss.haveExactSolutionPath():
            return name, text, None
        rows = [self._unscale(st[0:dim]) for st in ss.getSolutionPath().getStates()]
        rows[0] = start.tolist()
        if rows[-1] not in [g.tolist() for g in goals]:  # not expected: a goal state exactly
            last = np.array(rows[-1])
            rows[-1] = min(goals, key=lambda g: float(np.abs(g - last).max())).tolist()
        return name, text, rows

    def _make_planner(self, si: ob.SpaceInformation) -> ob.Planner:
        """The OMPL planner; RRTConnect's range in the scaled space is :data:`_RRT_RANGE`."""
        planner = PLANNERS[self.planner](si)
        if self.planner == "RRTConnect":
            planner.setRange(_RRT_RANGE)
        return planner

    def _simplify(
        self, rows: list[list[float]], deadline: float, lazy_until: float | None
    ) -> list[list[float]] | None:
        """Shorten a path within a deadline (every new segment checked like the others).

        First a greedy pass links each kept waypoint to the farthest later one it reaches in a
        straight line; then random shortcuts between two points of the path (drawn by arc
        length) replace the stretch between them when valid. A shortcut that would shorten
        the path by less than :data:`_MIN_GAIN` of its length is not tried (it counts as a
        failure). The shortcuts stop at the deadline, after :data:`_SHORTCUT_TRIES` tries or
        :data:`_SHORTCUT_FAILURES` failures in a row.

        With ``lazy_until`` (a time), ``rows`` is a lazy OMPL path: the first pass checks in
        full every edge of it that it keeps, whatever the deadline, and plans around one that
        collides (until ``lazy_until``); None if that fails.
        """
        now = time.perf_counter
        pts = rows
        out, i = [pts[0]], 0
        while i < len(pts) - 1:
            j = len(pts) - 1
            while j > i + 1 and not (
                now() < deadline and self._motion_ok(pts[i], pts[j], deadline)
            ):
                j -= 1
            if j == i + 1 and lazy_until is not None:
                sub = self._repair(pts[i], pts[j], lazy_until)
                if sub is None:
                    return None
                out += sub[1:-1]
            out.append(pts[j])
            i = j
        return self._shortcut(out, deadline)

    def _shortcut(self, out: list[list[float]], deadline: float) -> list[list[float]]:
        """The random shortcuts of :meth:`_simplify`."""
        now = time.perf_counter
        lever = self._lever
        rng = np.random.default_rng(len(out))

        def length(a: list[float], b: list[float]) -> float:
            return max(abs(y - x) * w for x, y, w in zip(a, b, lever, strict=True))

        failures = tries = 0
        while (
            len(out) > 2
            and tries < _SHORTCUT_TRIES
            and failures < _SHORTCUT_FAILURES
            and now() < deadline
        ):
            tries += 1
            seg = [length(out[k], out[k + 1]) for k in range(len(out) - 1)]
            cum = np.concatenate([[0.0], np.cumsum(seg)])
            t1, t2 = np.sort(rng.uniform(0.0, cum[-1], 2))
            k1 = min(int(np.searchsorted(cum, t1, side="right")) - 1, len(out) - 2)
            k2 = min(int(np.searchsorted(cum, t2, side="right")) - 1, len(out) - 2)
            if k1 == k2:
                failures += 1
                continue
            f1 = (t1 - cum[k1]) / max(seg[k1], 1e-12)
            f2 = (t2 - cum[k2]) / max(seg[k2], 1e-12)
            a = [x + f1 * (y - x) for x, y in zip(out[k1], out[k1 + 1], strict=True)]
            b = [x + f2 * (y - x) for x, y in zip(out[k2], out[k2 + 1], strict=True)]
            gain = t2 - t1 - length(a, b)
            if gain < max(_MIN_GAIN * cum[-1], 1e-6) or not self._motion_ok(a, b, deadline):
                failures += 1
                continue
            out = [*out[: k1 + 1], a, b, *out[k2 + 1 :]]
            failures = 0
        return [out[0]] + [r for k, r in enumerate(out[1:], 1) if length(out[k - 1], r) > 1e-9]

    # -- Cartesian paths ------------------------------------------------------------------------
    def _frame(self, frame: str | None) -> str:
        if frame is not None:
            return frame
        if self.tool_frame is None:
            raise InvalidSpecError([f"group {self.group!r} has no tool frame; pass frame"])
        return self.tool_frame

    def cartesian_line(
        self,
        q_full: np.ndarray,
        T_base_goal: pin.SE3,
        *,
        frame: str | None = None,
        step: float = 0.005,
        max_joint_step: float = 0.15,
        check_collisions: bool = True,
    ) -> CartesianResult:
        """Move a frame along a straight line (and a uniform rotation) to a pose.

        Args:
            q_full: The whole robot's current joint-space vector.
            T_base_goal: Goal pose of ``frame`` in ``base_footprint``.
            frame: Frame to move (default: the group's tool frame).
            step: Largest translation of a step [m]; a step turns at most ``step / 0.1`` rad.
            max_joint_step: Largest joint change allowed between two steps [rad].
            check_collisions: Check every step's motion at the planner's resolution.

        Returns:
            The path achieved and the fraction of the steps it covers.
        """
        frame = self._frame(frame)
        x = self._full(q_full)
        T0 = Configuration(self.robot, x).T_base_frame(frame)
        dist = float(np.linalg.norm(T_base_goal.translation - T0.translation))
        turn = float(np.linalg.norm(pin.log3(T0.rotation.T @ T_base_goal.rotation)))
        if not (step > 0 and math.isfinite(step)):
            raise InvalidSpecError([f"step must be finite and > 0, got {step!r}"])
        n = max(1, math.ceil(max(dist, turn * _ROT_LENGTH) / step - 1e-9))
        w = pin.log3(T0.rotation.T @ T_base_goal.rotation)
        poses = [
            pin.SE3(
                T0.rotation @ pin.exp3(w * k / n),
                T0.translation + (T_base_goal.translation - T0.translation) * k / n,
            )
            for k in range(1, n + 1)
        ]
        return self._follow(x, poses, frame, max_joint_step, check_collisions)

    def cartesian_arc(
        self,
        q_full: np.ndarray,
        axis_point: np.ndarray,
        axis_dir: np.ndarray,
        angle: float,
        *,
        frame: str | None = None,
        step: float = 0.01,
        max_joint_step: float = 0.15,
        check_collisions: bool = True,
    ) -> CartesianResult:
        """Rotate a frame's current pose rigidly about an axis (right-hand rule for ``angle``).

        Args:
            q_full: The whole robot's current joint-space vector.
            axis_point: A point of the axis in ``base_footprint`` [m].
            axis_dir: Direction of the axis in ``base_footprint`` (normalised here).
            angle: Rotation [rad], positive counterclockwise about ``axis_dir``.
            frame: Frame to move (default: the group's tool frame).
            step: Largest step, both as an angle [rad] and as the frame origin's arc length
                [m].
            max_joint_step: Largest joint change allowed between two steps [rad].
            check_collisions: Check every step's motion at the planner's resolution.

        Returns:
            The path achieved and the fraction of the steps it covers.
        """
        frame = self._frame(frame)
        x = self._full(q_full)
        p = np.asarray(axis_point, dtype=float).reshape(3)
        u = np.asarray(axis_dir, dtype=float).reshape(3)
        if not (np.all(np.isfinite(p)) and np.all(np.isfinite(u)) and np.linalg.norm(u) > 1e-9):
            raise InvalidSpecError(["axis_point and axis_dir must be finite, axis_dir non-zero"])
        if not (step > 0 and math.isfinite(step) and math.isfinite(angle)):
            raise InvalidSpecError([f"step must be > 0 and angle finite, got {step!r}, {angle!r}"])
        u = u / np.linalg.norm(u)
        T0 = Configuration(self.robot, x).T_base_frame(frame)
        r = T0.translation - p
        radius = float(np.linalg.norm(r - (r @ u) * u))
        n = max(1, math.ceil(abs(angle) * max(1.0, radius) / step - 1e-9))
        poses = []
        for k in range(1, n + 1):
            R = pin.AngleAxis(angle * k / n, u).matrix()
            poses.append(pin.SE3(R, p - R @ p) * T0)
        return self._follow(x, poses, frame, max_joint_step, check_collisions)

    def _follow(
        self,
        x: np.ndarray,
        poses: list[pin.SE3],
        frame: str,
        max_joint_step: float,
        check_collisions: bool,
    ) -> CartesianResult:
        """Track a sequence of poses by IK seeded from the previous step."""
        self._q = _Query()
        if not (max_joint_step > 0):
            raise InvalidSpecError([f"max_joint_step must be > 0 rad, got {max_joint_step!r}"])
        start = x[self.idx]
        self._begin(x)
        self._use_clearance([start])
        rows = [start]
        biggest, reason = 0.0, "complete"
        if check_collisions and not self._valid(start):
            pairs = self._checker.collisions(start)
            reason = "the start is in collision: " + ", ".join(f"{a}-{b}" for a, b in pairs)
            poses = []
        prev = start
        for k, T in enumerate(poses, start=1):
            res = solve_ik(
                self.robot,
                self.group,
                frame,
                T,
                self.robot.with_group(x, self.group, prev),
                tol_pos=5e-4,
                tol_rot=5e-3,
                restarts=0,
                time_limit_s=None,
                raise_on_failure=False,
            )
            if not res.success:
                reason = (
                    f"IK failed at step {k}/{len(poses)} (residual "
                    f"{res.position_residual * 1000:.1f} mm, {res.rotation_residual:.3f} rad)"
                )
                break
            q = np.array(res.q)
            jump = float(np.abs(q - prev).max())
            if jump > max_joint_step:
                reason = f"joint jump of {jump:.3f} rad > {max_joint_step} at step {k}/{len(poses)}"
                break
            if check_collisions and not self._motion_ok(prev, q):
                pairs = self._checker.collisions(q) if not self._valid(q) else []
                which = ", ".join(f"{a}-{b}" for a, b in pairs) or "between the steps"
                reason = f"collision at step {k}/{len(poses)}: {which}"
                break
            rows.append(q)
            biggest = max(biggest, jump)
            prev = q
        n = max(len(poses), 1)
        fraction = (len(rows) - 1) / n if poses else 0.0
        if fraction >= 1.0:
            fraction, reason = 1.0, "complete"
        self._stats("cartesian", "EXACT_SOLUTION" if fraction == 1.0 else "ABORT", len(rows))
        return CartesianResult(self._path(rows), fraction, biggest, reason)


# -- timing -----------------------------------------------------------------------------------
def _segment_profile(
    length: float, v0: float, v1: float, vmax: float, amax: float
) -> tuple[float, float, float, float]:
    """Return (t_acc, t_cruise, t_dec, v_peak) of a trapezoid from v0 to v1 over ``length``."""
    vp = min(vmax, math.sqrt(max(amax * length + 0.5 * (v0 * v0 + v1 * v1), 0.0)))
    vp = max(vp, v0, v1)
    t_acc, t_dec = (vp - v0) / amax, (vp - v1) / amax
    d_cruise = length - (vp * vp - v0 * v0) / (2 * amax) - (vp * vp - v1 * v1) / (2 * amax)
    t_cruise = max(d_cruise, 0.0) / vp if vp > 0 else 0.0
    return t_acc, t_cruise, t_dec, vp


def _segment_state(
    t: float, v0: float, profile: tuple[float, float, float, float], amax: float
) -> tuple[float, float]:
    """Return (distance [m or rad], speed) along a segment at time t of its profile."""
    t_acc, t_cruise, t_dec, vp = profile
    if t <= t_acc:
        return v0 * t + 0.5 * amax * t * t, v0 + amax * t
    s_acc = v0 * t_acc + 0.5 * amax * t_acc * t_acc
    if t <= t_acc + t_cruise:
        return s_acc + vp * (t - t_acc), vp
    tau = min(t - t_acc - t_cruise, t_dec)
    return s_acc + vp * t_cruise + vp * tau - 0.5 * amax * tau * tau, vp - amax * tau


def time_parameterize(
    path: JointPath,
    robot: RobotModel,
    *,
    vel_scale: float = 1.0,
    acc_limit: float | np.ndarray = 2.0,
    min_duration: float = 0.0,
    sample_dt: float = 0.02,
) -> Trajectory:
    r"""Time a joint path under velocity and acceleration limits (synchronised trapezoids).

    The path is cut where its direction (in joint space scaled by the velocity limits) turns
    by more than 0.1 rad; it comes to rest there. Along each piece the arc length :math:`s`
    follows the time-optimal profile with :math:`|\dot s\, u_i| \le v_i` and
    :math:`|\ddot s\, u_i| \le a_i` on every segment (direction :math:`u`), by a forward and a
    backward pass over the waypoint speeds. All joints move together, on the path.

    Args:
        path: The path (its joint names are looked up in ``robot``).
        robot: The model (URDF velocity limits).
        vel_scale: Factor on the velocity limits, in (0, 1].
        acc_limit: Acceleration limit [rad/s^2] (a scalar or one per joint).
        min_duration: Stretch the trajectory to last at least this long [s].
        sample_dt: Largest time between samples [s] (the backend interpolates linearly).

    Returns:
        Samples at every waypoint and at most ``sample_dt`` apart.

    Raises:
        InvalidSpecError: If a limit is not positive or a joint is unknown.
    """
    problems = []
    if not (0 < vel_scale <= 1.0):
        problems.append(f"vel_scale must be in (0, 1], got {vel_scale!r}")
    acc = np.broadcast_to(np.asarray(acc_limit, dtype=float), (len(path.names),)).copy()
    if not np.all((acc > 0) & np.isfinite(acc)):
        problems.append(f"acc_limit must be finite and > 0, got {acc_limit!r}")
    if not (math.isfinite(min_duration) and min_duration >= 0):
        problems.append(f"min_duration must be finite and >= 0 s, got {min_duration!r}")
    if not (math.isfinite(sample_dt) and sample_dt > 0):
        problems.append(f"sample_dt must be finite and > 0 s, got {sample_dt!r}")
    if problems:
        raise InvalidSpecError(problems)
    idx = np.array([robot.joint_index(n) for n in path.names], dtype=int)
    vel = np.asarray(robot.velocity_limits(), dtype=float)[idx]
    vel = np.where(np.isfinite(vel) & (vel > 0), vel, _DEFAULT_VMAX) * vel_scale
    P = np.asarray(path.positions, dtype=float)
    keep = [0] + [k for k in range(1, len(P)) if np.abs(P[k] - P[k - 1]).max() > 1e-9]
    P = P[keep]
    k_dim = P.shape[1]
    if len(P) == 1:
        rest = np.array([0.0, min_duration]) if min_duration > 0 else np.zeros(1)
        return Trajectory(
            path.names, rest, np.repeat(P, len(rest), axis=0), np.zeros((len(rest), k_dim))
        )
    D = np.diff(P, axis=0)
    L = np.linalg.norm(D, axis=1)
    U = D / L[:, None]
    with np.errstate(divide="ignore"):
        V = np.min(vel / np.abs(U), axis=1)
        A = np.min(acc / np.abs(U), axis=1)
    # Waypoint speeds: 0 at the ends and at corners, else limited by both neighbours.
    n_seg = len(D)
    W = U / vel
    W /= np.linalg.norm(W, axis=1)[:, None]
    v = np.zeros(n_seg + 1)
    for j in range(1, n_seg):
        cos = float(np.clip(W[j - 1] @ W[j], -1.0, 1.0))
        v[j] = min(V[j - 1], V[j]) if math.acos(cos) <= _CORNER else 0.0
    for j in range(n_seg):  # forward pass
        v[j + 1] = min(v[j + 1], math.sqrt(v[j] ** 2 + 2 * A[j] * L[j]))
    for j in range(n_seg - 1, -1, -1):  # backward pass
        v[j] = min(v[j], math.sqrt(v[j + 1] ** 2 + 2 * A[j] * L[j]))
    times: list[float] = [0.0]
    pos: list[np.ndarray] = [P[0]]
    vels: list[np.ndarray] = [U[0] * v[0]]
    t0 = 0.0
    for j in range(n_seg):
        prof = _segment_profile(float(L[j]), v[j], v[j + 1], float(V[j]), float(A[j]))
        dur = prof[0] + prof[1] + prof[2]
        n_samples = max(1, math.ceil(dur / sample_dt - 1e-9))
        for m in range(1, n_samples + 1):
            t = dur * m / n_samples
            s, sd = _segment_state(t, v[j], prof, float(A[j]))
            s = min(s, float(L[j]))
            times.append(t0 + t)
            pos.append(P[j + 1] if m == n_samples else P[j] + U[j] * s)
            nxt = U[j + 1] if (m == n_samples and j + 1 < n_seg) else U[j]
            vels.append(nxt * (v[j + 1] if m == n_samples else sd))
        t0 += dur
    T = np.array(times)
    Vel = np.array(vels)
    if min_duration > T[-1] > 0:
        factor = min_duration / T[-1]
        T, Vel = T * factor, Vel / factor
    return Trajectory(path.names, T, np.array(pos), Vel)
