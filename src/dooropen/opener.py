"""The door-opening state machine: the thesis' protocol and sequence on any `Backend`.

The machine receives a door description (the thesis' `Doors` message) and the door frames in a
`FrameTree`, answers `BAD_INFO` or `STARTING`, then runs the sequence of the thesis (chapter
4.2): prepare the arms, drive to the optimal pose in front of the door, pre-grasp, grasp, turn
the handle along a circle, push the door, release, put the arm in front, drive through; and
answers `SUCCESS` or `FAILURE` with the state and a specific reason.

Every state's action is a method of the same name; its outcome (`done`, `retry`, `fail`) is a
trigger of the transition table `TRANSITIONS`, which reads as the protocol. Every state has a
deadline in simulation time and retries are bounded. The machine reads only the robot side of
the backend (odometry, joints, gripper, wrist) and the frame tree: never the ground truth.
"""

from __future__ import annotations

import enum
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pinocchio as pin
from transitions import Machine

from dooropen.arm import MotionResult, execute
from dooropen.backend.base import Backend, Side
from dooropen.collision import CollisionWorld, door_obstacles
from dooropen.driving import FAST, THESIS, BaseDriver, DriveProfile
from dooropen.exceptions import DoorOpenError, InvalidSpecError
from dooropen.frames import FrameTree
from dooropen.ik import UnreachableError, solve_ik
from dooropen.kinematics import TOOL_FRAMES, TUCK_RIGHT, Configuration, RobotModel
from dooropen.messages import (
    DoorDescription,
    LatchState,
    Progress,
    ProgressLog,
    ProgressStatus,
    PushPull,
    RotDir,
)
from dooropen.planning import ArmPlanner, JointPath, PlanningError, time_parameterize

__all__ = ["TRANSITIONS", "DoorOpener", "OpenerConfig", "OpenerResult", "State", "StateRecord"]

log = logging.getLogger(__name__)

ODOM, BASE = "odom_combined", "base_footprint"
REQUIRED_FRAMES = ("ar_code", "doors", "handle_axis", "handle_grip")
LEFT_IDLE = np.array([0.05, 0.0, 0.0, -1.6, 0.0, -0.4, 0.0])
MIRROR = np.array([-1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0])  # left <-> right arm joint values
ARM_LINKS = ("upper_arm", "elbow_flex", "forearm_roll", "forearm", "wrist_flex", "wrist_roll")


class State(enum.Enum):
    """States of the door-opening machine (the thesis' Figure 4.2, plus the protocol's ends)."""

    IDLE = "idle"
    VALIDATING = "validating"
    PREPARING = "preparing"
    APPROACHING = "approaching"
    PREGRASPING = "pregrasping"
    GRASPING = "grasping"
    TURNING_HANDLE = "turning_handle"
    PUSHING_DOOR = "pushing_door"
    RELEASING = "releasing"
    ARM_FORWARD = "arm_forward"
    DRIVING_THROUGH = "driving_through"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    REJECTED = "rejected"


S = State
SEQUENCE = (
    S.PREPARING,
    S.APPROACHING,
    S.PREGRASPING,
    S.GRASPING,
    S.TURNING_HANDLE,
    S.PUSHING_DOOR,
    S.RELEASING,
    S.ARM_FORWARD,
    S.DRIVING_THROUGH,
)

#: The protocol as a transition table: (trigger, source, destination).
TRANSITIONS: tuple[tuple[str, Any, State], ...] = (
    ("receive", S.IDLE, S.VALIDATING),
    ("invalid", S.VALIDATING, S.REJECTED),  # -> BAD_INFO, nothing moved
    ("valid", S.VALIDATING, S.PREPARING),  # -> STARTING
    ("done", S.PREPARING, S.APPROACHING),
    ("done", S.APPROACHING, S.PREGRASPING),
    ("done", S.PREGRASPING, S.GRASPING),
    ("done", S.GRASPING, S.TURNING_HANDLE),
    ("retry", S.GRASPING, S.PREGRASPING),  # fingers closed on nothing: back off, try again
    ("done", S.TURNING_HANDLE, S.PUSHING_DOOR),
    ("done", S.PUSHING_DOOR, S.RELEASING),
    ("done", S.RELEASING, S.ARM_FORWARD),
    ("done", S.ARM_FORWARD, S.DRIVING_THROUGH),
    ("done", S.DRIVING_THROUGH, S.SUCCEEDED),  # -> SUCCESS
    ("fail", list(SEQUENCE), S.FAILED),  # -> FAILURE with the state and the reason
)
TERMINAL = (S.SUCCEEDED, S.FAILED, S.REJECTED)


