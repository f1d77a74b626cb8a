"""A Cartesian servo of one hand over the arm's joint position servos, and the hand's felt force.

`CartesianServo` keeps a commanded joint vector (the arm's equilibrium point) and moves it so
that its forward kinematics reaches a commanded tool pose (damped least squares through the
arm's Jacobian, a few iterations per command), then sends it as joint targets. The commanded
joints, not the measured ones, are the IK's seed: under load the hand sags by the servos'
compliance, and the next command does not wind that sag up.

`HandForce` turns the wrist sensor's reading into the external force on the hand, in
`base_footprint`: the sensor is zeroed in a pose where the hand touches nothing and the hand's
weight is carried along with the palm's orientation (the weight is fixed in the upright base
frame), so turning the hand does not read as a force.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Backend, Side
from dooropen.kinematics import TOOL_FRAMES, Configuration, RobotModel
from dooropen.vec import norm

__all__ = ["CartesianServo", "HandFelt", "HandForce", "HandPoses"]

PALM_FRAMES = {"left": "l_gripper_palm_link", "right": "r_gripper_palm_link"}


class HandPoses(NamedTuple):
    """One encoder reading's hand poses in `base_footprint` (one forward kinematics)."""

    tool: pin.SE3
    palm: pin.SE3


class HandFelt(NamedTuple):
    """One wrist reading in `base_footprint` (see `HandForce.felt`).

    Attributes:
        force: External force on the hand [N] (as `HandForce.force`).
        moment: Moment the hand applies, about the sensor's origin [N·m].
        origin: That origin [m].
    """

    force: np.ndarray
    moment: np.ndarray
    origin: np.ndarray


class CartesianServo:
    """Commands a tool pose in `base_footprint` through one arm's position servos.

    Args:
        backend: The robot (robot side only).
        robot: Its kinematic model (fixed base: poses are in `base_footprint`).
        side: The arm.
        damping: Damping of the least-squares steps (regularises near singularities).
        max_joint_step: Largest change of a joint's command per call [rad].
    """

    def __init__(
        self,
        backend: Backend,
        robot: RobotModel,
        side: Side,
        *,
        damping: float = 1e-3,
        max_joint_step: float = 0.05,
    ) -> None:
        self.backend = backend
        self.robot = robot
        self.side = side
        self.group = f"{side}_arm"
        self.tool = TOOL_FRAMES[self.group]
        self._idx = robot.group_indices(self.group)
        self._names = [robot.joint_names[i] for i in self._idx]
        self.damping = float(damping)
        self.max_joint_step = float(max_joint_step)
        self._damped = (math.nan, np.eye(6))  # (damping, damping * I)
        self._conf = Configuration(robot, self.measured_joints())
        self._q_cmd = np.array(self._conf.q_joint)

    def measured_joints(self) -> np.ndarray:
        """The full joint vector from the encoders."""
        js = self.backend.joint_state()
        return self.robot.joint_vector_of(js.names, js.position)

    def measured_pose(self) -> pin.SE3:
        """The tool's pose in `base_footprint` from the encoders."""
        self._conf.update(self.measured_joints())
        return self._conf.T_base_frame(self.tool)

    def measured_poses(self) -> HandPoses:
        """The tool's and the palm's poses in `base_footprint` from one encoder reading (what
        a control period of a feel loop reads, with `HandForce.felt`)."""
        self._conf.update(self.measured_joints())
        return HandPoses(
            self._conf.T_base_frame(self.tool), self._conf.T_base_frame(PALM_FRAMES[self.side])
        )

    def commanded_pose(self) -> pin.SE3:
        """The tool's pose of the commanded joints (the equilibrium point)."""
        self._conf.update(self._q_cmd)
        return self._conf.T_base_frame(self.tool)

    def sync(self, commanded: np.ndarray | None = None) -> None:
        """Take the measured joints as the command (before the servo takes over an arm), or
        `commanded`: the full joint vector another servo of this arm last commanded
        (`commanded_joints`), so that the arm goes on toward where it was sent instead of
        stopping where it lags behind."""
        self._q_cmd = self.measured_joints() if commanded is None else np.array(commanded)

    def commanded_joints(self) -> np.ndarray:
        """The full joint vector last commanded (the equilibrium point; a copy)."""
        return self._q_cmd.copy()

    def command(self, T_target: pin.SE3, iterations: int = 3) -> float:
        """Move the equilibrium point towards `T_target` and send it; return the residual [m].

        Args:
            T_target: Desired tool pose in `base_footprint`.
            iterations: Least-squares steps (each bounded by `max_joint_step`).
        """
        q = self._q_cmd.copy()
        if self._damped[0] != self.damping:  # (the damping term, made once: np.eye costs)
            self._damped = (self.damping, self.damping * np.eye(6))
        lo, hi = self.robot.limits(self.group)
        err = dls_toward(
            self._conf,
            self.tool,
            self._idx,
            q,
            T_target,
            iterations,
            self._damped[1],
            self.max_joint_step,
            (lo, hi),
        )
        self._q_cmd = q
        self.backend.set_joint_targets(dict(zip(self._names, q[self._idx].tolist(), strict=True)))
        return norm(err[:3])


