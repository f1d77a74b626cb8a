"""`MuJoCoBackend`: the `Backend` interface on a MuJoCo PR2 and a door built from a `DoorSpec`.

The backend is a thin facade over one module per side:

* robot side: `mujoco_robot` (base servo and odometry, joint servos), `mujoco_gripper`
  (grippers), `mujoco_senses` (efforts, fingertip pads, wrist force/torque, their noise);
* ground-truth side: `mujoco_truth` (evaluation and simulated perception only);
* pictures: `mujoco_viewer` (offscreen cameras, the passive viewer).
"""

from __future__ import annotations

import os

# Headless rendering on the CPU unless the user chose a GL backend (must precede the import).
os.environ.setdefault("MUJOCO_GL", "egl")

import copy
import logging
import math
from collections.abc import Callable, Mapping, Sequence

import mujoco
import numpy as np

from dooropen.backend.base import (
    Backend,
    GripperState,
    GroundTruth,
    JointState,
    Odometry,
    OdometryNoise,
    SensorNoise,
    Side,
    TruthWatcher,
    Wrench,
)
from dooropen.backend.mujoco_gripper import PAD_FORCE_PER_TENDON_FORCE, Grippers, check_side
from dooropen.backend.mujoco_replay import (
    FrameRenderer,
    GeomShape,
    body_poses,
    picture_state,
    visual_geoms,
)
from dooropen.backend.mujoco_robot import BaseServo, JointServos, planar
from dooropen.backend.mujoco_senses import ForceSenses
from dooropen.backend.mujoco_steps import Stepper
from dooropen.backend.mujoco_truth import DOOR_JOINTS, MuJoCoTruth
from dooropen.backend.mujoco_viewer import SceneViewer
from dooropen.backend.mujoco_watch import TruthWatch
from dooropen.backend.scene import build_scene_spec
from dooropen.door import DoorSpec
from dooropen.exceptions import InvalidSpecError, UnknownNameError

__all__ = ["PAD_FORCE_PER_TENDON_FORCE", "POSES", "ROBOT_CONTYPE", "MuJoCoBackend"]

log = logging.getLogger(__name__)

POSES = ("home", "tucked")
ROBOT_CONTYPE = 2
#: Compiled scenes by door (copied for each backend: nothing is shared between episodes),
#: the most recently used last.
_COMPILED: dict[DoorSpec, mujoco.MjModel] = {}
#: A compiled scene holds ~7 MB and takes ~0.15 s to build and compile, against ~3 s of an
#: episode: the cache pays only for a sweep running one door's seeds one after another, so
#: it keeps the two last doors. (16 let random doors, which never repeat, hold 16 scenes:
#: the one-process soak's +58 MB after its warm-up.)
_COMPILED_MAX = 2


