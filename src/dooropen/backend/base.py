"""The backend interface: what a controller may command and sense, free of MuJoCo types.

The shape follows dm_control's lifecycle hooks: `reset` starts an episode, `step` advances the
simulation, and hooks registered with `add_step_hook` run before and after every physics step.

Two sides, clearly apart:

* the **robot side** (`set_base_velocity`, `odometry`, `joint_state`, `set_joint_targets`,
  `set_joint_trajectory`, `set_gripper`, `gripper_state`, `set_head`, `wrist_wrench`): what a
  real PR2 offers. Controllers use only this side.
* the **ground-truth side** (`Backend.ground_truth`): the door's true hinge and handle angles,
  the latch, the base's true pose, robot↔environment contacts with forces: for evaluation and
  simulated perception (the detector adds noise) only; controllers must not read it.

All quantities are SI; poses are `pin.SE3`; the base's planar pose is (x [m], y [m], yaw [rad]).
"""

from __future__ import annotations

import abc
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import pinocchio as pin

from dooropen.backend.hooks import StepHook, StepHooks
from dooropen.backend.truth_samples import TruthSamples, TruthWatcher, samples_of
from dooropen.exceptions import BackendError, InvalidSpecError, range_problems
from dooropen.kinematics import GROUPS

__all__ = [
    "ARM_JOINTS",
    "Backend",
    "Contact",
    "DoorTruth",
    "GripperState",
    "GroundTruth",
    "JointState",
    "Odometry",
    "OdometryNoise",
    "SensorNoise",
    "Side",
    "StepHook",
    "TruthSamples",
    "TruthWatcher",
    "Wrench",
    "arm_joint_names",
]

Side = Literal["left", "right"]

#: The 7 arm joints without their side prefix, shoulder to wrist (from the kinematic groups).
ARM_JOINTS = tuple(n.removeprefix("l_") for n in GROUPS["left_arm"])


def arm_joint_names(side: Side) -> tuple[str, ...]:
    """The 7 joints of an arm, from shoulder to wrist (`l_...` or `r_...`)."""
    if side not in ("left", "right"):
        raise InvalidSpecError([f"side must be one of left, right, got {side!r}"])
    return GROUPS[f"{side}_arm"]


@dataclass(frozen=True)
class Odometry:
    """Pose and velocity of `base_footprint` in `odom_combined`.

    Attributes:
        stamp: Simulation time [s].
        x: Position [m]. y: Position [m]. yaw: Heading [rad].
        vx: Forward velocity in `base_footprint` [m/s]. vy: Lateral velocity [m/s].
        wz: Yaw rate [rad/s].
    """

    stamp: float
    x: float
    y: float
    yaw: float
    vx: float
    vy: float
    wz: float

    @property
    def T_odom_base(self) -> pin.SE3:
        """The pose of `base_footprint` in `odom_combined` (a copy of one made once: a
        reading's pose is asked for by several consumers every control tick)."""
        T = self.__dict__.get("_T_odom_base")
        if T is None:
            c, s = math.cos(self.yaw), math.sin(self.yaw)
            R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
            T = pin.SE3(R, np.array([self.x, self.y, 0.0]))
            object.__setattr__(self, "_T_odom_base", T)  # (not a field: frozen, equal alike)
        return T.copy()

    @property
    def speed(self) -> float:
        """Planar speed [m/s]."""
        return math.hypot(self.vx, self.vy)


@dataclass(frozen=True)
class OdometryNoise:
    """Wheel-odometry error model: per-episode scale bias plus per-step slip.

    The measured base-frame velocity is `v * (1 + b + e)` with a bias `b ~ N(0, scale_sigma)`
    drawn at reset and white slip `e ~ N(0, slip_sigma)` every step, separately for the
    translation and the rotation. Odometry integrates the measured velocity, so its error grows
    with the distance travelled: about `scale_sigma` of it (1 σ). The reported velocity is the
    same measured velocity (of the last physics step).

    Attributes:
        scale_sigma: 1 σ of the scale bias of translation and rotation [fraction].
        slip_sigma: 1 σ of the per-step slip [fraction].
        seed: Seed of the noise's random generator.
    """

    scale_sigma: float = 0.01
    slip_sigma: float = 0.05
    seed: int = 0

    def __post_init__(self) -> None:
        problems = range_problems(
            ("scale_sigma", self.scale_sigma, 0.0, 0.5), ("slip_sigma", self.slip_sigma, 0.0, 0.5)
        )
        if problems:
            raise InvalidSpecError(problems)