def dls_toward(
    conf: Configuration,
    tool: str,
    idx: np.ndarray,
    q: np.ndarray,
    T_target: pin.SE3,
    iterations: int,
    damped: np.ndarray,
    max_step: float,
    limits: tuple[np.ndarray, np.ndarray],
) -> np.ndarray:
    """Move the full joint vector `q` (in place) toward the tool pose `T_target` [base_footprint]
    by at most `iterations` damped least-squares steps (`damped`: the damping times the 6x6
    identity; each step's largest joint change at most `max_step` [rad]), then clip the joints
    `idx` to `limits`; return the last pose error (translation [m], rotation [rad])."""
    err = np.zeros(6)
    for _ in range(iterations):
        conf.update(q, jacobians=True)
        T = conf.T_base_frame(tool)
        err = np.concatenate(
            [T_target.translation - T.translation, pin.log3(T_target.rotation @ T.rotation.T)]
        )
        if norm(err[:3]) < 1e-5 and norm(err[3:]) < 1e-4:
            break
        J = conf.frame_jacobian(tool, "local_world_aligned")[:, idx]
        dq = J.T @ np.linalg.solve(J @ J.T + damped, err)
        m = float(np.max(np.abs(dq)))
        if m > max_step:
            dq *= max_step / m
        q[idx] += dq
    q[idx] = np.clip(q[idx], *limits)
    return err


class HandForce:
    """The external force on a hand (world on hand) in `base_footprint`, from the wrist sensor.

    Args:
        backend: The robot.
        robot: Its kinematic model.
        side: The hand.
    """

    def __init__(self, backend: Backend, robot: RobotModel, side: Side) -> None:
        self.backend = backend
        self.robot = robot
        self.side = side
        self._conf = Configuration(robot)
        self._weight_base = np.zeros(3)  # the hand's reading in base_footprint when untouched
        self._moment_base = np.zeros(3)

    def _T_base_palm(self) -> pin.SE3:
        js = self.backend.joint_state()
        self._conf.update(self.robot.joint_vector_of(js.names, js.position))
        return self._conf.T_base_frame(PALM_FRAMES[self.side])

    def _R_base_palm(self) -> np.ndarray:
        return np.asarray(self._T_base_palm().rotation)

    def zero(self, samples: int = 1) -> None:
        """Zero the sensor with the hand touching nothing (averages `samples` readings)."""
        R = self._R_base_palm()
        ws = [self.backend.wrist_wrench(self.side) for _ in range(samples)]
        self._weight_base = R @ np.mean([w.force for w in ws], axis=0)
        self._moment_base = R @ np.mean([w.torque for w in ws], axis=0)

    def applied_wrench(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The wrench the hand applies to the world, in `base_footprint`.

        Returns:
            (force [N], moment about the sensor's origin [N·m], that origin [m]).
        """
        T = self._T_base_palm()
        w = self.backend.wrist_wrench(self.side)
        R = np.asarray(T.rotation)
        return R @ w.force - self._weight_base, R @ w.torque - self._moment_base, T.translation

    def felt(self, T_base_palm: pin.SE3) -> HandFelt:
        """The external force on the hand and the wrench it applies, from one wrist reading,
        with the palm's pose given (`CartesianServo.measured_poses`: no second kinematics).

        `felt(T).force` is `force()` and `-felt(T).force, felt(T).moment, felt(T).origin` is
        `applied_wrench()`, read at the same instant.
        """
        w = self.backend.wrist_wrench(self.side)
        R = np.asarray(T_base_palm.rotation)
        return HandFelt(
            self._weight_base - R @ w.force,
            R @ w.torque - self._moment_base,
            np.asarray(T_base_palm.translation).copy(),
        )

    def force(self) -> np.ndarray:
        """External force on the hand in `base_footprint` [N] (3,)."""
        R = self._R_base_palm()
        reading = R @ self.backend.wrist_wrench(self.side).force
        return -(reading - self._weight_base)
