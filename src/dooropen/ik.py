"""Inverse kinematics of a robot model's joint groups: `solve_ik`.

`solve_ik` resolves the target (a pose in a model frame, in ``odom_combined`` with the planar
base, or in a frame given by its pose), the seed (a `KinematicState` such as
`dooropen.kinematics.Configuration`, or joint values) and the group's `JointChain`, then runs
the chain's damped least-squares solver (`dooropen.joint_chain`, whose docstring gives the
maths).

This module knows the robot model only through the two small interfaces below, `IKRobot`
(what `solve_ik` asks of a model) and `KinematicState` (a seed whose forward kinematics are
computed), which `dooropen.kinematics.RobotModel` and `Configuration` implement:
`dooropen.kinematics` imports this module, never the reverse. `IKError`, `IKResult`,
`JointChain` and `UnreachableError` are re-exported from `dooropen.joint_chain`.
"""

from __future__ import annotations

import abc
import logging
import time
from collections.abc import Mapping
from typing import Protocol

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from dooropen.joint_chain import IKError, IKResult, JointChain, UnreachableError

__all__ = [
    "IKError",
    "IKResult",
    "IKRobot",
    "JointChain",
    "JointValues",
    "KinematicState",
    "UnreachableError",
    "solve_ik",
]

_LOG = logging.getLogger(__name__)
_LOG.addHandler(logging.NullHandler())

#: Joint values: a full joint-space vector, or a (partial) {joint name: value} mapping.
JointValues = ArrayLike | Mapping[str, float]


class KinematicState(abc.ABC):
    """A joint state whose forward kinematics are computed (`kinematics.Configuration` is one).

    Attributes:
        data: Pinocchio data holding the joint and frame placements of `q_joint`.
    """

    data: pin.Data

    @property
    @abc.abstractmethod
    def q_joint(self) -> np.ndarray:
        """Joint-space configuration vector [rad] / [m] (read-only)."""


class IKRobot(Protocol):
    """What `solve_ik` asks of a robot model (`dooropen.kinematics.RobotModel` provides it)."""

    @property
    def model(self) -> pin.Model:
        """The full Pinocchio model."""

    def chain(self, group: str) -> JointChain:
        """The IK chain of a serial group."""

    def group_indices(self, group: str | None = None) -> np.ndarray:
        """Joint-space indices of a group's joints."""

    def reference_joints(self) -> np.ndarray:
        """The reference joint-space configuration."""

    def with_group(self, q_joint: ArrayLike, group: str, values: ArrayLike) -> np.ndarray:
        """A copy of `q_joint` with a group's joints set to `values`."""

    def joint_vector(
        self, values: JointValues | None = None, *, reference: ArrayLike | None = None
    ) -> np.ndarray:
        """A full joint-space vector from an array or a (partial) mapping."""

    def forward_data(self, q_joint: ArrayLike) -> pin.Data:
        """Pinocchio data with the joint placements of `q_joint`."""

    def is_world(self, frame: str) -> bool:
        """Whether `frame` is the model's world frame."""

    def frame_id(self, frame: str) -> int:
        """The model's id of a frame."""


def solve_ik(
    robot: IKRobot,
    group: str,
    frame: str | None,
    T_target: pin.SE3,
    q_seed: KinematicState | JointValues | None = None,
    *,
    in_frame: str = "base_footprint",
    T_base_in: pin.SE3 | None = None,
    tol_pos: float = 1e-3,
    tol_rot: float = 0.01,
    max_iters: int = 100,
    restarts: int = 50,
    rng: np.random.Generator | int | None = None,
    time_limit_s: float | None = None,
    raise_on_failure: bool = True,
) -> IKResult:
    """Find a group's joint values that put ``frame`` at ``T_target``.

    Args:
        robot: The model.
        group: Serial joint group, e.g. ``"left_arm"``.
        frame: Frame to place (default: the group's tool frame).
        T_target: Target pose of ``frame``, expressed in ``in_frame`` (or in the frame "in" of
            ``T_base_in``).
        q_seed: The current state: a `KinematicState` (a `Configuration`), a full joint-space
            vector or mapping, or the group's values only (other joints, incl. torso and base,
            at the reference). The first attempt starts from it.
        in_frame: Frame the target is expressed in: a model frame, or ``odom_combined`` with
            the planar base.
        T_base_in: If given, ``T_target`` is expressed in a frame "in" whose pose in
            ``in_frame`` is ``T_base_in``.
        tol_pos: Position tolerance [m].
        tol_rot: Rotation tolerance [rad].
        max_iters: Iteration cap of each attempt.
        restarts: Maximum restarts after the seed's attempt.
        rng: Source of random restarts (a Generator or seed; default seed 0).
        time_limit_s: Wall-time budget [s]. None (default): no wall clock, so the result is
            deterministic; attempts still end on a stall or after ``max_iters``.
        raise_on_failure: Raise :class:`UnreachableError` on failure (else return the best).

    Returns:
        The result; ``q`` holds the group's joints in group order, continuous joints within pi
        of the seed.

    Raises:
        UnreachableError: If no attempt reached the tolerances (carries the best attempt).
    """
    chain = robot.chain(group)
    if frame is None:
        if chain.tool_frame is None:
            raise IKError(f"group {group!r} has no tool frame; pass frame explicitly")
        frame = chain.tool_frame
    fid = chain.frame_id(frame)  # the first call per frame also builds its seed library
    t0 = time.perf_counter()
    idx = robot.group_indices(group)
    if isinstance(q_seed, KinematicState):
        data, seed = q_seed.data, q_seed.q_joint[idx]
    else:
        if q_seed is not None and not isinstance(q_seed, Mapping) and np.size(q_seed) == len(idx):
            q_full = robot.with_group(robot.reference_joints(), group, q_seed)
        else:
            q_full = robot.joint_vector(q_seed)
        data, seed = robot.forward_data(q_full), q_full[idx]
        if not robot.is_world(in_frame):
            pin.updateFramePlacement(robot.model, data, robot.frame_id(in_frame))
    T_world_target = T_target if T_base_in is None else T_base_in * T_target
    if not robot.is_world(in_frame):
        T_world_target = data.oMf[robot.frame_id(in_frame)] * T_world_target
    T_root_target = data.oMi[chain.root_joint_id].actInv(T_world_target)
    if rng is not None and not isinstance(rng, np.random.Generator):
        rng = np.random.default_rng(rng)
    result = chain.solve(
        fid,
        T_root_target,
        seed,
        tol_pos=tol_pos,
        tol_rot=tol_rot,
        max_iters=max_iters,
        restarts=restarts,
        rng=rng,
        time_limit_s=time_limit_s,
        t_start=t0,
    )
    if not result.success:
        _LOG.debug("IK for %s of %s failed: %s", frame, group, result)
        if raise_on_failure:
            raise UnreachableError(result, f"{frame} target")
    return result
