"""Goal regions of pose goals: distinct, valid IK solutions, deterministic.

The first IK solve starts from the current values, the others from random ones drawn from a
seeded generator; each is bounded by its restarts and iterations, not by time.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin

from dooropen.kinematics import RobotModel, solve_ik

__all__ = ["ik_goals", "nearest_first"]

_IK_RESTARTS = 2  # restarts of each IK solve for a pose goal (about 2 ms)
_GOAL_DISTINCT = 0.05  # [rad] IK goals closer than this (max-norm) count as one


def ik_goals(
    robot: RobotModel,
    group: str,
    x: np.ndarray,
    T_target: pin.SE3,
    frame: str,
    n_goals: int,
    rng: np.random.Generator,
    in_limits: Callable[[np.ndarray], bool],
    valid: Callable[[np.ndarray], bool],
    stop: Callable[[], bool],
    seed: np.ndarray | None = None,
) -> tuple[list[np.ndarray], np.ndarray | None]:
    """Return (distinct valid IK goals, the first solution that was not valid, or None).

    Args:
        robot: The model.
        group: The joint group.
        x: The whole robot's current joint-space vector (the first IK seed).
        T_target: Target pose of ``frame`` in ``base_footprint``.
        frame: The frame to place.
        n_goals: Goals wanted (the search stops at this many, after ``3 * n_goals`` solves, or
            after ``n_goals`` solves in a row without an IK solution: out of reach).
        rng: Source of the random IK starts.
        in_limits: Whether a solution is within the joint limits (else it is skipped).
        valid: Whether a solution within the limits is a goal (collision-free).
        stop: A safety net checked before each solve after the first (True: stop).
        seed: The group's values the first solve starts from, and the continuous joints of
            the goals within pi of (default: its current ones).

    Returns:
        The goals (continuous joints within pi of the start), and a solution that was not
        valid (to report its collisions) or None.
    """
    start = x[robot.group_indices(group)]
    cont = robot.continuous(group)
    goals: list[np.ndarray] = []
    colliding: np.ndarray | None = None
    misses = 0
    for attempt in range(3 * n_goals):
        if len(goals) >= n_goals or misses >= n_goals or (attempt > 0 and stop()):
            break
        first = start if seed is None else seed
        q0 = first if attempt == 0 else robot.random_configuration(group, rng)
        res = solve_ik(
            robot,
            group,
            frame,
            T_target,
            robot.with_group(x, group, q0),
            rng=rng,
            restarts=_IK_RESTARTS,
            time_limit_s=None,
            raise_on_failure=False,
        )
        if not res.success:
            misses += 1
            continue
        misses = 0
        g = np.array(res.q)
        g[cont] = first[cont] + (  # (near the seed's turns, as an IK solve from it gives)
            np.remainder(g[cont] - first[cont] + math.pi, 2 * math.pi) - math.pi
        )
        if not in_limits(g):
            continue
        if any(float(np.abs(g - h).max()) < _GOAL_DISTINCT for h in goals):
            continue
        if valid(g):
            goals.append(g)
        elif colliding is None:
            colliding = g
    return goals, colliding


def nearest_first(
    goals: list[np.ndarray], start: np.ndarray, seed: np.ndarray | None, cont: Any
) -> list[np.ndarray]:
    """The goals nearest `start` first (the largest joint difference), or, given a `seed`
    (a posture asked for, e.g. the elbow in), nearest it first: the sum of the joints'
    differences, the continuous joints (`cont`, indices) wrapped."""
    if seed is None:
        return sorted(goals, key=lambda g: float(np.abs(g - start).max()))
    s = np.asarray(seed, dtype=float)

    def off(g: np.ndarray) -> float:
        d = g - s
        d[cont] = np.remainder(d[cont] + math.pi, 2 * math.pi) - math.pi
        return float(np.abs(d).sum())

    return sorted(goals, key=off)
