"""`MuJoCoBackend`: the `Backend` interface on a MuJoCo PR2 and a door built from a `DoorSpec`."""

from __future__ import annotations

import os

# Headless rendering on the CPU unless the user chose a GL backend (must precede the import).
os.environ.setdefault("MUJOCO_GL", "egl")

import logging
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from dooropen.backend.base import (
    Backend,
    Contact,
    DoorTruth,
    GripperState,
    GroundTruth,
    JointState,
    Odometry,
    OdometryNoise,
    Side,
    Wrench,
)
from dooropen.backend.scene import build_scene_spec
from dooropen.door import DoorGeometry, DoorSpec
from dooropen.exceptions import BackendError, InvalidSpecError, UnknownNameError

# Headless rendering on the CPU unless the user chose a GL backend (must precede the import).
os.environ.setdefault("MUJOCO_GL", "egl")
import mujoco

__all__ = ["MuJoCoBackend"]

log = logging.getLogger(__name__)

POSES = ("home", "tucked")
ROBOT_CONTYPE = 2
# Squeeze per fingertip [N] per N·m of gripper tendon force limit (measured, see docs/world.md).
PAD_FORCE_PER_TENDON_FORCE = 5.5


@dataclass
class _Trajectory:
    act: np.ndarray  # actuator ids
    times: np.ndarray  # absolute sim times, shape (n,)
    positions: np.ndarray  # (n, k)


