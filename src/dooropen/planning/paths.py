"""The planner's values: joint paths, timed trajectories, Cartesian results, query statistics.

Frozen dataclasses with read-only arrays; :class:`PlanningError` is the planner's one failure.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from dooropen.exceptions import DoorOpenError, InvalidSpecError

__all__ = ["CartesianResult", "JointPath", "PlanStats", "PlanningError", "Trajectory"]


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
    """How the last query of an :class:`~dooropen.planning.ArmPlanner` went.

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
        wall_capped: Whether a wall-clock safety net (``time_limit``, ``simplify_time``) ended
            a part of the query: its result then depends on the machine's speed.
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
    wall_capped: bool = False
