r"""Numerical inverse kinematics of a serial joint chain (Levenberg-Marquardt on SE(3)).

The solver works on a :class:`JointChain`: the joints of one group (an arm) copied out of the
full Pinocchio model into a small model whose coordinates are plain joint values (continuous
joints as angles [rad], not as (cos, sin)), with poses expressed in the frame of the chain's root
joint (for the PR2 arms: ``torso_lift_link``). Every iteration then costs a few microseconds
of Pinocchio and a 6x6 linear solve.

One iteration, with :math:`T_e = T_t^{-1} T(q)` the pose of the frame in the target frame,
:math:`e = \log_6(T_e)` (linear part [m], angular part [rad]), :math:`W = \mathrm{diag}(1, 1, 1,
w, w, w)` and :math:`J = W\, J_{\log_6}(T_e)\, J_{\mathrm{local}}(q)`:

.. math::

    \Delta q = -J^\top (J J^\top + \lambda I)^{-1} W e, \qquad
    \lambda = c\,\|W e\|^2 + \lambda_0

(adaptive damping after Sugihara, 2011), with the norm of the step capped at ``_MAX_STEP``.
Joint limits are handled like pink's configuration limit, without a QP: a joint that the step
would carry past a limit moves only ``_LIMIT_GAIN`` of the way to it (all the way when closer
than ``_LIMIT_SNAP``), and the other joints are solved again for the error that remains (an
active set of up to ``_LIMIT_PASSES`` passes). An attempt that stops improving is restarted,
first from the configurations of a fixed sample of the workspace whose poses are nearest the
target, then from uniform random configurations within the limits.
"""

from __future__ import annotations

import itertools
import logging
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.linalg import lapack

from dooropen.exceptions import DoorOpenError

__all__ = ["IKError", "IKResult", "JointChain", "UnreachableError"]

_LOG = logging.getLogger(__name__)
_LOG.addHandler(logging.NullHandler())

#: Pinocchio joint type -> (one-dof joint of the chain model, continuous?).
_JOINT_TYPES = {
    f"JointModel{kind}{axis}": (getattr(pin, f"JointModel{kind[0]}{axis}"), kind == "RUB")
    for kind in ("R", "RUB", "P")
    for axis in "XYZ"
}
_ROT_WEIGHT = 0.2  # w [m/rad]: 0.01 rad weighs like 2 mm
_DAMPING_GAIN = 0.01  # c [-]
_DAMPING_FLOOR = 1e-6  # lambda_0 [m^2]
_MAX_STEP = 2.0  # [rad] or [m], norm of the step of one iteration
_STALL_ITERS = 3  # iterations without a 10 % decrease of ||W e|| before a restart
_LIBRARY_SIZE = 2048
_LIBRARY_RESTARTS = 16
_LIBRARY_SEED = 7919
#: The seed libraries built in this process, by what they depend on (`_library_key`).
_LIBRARIES: dict[bytes, tuple[np.ndarray, np.ndarray]] = {}
_LIMIT_GAIN = 0.3  # a joint crossing a limit moves this fraction of the way to it
_LIMIT_PASSES = 3
_LIMIT_SNAP = 0.02  # [rad] or [m]


class IKError(DoorOpenError):
    """Inverse kinematics failed."""


@dataclass(frozen=True)
class IKResult:
    """Outcome of an inverse-kinematics solve.

    Attributes:
        q: Joint values of the group in chain order [rad] / [m]; continuous joints within pi of
            the seed. Read-only.
        position_residual: Distance between the reached and the target position [m].
        rotation_residual: Angle between the reached and the target orientation [rad].
        iterations: Iterations summed over all attempts.
        restarts: Restarts used (0: the seed's attempt converged).
        success: Whether both residuals are within tolerance.
        elapsed_s: Wall time of the solve [s].
    """

    q: np.ndarray
    position_residual: float
    rotation_residual: float
    iterations: int
    restarts: int
    success: bool
    elapsed_s: float

    def __post_init__(self) -> None:
        q = np.array(self.q, dtype=float)
        q.setflags(write=False)
        object.__setattr__(self, "q", q)


