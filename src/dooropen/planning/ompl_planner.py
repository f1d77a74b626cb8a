"""One OMPL 2 query of a joint group, in coordinates scaled by the joints' lever arms.

OMPL plans in :math:`y_i = l_i q_i` [m] (``l_i`` a joint's lever arm), so that its distance,
range and nearest neighbours weigh each joint by how far it moves the arm (a turn of the wrist
roll is nearly free, one of the shoulder is not); RRTConnect's range there is 0.5 m
(:data:`_RRT_RANGE`; OMPL's default, a fifth of the space's extent, is 1 m). The state and
motion checks are the caller's (:class:`~dooropen.planning.validity.MotionChecker`).

**Reproducible.** Each solve first seeds OMPL's random numbers (:func:`seed_ompl`), and it
ends when the caller's budget says so (a count of collision checks, with a wall-clock safety
net), not after a time: the same query with the same seed gives the same path on any machine.

The OMPL objects live only inside :meth:`OmplSolver.solve` (nanobind reports objects still
alive at the interpreter's exit as leaks).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Final

import numpy as np
from ompl import base as ob
from ompl import geometric as og
from ompl import util as ou

__all__ = ["PLANNERS", "OmplSolver", "seed_ompl"]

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
_RRT_RANGE = 0.5  # [m] RRTConnect's range in the scaled space (OMPL's default: 1 m here)

StateCheck = Callable[[list[float]], bool]


def seed_ompl(seed: int) -> None:
    """Seed OMPL's random numbers: the OMPL objects made afterwards draw the same numbers.

    OMPL seeds every new random generator from one global sequence, and ``RNG.setSeed``
    restarts that sequence (it logs an error when generators exist already, though it
    still applies the seed: checked on OMPL 2.0; silenced here).

    Args:
        seed: Any integer (mapped into OMPL's 1 .. 2**31 - 1; 0 would be ignored).
    """
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(1 + seed % (2**31 - 2))
    finally:
        ou.setLogLevel(level)


MotionCheck = Callable[[list[float], list[float], bool], bool]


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


class OmplSolver:
    """Runs an OMPL planner for a joint group with our state and motion checks.

    Args:
        planner: A name of :data:`PLANNERS`.
        lever: Lever arm of each joint [m] (the scale of OMPL's coordinates).
        lo: Lower joint limits [rad] / [m].
        hi: Upper joint limits.
        continuous: Mask of the continuous joints (bounded by the ends' values -+ pi).
        state_ok: Validity of a state, given joint values.
        motion_ok: Validity of a straight motion ``(a, b, coarse)``, given joint values.
        on_error: Receives an exception raised by a check (which then counts as invalid:
            no exception may cross into OMPL).
    """

    def __init__(
        self,
        planner: str,
        lever: np.ndarray,
        lo: np.ndarray,
        hi: np.ndarray,
        continuous: np.ndarray,
        state_ok: StateCheck,
        motion_ok: MotionCheck,
        on_error: Callable[[BaseException], None],
    ) -> None:
        self.planner = planner
        self._scale = np.asarray(lever, dtype=float)
        self._inv_scale = (1.0 / self._scale).tolist()
        self._lo, self._hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
        self._continuous = continuous
        self._state_ok = state_ok
        self._motion_ok = motion_ok
        self._on_error = on_error
        self._exact: dict[tuple[float, ...], list[float]] = {}  # OMPL start/goals -> values
        self._lazy = False

    def _unscale(self, y: Sequence[float]) -> list[float]:
        """Joint values of an OMPL state (scaled coordinates); the start and goals exactly."""
        exact = self._exact.get(tuple(y))
        if exact is not None:
            return exact
        return [x * w for x, w in zip(y, self._inv_scale, strict=True)]

    def _motion_ok_scaled(self, a: Sequence[float], b: Sequence[float]) -> bool:
        """OMPL's motion check: states in scaled coordinates."""
        try:
            return self._motion_ok(self._unscale(a), self._unscale(b), self._lazy)
        except BaseException as exc:  # never let an exception cross into OMPL
            self._on_error(exc)
            return False

    def _state_ok_scaled(self, state: ob.State) -> bool:
        """OMPL's state check: a state in scaled coordinates."""
        try:
            return self._state_ok(self._unscale(state[0 : len(self._inv_scale)]))
        except BaseException as exc:
            self._on_error(exc)
            return False

    def _make_planner(self, si: ob.SpaceInformation) -> ob.Planner:
        """The OMPL planner; RRTConnect's range in the scaled space is :data:`_RRT_RANGE`."""
        planner = PLANNERS[self.planner](si)
        if self.planner == "RRTConnect":
            planner.setRange(_RRT_RANGE)
        return planner

    def solve(
        self,
        start: np.ndarray,
        goals: list[np.ndarray],
        done: Callable[[], bool],
        lazy: bool,
        seed: int,
        simplify: Callable[[], bool] | None = None,
    ) -> tuple[str, str, list[list[float]] | None]:
        """Run OMPL; return (status name, status text, path or None).

        Args:
            start: The start's joint values.
            goals: Goal joint values (any of them).
            done: OMPL's termination condition (True: stop; OMPL reports ``TIMEOUT``).
            lazy: Check OMPL's motions coarsely (``motion_ok(a, b, True)``).
            seed: OMPL's seed for this solve (:func:`seed_ompl`).
            simplify: If given, OMPL's ``PathSimplifier`` simplifies the path until this
                termination condition holds (its motions checked in full; the edges it keeps
                from a lazy solve are not checked again here).

        Returns:
            The path starts exactly at ``start`` and ends exactly at one of ``goals``.
        """
        seed_ompl(seed)
        dim = len(self._inv_scale)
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
            status = ss.solve(ob.PlannerTerminationCondition(done))
        finally:
            self._lazy = False
        name, text = status.getStatus().name, status.asString()
        if name != "EXACT_SOLUTION" or not ss.haveExactSolutionPath():
            return name, text, None
        path = ss.getSolutionPath()
        if simplify is not None:
            og.PathSimplifier(si, ss.getGoal()).simplify(
                path, ob.PlannerTerminationCondition(simplify)
            )
        rows = [self._unscale(st[0:dim]) for st in path.getStates()]
        rows[0] = start.tolist()
        if rows[-1] not in [g.tolist() for g in goals]:  # not expected: a goal state exactly
            last = np.array(rows[-1])
            rows[-1] = min(goals, key=lambda g: float(np.abs(g - last).max())).tolist()
        return name, text, rows