@dataclass(frozen=True)
class SensorNoise:
    """Noise of the robot's force senses: white Gaussian on every reading.

    The defaults are of the order of the real sensors: an ATI Mini45 at the wrist (about
    0.3 N / 0.02 N·m after filtering), the PR2's fingertip pressure arrays summed over a pad
    (about 0.5 N) and effort estimates from the motor currents (about 0.1 N·m). Pad forces
    stay >= 0; a fingertip counts as touching above `max(0.5 N, 3 pad_sigma)`.

    Attributes:
        effort_sigma: 1 σ of each joint effort [N·m or N].
        pad_sigma: 1 σ of each fingertip pad's normal force [N].
        force_sigma: 1 σ of each axis of the wrist force [N].
        torque_sigma: 1 σ of each axis of the wrist torque [N·m].
        seed: Seed of the noise's random generator (re-seeded at every reset).
    """

    effort_sigma: float = 0.1
    pad_sigma: float = 0.5
    force_sigma: float = 0.3
    torque_sigma: float = 0.02
    seed: int = 0

    def __post_init__(self) -> None:
        problems = range_problems(
            ("effort_sigma", self.effort_sigma, 0.0, 10.0),
            ("pad_sigma", self.pad_sigma, 0.0, 10.0),
            ("force_sigma", self.force_sigma, 0.0, 10.0),
            ("torque_sigma", self.torque_sigma, 0.0, 1.0),
        )
        if problems:
            raise InvalidSpecError(problems)


@dataclass(frozen=True)
class JointState:
    """Positions [rad or m], velocities and actuator efforts [N·m or N] of named joints."""

    stamp: float
    names: tuple[str, ...]
    position: np.ndarray
    velocity: np.ndarray
    effort: np.ndarray

    def __getitem__(self, name: str) -> float:
        return float(self.position[self.names.index(name)])

    def positions(self, names: Sequence[str]) -> np.ndarray:
        """Positions of `names`, in that order."""
        idx = [self.names.index(n) for n in names]
        return self.position[idx].copy()


@dataclass(frozen=True)
class GripperState:
    """What the PR2's gripper reports.

    Attributes:
        stamp: Simulation time [s].
        side: `left` or `right`.
        gap: Opening between the fingertips [m] (about -0.002 when they touch).
        effort: Squeezing effort currently applied, per fingertip [N] (approximate).
        finger_forces: Normal contact force on the left and right fingertip pads [N] (the PR2's
            fingertip pressure sensors).
        in_contact: Both fingertips touch something.
    """

    stamp: float
    side: str
    gap: float
    effort: float
    finger_forces: tuple[float, float]
    in_contact: bool


@dataclass(frozen=True)
class Wrench:
    """Force [N] and torque [N·m] measured at a wrist, in the sensor (palm) frame.

    What a force/torque sensor between the wrist roll link and the palm reads: the wrench the
    hand exerts on the wrist, about the sensor's origin. It includes the hand's own weight
    (about 1.3 kg, so ~13 N at rest; controllers compensate it from the kinematics or zero the
    sensor before contact) and the reaction to what the hand touches: the world pushing the
    hand along -x (the fingertips pressed against something) reads +x.
    """

    force: np.ndarray
    torque: np.ndarray


@dataclass(frozen=True)
class DoorTruth:
    """The door's true state (ground truth: evaluation only).

    Attributes:
        stamp: Simulation time [s].
        hinge_angle: Door angle, 0 closed, positive open [rad].
        handle_angle: Handle angle, 0 at rest, positive pressed [rad].
        bolt: Bolt position, 0 extended, negative retracted [m].
        latch_engaged: The bolt reaches into the strike and the door is closed.
    """

    stamp: float
    hinge_angle: float
    handle_angle: float
    bolt: float
    latch_engaged: bool


@dataclass(frozen=True)
class Contact:
    """A contact between a robot geom and the environment (ground truth).

    Attributes:
        robot_geom: Name of the robot's geom.
        env_geom: Name of the environment's geom.
        kind: `wall`, `frame`, `leaf` or `handle`.
        force: Normal force [N].
        robot_body: Name of the robot's body that holds the geom.
    """

    robot_geom: str
    env_geom: str
    kind: str
    force: float
    robot_body: str = ""


