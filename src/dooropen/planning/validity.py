r"""Validity checking of states and motions: resolution, clearance, fallback, lazy edges, cache.

A :class:`MotionChecker` checks the states and straight joint-space motions of one joint
group (the other joints fixed) for the planner.

**Resolution.** Each joint has a lever arm :math:`l_i` [m], the largest distance from its axis
of a point of the boxes it carries (:meth:`~dooropen.collision.GroupChecker.lever_arms`). A
motion is valid if every state of the segment is valid at steps where
:math:`\max_i l_i |\Delta q_i| \le` ``resolution`` [m]. The end state is checked first, then
the others by bisection, so collisions are found early; a query caches the states it checked
(by their values) and the segments found in collision.

**Clearance.** Motions are checked with an extra margin of ``resolution / 2``; the endpoints
without it. If an endpoint lacks the margin, the query runs in the fallback mode: a state
that is collision-free without the margin is valid too, and every motion checked in full (so
every segment a query returns) is checked once more without the margin, at steps where no box
point moves more than ``link_step`` (by default half the thinnest box the group carries: the
fingertips' 6 mm), bounded by the sum over the joints of lever arm times joint change. Each
box then overlaps its placement at the previous check, so no box can pass through an obstacle
between two checks, however thin the obstacle. (Before, only the steps next to a state
without the margin were checked again, at a quarter of the resolution in the max-norm, and
about 1 path in 100 grazed something between two checked states.)

**Lazy edges.** With ``coarse``, only the states of the bisection order that leave no gap of
more than :data:`_LAZY_SPAN` steps are checked (OMPL's tree edges); the full check later reuses
the cached states.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import cache

import numpy as np

from dooropen.collision import GroupChecker, robot_collision_boxes
from dooropen.kinematics import RobotModel

__all__ = ["MotionChecker", "Query", "thinnest_half_extent"]

_LOG = logging.getLogger(__name__)
_LOG.addHandler(logging.NullHandler())

_LAZY_SPAN = 8  # OMPL's lazy edge checks leave gaps of at most this many resolution steps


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


def thinnest_half_extent(robot: RobotModel, group: str) -> float:
    """Return the smallest half extent [m] of the collision boxes that a group's joints move.

    Args:
        robot: The model (its links are the boxes' links).
        group: A joint group of ``robot``.
    """
    model = robot.model
    joints = {model.getJointId(n) for n in robot.groups[group]}
    best = math.inf
    for box in robot_collision_boxes():
        if not model.existFrame(box.link):
            continue
        j = model.frames[model.getFrameId(box.link)].parentJoint
        while j > 0 and j not in joints:
            j = model.parents[j]
        if j in joints:
            best = min(best, float(min(box.half_extents)))
    return best


@dataclass
class Query:
    """Per-query bookkeeping.

    Attributes:
        n_checks: Collision checks made.
        error: The first exception raised inside an OMPL callback (as text).
        clearance: Whether motions are checked with the clearance (see
            :meth:`MotionChecker.use_clearance`).
        t0: Start time (``time.perf_counter()``).
        levels: Validity level of the states the motion checks met (see
            :meth:`MotionChecker.level`), by their values: the full checks of OMPL's lazy edges
            reuse the coarse ones, OMPL checks a tree node again as the end of the next motion
            of the goal tree.
        blocked: Segments (start values, end values) found in collision (the direct segment
            is not tried again by the simplification).
        n_replans: Whole queries planned again in full (a lazy edge could not be repaired).
        n_repairs: Lazy OMPL edges that collided when checked in full.
        n_solves: OMPL solves run (each seeds OMPL from the planner's seed and this count).
        wall_deadline: The wall-clock safety net (``time.perf_counter()``; inf: none).
        wall_capped: Whether the safety net ended a part of the query (reported in
            ``PlanStats.wall_capped`` and logged).
    """

    n_checks: int = 0
    error: str | None = None
    clearance: bool = True
    t0: float = field(default_factory=time.perf_counter)
    levels: dict[tuple[float, ...], int] = field(default_factory=dict)
    blocked: set[tuple[tuple[float, ...], tuple[float, ...]]] = field(default_factory=set)
    n_replans: int = 0
    n_repairs: int = 0
    n_solves: int = 0
    wall_deadline: float = math.inf
    wall_capped: bool = False

    def past_wall_deadline(self, what: str) -> bool:
        """Return whether the wall-clock safety net has fired (log it the first time)."""
        if self.wall_deadline == math.inf or time.perf_counter() <= self.wall_deadline:
            return False
        if not self.wall_capped:
            self.wall_capped = True
            _LOG.warning("planning: the wall-clock safety net fired during %s", what)
        return True


class MotionChecker:
    """Checks states and straight motions of a joint group (see the module docstring).

    Args:
        truth: The group's checker without the clearance.
        clear: The group's checker with the clearance (``resolution / 2``).
        resolution: Largest displacement of a box point between two checked states [m].
        lever: Lever arm of each joint of the group [m].
        group: The group's name (for log messages).
        link_step: Largest box point displacement between two states of the fallback mode's
            checks without the clearance [m] (see the module docstring).
    """

    def __init__(
        self,
        truth: GroupChecker,
        clear: GroupChecker,
        resolution: float,
        lever: Sequence[float],
        group: str = "",
        link_step: float = 0.006,
    ) -> None:
        self.truth = truth
        self.clear = clear
        self.resolution = float(resolution)
        self.lever = [float(v) for v in lever]
        self.group = group
        self.link_step = float(link_step)
        #: The checker that names colliding pairs (the one the current query's states need).
        self.checker = clear
        self._need = 2  # level a state needs to be valid (see level); 0: before the motions
        self._fine = False  # the fallback mode (see use_clearance)
        self.query = Query()

    def reset(self) -> Query:
        """Start the bookkeeping of a new query and return it."""
        self.query = Query()
        return self.query

    def begin(self, x: np.ndarray) -> None:
        """Start a query: fix the other joints, check endpoints without the clearance."""
        self.truth.set_fixed(x)
        self.clear.set_fixed(x)
        self.checker, self._need, self._fine = self.truth, 0, False

    def use_clearance(self, ends: Sequence[np.ndarray]) -> None:
        """Check motions with the clearance if every endpoint has it, else in the fallback
        mode: states without the clearance are valid too, but the steps next to them are
        checked without it at a quarter of the resolution (see :meth:`motion_ok`)."""
        levels = self.query.levels
        clear = True
        for e in ends:
            if self.clear.is_valid(e):
                levels[tuple(e.tolist())] = 2
            else:
                clear = False
        if clear:
            self.checker, self._need, self._fine = self.clear, 2, False
        else:
            self.checker, self._need, self._fine = self.truth, 1, True
            self.query.clearance = False
            _LOG.debug("%s: an endpoint is within the clearance; checking without it", self.group)

    def valid(self, values: Sequence[float] | np.ndarray) -> bool:
        """Return whether a state is valid: without the clearance before
        :meth:`use_clearance`, then as the motion checks see it (:meth:`level`)."""
        if self._need:
            v = values.tolist() if isinstance(values, np.ndarray) else list(values)
            return self.level(v) >= self._need
        self.query.n_checks += 1
        return self.truth.is_valid(values)

    def level(self, values: list[float]) -> int:
        """Return a state's validity level (cached per query): 2 if it is free with the
        clearance, 1 if only without it (tested in the fallback mode only, else 0), 0 if in
        collision."""
        key = tuple(values)
        query = self.query
        level = query.levels.get(key)
        if level is None:
            query.n_checks += 1
            if self.clear.is_valid(values):
                level = 2
            elif self._fine:
                query.n_checks += 1
                level = 1 if self.truth.is_valid(values) else 0
            else:
                level = 0
            query.levels[key] = level
        return level

    def motion_ok(
        self,
        a: Sequence[float] | np.ndarray,
        b: Sequence[float] | np.ndarray,
        limit: float = math.inf,
        coarse: bool = False,
    ) -> bool:
        """Return whether the straight segment a -> b is valid (``a`` is assumed valid).

        The segment is cut into n steps such that no joint moves a box point more than the
        resolution [m] per step (its change times its lever arm); the end state is checked
        first, then the others by bisection, each with the clearance. In the fallback mode
        (see :meth:`use_clearance`) a state without the clearance may still be valid, and
        the whole segment is then checked again without it at steps of ``link_step`` in the
        sum of the joints' box point displacements. Once the query's check count passes
        ``limit`` the motion counts as invalid (a budget in checks, not in time: the result
        does not depend on the machine).

        With ``coarse`` (OMPL's lazy edges) only the states of the bisection order that leave
        no gap of more than :data:`_LAZY_SPAN` steps are checked, with the clearance; a True
        is then provisional (the full check reuses the cached states).
        """
        a = a.tolist() if isinstance(a, np.ndarray) else list(a)
        b = b.tolist() if isinstance(b, np.ndarray) else list(b)
        query = self.query
        key = (tuple(a), tuple(b))
        if key in query.blocked:
            return False
        d = [bi - ai for ai, bi in zip(a, b, strict=True)]
        sweep = max(abs(di) * li for di, li in zip(d, self.lever, strict=True))
        n = max(1, math.ceil(sweep / self.resolution - 1e-9))
        if self._segment_ok(a, d, n, limit, coarse):
            return True
        if query.n_checks <= limit:
            query.blocked.add(key)
        return False

    def _segment_ok(
        self, a: list[float], d: list[float], n: int, limit: float, coarse: bool
    ) -> bool:
        """The checks of :meth:`motion_ok`: the states a + d k / n, k = n, then bisection."""
        level, need = self.level, self._need
        order, n_coarse = _check_order(n)
        if coarse:
            order = order[:n_coarse]
        query = self.query
        for k in order:
            f = k / n
            if level([ai + f * di for ai, di in zip(a, d, strict=True)]) < need:
                return False
            if query.n_checks > limit:
                return False
        if coarse or not self._fine:
            return True
        if level(a) < need:
            return False
        # The fallback mode: the whole segment without the clearance, no box point moving
        # more than link_step between two checks (the sum bounds any point's displacement).
        sweep = sum(abs(di) * li for di, li in zip(d, self.lever, strict=True))
        n_fine = max(1, math.ceil(sweep / self.link_step - 1e-9))
        check = self.truth.is_valid
        for k in _check_order(n_fine)[0][1:]:
            f = k / n_fine
            query.n_checks += 1
            if not check([ai + f * di for ai, di in zip(a, d, strict=True)]):
                return False
            if query.n_checks > limit:
                return False
        return True