def _planar(x: float, y: float, yaw: float) -> pin.SE3:
    c, s = math.cos(yaw), math.sin(yaw)
    return pin.SE3(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), np.array([x, y, 0.0]))


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class MuJoCoBackend(Backend):
    """A MuJoCo PR2 in front of a door.

    Args:
        door_spec: The door (default: the thesis' door, `DoorSpec()`).
        start: Start pose of `base_footprint` in the doorway frame (x [m], y [m], yaw [rad]).
        pose: Initial posture, `home` or `tucked`.
        odometry_noise: Wheel-odometry error model; None for exact odometry.
        base_command_timeout: A base command older than this is dropped [s] (as the PR2's
            base controller does).
        customize: Called with the scene's `mujoco.MjSpec` before it is compiled (to add
            props in tests or experiments).

    Attributes:
        model: The `mujoco.MjModel` (power users; controllers use the interface).
        data: The `mujoco.MjData`.
    """

    def __init__(
        self,
        door_spec: DoorSpec | None = None,
        *,
        start: tuple[float, float, float] = (-1.5, 0.0, 0.0),
        pose: str = "tucked",
        odometry_noise: OdometryNoise | None = None,
        base_command_timeout: float = 0.5,
        customize: Callable[[mujoco.MjSpec], None] | None = None,
    ) -> None:
        super().__init__()
        self.door_spec = door_spec if door_spec is not None else DoorSpec()
        spec = build_scene_spec(self.door_spec)
        if customize is not None:
            customize(spec)
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.odometry_noise = odometry_noise
        self.base_command_timeout = float(base_command_timeout)
        m = self.model
        self._base_qadr = [m.joint(n).qposadr[0] for n in ("base_x", "base_y", "base_yaw")]
        self._base_dadr = [m.joint(n).dofadr[0] for n in ("base_x", "base_y", "base_yaw")]
        self._base_act = [m.actuator(n).id for n in ("base_x", "base_y", "base_yaw")]
        mass = m.body_subtreemass[m.body("base_footprint").id]
        self._base_tau = float(mass / m.actuator_gainprm[self._base_act[0], 0])
        self._joint_names = tuple(
            m.joint(i).name
            for i in range(m.njnt)
            if not m.joint(i).name.startswith(("base_", "door_"))
        )
        self._jq = np.array([m.joint(n).qposadr[0] for n in self._joint_names])
        self._jd = np.array([m.joint(n).dofadr[0] for n in self._joint_names])
        self._joint_act: dict[str, int] = {}
        for a in range(m.nu):
            if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT:
                self._joint_act[m.joint(m.actuator_trnid[a, 0]).name] = a
        self._gripper_act = {s: m.actuator(f"{s[0]}_gripper").id for s in ("left", "right")}
        self._tip_geoms = {
            s: (
                m.geom(f"{s[0]}_gripper_l_finger_tip_link_collision").id,
                m.geom(f"{s[0]}_gripper_r_finger_tip_link_collision").id,
            )
            for s in ("left", "right")
        }
        self._robot_geom = m.geom_contype == ROBOT_CONTYPE
        self._gap_table = self._calibrate_gap()
        self._cameras = tuple(m.camera(i).name for i in range(m.ncam))
        self._renderer: mujoco.Renderer | None = None
        self._viewer: Any = None
        self._truth = _MuJoCoTruth(self)
        self._door_qadr = {
            n: m.joint(n).qposadr[0] for n in ("door_hinge", "door_handle", "door_bolt")
        }
        self.reset(start, pose)

    # -- lifecycle ------------------------------------------------------------------------
    def reset(
        self, start: tuple[float, float, float] = (-1.5, 0.0, 0.0), pose: str = "tucked"
    ) -> None:
        if pose not in POSES:
            raise UnknownNameError("pose", pose, POSES)
        x, y, yaw = (float(v) for v in start)
        if not all(math.isfinite(v) for v in (x, y, yaw)):
            raise InvalidSpecError([f"start must be finite, got {start!r}"])
        m, d = self.model, self.data
        mujoco.mj_resetDataKeyframe(m, d, m.key(pose).id)
        for adr, v in zip(self._base_qadr, (x, y, yaw), strict=True):
            d.qpos[adr] = v
        d.ctrl[self._base_act] = 0.0
        for name in ("door_hinge", "door_handle", "door_bolt"):  # start inside their ranges
            j = m.joint(name)
            d.qpos[j.qposadr[0]] = np.clip(0.0, *m.jnt_range[j.id])
        mujoco.mj_forward(m, d)
        self._T_world_odom = _planar(x, y, yaw)
        self._odom = np.zeros(3)  # integrated (x, y, yaw) in odom, used with the noise model
        self._rng = np.random.default_rng(self.odometry_noise.seed if self.odometry_noise else 0)
        n = self.odometry_noise
        self._bias = self._rng.normal(0.0, n.scale_sigma, size=2) if n is not None else np.zeros(2)
        self._base_cmd = np.zeros(3)
        self._base_cmd_time = -math.inf
        self._trajectories: list[_Trajectory] = []
        self.commands_sent = 0
        log.debug("reset at start=%s pose=%s", start, pose)

    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def step(self, n: int = 1) -> None:
        m, d = self.model, self.data
        for _ in range(int(n)):
            for hook in self._hooks.before:
                hook(self)
            self._apply_base_command()
            self._apply_trajectories()
            mujoco.mj_step(m, d)
            if self.odometry_noise is not None:
                self._integrate_noisy_odometry()
            for hook in self._hooks.after:
                hook(self)

    # -- base ------------------------------------------------------------------------------
    def set_base_velocity(self, vx: float, vy: float, wz: float) -> None:
        cmd = np.array([vx, vy, wz], float)
        if not np.all(np.isfinite(cmd)):
            raise InvalidSpecError([f"base velocity must be finite, got {cmd.tolist()}"])
        self._base_cmd = cmd
        self._base_cmd_time = self.time
        self.commands_sent += 1

    def _apply_base_command(self) -> None:
        d = self.data
        cmd = self._base_cmd
        if self.time - self._base_cmd_time > self.base_command_timeout:
            cmd = np.zeros(3)
        # Lead the heading by the servo's time constant, so that a body-frame velocity is
        # tracked while turning (as the PR2's wheel-level base controller does).
        yaw = d.qpos[self._base_qadr[2]] + d.qvel[self._base_dadr[2]] * self._base_tau
        c, s = math.cos(yaw), math.sin(yaw)
        d.ctrl[self._base_act[0]] = c * cmd[0] - s * cmd[1]
        d.ctrl[self._base_act[1]] = s * cmd[0] + c * cmd[1]
        d.ctrl[self._base_act[2]] = cmd[2]

    def _base_velocity_in_base(self) -> np.ndarray:
        d = self.data
        yaw = d.qpos[self._base_qadr[2]]
        vxw, vyw, wz = (d.qvel[a] for a in self._base_dadr)
        c, s = math.cos(yaw), math.sin(yaw)
        return np.array([c * vxw + s * vyw, -s * vxw + c * vyw, wz])

    def _integrate_noisy_odometry(self) -> None:
        n = self.odometry_noise
        assert n is not None
        v = self._base_velocity_in_base()
        e = self._rng.normal(0.0, n.slip_sigma, size=2)
        v[:2] *= 1.0 + self._bias[0] + e[0]
        v[2] *= 1.0 + self._bias[1] + e[1]
        dt = self.timestep
        yaw = self._odom[2]
        c, s = math.cos(yaw), math.sin(yaw)
        self._odom += dt * np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])

    def odometry(self) -> Odometry:
        v = self._base_velocity_in_base()
        if self.odometry_noise is None:
            x, y, yaw = self._truth.base_pose()
            T = self._T_world_odom.actInv(_planar(x, y, yaw))
            ox, oy = T.translation[:2]
            oyaw = math.atan2(T.rotation[1, 0], T.rotation[0, 0])
        else:
            ox, oy, oyaw = self._odom[0], self._odom[1], _wrap(self._odom[2])
        return Odometry(self.time, float(ox), float(oy), float(oyaw), *map(float, v))

    # -- joints ----------------------------------------------------------------------------
    @property
    def joint_names(self) -> tuple[str, ...]:
        return self._joint_names

    def joint_state(self) -> JointState:
        d = self.data
        effort = np.array(
            [
                d.actuator_force[self._joint_act[n]] if n in self._joint_act else 0.0
                for n in self._joint_names
            ]
        )
        return JointState(
            self.time, self._joint_names, d.qpos[self._jq].copy(), d.qvel[self._jd].copy(), effort
        )

    def _actuators(self, names: Sequence[str]) -> np.ndarray:
        missing = [n for n in names if n not in self._joint_act]
        if missing:
            raise UnknownNameError("actuated joint", missing[0], tuple(self._joint_act))
        return np.array([self._joint_act[n] for n in names], int)

    def _cancel(self, act: np.ndarray) -> None:
        keep = []
        for tr in self._trajectories:
            mask = ~np.isin(tr.act, act)
            if mask.all():
                keep.append(tr)
            elif mask.any():
                keep.append(_Trajectory(tr.act[mask], tr.times, tr.positions[:, mask]))
        self._trajectories = keep

    def set_joint_targets(self, targets: Mapping[str, float]) -> None:
        names = list(targets)
        act = self._actuators(names)
        vals = np.array([targets[n] for n in names], float)
        if not np.all(np.isfinite(vals)):
            raise InvalidSpecError([f"joint targets must be finite, got {dict(targets)}"])
        self._cancel(act)
        self.data.ctrl[act] = self._clip(act, vals)
        self.commands_sent += 1

    def set_joint_trajectory(
        self, names: Sequence[str], times: Sequence[float], positions: np.ndarray
    ) -> None:
        act = self._actuators(list(names))
        t = np.asarray(times, float)
        q = np.asarray(positions, float).reshape(len(t), len(act))
        if len(t) == 0 or np.any(np.diff(t) <= 0) or t[0] < 0 or not np.all(np.isfinite(q)):
            raise InvalidSpecError(
                ["trajectory times must be >= 0 and increasing, positions finite"]
            )
        self._cancel(act)
        self._trajectories.append(_Trajectory(act, self.time + t, q))
        self.commands_sent += 1

    def _clip(self, act: np.ndarray, vals: np.ndarray) -> np.ndarray:
        m = self.model
        lo, hi = m.actuator_ctrlrange[act, 0], m.actuator_ctrlrange[act, 1]
        limited = m.actuator_ctrllimited[act].astype(bool)
        return np.where(limited, np.clip(vals, lo, hi), vals)

    def _apply_trajectories(self) -> None:
        t = self.time
        for tr in self._trajectories:
            if t >= tr.times[-1]:
                q = tr.positions[-1]
            elif t <= tr.times[0]:
                q = tr.positions[0]
            else:
                i = int(np.searchsorted(tr.times, t)) - 1
                a = (t - tr.times[i]) / (tr.times[i + 1] - tr.times[i])
                q = (1 - a) * tr.positions[i] + a * tr.positions[i + 1]
            self.data.ctrl[tr.act] = self._clip(tr.act, q)

    def trajectory_done(self, names: Sequence[str] | None = None) -> bool:
        act = None if names is None else set(self._actuators(list(names)).tolist())
        for tr in self._trajectories:
            if (act is None or act & set(tr.act.tolist())) and self.time < tr.times[-1]:
                return False
        return True

    # -- gripper ---------------------------------------------------------------------------
    def _calibrate_gap(self) -> tuple[np.ndarray, np.ndarray]:
        """Fingertip gap [m] as a function of the finger angle, from the collision geoms."""
        m = self.model
        d = mujoco.MjData(m)
        qs = np.linspace(-0.1, 0.548, 60)
        gaps = []
        g1, g2 = self._tip_geoms["left"]
        for q in qs:
            for f in (
                "l_gripper_l_finger_joint",
                "l_gripper_r_finger_joint",
                "l_gripper_l_finger_tip_joint",
                "l_gripper_r_finger_tip_joint",
            ):
                d.qpos[m.joint(f).qposadr[0]] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_collision(m, d)
            fromto = np.zeros(6)
            gaps.append(mujoco.mj_geomDistance(m, d, g1, g2, 0.5, fromto))
        return qs, np.array(gaps)

    def _check_side(self, side: str) -> None:
        if side not in ("left", "right"):
            raise UnknownNameError("side", side, ("left", "right"))

    def set_gripper(self, side: Side, gap: float, effort: float = 50.0) -> None:
        self._check_side(side)
        if not (math.isfinite(gap) and math.isfinite(effort) and effort > 0):
            raise InvalidSpecError(
                [f"gripper gap must be finite and effort > 0 N, got {gap}, {effort}"]
            )
        qs, gaps = self._gap_table
        if not -0.02 <= gap <= gaps[-1] + 1e-6:
            raise InvalidSpecError([f"gripper gap must be in [-0.02, {gaps[-1]:.4f}] m, got {gap}"])
        q = float(np.interp(gap, gaps, qs))  # below the table: squeeze at the finger's limit
        a = self._gripper_act[side]
        self.data.ctrl[a] = q
        limit = effort / PAD_FORCE_PER_TENDON_FORCE
        self.model.actuator_forcerange[a] = (-limit, limit)
        self.commands_sent += 1

    def gripper_state(self, side: Side) -> GripperState:
        self._check_side(side)
        m, d = self.model, self.data
        q = d.qpos[m.joint(f"{side[0]}_gripper_l_finger_joint").qposadr[0]]
        qs, gaps = self._gap_table
        forces = [0.0, 0.0]
        f6 = np.zeros(6)
        tips = self._tip_geoms[side]
        for i in range(d.ncon):
            c = d.contact[i]
            for k, g in enumerate(tips):
                if g in (c.geom1, c.geom2):
                    mujoco.mj_contactForce(m, d, i, f6)
                    forces[k] += abs(f6[0])
        effort = abs(d.actuator_force[self._gripper_act[side]]) * PAD_FORCE_PER_TENDON_FORCE
        return GripperState(
            self.time,
            side,
            float(np.interp(q, qs, gaps)),
            float(effort),
            (forces[0], forces[1]),
            forces[0] > 0.5 and forces[1] > 0.5,
        )

    def set_head(self, pan: float, tilt: float) -> None:
        self.set_joint_targets({"head_pan_joint": pan, "head_tilt_joint": tilt})

    def wrist_wrench(self, side: Side) -> Wrench:
        self._check_side(side)
        d = self.data
        return Wrench(
            d.sensor(f"{side[0]}_wrist_force").data.copy(),
            d.sensor(f"{side[0]}_wrist_torque").data.copy(),
        )

    # -- evaluation and pictures -----------------------------------------------------------
    @property
    def ground_truth(self) -> GroundTruth:
        return self._truth

    @property
    def cameras(self) -> tuple[str, ...]:
        """Names of the scene's cameras."""
        return self._cameras

    def render(
        self, camera: str = "overview", width: int = 640, height: int = 480, pretty: bool = False
    ) -> np.ndarray:
        """Render an RGB image from a named camera.

        Args:
            camera: One of `cameras`.
            width: Image width [px]. height: Image height [px].
            pretty: Shadows and reflections (about 3.5x slower on the CPU).
        """
        if camera not in self._cameras:
            raise UnknownNameError("camera", camera, self._cameras)
        r = self._renderer
        if r is None or (r.width, r.height) != (width, height):
            if r is not None:
                r.close()
            try:
                r = mujoco.Renderer(self.model, height, width)
            except Exception as exc:  # no GL context: say how to get one
                raise BackendError(
                    f"offscreen rendering failed ({exc}); install the EGL libraries "
                    "(apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri) and set "
                    "MUJOCO_GL=egl before importing mujoco"
                ) from exc
            self._renderer = r
        r.update_scene(self.data, camera=camera)
        r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = pretty
        r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = pretty
        return r.render().copy()

    def open_viewer(self) -> None:
        """Show MuJoCo's passive viewer, synced after every physics step (needs a display).

        Raises:
            BackendError: There is no display or the viewer cannot start.
        """
        import sys

        import mujoco.viewer

        if sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
        ):
            raise BackendError("the viewer needs a display (DISPLAY is not set); run without it")
        try:
            view = mujoco.viewer.launch_passive(self.model, self.data)
        except Exception as exc:  # no GLFW or no GL
            raise BackendError(f"the viewer could not start ({exc}); run without it") from exc
        self._viewer = view
        self.add_step_hook(after=lambda _b: view.sync() if view.is_running() else None)

    def close(self) -> None:
        """Release the renderer's GL context and close the viewer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None


class _MuJoCoTruth(GroundTruth):
    def __init__(self, backend: MuJoCoBackend) -> None:
        self._b = backend
        m = backend.model
        self._kinds = {}
        for g in range(m.ngeom):
            name = m.geom(g).name
            if name.startswith("wall_"):
                self._kinds[g] = "wall"
            elif name.startswith("frame_"):
                self._kinds[g] = "frame"
            elif name.startswith("door_lever"):
                self._kinds[g] = "handle"
            elif name.startswith("door_"):
                self._kinds[g] = "leaf"

    def door(self) -> DoorTruth:
        b = self._b
        d = b.data
        q = {n: float(d.qpos[a]) for n, a in b._door_qadr.items()}
        engaged = (
            q["door_bolt"] > -(DoorGeometry.BOLT_THROW - DoorGeometry.GAP)
            and q["door_hinge"] < 0.02
        )
        return DoorTruth(b.time, q["door_hinge"], q["door_handle"], q["door_bolt"], engaged)

    def base_pose(self) -> tuple[float, float, float]:
        d = self._b.data
        x, y, yaw = (float(d.qpos[a]) for a in self._b._base_qadr)
        return x, y, _wrap(yaw)

    def base_velocity(self) -> tuple[float, float, float]:
        vx, vy, wz = self._b._base_velocity_in_base()
        return float(vx), float(vy), float(wz)

    def T_world_odom(self) -> pin.SE3:
        return self._b._T_world_odom.copy()

    def robot_contacts(self) -> tuple[Contact, ...]:
        b = self._b
        m, d = b.model, b.data
        out = []
        f6 = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            g1, g2 = int(c.geom1), int(c.geom2)
            if b._robot_geom[g2]:
                g1, g2 = g2, g1
            if not b._robot_geom[g1] or g2 not in self._kinds:
                continue
            mujoco.mj_contactForce(m, d, i, f6)
            out.append(
                Contact(m.geom(g1).name, m.geom(g2).name, self._kinds[g2], float(abs(f6[0])))
            )
        return tuple(out)

    def T_world_frame(self, body: str) -> pin.SE3:
        m, d = self._b.model, self._b.data
        bid = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, body)
        if bid < 0:
            raise UnknownNameError("body", body, [m.body(i).name for i in range(m.nbody)])
        return pin.SE3(d.xmat[bid].reshape(3, 3).copy(), d.xpos[bid].copy())
