"""Arm execution on a backend: send a time-parameterised trajectory, wait on simulation time, and
check that the arm got there (from the joint encoders only).

This is the controller layer between the planner (`dooropen.planning`) and a `Backend`; it knows
no MuJoCo and never reads the ground truth.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from dooropen.backend.base import Backend
from dooropen.planning import Trajectory

__all__ = ["MotionResult", "execute"]

log = logging.getLogger(__name__)

CHUNK = 10  # physics steps between checks (20 ms at 2 ms)


@dataclass(frozen=True)
class MotionResult:
    """How an executed arm motion ended.

    Attributes:
        reached: The final joint error is within the tolerance.
        reason: `reached`, `deadline` or `tracking` (the error stayed above the tolerance).
        max_final_error: Largest joint error after the motion and settling [rad].
        duration: Simulation time spent [s].
    """

    reached: bool
    reason: str
    max_final_error: float
    duration: float


def execute(
    backend: Backend,
    traj: Trajectory,
    *,
    deadline: float,
    tolerance: float = 0.05,
    settle: float = 0.15,
    on_chunk: Callable[[], None] | None = None,
) -> MotionResult:
    """Follow `traj` on the backend's position servos and check the final joint error.

    Args:
        backend: The robot.
        traj: Joint trajectory (times from now [s]).
        deadline: Absolute simulation time by which it must be done [s].
        tolerance: Largest accepted final joint error [rad].
        settle: Time allowed after the last sample for the servos to settle [s].
        on_chunk: Called every `CHUNK` physics steps (e.g. to publish odometry).

    Returns:
        The result (not raised: the caller decides what a miss means).
    """
    t0 = backend.time
    names = list(traj.names)
    backend.set_joint_trajectory(names, traj.times.tolist(), traj.positions)
    goal = traj.positions[-1]
    end = t0 + float(traj.times[-1]) + settle
    n_chunks = math.ceil((min(end, deadline) - t0) / (CHUNK * backend.timestep)) + 1
    for _ in range(max(1, n_chunks)):
        if backend.time >= end or backend.time >= deadline:
            break
        backend.step(CHUNK)
        if on_chunk is not None:
            on_chunk()
    err = float(np.max(np.abs(backend.joint_state().positions(names) - goal)))
    reached = err <= tolerance
    reason = "reached" if reached else ("deadline" if backend.time >= deadline else "tracking")
    res = MotionResult(reached, reason, err, backend.time - t0)
    log.debug("arm motion %s: error %.4f rad in %.2f s", reason, err, res.duration)
    return res
