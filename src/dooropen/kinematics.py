"""Kinematics of the PR2 on Pinocchio: model, joint groups, forward and inverse kinematics.

Two views of a configuration are used:

* the **joint-space** view (``q_joint``): one float per degree of freedom, in the order of
  :attr:`RobotModel.joint_names` (Pinocchio's velocity order); continuous joints are angles
  [rad], the planar base is ``base_x`` [m], ``base_y`` [m], ``base_yaw`` [rad]. This is the view
  of the rest of the project and of MuJoCo.
* Pinocchio's ``q``: continuous joints and the planar base's yaw as (cos, sin).

Poses are ``pin.SE3`` named ``T_a_b`` (pose of ``b`` in ``a``, see docs/conventions.md). The
model's world is ``base_footprint`` with the fixed base and ``odom_combined`` with the planar
base. No MuJoCo here.
"""

from __future__ import annotations

import itertools
import logging
import math
import xml.etree.ElementTree as ET
from collections.abc import Mapping
from functools import cache
from pathlib import Path
from types import MappingProxyType
from typing import Final, Literal

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from dooropen.exceptions import DoorOpenError, InvalidSpecError
from dooropen.ik import (
    IKError,
    IKResult,
    JointChain,
    JointValues,
    KinematicState,
    UnreachableError,
    solve_ik,
)
from dooropen.resources import pr2_srdf_path, pr2_urdf_path

__all__ = [
    "BASE_JOINTS",
    "GROUPS",
    "TOOL_FRAMES",
    "TUCK_LEFT",
    "TUCK_RIGHT",
    "Configuration",
    "IKError",
    "IKResult",
    "KinematicsError",
    "RobotModel",
    "UnknownKinematicNameError",
    "UnreachableError",
    "solve_ik",
    "srdf_disabled_pairs",
    "srdf_group_state",
]

_LOG = logging.getLogger(__name__)
_LOG.addHandler(logging.NullHandler())

_ARM = "shoulder_pan shoulder_lift upper_arm_roll elbow_flex forearm_roll wrist_flex wrist_roll"
#: Named joint groups, in kinematic-chain order (checked against the model).
GROUPS: Final[Mapping[str, tuple[str, ...]]] = MappingProxyType(
    {
        "left_arm": tuple(f"l_{j}_joint" for j in _ARM.split()),
        "right_arm": tuple(f"r_{j}_joint" for j in _ARM.split()),
        "torso": ("torso_lift_joint",),
        "head": ("head_pan_joint", "head_tilt_joint"),
    }
)
#: Joint-space names of the planar base (the SRDF's virtual ``world_joint``).
BASE_JOINTS: Final = ("base_x", "base_y", "base_yaw")
TOOL_FRAMES: Final[Mapping[str, str]] = MappingProxyType(
    {"left_arm": "l_gripper_tool_frame", "right_arm": "r_gripper_tool_frame"}
)
_ODOM = "odom_combined"
_HUGE = 1e300
_REFERENCE_FRAMES = {
    "local": pin.LOCAL,
    "world": pin.WORLD,
    "local_world_aligned": pin.LOCAL_WORLD_ALIGNED,
}


class KinematicsError(DoorOpenError):
    """A kinematic query cannot be answered."""


class UnknownKinematicNameError(KinematicsError, KeyError):
    """A joint, frame or group name is not known; the message lists the known ones."""

    def __init__(self, kind: str, name: str, known: list[str] | tuple[str, ...]) -> None:
        self.kind, self.name, self.known = kind, name, tuple(known)
        super().__init__(f"unknown {kind} {name!r}; available: {sorted(self.known)}")

    def __str__(self) -> str:  # KeyError would quote the whole message otherwise
        return str(self.args[0])


@cache
def _srdf(path: str) -> ET.Element:
    return ET.parse(path).getroot()


def srdf_group_state(name: str, *, srdf_path: Path | None = None) -> dict[str, float]:
    """Return a named ``group_state`` of the SRDF as {joint: value [rad] or [m]}.

    Raises:
        UnknownKinematicNameError: If the SRDF has no such state.
    """
    root = _srdf(str(srdf_path or pr2_srdf_path()))
    states = {s.get("name", ""): s for s in root.iter("group_state")}
    if name not in states:
        raise UnknownKinematicNameError("group_state", name, list(states))
    return {j.get("name", ""): float(j.get("value", "nan")) for j in states[name].iter("joint")}


