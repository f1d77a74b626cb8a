"""The ground-truth side of `MuJoCoBackend`: true door state, base pose, contacts, body poses.

Evaluation and simulated perception read it; controllers never do (see `backend.base`).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pinocchio as pin

from dooropen.backend.base import Contact, DoorTruth, GroundTruth
from dooropen.backend.scene import (
    HANDLE_SENSOR,
    JUDGE_SENSOR_PREFIX,
    LEAF_PARTS,
    LEAF_SENSOR_PREFIX,
    LEAF_SENSORS,
)
from dooropen.door import DoorGeometry
from dooropen.exceptions import BackendError, UnknownNameError

__all__ = [
    "DOOR_JOINTS",
    "MuJoCoTruth",
    "base_velocity_in_base",
    "handle_torques",
    "leaf_peaks",
    "wrap_angle",
]

#: The door's joints (hinge, lever, bolt), named as in the scene.
DOOR_JOINTS = ("door_hinge", "door_handle", "door_bolt")


def wrap_angle(a: float) -> float:
    """An angle wrapped to [-π, π) [rad]."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def handle_torques(wrench: np.ndarray, anchor: np.ndarray, axis: np.ndarray) -> np.ndarray:
    """Magnitude of the torque about the lever's axis of the robot's contacts on it [N·m].

    Args:
        wrench: `HANDLE_SENSOR`'s data (count; net force [N] and torque [N·m] in the world
            frame about the contacts' force-weighted centroid; that centroid [m]), shape
            (..., 10).
        anchor: A point of the lever's axis [m], shape (..., 3). axis: Its direction, unit.

    Returns:
        |(torque + (centroid - anchor) × force) · axis|, shape (...); 0 without a contact.
    """
    w = np.asarray(wrench, float)
    f, tau, c = w[..., 1:4], w[..., 4:7], w[..., 7:10]
    moment = tau + np.cross(c - anchor, f)
    return np.where(w[..., 0] > 0, np.abs(np.einsum("...i,...i->...", moment, axis)), 0.0)