class UnreachableError(IKError):
    """No configuration within the joint limits reached the target within tolerance.

    Attributes:
        result: The best attempt (``success`` False).
        q: Joint values of the best attempt [rad].
        position_residual: Its position residual [m].
        rotation_residual: Its rotation residual [rad].
    """

    def __init__(self, result: IKResult, what: str = "target") -> None:
        self.result = result
        self.q = result.q
        self.position_residual = result.position_residual
        self.rotation_residual = result.rotation_residual
        super().__init__(
            f"{what} unreachable: best residuals {result.position_residual:.4g} m and "
            f"{result.rotation_residual:.4g} rad after {result.iterations} iterations, "
            f"{result.restarts} restarts, {result.elapsed_s * 1e3:.2f} ms"
        )


class JointChain:
    """A serial chain of one-dof joints cut out of a Pinocchio model, with an IK solver.

    Args:
        model: The full model (continuous joints may be Pinocchio's (cos, sin) joints).
        joint_names: The chain's joints, root first; each must be the parent of the next.
        tool_frame: The frame that `dooropen.ik.solve_ik` places when given none (the
            group's tool frame, e.g. ``l_gripper_tool_frame``); None if the chain has none.

    Raises:
        IKError: If the joints are not a serial chain of supported one-dof joints.

    Not thread-safe: the chain owns one Pinocchio data and work buffers.
    """

    def __init__(
        self, model: pin.Model, joint_names: Sequence[str], tool_frame: str | None = None
    ) -> None:
        ids = [model.getJointId(name) for name in joint_names]
        for name, jid in zip(joint_names, ids, strict=True):
            if jid >= model.njoints:
                raise IKError(f"unknown joint {name!r}; available: {list(model.names)[1:]}")
        for parent, child in itertools.pairwise(ids):
            if model.parents[child] != parent:
                raise IKError(
                    f"{model.names[child]!r} is not a child of {model.names[parent]!r}: "
                    "the joints are not a serial chain in this order"
                )
        self.full_model = model
        self.joint_names = tuple(joint_names)
        self.tool_frame = tool_frame
        self.root_joint_id = int(model.parents[ids[0]])
        self._full_ids = ids
        self.model = pin.Model()
        lower, upper, continuous = [], [], []
        parent = 0
        for jid in ids:
            joint = model.joints[jid]
            kind = joint.shortname()
            if kind not in _JOINT_TYPES:
                raise IKError(
                    f"joint {model.names[jid]!r} has unsupported type {kind}; "
                    f"supported: {sorted(_JOINT_TYPES)}"
                )
            factory, is_continuous = _JOINT_TYPES[kind]
            parent = self.model.addJoint(
                parent, factory(), model.jointPlacements[jid], model.names[jid]
            )
            continuous.append(is_continuous)
            lower.append(-math.inf if is_continuous else model.lowerPositionLimit[joint.idx_q])
            upper.append(math.inf if is_continuous else model.upperPositionLimit[joint.idx_q])
        self.lower = np.array(lower)
        self.upper = np.array(upper)
        self.continuous = np.array(continuous)
        self.sample_lower = np.where(self.continuous, -math.pi, self.lower)
        self.sample_upper = np.where(self.continuous, math.pi, self.upper)
        for arr in (self.lower, self.upper, self.continuous, self.sample_lower, self.sample_upper):
            arr.setflags(write=False)
        self.data = self.model.createData()
        self._frames: dict[str, int] = {}
        self._libraries: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._weights = np.array([1.0, 1.0, 1.0, _ROT_WEIGHT, _ROT_WEIGHT, _ROT_WEIGHT])
        self._normal = np.empty((6, 6))
        self._normal_diag = self._normal.reshape(-1)[::7]

    @property
    def nq(self) -> int:
        """Number of joints of the chain."""
        return len(self.joint_names)

    def frame_id(self, frame: str) -> int:
        """Return the chain-model id of a frame of the full model moved by the chain's joints.

        Raises:
            IKError: If the frame does not exist or is not carried by one of the chain's joints.
        """
        if frame in self._frames:
            return self._frames[frame]
        full = self.full_model
        fid = full.getFrameId(frame)
        if fid >= full.nframes:
            raise IKError(f"unknown frame {frame!r}; available: {[f.name for f in full.frames]}")
        fr = full.frames[fid]
        if fr.parentJoint not in self._full_ids:
            raise IKError(
                f"frame {frame!r} hangs from {full.names[fr.parentJoint]!r}, which is not one "
                f"of the chain's joints {list(self.joint_names)}"
            )
        parent = self._full_ids.index(fr.parentJoint) + 1
        cid = self.model.addFrame(pin.Frame(frame, parent, fr.placement, pin.FrameType.OP_FRAME))
        self.data = self.model.createData()
        self._frames[frame] = cid
        self._library(cid)
        return cid

    def fk(self, frame_id: int, q: np.ndarray) -> pin.SE3:
        """Return the pose of a chain frame in the root joint's frame at joint values ``q``."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q, dtype=float))
        return pin.updateFramePlacement(self.model, self.data, frame_id).copy()

    def _library(self, frame_id: int) -> tuple[np.ndarray, np.ndarray]:
        """Return (configurations, pose features) of a fixed sample of the chain's workspace."""
        if frame_id not in self._libraries:
            key = self._library_key(frame_id)
            lib = _LIBRARIES.get(key)
            if lib is None:
                rng = np.random.default_rng(_LIBRARY_SEED)
                qs = rng.uniform(self.sample_lower, self.sample_upper, (_LIBRARY_SIZE, self.nq))
                feats = np.empty((_LIBRARY_SIZE, 12))
                for k, qk in enumerate(qs):
                    feats[k] = self._features(self.fk(frame_id, qk))
                qs.setflags(write=False)
                feats.setflags(write=False)
                lib = _LIBRARIES[key] = (qs, feats)
                _LOG.debug(
                    "built IK seed library of %d poses for frame %d", _LIBRARY_SIZE, frame_id
                )
            self._libraries[frame_id] = lib
        return self._libraries[frame_id]

    def _library_key(self, frame_id: int) -> bytes:
        """What a frame's library depends on: the chain's joints (kinds, placements, sampled
        ranges) and the frame's placement on its joint (a new `RobotModel` of the same robot
        builds the same library, so a process builds it once)."""
        m = self.model
        fr = m.frames[frame_id]
        parts = [
            repr([j.shortname() for j in m.joints]).encode(),
            np.array([p.homogeneous for p in m.jointPlacements]).tobytes(),
            self.sample_lower.tobytes(),
            self.sample_upper.tobytes(),
            repr(int(fr.parentJoint)).encode(),
            fr.placement.homogeneous.tobytes(),
        ]
        return b"|".join(parts)

    @staticmethod
    def _features(T: pin.SE3) -> np.ndarray:
        """Pose features whose squared distance is |dp|^2 + w^2 (3 - trace(R_a^T R_b))."""
        scale = _ROT_WEIGHT / math.sqrt(2.0)
        return np.concatenate([T.translation, scale * T.rotation.ravel()])

    def solve(
        self,
        frame_id: int,
        T_root_target: pin.SE3,
        q_seed: np.ndarray,
        *,
        tol_pos: float = 1e-3,
        tol_rot: float = 0.01,
        max_iters: int = 100,
        restarts: int = 50,
        rng: np.random.Generator | None = None,
        time_limit_s: float | None = None,
        t_start: float | None = None,
    ) -> IKResult:
        """Find joint values that put a chain frame at a target pose (never raises on failure).

        Args:
            frame_id: Chain frame id from :meth:`frame_id`.
            T_root_target: Target pose of the frame in the root joint's frame.
            q_seed: Seed joint values (clamped into the limits) [rad] / [m].
            tol_pos: Position tolerance [m].
            tol_rot: Rotation tolerance [rad].
            max_iters: Iteration cap of each attempt.
            restarts: Maximum number of restarts after the seed's attempt.
            rng: Source of the random restarts (default: a generator seeded with 0).
            time_limit_s: Wall-time budget [s]; None for no limit.
            t_start: ``time.perf_counter()`` at which the budget started (default: now).

        Returns:
            The converged result, or the best attempt with ``success`` False.
        """
        t0 = time.perf_counter() if t_start is None else t_start
        deadline = math.inf if time_limit_s is None else t0 + time_limit_s
        model, lo, hi, w = self.model, self.lower, self.upper, self._weights
        w_col = w[:, None]
        gain, floor, max_step2 = _DAMPING_GAIN, _DAMPING_FLOOR, _MAX_STEP * _MAX_STEP
        T_inv = T_root_target.inverse()
        seed = np.minimum(np.maximum(np.asarray(q_seed, dtype=float), lo), hi)
        q = seed.copy()
        best_e, best_q, best_pos, best_rot = math.inf, q.copy(), math.inf, math.inf
        iters = used = 0
        order: np.ndarray | None = None
        success = timed_out = False
        while True:
            data = self.data
            att_best, stall = math.inf, 0
            for _ in range(max_iters):
                pin.computeJointJacobians(model, data, q)
                err = T_inv * pin.updateFramePlacement(model, data, frame_id)
                iters += 1
                p = err.translation
                e = pin.log6(err).vector
                pos = math.sqrt(p @ p)
                rot = math.sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5])
                if pos <= tol_pos and rot <= tol_rot:
                    best_q, best_pos, best_rot, success = q, pos, rot, True
                    break
                we = w * e
                cost = float(we @ we)
                if cost < best_e:
                    best_e, best_q, best_pos, best_rot = cost, q.copy(), pos, rot
                if cost < 0.81 * att_best:
                    att_best, stall = cost, 0
                else:
                    stall += 1
                    if stall >= _STALL_ITERS:
                        break
                if time.perf_counter() > deadline:
                    timed_out = True
                    break
                jac = pin.Jlog6(err)
                jac *= w_col
                jac = jac @ pin.getFrameJacobian(model, data, frame_id, pin.LOCAL)
                damping = gain * cost + floor
                dq = self._step(jac, we, damping)
                n2 = dq.dot(dq)
                if n2 > max_step2:
                    dq *= math.sqrt(max_step2 / n2)
                q_new = q - dq
                over = (q_new < lo) | (q_new > hi)
                if over.any():
                    dq = self._bounded_step(q, q_new, over, jac, we, damping)
                    n2 = dq.dot(dq)
                    if n2 > max_step2:
                        dq *= math.sqrt(max_step2 / n2)
                    q_new = q - dq
                np.minimum(np.maximum(q_new, lo, out=q), hi, out=q)
            if success or timed_out or used >= restarts or time.perf_counter() > deadline:
                break
            used += 1
            if used <= _LIBRARY_RESTARTS:
                qs, feats = self._library(frame_id)
                if order is None:
                    dist = ((feats - self._features(T_root_target)) ** 2).sum(axis=1)
                    order = np.argpartition(dist, _LIBRARY_RESTARTS)[:_LIBRARY_RESTARTS]
                    order = order[np.argsort(dist[order])]
                q = qs[order[used - 1]].copy()
            else:
                if rng is None:
                    rng = np.random.default_rng(0)
                q = rng.uniform(self.sample_lower, self.sample_upper)
        wrapped = seed + (np.remainder(best_q - seed + math.pi, 2 * math.pi) - math.pi)
        return IKResult(
            q=np.where(self.continuous, wrapped, best_q),
            position_residual=best_pos,
            rotation_residual=best_rot,
            iterations=iters,
            restarts=used,
            success=success,
            elapsed_s=time.perf_counter() - t0,
        )

    def _step(self, jac: np.ndarray, we: np.ndarray, damping: float) -> np.ndarray:
        """Return the damped least-squares step J^T (J J^T + damping I)^-1 we (to subtract)."""
        a = self._normal
        np.dot(jac, jac.T, out=a)
        np.add(self._normal_diag, damping, out=self._normal_diag)
        x = lapack.dposv(a, we)[1]
        return jac.T.dot(x)

    def _bounded_step(
        self,
        q: np.ndarray,
        q_new: np.ndarray,
        over: np.ndarray,
        jac: np.ndarray,
        we: np.ndarray,
        damping: float,
    ) -> np.ndarray:
        """Return a step (to subtract) that keeps the joints within their limits.

        An active set of up to ``_LIMIT_PASSES`` passes: each joint that the step takes past a
        limit moves only ``_LIMIT_GAIN`` of the way to it, and the other joints are solved again
        for the error that remains. ``jac`` is modified.
        """
        lo, hi = self.lower, self.upper
        jac0 = jac.copy()
        fixed = np.zeros(self.nq, dtype=bool)
        fixed_step = np.zeros(self.nq)
        dq = q - q_new
        for _ in range(_LIMIT_PASSES):
            crossed = np.where(q_new < lo, lo, hi)
            gap = q - crossed
            fixed_step[over] = np.where(np.abs(gap) < _LIMIT_SNAP, gap, _LIMIT_GAIN * gap)[over]
            fixed |= over
            jac[:, fixed] = 0.0
            dq = self._step(jac, we - jac0.dot(fixed_step), damping)
            dq[fixed] = fixed_step[fixed]
            q_new = q - dq
            over = ((q_new < lo) | (q_new > hi)) & ~fixed
            if not over.any():
                break
        return dq