@dataclass(frozen=True)
class OpenerConfig:
    """Parameters of the opening sequence.

    Attributes:
        drive: Base driving profile (`THESIS`: 0.15 m/s, 0.75 rad/s; `FAST`: 0.5 m/s).
        arm_speed: Share of the URDF joint velocity limits used by free arm motions.
        arm_acc: Joint acceleration limit of arm motions [rad/s²].
        contact_time: Duration of each contact motion (approach, turn, push) [s].
        settle: Time given to the servos after each arm motion [s].
        reach: Distance along the door normal from the base to the handle's grip at the
            optimal pose [m].
        staging: The base faces the door this far behind the optimal pose, then drives
            straight to it [m] (below the driver's 0.5 m omnidirectional radius).
        pregrasp_distance: Pre-grasp stand-off before the handle [m] (thesis: about 0.2).
        push_angle: Door angle the hand pushes it open to before letting go [rad]; the arm in
            front and the base push it the rest of the way.
        min_push_fraction: Shortest feasible share of that push accepted (the door only has
            to be clear of the latch).
        drive_past: How far past the `doors` frame the base drives [m].
        drive_overlap: Share of the arm's move to the front during which the base already
            drives through (0: one after the other, as the thesis).
        through_tolerance: Driving through ends well if it stops this close to its goal [m]
            (the open leaf's lever may brush the base at the end).
        gripper_effort: Squeeze on the handle per fingertip [N].
        max_retries: Grasp attempts after the first.
        deadlines: Longest simulation time per state [s].
    """

    drive: DriveProfile = THESIS
    arm_speed: float = 0.8
    arm_acc: float = 5.0
    contact_time: float = 1.0
    settle: float = 0.08
    reach: float = 0.68
    staging: float = 0.45
    pregrasp_distance: float = 0.2
    push_angle: float = 0.12
    min_push_fraction: float = 0.5
    drive_past: float = 0.62
    through_tolerance: float = 0.03
    drive_overlap: float = 0.5
    gripper_effort: float = 60.0
    max_retries: int = 1
    deadlines: dict[State, float] = field(
        default_factory=lambda: {
            S.PREPARING: 15.0,
            S.APPROACHING: 90.0,
            S.PREGRASPING: 10.0,
            S.GRASPING: 8.0,
            S.TURNING_HANDLE: 6.0,
            S.PUSHING_DOOR: 6.0,
            S.RELEASING: 8.0,
            S.ARM_FORWARD: 10.0,
            S.DRIVING_THROUGH: 40.0,
        }
    )

    def __post_init__(self) -> None:
        problems = []
        for name in (
            "arm_acc",
            "contact_time",
            "reach",
            "pregrasp_distance",
            "push_angle",
            "drive_past",
            "gripper_effort",
        ):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                problems.append(f"{name} must be a finite number > 0, got {v!r}")
        for name in ("arm_speed", "min_push_fraction"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and 0 < v <= 1):
                problems.append(f"{name} must be in (0, 1], got {v!r}")
        for name in ("settle", "staging", "through_tolerance"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                problems.append(f"{name} must be a finite number >= 0, got {v!r}")
        if not 0 <= self.drive_overlap < 1:
            problems.append(f"drive_overlap must be in [0, 1), got {self.drive_overlap!r}")
        if not (isinstance(self.max_retries, int) and 0 <= self.max_retries <= 5):
            problems.append(f"max_retries must be an int in [0, 5], got {self.max_retries!r}")
        missing = [st.value for st in SEQUENCE if st not in self.deadlines]
        if missing:
            problems.append(f"deadlines missing for {missing}")
        bad = [k.value for k, v in self.deadlines.items() if not (math.isfinite(v) and v > 0)]
        if bad:
            problems.append(f"deadlines must be finite and > 0 s: {bad}")
        if problems:
            raise InvalidSpecError(problems)

    @classmethod
    def for_profile(cls, name: str) -> OpenerConfig:
        """The configuration of a named profile, `thesis` or `fast`."""
        if name == "thesis":
            return cls()
        if name == "fast":
            return cls(drive=FAST, arm_speed=1.0, arm_acc=6.0, contact_time=0.7)
        raise InvalidSpecError([f"unknown profile {name!r}; available: ['fast', 'thesis']"])


@dataclass(frozen=True)
class StateRecord:
    """When a state was entered and left [s, simulation time]."""

    name: str
    t_start: float
    t_end: float


@dataclass(frozen=True)
class OpenerResult:
    """What the machine reported.

    Attributes:
        status: The last protocol message's status.
        reason: Why it failed or was rejected ("" on success).
        failed_state: The state in which it failed ("" otherwise).
        progress: Every protocol message with its simulation time.
        states: Every state passed, with its times.
        retries: Retries used.
        t_optimal_pose: Simulation time at which the base stood at the optimal pose [s].
    """

    status: ProgressStatus
    reason: str
    failed_state: str
    progress: tuple[Progress, ...]
    states: tuple[StateRecord, ...]
    retries: int
    t_optimal_pose: float | None


class _CheckError(DoorOpenError):
    """A state's check failed: ends the episode in FAILURE with this reason."""


class DoorOpener:
    """The door-opening state machine.

    Args:
        backend: The robot (only its robot side is used).
        tree: The frame tree the detector published the door frames into.
        config: Parameters of the sequence.
        on_progress: Called with each protocol message (`Progress`).
        on_state: Called with each state entered (`State`, simulation time).
        robot: A kinematic model to share (built if None).
    """

    def __init__(
        self,
        backend: Backend,
        tree: FrameTree,
        config: OpenerConfig | None = None,
        *,
        on_progress: Callable[[Progress], None] | None = None,
        on_state: Callable[[State, float], None] | None = None,
        robot: RobotModel | None = None,
    ) -> None:
        self.backend = backend
        self.tree = tree
        self.config = config or OpenerConfig()
        self.progress = ProgressLog(callback=on_progress)
        self._on_state = on_state
        self.robot = robot or RobotModel()
        self.world = CollisionWorld(self.robot)
        self.driver = BaseDriver(backend, tree, self.config.drive)
        self.state: State = S.IDLE
        self.trigger: Callable[[str], bool]  # added by the Machine
        self.machine = Machine(
            model=self,
            states=State,
            initial=S.IDLE,
            transitions=[list(t) for t in TRANSITIONS],
            auto_transitions=False,
            model_attribute="state",
            after_state_change="_entered",
        )
        self._records: list[StateRecord] = []
        self._retries = 0
        self._last_retry_reason = ""
        self._t_optimal: float | None = None
        self._desc: DoorDescription | None = None
        self._side: Side = "left"
        self._door_angle = 0.0
        self._handle_angle = 0.0
        self._flip = False
        self._arm_goal: tuple[tuple[str, ...], np.ndarray] = ((), np.zeros(0))
        self._rng = np.random.default_rng(0)

    # -- protocol -----------------------------------------------------------------------------
    def _emit(self, status: ProgressStatus, reason: str = "") -> None:
        msg = Progress(status, self.backend.time, reason, self.state.value)
        self.progress.append(msg)
        log.info("%s %s", status.value, reason)

    def _entered(self) -> None:
        now = self.backend.time
        if self._on_state is not None:
            self._on_state(self.state, now)

    def run(self, description: DoorDescription) -> OpenerResult:
        """Open the door described by `description` (blocking, on simulation time).

        Returns:
            What the machine reported; the last progress message is SUCCESS, FAILURE or
            BAD_INFO.
        """
        if self.state is not S.IDLE:
            raise DoorOpenError(
                f"the machine already ran (state {self.state.value}); make a new one"
            )
        self._desc = description
        self.trigger("receive")
        problems = self._validate(description)
        t0 = self.backend.time
        if problems:
            self._emit(ProgressStatus.BAD_INFO, "; ".join(problems))
            self._records.append(StateRecord(S.VALIDATING.value, t0, t0))
            self.trigger("invalid")
            return self._result("; ".join(problems), S.VALIDATING.value, ProgressStatus.BAD_INFO)
        self._records.append(StateRecord(S.VALIDATING.value, t0, t0))
        owner = f"DoorOpener@{id(self):x}"
        self.backend.claim(owner)  # exclusive control from STARTING to SUCCESS/FAILURE
        self._emit(ProgressStatus.STARTING)
        self.trigger("valid")
        reason, failed = "", ""
        try:
            while self.state not in TERMINAL:
                reason, failed = self._step(reason, failed)
        except Exception as exc:  # a bug: still answer the protocol, then let it surface
            self._emit(ProgressStatus.FAILURE, f"{self.state.value}: internal error: {exc!r}")
            raise
        finally:
            self.backend.release(owner)
        if self.state is S.SUCCEEDED:
            self._emit(ProgressStatus.SUCCESS)
            return self._result("", "", ProgressStatus.SUCCESS)
        self._emit(ProgressStatus.FAILURE, f"{failed}: {reason}")
        return self._result(reason, failed, ProgressStatus.FAILURE)

    def _step(self, reason: str, failed: str) -> tuple[str, str]:
        """Run the current state's action under its deadline and fire its outcome."""
        state = self.state
        t_enter = self.backend.time
        deadline = t_enter + self.config.deadlines[state]
        try:
            outcome = getattr(self, f"_do_{state.value}")(deadline)
            if self.backend.time > deadline + 1e-9:
                raise _CheckError(f"deadline of {self.config.deadlines[state]:.1f} s passed")
        except _CheckError as exc:
            outcome, reason, failed = "fail", str(exc), state.value
        except DoorOpenError as exc:  # planning, IK, frames, driving, backend: a named failure
            outcome, reason, failed = "fail", f"{type(exc).__name__}: {exc}", state.value
        self._records.append(StateRecord(state.value, t_enter, self.backend.time))
        if outcome == "retry":
            if self._retries >= self.config.max_retries:
                outcome, failed = "fail", state.value
                reason = f"{self._last_retry_reason} (after {self._retries} retries)"
            else:
                self._retries += 1
                log.info("retry %d: %s", self._retries, self._last_retry_reason)
        self.trigger(outcome)
        return reason, failed

    def _result(self, reason: str, failed: str, status: ProgressStatus) -> OpenerResult:
        return OpenerResult(
            status,
            reason,
            failed,
            tuple(self.progress),
            tuple(self._records),
            self._retries,
            self._t_optimal,
        )

    def _validate(self, d: DoorDescription) -> list[str]:
        problems = (
            d.validate()
            if isinstance(d, DoorDescription)
            else [f"expected a DoorDescription, got {type(d).__name__}"]
        )
        for f in REQUIRED_FRAMES:
            if not self.tree.can_transform(ODOM, f):
                problems.append(f"frame {f!r} is not in the frame tree (connected to {ODOM!r})")
        return problems

    # -- helpers ------------------------------------------------------------------------------
    @property
    def description(self) -> DoorDescription:
        assert self._desc is not None
        return self._desc

    def _publish_odometry(self) -> None:
        o = self.backend.odometry()
        self.tree.set_transform(ODOM, BASE, o.T_odom_base, o.stamp)

    def _T_base(self, frame: str) -> pin.SE3:
        self._publish_odometry()
        return self.tree.lookup_transform(BASE, frame)

    def _q_full(self) -> np.ndarray:
        js = self.backend.joint_state()
        return self.robot.joint_vector(dict(zip(js.names, js.position.tolist(), strict=True)))

    @property
    def _group(self) -> str:
        return f"{self._side}_arm"

    @property
    def _tool(self) -> str:
        return TOOL_FRAMES[self._group]

    def _hinge_right(self) -> bool:
        d = self.description
        return (d.rot_dir is RotDir.CLOCKWISE) == (d.push_pull is PushPull.PUSH)

    def _refresh_world(self) -> None:
        """Rebuild the planning world in base_footprint from the frames (the base moved)."""
        T_bd = self._T_base("doors")
        T_dh = self.tree.lookup_transform("doors", "handle_axis")
        if self._handle_angle:  # the lever as the hand holds it (turned about handle_axis x)
            T_dh = T_dh * pin.SE3(
                pin.AngleAxis(self._handle_angle, np.array([1.0, 0, 0])).matrix(), np.zeros(3)
            )
        grip = float(self.tree.lookup_transform("handle_axis", "handle_grip").translation[1])
        self.world.set_obstacles(
            door_obstacles(T_bd, self.description, T_dh, grip, door_angle=self._door_angle)
        )

    def _planner(self) -> ArmPlanner:
        return ArmPlanner(self.robot, self.world, self._group)

    def _run_path(
        self,
        path: JointPath,
        deadline: float,
        *,
        duration: float | None = None,
        tolerance: float = 0.05,
    ) -> MotionResult:
        cfg = self.config
        traj = time_parameterize(
            path,
            self.robot,
            vel_scale=cfg.arm_speed,
            acc_limit=cfg.arm_acc,
            min_duration=duration or 0.0,
        )
        return execute(
            self.backend,
            traj,
            deadline=deadline,
            tolerance=tolerance,
            settle=cfg.settle,
            on_chunk=self._publish_odometry,
        )

    def _plan_pose(self, T: pin.SE3, seed: np.ndarray | None = None) -> JointPath:
        """Plan to a tool pose: IK seeded from the current arm (or `seed`), then a joint goal;
        if that fails, OMPL with a goal region of IK samples."""
        q = self._q_full()
        planner = self._planner()
        try:
            r = solve_ik(
                self.robot,
                self._group,
                None,
                T,
                q if seed is None else self.robot.with_group(q, self._group, seed),
                rng=self._rng,
            )
            return planner.plan_to_joints(q, np.asarray(r.q))
        except (UnreachableError, PlanningError) as exc:
            log.info("joint goal from IK failed (%s); planning to the pose", exc)
            return planner.plan_to_pose(q, T, rng=self._rng)

    def _tool_pose_measured(self) -> pin.SE3:
        conf = Configuration(self.robot, self._q_full())
        return conf.T_base_frame(self._tool)

    def _grasp_pose(self, offset: float) -> pin.SE3:
        """Tool pose on the grip point (offset along the approach axis) in base_footprint.

        The tool's x (finger direction) points into the door, its y (closing direction) is
        vertical (up, or down when `_flip`), so the fingers close on the lever from above and
        below.
        """
        T_bd = self._T_base("doors")
        p = self._T_base("handle_grip").translation
        x = T_bd.rotation[:, 0]
        y = T_bd.rotation[:, 2] * (-1.0 if self._flip else 1.0)
        R = np.column_stack([x, y, np.cross(x, y)])
        # The lever's bar sits 4 mm inside the pads' centre (tool x from -9 to +18 mm).
        return pin.SE3(R, p + (offset - 0.004) * x)

    def _look_at(self, point_base: np.ndarray) -> None:
        conf = Configuration(self.robot, self._q_full())
        h = conf.T_base_frame("head_tilt_link").translation
        d = point_base - h
        pan = math.atan2(d[1], d[0])
        tilt = math.atan2(-d[2], math.hypot(d[0], d[1]))
        self.backend.set_head(pan, tilt)

    def _check_motion(self, res: MotionResult, what: str) -> None:
        if not res.reached:
            raise _CheckError(
                f"{what}: arm did not get there ({res.reason}, "
                f"joint error {res.max_final_error:.3f} rad)"
            )

    # -- states ---------------------------------------------------------------------------------
    def _do_preparing(self, deadline: float) -> str:
        d = self.description
        unsupported = []
        if d.push_pull is PushPull.PULL:
            unsupported.append("pull door")
        if d.latch_state is LatchState.LOCKED:
            unsupported.append("locked door")
        if d.latch_state is LatchState.UNLATCHED:
            unsupported.append("unlatched door (no handle to turn)")
        if unsupported:
            raise _CheckError("unsupported: " + ", ".join(unsupported))
        self._side = "left" if self._hinge_right() else "right"
        other: Side = "right" if self._side == "left" else "left"
        self.backend.set_gripper(self._side, 0.08, self.config.gripper_effort)
        self._look_at(self._T_base("handle_grip").translation)
        self._refresh_world()
        # The other arm tucked (a joint goal), then the working arm to its ready pose.
        q = self._q_full()
        goal = idle_tuck(self.robot, other)
        path = ArmPlanner(self.robot, self.world, f"{other}_arm").plan_to_joints(q, goal)
        self._check_motion(self._run_path(path, deadline), "tucking the other arm")
        s = 1.0 if self._side == "left" else -1.0
        x = np.array([1.0, 0.0, 0.0])
        y = np.array([0.0, 0.0, 1.0])
        T_ready = pin.SE3(np.column_stack([x, y, np.cross(x, y)]), np.array([0.45, 0.3 * s, 1.0]))
        seed = np.array([0.4, 0.1, 0.0, -1.6, 0.0, -0.6, 1.57]) * (1.0 if s > 0 else MIRROR)
        path = self._plan_pose(T_ready, seed)
        self._check_motion(self._run_path(path, deadline), "working arm to its ready pose")
        return "done"

    def _do_approaching(self, deadline: float) -> str:
        d = self.description
        grip = self.tree.lookup_transform("doors", "handle_grip").translation
        centre_y = (1.0 if self._hinge_right() else -1.0) * d.width / 2
        x = float(grip[0]) - self.config.reach
        # Face the door at a staging pose `staging` metres back, so that no turn sweeps the
        # arm near the door; then the last stretch is straight (omnidirectional, no turning).
        for x_goal in (x - self.config.staging, x):
            res = self.driver.go_to_pose(
                x_goal, centre_y, 0.0, frame="doors", deadline=deadline - self.backend.time
            )
            if not res.reached:
                break
        if not res.reached:
            raise _CheckError(
                f"did not reach the optimal pose ({res.reason}, {res.position_error:.3f} m)"
            )
        self._t_optimal = self.backend.time
        self._look_at(self._T_base("handle_grip").translation)
        self._refresh_world()
        return "done"

    def _do_pregrasping(self, deadline: float) -> str:
        self.backend.set_gripper(self._side, 0.08, self.config.gripper_effort)
        path = None
        for flip in (False, True):  # the wrist upright, or rolled half a turn
            self._flip = flip
            try:
                path = self._plan_pose(self._grasp_pose(-self.config.pregrasp_distance))
                break
            except PlanningError as exc:
                if flip:
                    raise
                log.info("pre-grasp with the wrist upright failed (%s); trying it rolled", exc)
        assert path is not None
        self._check_motion(self._run_path(path, deadline), "pre-grasp")
        return "done"

    def _do_grasping(self, deadline: float) -> str:
        planner = self._planner()
        touch = CollisionWorld.GRIPPER_LINKS[self._side]
        with self.world.allowed(touch, ["door_lever"]):
            line = planner.cartesian_line(self._q_full(), self._grasp_pose(0.0))
        if line.fraction < 0.999:
            raise _CheckError(
                f"approach to the handle blocked at {line.fraction:.0%} ({line.reason})"
            )
        self._check_motion(
            self._run_path(line.path, deadline, duration=self.config.contact_time, tolerance=0.08),
            "approach to the handle",
        )
        self.backend.set_gripper(self._side, -0.01, self.config.gripper_effort)
        t_end = min(deadline, self.backend.time + 0.4)
        while self.backend.time < t_end:
            self.backend.step(10)
        gs = self.backend.gripper_state(self._side)
        if not (gs.in_contact and 0.008 < gs.gap < 0.045):
            self._last_retry_reason = (
                f"grasp: the fingers closed on nothing (gap {gs.gap * 1000:.1f} mm, "
                f"pad forces {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
            )
            self.backend.set_gripper(self._side, 0.08, self.config.gripper_effort)
            back = self._grasp_pose(-self.config.pregrasp_distance)
            retreat = self._planner().cartesian_line(self._q_full(), back, check_collisions=False)
            self._run_path(retreat.path, deadline, duration=self.config.contact_time)
            return "retry"
        return "done"

    def _holding(self, what: str) -> None:
        gs = self.backend.gripper_state(self._side)
        if not gs.in_contact:
            raise _CheckError(
                f"{what}: lost the handle "
                f"(pad forces {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
            )

    def _arm_links(self) -> list[str]:
        p = self._side[0]
        return [f"{p}_{n}_link" for n in ARM_LINKS] + list(CollisionWorld.GRIPPER_LINKS[self._side])

    def _arc_and_check(
        self,
        axis_point: np.ndarray,
        axis_dir: np.ndarray,
        angle: float,
        deadline: float,
        what: str,
        allow: list[str],
        tol: float,
        whole_arm: bool = False,
        min_fraction: float = 0.999,
    ) -> float:
        """Follow an arc with the hand and check from the joints that the hand got there.

        With `whole_arm`, the whole arm may touch the allowed obstacles: while the hand moves
        the door, the planning world's leaf and lever (static, at their state before the
        motion) travel with the hand, like an attached object.
        """
        planner = self._planner()
        touch = self._arm_links() if whole_arm else CollisionWorld.GRIPPER_LINKS[self._side]
        with self.world.allowed(touch, allow):
            arc = planner.cartesian_arc(self._q_full(), axis_point, axis_dir, angle)
        if arc.fraction < min_fraction:
            raise _CheckError(f"{what}: arc only {arc.fraction:.0%} feasible ({arc.reason})")
        goal_q = self.robot.with_group(self._q_full(), self._group, arc.path.positions[-1])
        T_goal = Configuration(self.robot, goal_q).T_base_frame(self._tool)
        self._run_path(arc.path, deadline, duration=self.config.contact_time, tolerance=math.inf)
        err = float(np.linalg.norm(self._tool_pose_measured().translation - T_goal.translation))
        if err > tol:
            raise _CheckError(f"{what}: the hand is {err * 100:.1f} cm short of the arc's end")
        return arc.fraction * angle

    def _do_turning_handle(self, deadline: float) -> str:
        T_ax = self._T_base("handle_axis")
        self._arc_and_check(
            T_ax.translation,
            T_ax.rotation[:, 0],
            self.description.handle_rot_angle,
            deadline,
            "turning the handle (locked or stuck?)",
            ["door_lever"],
            0.035,  # perception errors of the handle axis make the hand fight the lever a little
        )
        self._holding("turning the handle")
        self._handle_angle = self.description.handle_rot_angle
        self._refresh_world()
        return "done"

    def _hinge_axis(self) -> tuple[np.ndarray, np.ndarray]:
        T_bd = self._T_base("doors")
        sign = -1.0 if self.description.rot_dir is RotDir.CLOCKWISE else 1.0
        return T_bd.translation, sign * T_bd.rotation[:, 2]

    def _do_pushing_door(self, deadline: float) -> str:
        p, axis = self._hinge_axis()
        self._door_angle = self._arc_and_check(
            p,
            axis,
            self.config.push_angle,
            deadline,
            "pushing the door (still latched?)",
            ["door_lever", "door_leaf"],
            0.03,
            whole_arm=True,
            min_fraction=self.config.min_push_fraction,
        )
        self._holding("pushing the door")
        return "done"

    def _do_releasing(self, deadline: float) -> str:
        p, axis = self._hinge_axis()
        R = pin.AngleAxis(self._door_angle, axis).matrix()
        T_ax = self._T_base("handle_axis")
        ax_point = p + R @ (T_ax.translation - p)
        ax_dir = R @ T_ax.rotation[:, 0]
        touch = self._arm_links()
        self._refresh_world()
        with self.world.allowed(touch, ["door_lever", "door_leaf"]):
            arc = self._planner().cartesian_arc(
                self._q_full(), ax_point, ax_dir, -self.description.handle_rot_angle
            )
        self._run_path(arc.path, deadline, duration=self.config.contact_time, tolerance=math.inf)
        self._handle_angle = 0.0
        self._refresh_world()
        self.backend.set_gripper(self._side, 0.08, self.config.gripper_effort)
        t_end = min(deadline, self.backend.time + 0.25)
        while self.backend.time < t_end:
            self.backend.step(10)
        T = self._tool_pose_measured()
        back = pin.SE3(T.rotation, T.translation - 0.12 * T.rotation[:, 0])
        with self.world.allowed(touch, ["door_lever", "door_leaf"]):
            line = self._planner().cartesian_line(self._q_full(), back)
        self._run_path(
            line.path, deadline, duration=0.6 * self.config.contact_time, tolerance=math.inf
        )
        if self.backend.gripper_state(self._side).in_contact:
            raise _CheckError("could not let go of the handle")
        return "done"

    def _do_arm_forward(self, deadline: float) -> str:
        # A joint goal that keeps the whole arm inside the base's width, the hand about 0.85 m
        # in front at 0.9 m: it pushes the leaf as the base drives (an IK pose goal let the
        # elbow stick out sideways into the jamb).
        s = 1.0 if self._side == "left" else -1.0
        goal = np.array([-0.05 * s, 0.25, 0.0, -0.5, 0.0, -0.5, 0.0])
        self._refresh_world()
        with self.world.allowed(self._arm_links(), ["door_leaf", "door_lever"]):
            path = self._planner().plan_to_joints(self._q_full(), goal)
        cfg = self.config
        traj = time_parameterize(path, self.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
        # The base starts driving once the arm is `drive_overlap` of the way: both move at once
        # (the arm's servos follow the trajectory while the driver steps the simulation).
        self.backend.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
        lead = self.backend.time + (1.0 - cfg.drive_overlap) * traj.duration
        while self.backend.time < min(lead, deadline):
            self.backend.step(10)
        self._arm_goal = (traj.names, traj.positions[-1])
        return "done"

    def _do_driving_through(self, deadline: float) -> str:
        d = self.description
        centre_y = (1.0 if self._hinge_right() else -1.0) * d.width / 2
        # Position only: the base already faces the doorway; a final heading fight against the
        # swinging leaf would only cost time.
        res = self.driver.drive_to_target(
            (self.config.drive_past, centre_y), frame="doors", deadline=deadline - self.backend.time
        )
        names, goal = self._arm_goal
        err = float(np.max(np.abs(self.backend.joint_state().positions(names) - goal)))
        if not self.backend.trajectory_done(list(names)) or err > 0.3:
            raise _CheckError(f"the arm did not come forward (joint error {err:.2f} rad)")
        if not res.reached and res.position_error > self.config.through_tolerance:
            raise _CheckError(
                f"blocked while driving through ({res.reason}, {res.position_error:.2f} m short)"
            )
        return "done"


def idle_tuck(robot: RobotModel, side: Side) -> np.ndarray:
    """Joint goal of the idle arm.

    The right arm takes the SRDF's tuck. The SRDF's left tuck crosses under the right arm and
    puts the left hand under the right shoulder, in the way of a working right arm; an idle
    left arm is instead folded up in front of its own shoulder, within the base's width.
    """
    if side == "right":
        return np.array([TUCK_RIGHT[n] for n in robot.groups["right_arm"]])
    return LEFT_IDLE.copy()