def leaf_peaks(rows: np.ndarray, mix: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each step's largest robot↔leaf force of one part [N] and that part's index.

    Args:
        rows: The leaf sensors' data of k steps (`scene.LEAF_SENSORS`' net forces, 3 each, in
            the world frame), shape (k, 3 n).
        mix: Which sensors, added or taken away, make each part (`scene.LEAF_PARTS`), shape
            (parts, n).

    Returns:
        The largest |part's net force| of each step, shape (k,), and its part, shape (k,).
    """
    f = np.einsum("ps,ksc->kpc", mix, rows.reshape(len(rows), -1, 3))
    per = np.sqrt(np.square(f).sum(axis=2))
    j = per.argmax(axis=1)
    return per[np.arange(len(rows)), j], j


def base_velocity_in_base(data: mujoco.MjData, qadr: list[int], dadr: list[int]) -> np.ndarray:
    """True (vx, vy, wz) of the planar base in `base_footprint` [m/s, m/s, rad/s].

    Args:
        data: The simulation state.
        qadr: qpos addresses of the base's x, y and yaw joints.
        dadr: qvel addresses of the same joints.
    """
    yaw = data.qpos[qadr[2]]
    vxw, vyw, wz = (data.qvel[a] for a in dadr)
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c * vxw + s * vyw, -s * vxw + c * vyw, wz])


class MuJoCoTruth(GroundTruth):
    """Ground truth read from a MuJoCo model and its data.

    Args:
        model: The compiled scene.
        data: Its state (read, never written).
        base_qadr: qpos addresses of the base's x, y, yaw joints.
        base_dadr: qvel addresses of the same joints.
        robot_geom: Boolean mask over the geoms: which belong to the robot.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        base_qadr: list[int],
        base_dadr: list[int],
        robot_geom: np.ndarray,
    ) -> None:
        self._m, self._d = model, data
        self._base_qadr, self._base_dadr = base_qadr, base_dadr
        self._robot_geom = robot_geom
        self._T_world_odom = pin.SE3.Identity()
        self._door_qadr = {n: int(model.joint(n).qposadr[0]) for n in DOOR_JOINTS}
        self._door_idx = np.array([self._door_qadr[n] for n in DOOR_JOINTS], int)
        a, v = int(base_qadr[0]), int(base_dadr[0])  # x, y, yaw: consecutive (the scene's)
        contiguous = list(base_qadr) == [a, a + 1, a + 2] and list(base_dadr) == [v, v + 1, v + 2]
        self._base_idx: slice | np.ndarray = slice(a, a + 3) if contiguous else np.array(base_qadr)
        self._base_vidx: slice | np.ndarray = slice(v, v + 3) if contiguous else np.array(base_dadr)
        self._yaw_adr = int(base_qadr[2])
        # sensordata addresses of the scene's robot-touches-wall/frame counters (none: no gate)
        gate = [
            int(model.sensor_adr[i])
            for i in range(model.nsensor)
            if model.sensor(i).name.startswith(JUDGE_SENSOR_PREFIX)
        ]
        # (added one after the other: contiguous; a wider span would only sum more often)
        self._touch = slice(min(gate), max(gate) + 1) if gate else None
        # the robot's parts' net contact forces on the leaf (`scene.add_leaf_sensors`)
        leaf = [
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, LEAF_SENSOR_PREFIX + n)
            for n in LEAF_SENSORS
        ]
        #: The robot's parts the leaf's contacts are measured of (`scene.LEAF_PARTS`).
        self.leaf_parts = tuple(LEAF_PARTS)
        self._leaf: slice | None = None
        self._leaf_mix = np.zeros((len(LEAF_PARTS), len(LEAF_SENSORS)))
        if min(leaf) >= 0:
            adr = [int(model.sensor_adr[i]) for i in leaf]
            if adr != list(range(adr[0], adr[0] + 3 * len(adr), 3)):
                raise BackendError("the leaf's contact sensors are not one block of sensordata")
            self._leaf = slice(adr[0], adr[0] + 3 * len(adr))
            names = list(LEAF_SENSORS)
            for p, terms in enumerate(LEAF_PARTS.values()):
                for sensor, sign in terms:
                    self._leaf_mix[p, names.index(sensor)] = sign
        hs = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, HANDLE_SENSOR)
        self._handle_gate = int(model.sensor_adr[hs]) if hs >= 0 else None
        # the lever's joint: at its body's origin, along the body's x axis (the scene's)
        self._handle_jnt = int(model.joint("door_handle").id)
        self._handle_body = int(model.body("door_handle").id)
        self._palm = {s: int(model.body(f"{s[0]}_gripper_palm_link").id) for s in "lr"}
        self._hand_mass = {s: float(model.body_subtreemass[self._palm[s]]) for s in "lr"}
        self._wrist_force = {s: int(model.sensor(f"{s}_wrist_force").adr[0]) for s in "lr"}
        self._kinds: dict[int, str] = {}
        for g in range(model.ngeom):
            name = model.geom(g).name
            if name.startswith("wall_"):
                self._kinds[g] = "wall"
            elif name.startswith("frame_"):
                self._kinds[g] = "frame"
            elif name.startswith("door_lever"):
                self._kinds[g] = "handle"
            elif name.startswith("door_"):
                self._kinds[g] = "leaf"

    def set_T_world_odom(self, T_world_odom: pin.SE3) -> None:
        """Where `odom_combined` starts (set by the backend at reset)."""
        self._T_world_odom = T_world_odom.copy()

    @property
    def time(self) -> float:
        return float(self._d.time)

    def door(self) -> DoorTruth:
        d = self._d
        hinge, handle, bolt = d.qpos[self._door_idx].tolist()  # DOOR_JOINTS' order
        engaged = bolt > -(DoorGeometry.BOLT_THROW - DoorGeometry.GAP) and hinge < 0.02
        return DoorTruth(float(d.time), hinge, handle, bolt, engaged)

    def base_pose(self) -> tuple[float, float, float]:
        x, y, yaw = self._d.qpos[self._base_idx].tolist()
        return x, y, wrap_angle(yaw)

    def base_velocity(self) -> tuple[float, float, float]:
        d = self._d
        yaw = d.qpos.item(self._yaw_adr)
        vxw, vyw, wz = d.qvel[self._base_vidx].tolist()
        c, s = math.cos(yaw), math.sin(yaw)
        return c * vxw + s * vyw, -s * vxw + c * vyw, wz

    def judge_sample(self) -> tuple[float, float, float, float, float, float, float, float]:
        d = self._d
        hinge, handle, bolt = d.qpos[self._door_idx].tolist()
        x, y, yaw = d.qpos[self._base_idx].tolist()
        vx, vy, wz = d.qvel[self._base_vidx].tolist()  # world frame: the same planar speed
        return hinge, handle, bolt, x, y, wrap_angle(yaw), math.hypot(vx, vy), wz

    def frame_contact_peak(self) -> tuple[float, str]:
        # MuJoCo counted the robot's contacts with each wall/frame geom in this step's
        # mj_step: with none, no sum can be non-zero; with some, sum them as the base does.
        if self._touch is not None and not self._d.sensordata[self._touch].any():
            return 0.0, ""
        return super().frame_contact_peak()

    def leaf_contact_peak(self) -> tuple[float, str]:
        """The largest robot↔leaf contact force of one part of the robot now [N], and that
        part (a ground truth that measures it; `truth_samples.leaf_peak_of` reads any).

        Per part of the robot (the base, the torso, each arm's upper arm, forearm and hand:
        `scene.LEAF_PARTS`), the magnitude of the net force of all its contacts with the leaf's
        own geoms (the plate and the rose: not the lever or knob, which the hand grasps, nor
        the bolt); the largest over the parts; (0.0, "") when nothing touches the leaf. MuJoCo
        summed each part's forces in this step's mj_step (`scene.add_leaf_sensors`).
        """
        if self._leaf is None:
            raise BackendError("the scene has no leaf contact sensors: no leaf contact")
        f, j = leaf_peaks(self._d.sensordata[None, self._leaf], self._leaf_mix)
        return (float(f[0]), self.leaf_parts[int(j[0])]) if f[0] > 0 else (0.0, "")

    def T_world_odom(self) -> pin.SE3:
        return self._T_world_odom.copy()

    def robot_contacts(self) -> tuple[Contact, ...]:
        m, d = self._m, self._d
        out: list[Contact] = []
        if d.ncon == 0:
            return ()
        f6 = np.zeros(6)
        for i, (g1, g2) in enumerate(d.contact.geom.tolist()):  # (one view of all contacts)
            if self._robot_geom[g2]:
                g1, g2 = g2, g1
            if not self._robot_geom[g1] or g2 not in self._kinds:
                continue
            mujoco.mj_contactForce(m, d, i, f6)
            out.append(
                Contact(
                    m.geom(g1).name,
                    m.geom(g2).name,
                    self._kinds[g2],
                    float(abs(f6[0])),
                    m.body(m.geom_bodyid[g1]).name,
                )
            )
        return tuple(out)

    def handle_torque(self) -> float:
        """Torque the robot's contacts apply to the lever about its axis [N·m] (magnitude)."""
        if self._handle_gate is None:
            raise BackendError(f"the scene has no {HANDLE_SENSOR!r} sensor: no handle torque")
        d, a, b = self._d, self._handle_gate, self._handle_body
        return float(handle_torques(d.sensordata[a : a + 10], d.xpos[b], d.xmat[b, 0::3]))

    def hand_load(self, side: str) -> float:
        """Magnitude of the wrist sensor's force less the hand's own weight [N]."""
        s = side[0]
        R = self._d.xmat[self._palm[s]].reshape(3, 3)
        a = self._wrist_force[s]
        weight = R.T @ np.array([0.0, 0.0, -9.81 * self._hand_mass[s]])
        return float(np.linalg.norm(self._d.sensordata[a : a + 3] - weight))

    def T_world_frame(self, body: str) -> pin.SE3:
        m, d = self._m, self._d
        bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
        if bid < 0:
            raise UnknownNameError("body", body, [m.body(i).name for i in range(m.nbody)])
        return pin.SE3(d.xmat[bid].reshape(3, 3).copy(), d.xpos[bid].copy())