class GroundTruth(abc.ABC):
    """Evaluation-only view of the simulation. Controllers must not read it."""

    @abc.abstractmethod
    def door(self) -> DoorTruth:
        """The door's true state."""

    @abc.abstractmethod
    def base_pose(self) -> tuple[float, float, float]:
        """True (x [m], y [m], yaw [rad]) of `base_footprint` in the doorway (world) frame."""

    @abc.abstractmethod
    def base_velocity(self) -> tuple[float, float, float]:
        """True (vx [m/s], vy [m/s], wz [rad/s]) of `base_footprint`, in `base_footprint`."""

    @abc.abstractmethod
    def T_world_odom(self) -> pin.SE3:
        """True pose of `odom_combined` in the doorway (world) frame."""

    @abc.abstractmethod
    def robot_contacts(self) -> tuple[Contact, ...]:
        """Current robot↔environment contacts with their normal forces."""

    @abc.abstractmethod
    def T_world_frame(self, body: str) -> pin.SE3:
        """True pose of a named body of the world (e.g. `door_handle`, `l_gripper_tool_frame`)."""

    def judge_sample(self) -> tuple[float, float, float, float, float, float, float, float]:
        """What the judge reads every physics step, at once: the door's hinge [rad], handle
        [rad] and bolt [m], the base's x [m], y [m], yaw [rad], planar speed [m/s] and yaw
        rate [rad/s]. Backends may answer faster; the result must equal this one."""
        d = self.door()
        x, y, yaw = self.base_pose()
        vx, vy, wz = self.base_velocity()
        return d.hinge_angle, d.handle_angle, d.bolt, x, y, yaw, math.hypot(vx, vy), wz

    def frame_contact_peak(self) -> tuple[float, str]:
        """The largest per-robot-body sum of robot↔wall/frame normal forces now [N], and that body:
        every contact of one robot body with the wall or the frame counts, summed (many small
        contacts of one link are one push); (0.0, "") when there is none. Backends may answer
        faster (e.g. skip the sum when the physics reports no contact); the result must be this.
        """
        per_body: dict[str, float] = {}
        for c in self.robot_contacts():
            if c.kind in ("wall", "frame"):
                key = c.robot_body or c.robot_geom
                per_body[key] = per_body.get(key, 0.0) + c.force
        best, body = 0.0, ""
        for b, f in per_body.items():
            if f > best:
                best, body = f, b
        return best, body

    def handle_torque(self) -> float:
        """Torque the robot applies to the lever about its axis [N·m] (if measured)."""
        raise BackendError(f"{type(self).__name__} does not measure the handle torque")

    def hand_load(self, side: str) -> float:
        """Force on a wrist beyond the hand's own weight [N] (if measured)."""
        raise BackendError(f"{type(self).__name__} does not measure the hand's load")

    def leaf_contact_peak(self) -> tuple[float, str]:
        """The largest robot part↔leaf contact force now [N] and that part (if measured)."""
        raise BackendError(f"{type(self).__name__} does not measure the leaf's contacts")


