"""What every step of every door strategy works with: the robot, the frames and their helpers.

`OpenerContext` holds the robot side of the backend, the frame tree, the kinematic model, the
planning world and the base driver, plus what the machine believes about the door as it goes
(the door and handle angles it set, the working arm). Its helpers are the plumbing the steps
share: frame lookups in `base_footprint`, planning and executing arm paths, arcs checked from
the encoders, and the planning world rebuilt after the base moved. It reads only the robot
side of the backend and the frame tree, never the ground truth.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np
import pinocchio as pin

from dooropen.arm import MotionResult, execute
from dooropen.backend.base import Backend, Side
from dooropen.collision import CollisionWorld, door_obstacles
from dooropen.driving import BaseDriver
from dooropen.frames import FrameTree
from dooropen.ik import UnreachableError, solve_ik
from dooropen.kinematics import TOOL_FRAMES, Configuration, RobotModel
from dooropen.messages import DoorDescription, PushPull, RotDir
from dooropen.opener.config import CheckError, OpenerConfig
from dooropen.planning import (
    ArmPlanner,
    JointPath,
    PlanningError,
    Trajectory,
    time_parameterize,
)

__all__ = ["ARM_LINKS", "BASE", "ODOM", "OpenerContext", "Perception"]

log = logging.getLogger(__name__)

ODOM, BASE = "odom_combined", "base_footprint"
MIN_GRIP_OFFSET = 0.005  # [m]
ARM_LINKS = ("upper_arm", "elbow_flex", "forearm_roll", "forearm", "wrist_flex", "wrist_roll")
#: Attempts of a planning query, each with the next seed: a sampling planner that found no
#: path within its budget may find one with other samples (MoveIt's planning attempts). A
#: start or goal in collision is not tried again.
PLAN_ATTEMPTS = 3
_NOT_AGAIN = ("INVALID_START", "INVALID_GOAL", "CRASH")


class _Attempts(ArmPlanner):
    """An `ArmPlanner` whose joint and pose queries get `PLAN_ATTEMPTS` seeds (counted)."""

    def plan_to_joints(self, *args: Any, **kwargs: Any) -> JointPath:
        return self._attempts(ArmPlanner.plan_to_joints, args, kwargs)

    def plan_to_pose(self, *args: Any, **kwargs: Any) -> JointPath:
        return self._attempts(ArmPlanner.plan_to_pose, args, kwargs)

    def _attempts(self, query: Callable[..., JointPath], args: Any, kwargs: Any) -> JointPath:
        seed = self.seed
        try:
            for k in range(PLAN_ATTEMPTS):
                self.seed = seed + k
                try:
                    return query(self, *args, **kwargs)
                except PlanningError as exc:
                    if exc.status in _NOT_AGAIN or k == PLAN_ATTEMPTS - 1:
                        raise
                    log.info("planning attempt %d of %d failed (%s)", k + 1, PLAN_ATTEMPTS, exc)
        finally:
            self.seed = seed
        raise AssertionError("unreachable")  # pragma: no cover


class Perception(Protocol):
    """What the machine can ask perception: look now, update the door frames if seen."""

    def look(self, tree: FrameTree, odom_to_base: pin.SE3 | None = None) -> Any:
        """Look at the door, placing it in odom by `odom_to_base` (the robot's belief
        `T_odom_base`); the result's `visible` says whether it was seen."""


class Rolling(Protocol):
    """The base rolling on while the arm moves (`letting_go.Rolling`): steps keep it going."""

    def step(self, t: float, speed_up: tuple[float, float] | None = None) -> None:
        """Command the base toward its reference at time `t` [s] (speeding up to (speed
        [m/s], acceleration [m/s²]) if given)."""

    def brake(self) -> bool:
        """One rate-limited step toward standstill; True once stopped."""


