"""A Cartesian servo that keeps the arm's posture in the null space of the hand's task.

The PR2's arm has seven joints for a six-dimensional hand pose: over a long motion (a leaf
swung through 80°, the hand's heading turning with it) the damped least-squares steps of
`CartesianServo` drift along that spare freedom until a joint reaches its limit (the shoulder
lift, the wrist flex straightening) and the hand can no longer follow. `PostureServo` adds a
step towards a rest posture (and away from limits) projected into the null space of the
hand's Jacobian, so the hand's pose is unchanged to first order.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from dooropen.control import CartesianServo

__all__ = ["PostureServo"]

#: Within this distance of a joint limit the posture step pushes away from it [rad].
LIMIT_ZONE = 0.35


class PostureServo(CartesianServo):
    """`CartesianServo` with a null-space pull towards `rest` (the arm's joints) and away
    from the joint limits.

    Args:
        *args: As `CartesianServo`.
        gain: Share of the posture error corrected per command (0–1).
        **kwargs: As `CartesianServo`.
    """

    def __init__(self, *args, gain: float = 0.08, **kwargs) -> None:  # type: ignore[no-untyped-def]
        super().__init__(*args, **kwargs)
        self.gain = float(gain)
        self.rest = self.measured_joints()[self._idx].copy()

    def set_rest(self) -> None:
        """Take the arm's measured joints as the rest posture."""
        self.rest = self.measured_joints()[self._idx].copy()

    def _task(self, q: np.ndarray, T_target: pin.SE3) -> tuple[np.ndarray, np.ndarray]:
        """The hand task's error (position, rotation) and Jacobian at `q`."""
        self._conf.update(q, jacobians=True)
        T = self._conf.T_base_frame(self.tool)
        err = np.concatenate(
            [T_target.translation - T.translation, pin.log3(T_target.rotation @ T.rotation.T)]
        )
        return err, self._conf.frame_jacobian(self.tool, "local_world_aligned")[:, self._idx]

    def command(self, T_target: pin.SE3, iterations: int = 3) -> float:
        """Move the equilibrium point towards `T_target` (damped least squares on the task),
        then take a posture step in the task's null space, and send it; return the residual
        [m]."""
        q = self._q_cmd.copy()
        lo, hi = self.robot.limits(self.group)
        err = np.zeros(6)
        for _ in range(iterations):
            err, J = self._task(q, T_target)
            if np.linalg.norm(err[:3]) < 1e-5 and np.linalg.norm(err[3:]) < 1e-4:
                break
            n = len(err)
            dq = J.T @ np.linalg.solve(J @ J.T + self.damping * np.eye(n), err)
            m = float(np.max(np.abs(dq)))
            if m > self.max_joint_step:
                dq *= self.max_joint_step / m
            q[self._idx] = np.clip(q[self._idx] + dq, lo, hi)
        qa = q[self._idx]
        step = self.gain * (self.rest - qa)
        # Away from limits: a push growing as a joint enters the last LIMIT_ZONE of its range.
        near_lo = np.clip(LIMIT_ZONE - (qa - lo), 0.0, LIMIT_ZONE)
        near_hi = np.clip(LIMIT_ZONE - (hi - qa), 0.0, LIMIT_ZONE)
        step = np.where(np.isfinite(step), step, 0.0) + 0.3 * (near_lo - near_hi)
        _, J = self._task(q, T_target)
        J_pinv = J.T @ np.linalg.inv(J @ J.T + self.damping * np.eye(len(J)))
        null = (np.eye(len(qa)) - J_pinv @ J) @ step
        m = float(np.max(np.abs(null)))
        if m > self.max_joint_step:
            null *= self.max_joint_step / m
        q[self._idx] = np.clip(qa + null, lo, hi)
        self._q_cmd = q
        self.backend.set_joint_targets(dict(zip(self._names, q[self._idx].tolist(), strict=True)))
        return float(np.linalg.norm(err[:3]))
