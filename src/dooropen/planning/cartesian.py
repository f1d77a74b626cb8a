"""Cartesian paths by dense IK: straight lines and rigid arcs of a frame (MoveIt's contract).

:meth:`CartesianPaths.cartesian_line` moves a frame along a straight line (and a uniform
rotation) to a pose; :meth:`CartesianPaths.cartesian_arc` turns its pose rigidly about an axis
(the handle's turn, the door's swing). Each step is solved by IK seeded by the previous one,
checking joint continuity and collisions (as the planner checks motions), and the result
returns the fraction achieved (MoveIt's ``computeCartesianPath`` contract).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin

from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import Configuration, RobotModel, solve_ik
from dooropen.planning.paths import CartesianResult, JointPath
from dooropen.planning.validity import MotionChecker

__all__ = ["CartesianPaths"]

_ROT_LENGTH = 0.1  # [m/rad]: a Cartesian line step of `step` m turns at most step/0.1 rad


class CartesianPaths:
    """The Cartesian paths of :class:`~dooropen.planning.ArmPlanner` (a mixin: it uses the
    planner's model, group, tool frame and motion checks)."""

    robot: RobotModel
    group: str
    idx: np.ndarray
    tool_frame: str | None
    _motion: MotionChecker

    # Defined by the planner: the checked full vector, the query's statistics, the path value.
    def _full(self, q_full: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _stats(self, method: str, status: str, n_waypoints: int, **kw: Any) -> None:
        raise NotImplementedError

    def _path(self, rows: Sequence[np.ndarray] | Sequence[list[float]]) -> JointPath:
        raise NotImplementedError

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
        w = pin.log3(T0.rotation.T @ T_base_goal.rotation)
        turn = float(np.linalg.norm(w))
        if not (step > 0 and math.isfinite(step)):
            raise InvalidSpecError([f"step must be finite and > 0, got {step!r}"])
        n = max(1, math.ceil(max(dist, turn * _ROT_LENGTH) / step - 1e-9))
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
        self._motion.reset()
        if not (max_joint_step > 0):
            raise InvalidSpecError([f"max_joint_step must be > 0 rad, got {max_joint_step!r}"])
        start = x[self.idx]
        motion = self._motion
        motion.begin(x)
        motion.use_clearance([start])
        rows = [start]
        biggest, reason = 0.0, "complete"
        if check_collisions and not motion.valid(start):
            pairs = motion.checker.collisions(start)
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
            if check_collisions and not motion.motion_ok(prev, q):
                pairs = motion.checker.collisions(q) if not motion.valid(q) else []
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