class OpenerContext:
    """The robot, the door frames and the machine's beliefs, shared by every step.

    Args:
        backend: The robot (only its robot side is used).
        tree: The frame tree the detector published the door frames into.
        config: Parameters of the sequence.
        robot: The kinematic model.
        perception: Looks again at the door on the way (None: live on the first look).
    """

    def __init__(
        self,
        backend: Backend,
        tree: FrameTree,
        config: OpenerConfig,
        robot: RobotModel,
        perception: Perception | None = None,
    ) -> None:
        self.backend = backend
        self.perception = perception
        self.looks = 0
        self.tree = tree
        self.config = config
        self.robot = robot
        self.world = CollisionWorld(robot)
        self.driver = BaseDriver(backend, tree, config.drive)
        self.desc: DoorDescription | None = None
        self.side: Side = "left"
        self.door_angle = 0.0  # the door angle the machine believes it set [rad]
        self.handle_angle = 0.0  # the handle angle the hand holds it at [rad]
        self.flip = False  # the wrist rolled half a turn for the grasp
        self.arm_goal: tuple[tuple[str, ...], np.ndarray] = ((), np.zeros(0))
        self.arm_goal_time = 0.0  # when the arm's trajectories to `arm_goal` end [s, sim]
        # From when on the base may pass the staging pose with the arm still moving to
        # `arm_goal` [s, sim] (`approach.prepare(early=True)`; inf: once it is there).
        self.arm_clear_time = math.inf
        # Looks at the arm coming forward for a block (see `through.arm_blocked`).
        self.arm_watch: Callable[[Backend], str | None] | None = None
        self.rng = np.random.default_rng(0)
        self.t_optimal: float | None = None
        self.retry_reason = ""
        self.hand_on_handle_s = 0.0  # the hand held the handle while the base moved [s]
        # The base rolling on after the hand held the handle (`letting_go.Rolling`), or None.
        self.rolling: Rolling | None = None
        self.grip_shift = np.zeros(3)  # correction of the grip point learnt by touch [m, base]
        self.grasp_attempts = 0
        # The pre-grasp's stand-off before the handle where the usual one is out of the
        # arm's reach (`handle.standoff`) [m], or None.
        self.pregrasp_standoff: float | None = None
        # A knob searched for deeper than the frames put it (`knob_approach`): how far of
        # `grip_shift` along the fingers is that blind search [m], and why it can go no
        # deeper (the open fingertips met something that is not the knob), or None.
        self.knob_blind = 0.0
        self.knob_blocked: str | None = None
        self.knob_slips = 0  # turns in which a knob slipped in the fingers (`turn`)
        self.handle_axis_point: np.ndarray | None = None  # fitted while turning [m, base]
        # The working arm's joints last commanded by a motion that left the hand catching up
        # with them, and when [s, sim] (`turn.take_over`), or None.
        self.arm_command: tuple[float, np.ndarray] | None = None
        # The hinge axis fitted to the hand's path while it carried the leaf: a point and the
        # direction (positive opens) in odom_combined [m], or None.
        self.hinge_estimate: tuple[np.ndarray, np.ndarray] | None = None
        self.hinge_in_doors: np.ndarray | None = None  # the hinge as the push felt it [m, doors]
        # Pull doors with a closer: the arm that takes the handle (None: `working_side`'s),
        # and where the swing ends the edge hand in front of the base (None: the swing's).
        self.handle_arm: Side | None = None
        self.hand_end: tuple[float, float] | None = None
        self.swing_to: float | None = None  # the swing's end angle [rad] (None: the swing's)
        # Where the approach stands off the doorway's centre line (y in `doors`) [m], or None.
        self.approach_y: float | None = None
        # An arm folding while the next step moves on: its joint names and goal, or None.
        self.fold_goal: tuple[tuple[str, ...], np.ndarray] | None = None
        # An arm trajectory still running while the next step starts, and when it was sent
        # [s, sim], or None.
        self.moving_arm: tuple[Trajectory, float] | None = None
        # The edge arm's move to a pull door's edge sent during the pull
        # (`hook_ahead.HookAhead`), or None.
        self.hook_ahead: Any | None = None
        # An arm folding while the base is about to move (`gap_start.FoldUnderway`), or None.
        self.fold_underway: Any | None = None
        self._conf = Configuration(robot)  # scratch forward kinematics (see `configuration`)

    # -- the door as described --------------------------------------------------------------
    @property
    def description(self) -> DoorDescription:
        assert self.desc is not None
        return self.desc

    def hinge_right(self) -> bool:
        """Whether the hinge is on the robot's right (seen from its starting side)."""
        d = self.description
        return (d.rot_dir is RotDir.CLOCKWISE) == (d.push_pull is PushPull.PUSH)

    def doorway_centre_y(self) -> float:
        """The doorway's centre line in `doors` (y) [m]."""
        return (1.0 if self.hinge_right() else -1.0) * self.description.width / 2

    def hinge_axis(self) -> tuple[np.ndarray, np.ndarray]:
        """A point of the hinge axis and its direction (positive opens) in base_footprint:
        the frames', or where the hand's push found it (`hinge_in_doors`)."""
        T_bd = self.T_base("doors")
        sign = -1.0 if self.description.rot_dir is RotDir.CLOCKWISE else 1.0
        p = T_bd.translation if self.hinge_in_doors is None else T_bd.act(self.hinge_in_doors)
        return p, sign * T_bd.rotation[:, 2]

    # -- frames and joints ------------------------------------------------------------------
    def publish_odometry(self) -> None:
        o = self.backend.odometry()
        self.tree.set_transform(ODOM, BASE, o.T_odom_base, o.stamp)

    def T_base(self, frame: str) -> pin.SE3:
        """Pose of `frame` in base_footprint, with the latest odometry."""
        self.publish_odometry()
        return self.tree.lookup_transform(BASE, frame)

    def q_full(self) -> np.ndarray:
        """The full joint vector from the encoders (the base's joints at zero)."""
        js = self.backend.joint_state()
        return self.robot.joint_vector_of(js.names, js.position)

    @property
    def group(self) -> str:
        return f"{self.side}_arm"

    @property
    def tool(self) -> str:
        return TOOL_FRAMES[self.group]

    def configuration(self, q: np.ndarray | None = None) -> Configuration:
        """Forward kinematics at the full joint vector `q` (None: the encoders'), on one
        scratch `Configuration` that the next call overwrites (making one costs more than
        the kinematics)."""
        self._conf.update(self.q_full() if q is None else q)
        return self._conf

    def tool_pose_measured(self) -> pin.SE3:
        """The working tool's pose in base_footprint from the joint encoders."""
        return self.configuration().T_base_frame(self.tool)

    def arm_links(self) -> list[str]:
        p = self.side[0]
        return [f"{p}_{n}_link" for n in ARM_LINKS] + list(CollisionWorld.GRIPPER_LINKS[self.side])

    def look_at(self, point_base: np.ndarray) -> tuple[float, float]:
        """Point the head at a point in base_footprint; the (pan, tilt) commanded [rad]."""
        h = self.configuration().T_base_frame("head_tilt_link").translation
        d = point_base - h
        pan = math.atan2(d[1], d[0])
        tilt = math.atan2(-d[2], math.hypot(d[0], d[1]))
        self.backend.set_head(pan, tilt)
        return pan, tilt

    def observe(self, deadline: float) -> bool:
        """Point the head at the marker, let it settle, look again; refresh the world if seen."""
        if self.perception is None:
            return False
        self.look_at(self.T_base("ar_code").translation)
        self.wait(0.3, deadline)
        self.publish_odometry()
        # In the robot's odometry (what the machine drives on), not the simulation's own.
        seen = bool(self.perception.look(self.tree, self.backend.odometry().T_odom_base).visible)
        self.looks += 1
        if seen and self.desc is not None:
            self.refresh_world()
        return seen

    def wait(self, duration: float, deadline: float) -> None:
        """Let the simulation run for `duration` [s] (not past `deadline`)."""
        t_end = min(deadline, self.backend.time + duration)
        while self.backend.time < t_end:
            self.backend.step(10)

    def wait_trajectory(self, names: Sequence[str], deadline: float, every: int = 10) -> None:
        """Let the simulation run, `every` physics steps at a time, until the arm servos of
        joints `names` have played their trajectory out (not past `deadline` [s])."""
        b, joints = self.backend, list(names)
        while not b.trajectory_done(joints) and b.time < deadline:
            b.step(every)

    # -- planning world ---------------------------------------------------------------------
    def refresh_world(self, ahead: np.ndarray | None = None) -> None:
        """Rebuild the planning world in base_footprint from the frames (the base moved), the
        door moved to the hinge the hand felt (`hinge_estimate`) once it has.

        Args:
            ahead: Where the base will be, from where odometry puts it now, in base_footprint
                [m] (x, y): the world as it will be seen from there (None: from here).
        """
        T_bd = self.T_base("doors")
        if ahead is not None:
            T_bd = pin.SE3(T_bd.rotation, T_bd.translation - np.array([ahead[0], ahead[1], 0.0]))
        if self.hinge_estimate is not None:
            shift = self.backend.odometry().T_odom_base.actInv(self.hinge_estimate[0])
            shift = shift - T_bd.translation
            shift[2] = 0.0
            T_bd = pin.SE3(T_bd.rotation, T_bd.translation + shift)
        T_dh = self.tree.lookup_transform("doors", "handle_axis")
        if self.handle_angle:  # the lever as the hand holds it (turned about handle_axis x)
            T_dh = T_dh * pin.SE3(
                pin.AngleAxis(self.handle_angle, np.array([1.0, 0, 0])).matrix(), np.zeros(3)
            )
        grip = float(self.tree.lookup_transform("handle_axis", "handle_grip").translation[1])
        # A knob is gripped on its axis (offset 0): model it as the shortest lever.
        grip = max(grip, MIN_GRIP_OFFSET)
        self.world.set_obstacles(
            door_obstacles(T_bd, self.description, T_dh, grip, door_angle=self.door_angle)
        )

    def planner(self, group: str | None = None) -> ArmPlanner:
        """A planner of the working arm (or `group`), `PLAN_ATTEMPTS` seeds per query."""
        return _Attempts(self.robot, self.world, group or self.group)

    # -- arm motions ------------------------------------------------------------------------
    def run_path(
        self,
        path: JointPath,
        deadline: float,
        *,
        duration: float | None = None,
        tolerance: float = 0.05,
        settle: float | None = None,
    ) -> MotionResult:
        """Time-parameterise a joint path and execute it on the arm servos (`duration`: at
        least this long [s]; `settle`: the wait after it [s], default the config's)."""
        return execute(
            self.backend,
            self.timed(path, duration),
            deadline=deadline,
            tolerance=tolerance,
            settle=self.config.settle if settle is None else settle,
            on_chunk=self.publish_odometry,
        )

    def timed(self, path: JointPath, duration: float | None = None) -> Trajectory:
        """A joint path timed at the profile's arm caps, at least `duration` [s] long."""
        cfg = self.config
        return time_parameterize(
            path,
            self.robot,
            vel_scale=cfg.arm_speed,
            acc_limit=cfg.arm_acc,
            min_duration=duration or 0.0,
        )

    def plan_pose(
        self, T: pin.SE3, seed: np.ndarray | None = None, q: np.ndarray | None = None
    ) -> JointPath:
        """Plan to a tool pose: IK seeded from the current arm (or `seed`), then a joint goal;
        if that fails, OMPL with a goal region of IK samples. `q`: plan from this whole-robot
        configuration instead of the current one (e.g. the other arm where it will be)."""
        q = self.q_full() if q is None else q
        planner = self.planner()
        try:
            r = solve_ik(
                self.robot,
                self.group,
                None,
                T,
                q if seed is None else self.robot.with_group(q, self.group, seed),
                rng=self.rng,
            )
            return planner.plan_to_joints(q, np.asarray(r.q))
        except (UnreachableError, PlanningError) as exc:
            log.info("joint goal from IK failed (%s); planning to the pose", exc)
            # The goals nearest the seed first: the posture asked for (e.g. the elbow in).
            return planner.plan_to_pose(q, T, rng=self.rng, seed=seed)

    def check_motion(self, res: MotionResult, what: str) -> None:
        if not res.reached:
            raise CheckError(
                f"{what}: arm did not get there ({res.reason}, "
                f"joint error {res.max_final_error:.3f} rad)"
            )

    def holding(self, what: str) -> None:
        """Raise unless both fingertips still touch something."""
        gs = self.backend.gripper_state(self.side)
        if not gs.in_contact:
            raise CheckError(
                f"{what}: lost the handle "
                f"(pad forces {gs.finger_forces[0]:.0f}/{gs.finger_forces[1]:.0f} N)"
            )

    def arc_and_check(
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

        Returns:
            The angle of the arc that was followed [rad].
        """
        planner = self.planner()
        touch = self.arm_links() if whole_arm else CollisionWorld.GRIPPER_LINKS[self.side]
        with self.world.allowed(touch, allow):
            arc = planner.cartesian_arc(self.q_full(), axis_point, axis_dir, angle)
        if arc.fraction < min_fraction:
            raise CheckError(f"{what}: arc only {arc.fraction:.0%} feasible ({arc.reason})")
        goal_q = self.robot.with_group(self.q_full(), self.group, arc.path.positions[-1])
        T_goal = Configuration(self.robot, goal_q).T_base_frame(self.tool)
        self.run_path(arc.path, deadline, duration=self.config.contact_time, tolerance=math.inf)
        err = float(np.linalg.norm(self.tool_pose_measured().translation - T_goal.translation))
        if err > tol:
            raise CheckError(f"{what}: the hand is {err * 100:.1f} cm short of the arc's end")
        return arc.fraction * angle