def srdf_disabled_pairs(srdf_path: Path | None = None) -> frozenset[tuple[str, str]]:
    """Return the SRDF's ``disable_collisions`` link pairs, each sorted (``a < b``)."""
    root = _srdf(str(srdf_path or pr2_srdf_path()))
    pairs = ((d.get("link1", ""), d.get("link2", "")) for d in root.iter("disable_collisions"))
    return frozenset((min(a, b), max(a, b)) for a, b in pairs)


def _tuck(state: str, group: str) -> Mapping[str, float]:
    values = srdf_group_state(state)
    return MappingProxyType({j: values[j] for j in GROUPS[group]})


#: SRDF ``tuck_left_arm`` / ``tuck_right_arm`` as {joint: angle [rad]} in group order.
TUCK_LEFT: Final[Mapping[str, float]] = _tuck("tuck_left_arm", "left_arm")
TUCK_RIGHT: Final[Mapping[str, float]] = _tuck("tuck_right_arm", "right_arm")


def _readonly(a: np.ndarray) -> np.ndarray:
    a.setflags(write=False)
    return a


class RobotModel:
    """The PR2's kinematic model (from the upstream URDF), its groups, limits and conversions.

    Args:
        base: ``"fixed"`` (world = ``base_footprint``) or ``"planar"`` (a planar root joint puts
            ``base_footprint`` in ``odom_combined``; joint space gains ``base_x``, ``base_y``,
            ``base_yaw``).
        urdf_path: URDF to load (default: the upstream PR2 of example-robot-data).

    Raises:
        InvalidSpecError: If ``base`` is neither value.
    """

    def __init__(
        self, base: Literal["fixed", "planar"] = "fixed", *, urdf_path: Path | None = None
    ) -> None:
        if base not in ("fixed", "planar"):
            raise InvalidSpecError([f"base must be 'fixed' or 'planar', not {base!r}"])
        path = str(urdf_path or pr2_urdf_path())
        if base == "planar":
            self.model = pin.buildModelFromUrdf(path, pin.JointModelPlanar(), "world_joint")
        else:
            self.model = pin.buildModelFromUrdf(path)
        self.base = base
        self._frame_ids: dict[str, int] = {}
        self.urdf_path = path  # with `base`: what the model was built from (caches key on it)
        self.world_frame = _ODOM if base == "planar" else "base_footprint"
        m = self.model
        names: list[str] = []
        direct_q, direct_v, angle_q, angle_v = [], [], [], []
        for jid in range(1, m.njoints):
            joint = m.joints[jid]
            iq, iv = joint.idx_q, joint.idx_v
            if joint.shortname() == "JointModelPlanar":
                names += BASE_JOINTS
                direct_q += [iq, iq + 1]
                direct_v += [iv, iv + 1]
                angle_q.append(iq + 2)
                angle_v.append(iv + 2)
            elif joint.nq == 1 and joint.nv == 1:
                names.append(m.names[jid])
                direct_q.append(iq)
                direct_v.append(iv)
            elif joint.nq == 2 and joint.nv == 1:
                names.append(m.names[jid])
                angle_q.append(iq)
                angle_v.append(iv)
            else:
                raise KinematicsError(f"joint {m.names[jid]!r} ({joint.shortname()}) unsupported")
        self.joint_names: tuple[str, ...] = tuple(names)
        self._index = {n: i for i, n in enumerate(names)}
        self._direct = (np.array(direct_q, dtype=int), np.array(direct_v, dtype=int))
        self._angle = (np.array(angle_q, dtype=int), np.array(angle_v, dtype=int))
        lower = np.full(m.nv, -math.inf)
        upper = np.full(m.nv, math.inf)
        lower[direct_v] = m.lowerPositionLimit[direct_q]
        upper[direct_v] = m.upperPositionLimit[direct_q]
        lower[np.abs(lower) > _HUGE] = -math.inf
        upper[np.abs(upper) > _HUGE] = math.inf
        self._lower, self._upper = _readonly(lower), _readonly(upper)
        self._continuous = np.zeros(m.nv, dtype=bool)
        self._continuous[angle_v] = True
        _readonly(self._continuous)
        velocity = np.array(m.velocityLimit, dtype=float)
        self._velocity = _readonly(np.where(velocity > _HUGE, math.inf, velocity))
        groups = dict(GROUPS)
        if base == "planar":
            groups["base"] = BASE_JOINTS
        self.groups: Mapping[str, tuple[str, ...]] = MappingProxyType(groups)
        for group, joints in GROUPS.items():
            ids = [m.getJointId(j) for j in joints]
            if any(m.parents[b] != a for a, b in itertools.pairwise(ids)):
                raise KinematicsError(f"group {group!r} is not a chain in kinematic order")
        self._group_idx = {
            g: _readonly(np.array([self._index[j] for j in js], dtype=int))
            for g, js in groups.items()
        }
        self._group_idx[""] = _readonly(np.arange(m.nv))
        self._reference = _readonly(np.clip(np.zeros(m.nv), lower, upper))
        self._chains: dict[str, JointChain] = {}
        self._scratch = m.createData()
        self._nv = int(m.nv)  # (read by every conversion: Pinocchio's attribute costs)
        self._name_idx: dict[tuple[str, ...], np.ndarray] = {}

    @property
    def nv(self) -> int:
        """Number of joint-space coordinates."""
        return self._nv

    def group_indices(self, group: str | None = None) -> np.ndarray:
        """Return the joint-space indices of a group's joints (all for None; read-only)."""
        try:
            return self._group_idx[group or ""]
        except KeyError:
            raise UnknownKinematicNameError("group", str(group), list(self.groups)) from None

    def joint_index(self, joint: str) -> int:
        """Return the joint-space index of a joint (or of ``base_x``/``base_y``/``base_yaw``)."""
        if joint not in self._index:
            raise UnknownKinematicNameError("joint", joint, self.joint_names)
        return self._index[joint]

    def frame_id(self, frame: str) -> int:
        """Return the Pinocchio id of a frame of the model."""
        fid = self._frame_ids.get(frame)  # (Pinocchio searches the frames by name)
        if fid is None:
            fid = self.model.getFrameId(frame)
            if fid >= self.model.nframes:
                raise UnknownKinematicNameError("frame", frame, [f.name for f in self.model.frames])
            fid = self._frame_ids[frame] = int(fid)
        return fid

    def limits(
        self, group: str | None = None, *, sampling: bool = False
    ) -> tuple[np.ndarray, np.ndarray]:
        """Return (lower, upper) position limits [rad] / [m] of a group in joint space.

        Continuous joints (and the base's x, y, yaw) are unbounded (+-inf); with
        ``sampling=True`` angles get +-pi instead (x and y stay infinite).
        """
        idx = self.group_indices(group)
        lo, hi = self._lower[idx], self._upper[idx]
        if sampling:
            angle = np.isin(idx, self._angle[1])
            lo, hi = np.where(angle, -math.pi, lo), np.where(angle, math.pi, hi)
        return lo, hi

    def continuous(self, group: str | None = None) -> np.ndarray:
        """Return a mask of a group's unbounded angles (continuous joints, base yaw)."""
        return self._continuous[self.group_indices(group)]

    def velocity_limits(self, group: str | None = None) -> np.ndarray:
        """Return the URDF velocity limits [rad/s] / [m/s] of a group (inf if none)."""
        return self._velocity[self.group_indices(group)]

    def reference_joints(self) -> np.ndarray:
        """Return the reference joint-space configuration (zeros clamped into the limits)."""
        return self._reference.copy()

    def random_configuration(
        self, group: str | None, rng: np.random.Generator | int | None = None
    ) -> np.ndarray:
        """Return uniform random joint values of a group within its limits (angles +-pi).

        Raises:
            KinematicsError: If the group has an unbounded translation (the base's x, y).
        """
        lo, hi = self.limits(group, sampling=True)
        if not (np.isfinite(lo).all() and np.isfinite(hi).all()):
            raise KinematicsError(f"group {group!r} has unbounded coordinates; cannot sample")
        return np.random.default_rng(rng).uniform(lo, hi)

    def to_pin(self, q_joint: ArrayLike) -> np.ndarray:
        """Convert a full joint-space vector into Pinocchio's ``q`` ((cos, sin) for angles)."""
        x = np.asarray(q_joint, dtype=float)
        if x.shape != (self.nv,):
            raise InvalidSpecError([f"joint-space vector must have shape ({self.nv},)"])
        q = np.empty(self.model.nq)
        q[self._direct[0]] = x[self._direct[1]]
        a = x[self._angle[1]]
        q[self._angle[0]] = np.cos(a)
        q[self._angle[0] + 1] = np.sin(a)
        return q

    def from_pin(self, q: ArrayLike) -> np.ndarray:
        """Convert Pinocchio's ``q`` into a full joint-space vector (angles in (-pi, pi])."""
        qa = np.asarray(q, dtype=float)
        x = np.empty(self.nv)
        x[self._direct[1]] = qa[self._direct[0]]
        x[self._angle[1]] = np.arctan2(qa[self._angle[0] + 1], qa[self._angle[0]])
        return x

    def joint_vector(
        self, values: JointValues | None = None, *, reference: ArrayLike | None = None
    ) -> np.ndarray:
        """Return a full joint-space vector from an array or a (partial) {joint: value} mapping.

        Args:
            values: A full vector, a mapping (missing joints keep ``reference``) or None.
            reference: Values of the joints not given (default: :meth:`reference_joints`).
        """
        if values is not None and not isinstance(values, Mapping):
            out = np.array(values, dtype=float)
            if out.shape != (self.nv,):
                raise InvalidSpecError([f"joint-space vector must have shape ({self.nv},)"])
            return out
        ref = self.reference_joints() if reference is None else reference
        out = np.array(ref, dtype=float)
        for name, value in (values or {}).items():
            out[self.joint_index(name)] = value
        return out

    def joint_vector_of(self, names: tuple[str, ...], values: ArrayLike) -> np.ndarray:
        """A full joint-space vector from `values` of the joints `names` (the others at the
        reference): ``joint_vector(dict(zip(names, values)))`` without the mapping, the
        names' indices cached (a joint state's names, read every control period).

        Raises:
            UnknownKinematicNameError: A name is not a joint of the model.
        """
        idx = self._name_idx.get(names)
        if idx is None:
            idx = np.array([self.joint_index(n) for n in names], dtype=int)
            self._name_idx[names] = idx
        out = np.array(self._reference)
        out[idx] = values
        return out

    def with_group(self, q_joint: ArrayLike, group: str, values: ArrayLike) -> np.ndarray:
        """Return a copy of a joint-space vector with a group's joints set to ``values``."""
        out = np.array(q_joint, dtype=float)
        idx = self.group_indices(group)
        out[idx] = np.asarray(values, dtype=float).reshape(len(idx))
        return out

    def as_dict(self, q_joint: ArrayLike, group: str | None = None) -> dict[str, float]:
        """Return {joint: value} for a group's joints of a full joint-space vector."""
        x = np.asarray(q_joint, dtype=float)
        return {self.joint_names[i]: float(x[i]) for i in self.group_indices(group)}

    def fk(
        self,
        frame: str,
        q: JointValues,
        *,
        group: str | None = None,
        reference: ArrayLike | None = None,
    ) -> pin.SE3:
        """Return the pose of ``frame`` in the world frame (base_footprint or odom_combined).

        Args:
            frame: Frame name.
            q: Full joint-space values (array or mapping), or the group's values if ``group``.
            group: Group whose joints ``q`` gives; the others are at ``reference``.
            reference: Full joint-space values of the other joints (default: zeros).
        """
        if group is not None and not isinstance(q, Mapping):
            q_joint = self.with_group(self.joint_vector(reference=reference), group, q)
        else:
            q_joint = self.joint_vector(q, reference=reference)
        data = self.forward_data(q_joint)
        return pin.updateFramePlacement(self.model, data, self.frame_id(frame)).copy()

    def forward_data(self, q_joint: ArrayLike) -> pin.Data:
        """Run joint FK at a full joint-space vector on the model's scratch data and return it.

        The data is shared and overwritten by the next call; frames are not updated. For a
        state that persists, use :class:`Configuration`.
        """
        pin.forwardKinematics(self.model, self._scratch, self.to_pin(q_joint))
        return self._scratch

    def is_world(self, frame: str) -> bool:
        """Return whether ``frame`` is the world frame (``odom`` aliases ``odom_combined``)."""
        return frame == self.world_frame or (self.base == "planar" and frame == "odom")

    def chain(self, group: str) -> JointChain:
        """Return the (cached) IK chain of a serial group such as ``left_arm``."""
        if group not in self._chains:
            self.group_indices(group)  # validates the name
            self._chains[group] = JointChain(
                self.model, self.groups[group], tool_frame=TOOL_FRAMES.get(group)
            )
        return self._chains[group]