class MuJoCoBackend(Backend):
    """A MuJoCo PR2 in front of a door.

    Args:
        door_spec: The door (default: the thesis' door, `DoorSpec()`).
        start: Start pose of `base_footprint` in the doorway frame (x [m], y [m], yaw [rad]).
        pose: Initial posture, `home` or `tucked`.
        odometry_noise: Wheel-odometry error model (pose and reported velocity); None for
            exact odometry.
        sensor_noise: Noise of the force senses (joint efforts, fingertip pads, wrist
            force/torque); None for exact readings.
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
        sensor_noise: SensorNoise | None = None,
        base_command_timeout: float = 0.5,
        customize: Callable[[mujoco.MjSpec], None] | None = None,
    ) -> None:
        super().__init__()
        self.door_spec = door_spec if door_spec is not None else DoorSpec()
        if customize is not None:
            spec = build_scene_spec(self.door_spec)
            customize(spec)
            m = spec.compile()
        else:  # the same door compiles to the same model: a copy of the first (sweeps)
            m = _COMPILED.pop(self.door_spec, None)
            if m is None:
                while len(_COMPILED) >= _COMPILED_MAX:
                    _COMPILED.pop(next(iter(_COMPILED)))  # the least recently used
                m = build_scene_spec(self.door_spec).compile()
            _COMPILED[self.door_spec] = m
            m = copy.deepcopy(m)
        self.model = m
        self.data = mujoco.MjData(m)
        self._base = BaseServo(m, self.data, odometry_noise, base_command_timeout)
        self._joints = JointServos(m, self.data)
        self._senses = ForceSenses(m, self.data, sensor_noise)
        self._grippers = Grippers(m, self.data, self._senses)
        self._truth = MuJoCoTruth(
            m, self.data, self._base.qadr, self._base.dadr, m.geom_contype == ROBOT_CONTYPE
        )
        self._watch = TruthWatch(m, self.data, self._truth)
        self._stepper = Stepper(m, self.data, self._base, self._joints, self._watch)
        self._pictures = SceneViewer(m, self.data)
        self.reset(start, pose)

    @property
    def odometry_noise(self) -> OdometryNoise | None:
        """The wheel-odometry error model (None: exact)."""
        return self._base.noise

    @property
    def sensor_noise(self) -> SensorNoise | None:
        """The force senses' noise model (None: exact)."""
        return self._senses.noise

    @property
    def base_command_timeout(self) -> float:
        """A base command older than this is dropped [s]."""
        return self._base.command_timeout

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
        for adr, v in zip(self._base.qadr, (x, y, yaw), strict=True):
            d.qpos[adr] = v
        for name in DOOR_JOINTS:  # start inside their ranges
            j = m.joint(name)
            d.qpos[j.qposadr[0]] = np.clip(0.0, *m.jnt_range[j.id])
        mujoco.mj_forward(m, d)
        T_world_odom = planar(x, y, yaw)
        self._base.reset(T_world_odom)
        self._truth.set_T_world_odom(T_world_odom)
        self._joints.reset()
        self._senses.reset()
        self._odometry: Odometry | None = None
        self.commands_sent = 0
        log.debug("reset at start=%s pose=%s", start, pose)

    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def step(self, n: int = 1) -> None:
        """Advance `n` physics steps (see `Backend.step`).

        The controls of all `n` steps are computed at once (the arm's trajectories sampled at
        each step's time, the base's command turned by its extrapolated heading) and, with no
        step hooks, the steps run in C (`mujoco.rollout`) while the truth watchers' rows are
        gathered from the rollout's rows and handed over in batches (at the latest on
        `flush_truth`): no Python per step (`Stepper`). Step hooks run around every step; a
        command they send takes effect at the next step.
        """
        n = int(n)
        if n > 0:
            self._stepper.step(self, n)

    def watch_truth(
        self, watcher: TruthWatcher, hand_load: Callable[[], bool] = lambda: False
    ) -> None:
        self._watch.watchers.append((watcher, hand_load))

    def flush_truth(self) -> None:
        self._watch.flush()

    # -- base ------------------------------------------------------------------------------
    def set_base_velocity(self, vx: float, vy: float, wz: float) -> None:
        self._base.command(vx, vy, wz)
        self.commands_sent += 1

    def odometry(self) -> Odometry:
        o = self._odometry  # (the same step's reading is asked for more than once)
        if o is None or o.stamp != self.data.time:
            o = self._odometry = self._base.odometry(*self._truth.base_pose())
        return o

    @property
    def max_base_command(self) -> tuple[float, float]:
        """Largest planar speed [m/s] and yaw rate [rad/s] commanded since the reset (what a
        speed cap such as the thesis' limits; the true speed adds the servo's tracking error)."""
        return self._base.max_command

    # -- joints ----------------------------------------------------------------------------
    @property
    def joint_names(self) -> tuple[str, ...]:
        return self._joints.names

    def joint_state(self) -> JointState:
        return self._joints.state(self._senses)

    def set_joint_targets(self, targets: Mapping[str, float]) -> None:
        self._joints.set_targets(targets)
        self.commands_sent += 1

    def set_joint_trajectory(
        self, names: Sequence[str], times: Sequence[float], positions: np.ndarray
    ) -> None:
        self._joints.set_trajectory(names, times, positions)
        self.commands_sent += 1

    def trajectory_done(self, names: Sequence[str] | None = None) -> bool:
        return self._joints.done(names)

    # -- gripper, head, sensors ------------------------------------------------------------
    def set_gripper(self, side: Side, gap: float, effort: float = 50.0) -> None:
        self._grippers.command(side, gap, effort)
        self.commands_sent += 1

    def gripper_state(self, side: Side) -> GripperState:
        return self._grippers.state(side)

    def set_head(self, pan: float, tilt: float) -> None:
        self.set_joint_targets({"head_pan_joint": pan, "head_tilt_joint": tilt})

    def wrist_wrench(self, side: Side) -> Wrench:
        check_side(side)
        return self._senses.wrist(side)

    # -- evaluation and pictures -----------------------------------------------------------
    @property
    def ground_truth(self) -> GroundTruth:
        return self._guarded(self._truth)

    @property
    def cameras(self) -> tuple[str, ...]:
        """Names of the scene's cameras."""
        return self._pictures.cameras

    def render(
        self, camera: str = "overview", width: int = 640, height: int = 480, pretty: bool = False
    ) -> np.ndarray:
        """Render an RGB image from a named camera.

        Args:
            camera: One of `cameras`.
            width: Image width [px]. height: Image height [px].
            pretty: Shadows and reflections (about 3.5x slower on the CPU).
        """
        return self._pictures.render(camera, width, height, pretty)

    def picture_state(self) -> np.ndarray:
        """The state a picture needs (time and positions), for `frame_renderer` [s, qpos]."""
        return picture_state(self.data)

    def frame_renderer(
        self, camera: str, width: int, height: int, samples: int | None = None
    ) -> FrameRenderer:
        """A picklable renderer of `picture_state` arrays (for a worker process); `samples`:
        multisamples per pixel (None: the model's 4; see `FrameRenderer`)."""
        return FrameRenderer(self.model, camera, width, height, samples)

    def visual_geoms(self) -> list[GeomShape]:
        """The scene's visible geoms in their bodies' frames (for recordings)."""
        return visual_geoms(self.model)

    def body_poses(self, states: np.ndarray) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
        """Every body's world pose at each recorded `picture_state` (names, (T, nb, 3),
        (T, nb, 4) w, x, y, z) [m]; computed from the states, not the live physics."""
        return body_poses(self.model, states)

    def open_viewer(self) -> None:
        """Show MuJoCo's passive viewer, synced after every physics step (needs a display).

        Raises:
            BackendError: There is no display or the viewer cannot start.
        """
        view = self._pictures.open_viewer()
        self.add_step_hook(after=lambda _b: view.sync() if view.is_running() else None)

    def close(self) -> None:
        """Release the renderer's GL context and close the viewer."""
        self._pictures.close()