class Backend(abc.ABC):
    """A simulated PR2 in a world with a door. See the module docstring for the two sides."""

    def __init__(self) -> None:
        self._hooks = StepHooks()
        self.commands_sent = 0  # every robot command counts (used to prove "no motion")
        self._owner: str | None = None
        self._truth_view: Callable[[GroundTruth], GroundTruth] | None = None

    # -- exclusive control -----------------------------------------------------------------
    def claim(self, owner: str) -> None:
        """Take exclusive control of the robot (the thesis' protocol: from STARTING to the end).

        Raises:
            BackendError: Someone else holds it (the message names them).
        """
        if self._owner is not None and self._owner != owner:
            raise BackendError(f"the robot is controlled by {self._owner!r}; {owner!r} must wait")
        self._owner = owner

    def release(self, owner: str) -> None:
        """Give control back (a no-op if `owner` does not hold it)."""
        if self._owner == owner:
            self._owner = None

    @property
    def owner(self) -> str | None:
        """Who holds exclusive control, if anyone."""
        return self._owner

    def guard_ground_truth(self, view: Callable[[GroundTruth], GroundTruth] | None) -> None:
        """Hand out the ground truth through `view` (the evaluation's guard), None to stop."""
        self._truth_view = view

    def _guarded(self, truth: GroundTruth) -> GroundTruth:
        return truth if self._truth_view is None else self._truth_view(truth)

    # -- lifecycle ------------------------------------------------------------------------
    @abc.abstractmethod
    def reset(
        self, start: tuple[float, float, float] = (-1.5, 0.0, 0.0), pose: str = "tucked"
    ) -> None:
        """Start an episode with the base at `start` (x, y, yaw in the doorway frame).

        Args:
            start: Start pose of `base_footprint` in the doorway frame [m, m, rad].
            pose: Named robot posture (`home` or `tucked`).
        """

    @property
    @abc.abstractmethod
    def time(self) -> float:
        """Simulation time [s]."""

    @property
    @abc.abstractmethod
    def timestep(self) -> float:
        """Physics time step [s]."""

    @abc.abstractmethod
    def step(self, n: int = 1) -> None:
        """Advance the physics by `n` steps, running the hooks around each."""

    def add_step_hook(
        self, before: StepHook | None = None, after: StepHook | None = None, every: int = 1
    ) -> None:
        """Register callables run before and/or after every physics step.

        Args:
            before: Run before every step.
            after: Run after every step, or after every `every`-th step counted from now
                (a backend may then step the steps in between without Python).
            every: Steps between two runs of `after` (>= 1), or 0: `after` runs after the
                next step and returns the steps until its next run each time (int >= 1).
        """
        self._hooks.add(before, after, every)

    def remove_step_hook(self, hook: StepHook) -> None:
        """Unregister a hook registered with `add_step_hook`."""
        self._hooks.remove(hook)

    def watch_truth(
        self, watcher: TruthWatcher, hand_load: Callable[[], bool] = lambda: False
    ) -> None:
        """Hand `watcher` the ground truth of every physics step (the judge's way in).

        Every step is seen, in order; a backend may hand over one `step` call's steps at once
        (`TruthSamples`, gathered in C). This default reads them through a step hook.

        Args:
            watcher: Called with the samples (evaluation only: it may read the ground truth).
            hand_load: Asked before the steps whether to measure the hands' loads.
        """

        def hook(b: Backend) -> None:
            watcher(samples_of(b.ground_truth, b.time, hand_load()))

        self.add_step_hook(after=hook)

    def flush_truth(self) -> None:  # noqa: B027 (a no-op unless the backend batches)
        """Hand the truth watchers every step taken so far (before reading what they kept)."""

    # -- base ------------------------------------------------------------------------------
    @abc.abstractmethod
    def set_base_velocity(self, vx: float, vy: float, wz: float) -> None:
        """Command the base velocity in `base_footprint` [m/s, m/s, rad/s].

        The command holds until replaced or for `base_command_timeout` seconds.
        """

    @abc.abstractmethod
    def odometry(self) -> Odometry:
        """Pose and velocity of `base_footprint` in `odom_combined` (with the noise model)."""

    # -- joints ----------------------------------------------------------------------------
    @property
    @abc.abstractmethod
    def joint_names(self) -> tuple[str, ...]:
        """The robot's joints (torso, head, arms, grippers); the base is in `odometry`."""

    @abc.abstractmethod
    def joint_state(self) -> JointState:
        """Positions, velocities and efforts of `joint_names`."""

    @abc.abstractmethod
    def set_joint_targets(self, targets: Mapping[str, float]) -> None:
        """Set position targets [rad or m] of named joints (cancels their trajectory)."""

    @abc.abstractmethod
    def set_joint_trajectory(
        self, names: Sequence[str], times: Sequence[float], positions: np.ndarray
    ) -> None:
        """Follow a trajectory: `positions[i]` at `times[i]` seconds from now (linear between).

        Args:
            names: Joint names (k of them).
            times: Increasing times from now [s], n of them.
            positions: (n, k) joint positions.
        """

    @abc.abstractmethod
    def trajectory_done(self, names: Sequence[str] | None = None) -> bool:
        """Whether the trajectories of `names` (default all) have reached their last sample."""

    # -- gripper, head, sensors ------------------------------------------------------------
    @abc.abstractmethod
    def set_gripper(self, side: Side, gap: float, effort: float = 50.0) -> None:
        """Command a gripper to a fingertip gap [m] with a maximum squeeze per finger [N].

        A gap below 0 squeezes whatever is between the fingers with `effort`.
        """

    @abc.abstractmethod
    def gripper_state(self, side: Side) -> GripperState:
        """The gripper's opening, effort and fingertip contact forces."""

    @abc.abstractmethod
    def set_head(self, pan: float, tilt: float) -> None:
        """Point the head: pan [rad] (left positive) and tilt [rad] (down positive)."""

    @abc.abstractmethod
    def wrist_wrench(self, side: Side) -> Wrench:
        """Force/torque between wrist and palm, in the palm frame."""

    # -- evaluation and pictures -----------------------------------------------------------
    @property
    @abc.abstractmethod
    def ground_truth(self) -> GroundTruth:
        """The evaluation-only side (see `GroundTruth`)."""

    @abc.abstractmethod
    def render(
        self, camera: str = "overview", width: int = 640, height: int = 480, pretty: bool = False
    ) -> np.ndarray:
        """An RGB image (height, width, 3) uint8 from a named camera (`pretty`: with shadows
        and reflections)."""