class Configuration(KinematicState):
    """The joint state of a :class:`RobotModel` and its forward kinematics (single owner).

    :meth:`update` is the only path that recomputes forward kinematics (frame placements;
    the joint Jacobians at the first Jacobian asked for after it); ``q`` and ``q_joint`` are
    read-only.

    Args:
        robot: The model.
        q_joint: Initial joint values (default: the reference configuration).
    """

    def __init__(self, robot: RobotModel, q_joint: JointValues | None = None) -> None:
        self.robot = robot
        self.data = robot.model.createData()
        self._q_joint = robot.reference_joints()
        self.update(q_joint if q_joint is not None else self._q_joint)

    def update(self, q_joint: JointValues, jacobians: bool = False) -> None:
        """Set the joint values (full vector, or a partial mapping) and recompute FK; the joint
        Jacobians now with `jacobians`, else at the first `frame_jacobian` (poses only)."""
        x = self.robot.joint_vector(q_joint, reference=self._q_joint)
        q = self.robot.to_pin(x)
        model = self.robot.model
        # (computeJointJacobians' forward pass gives forwardKinematics' placements, to the bit)
        (pin.computeJointJacobians if jacobians else pin.forwardKinematics)(model, self.data, q)
        pin.updateFramePlacements(model, self.data)
        self._q_joint, self._q = _readonly(x), _readonly(q)
        self._jacobians = jacobians

    @property
    def q(self) -> np.ndarray:
        """Pinocchio configuration vector (read-only)."""
        return self._q

    @property
    def q_joint(self) -> np.ndarray:
        """Joint-space configuration vector (read-only)."""
        return self._q_joint

    def group_values(self, group: str) -> np.ndarray:
        """Return the joint values of a group [rad] / [m]."""
        return self._q_joint[self.robot.group_indices(group)].copy()

    def T_world_frame(self, frame: str) -> pin.SE3:
        """Return the pose of ``frame`` in the model's world frame."""
        if self.robot.is_world(frame):
            return pin.SE3.Identity()
        return self.data.oMf[self.robot.frame_id(frame)].copy()

    def get_transform(self, frame: str, base: str = "base_footprint") -> pin.SE3:
        """Return ``T_base_frame``: the pose of ``frame`` expressed in ``base``.

        Both may be model frames; with the planar base either may be ``odom_combined``.
        """
        robot, oMf = self.robot, self.data.oMf  # (the placements themselves: not handed out)
        T_world_base = pin.SE3.Identity() if robot.is_world(base) else oMf[robot.frame_id(base)]
        if robot.is_world(frame):
            return T_world_base.actInv(pin.SE3.Identity())
        return T_world_base.actInv(oMf[robot.frame_id(frame)])

    def T_base_frame(self, frame: str) -> pin.SE3:
        """Return the pose of ``frame`` in ``base_footprint``."""
        return self.get_transform(frame, "base_footprint")

    def frame_jacobian(self, frame: str, reference: str = "local") -> np.ndarray:
        """Return the 6 x nv Jacobian of a frame's twist w.r.t. the joint-space coordinates.

        Args:
            frame: Frame name.
            reference: ``"local"``, ``"world"`` or ``"local_world_aligned"`` (Pinocchio's).

        Returns:
            J with rows (linear [m/s], angular [rad/s]) per unit joint velocity.
        """
        if reference not in _REFERENCE_FRAMES:
            raise UnknownKinematicNameError("reference frame", reference, list(_REFERENCE_FRAMES))
        if not self._jacobians:
            pin.computeJointJacobians(self.robot.model, self.data, self._q)
            self._jacobians = True
        jac = pin.getFrameJacobian(
            self.robot.model, self.data, self.robot.frame_id(frame), _REFERENCE_FRAMES[reference]
        ).reshape(6, -1)
        if self.robot.base == "planar":  # pin's planar velocity is in the base frame
            yaw = self._q_joint[self.robot.joint_index("base_yaw")]
            c, s = math.cos(yaw), math.sin(yaw)
            ix = self.robot.joint_index("base_x")
            jac[:, ix : ix + 2] = jac[:, ix : ix + 2] @ np.array([[c, s], [-s, c]])
        return jac
