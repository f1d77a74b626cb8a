"""`BaseDriver`: turn, drive, face or reach a target, follow a path (see `dooropen.driving`).

Units: m, rad, s. Poses are planar (x [m], y [m], yaw [rad]).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from dooropen.backend.base import Odometry
from dooropen.driving.control import GoTo, GoToPose, GoVia, Track, Turn, TurnBy, wrap_angle
from dooropen.driving.follower import PathFollower
from dooropen.driving.loop import DEADLINE_MARGIN, DriveLoop
from dooropen.driving.paths import Heading, TimedPath, arc_path
from dooropen.driving.results import DriveResult
from dooropen.driving.targets import (
    ODOM_FRAME,
    check_finite,
    goal_in_odom,
    point3,
    pose_in_odom,
)
from dooropen.exceptions import InvalidSpecError

__all__ = ["BaseDriver"]

Vec = npt.NDArray[np.float64]


class BaseDriver(DriveLoop):
    """Drives the base closed-loop on odometry (see `dooropen.driving`).

    Args:
        backend: The robot (only its robot side is used: odometry and base commands).
        tree: The frame tree to resolve targets in and publish `odom_combined ->
            base_footprint` into; a new one if None.
        profile: The limits, a `DriveProfile` or the name of one (`thesis`, `fast`).

    Attributes:
        steps_per_tick: Physics steps per control period.
        period: The control period actually used [s] (a whole number of physics steps).
    """

    def _goal(self, point: Sequence[float], frame: str, track: bool) -> Callable[[], Vec]:
        """The goal (x, y) in odom: looked up now (fixed), or at every call if `track`."""
        self.observe()
        return goal_in_odom(self.tree, point, frame, track)

    # -- operations -------------------------------------------------------------------------
    def turn(self, angle: float, deadline: float | None = None) -> DriveResult:
        """Turn in place by `angle` [rad] (positive counter-clockwise; beyond ±π allowed).

        Args:
            angle: Relative rotation [rad].
            deadline: Longest duration [s of simulation time]; default from the caps.
        """
        check_finite(angle=angle)
        o = self.observe()
        dl = self._deadline(deadline, 0.0, abs(angle))
        ctrl = Turn(self.profile, self.period, TurnBy(angle, o.yaw), np.array([o.x, o.y]))
        return self._run("turn", ctrl, dl)

    def drive(self, dx: float, dy: float, deadline: float | None = None) -> DriveResult:
        """Drive omnidirectionally by (dx, dy) [m] in the base frame at the start, not turning.

        Args:
            dx: Forward distance [m].
            dy: Leftward distance [m].
            deadline: Longest duration [s of simulation time]; default from the caps.
        """
        check_finite(dx=dx, dy=dy)
        o = self.observe()
        c, s = math.cos(o.yaw), math.sin(o.yaw)
        goal = np.array([o.x + c * dx - s * dy, o.y + s * dx + c * dy])
        dl = self._deadline(deadline, math.hypot(dx, dy), 0.0)
        return self._run("drive", GoTo(self.profile, self.period, lambda: goal, o.yaw), dl)

    def face_target(
        self,
        point: Sequence[float],
        frame: str = ODOM_FRAME,
        deadline: float | None = None,
        track: bool = False,
    ) -> DriveResult:
        """Turn in place until the base's x axis points at `point`.

        Args:
            point: (x, y) or (x, y, z) [m] in `frame` (any frame; z is dropped in odom).
            frame: Frame of `point`.
            deadline: Longest duration [s of simulation time]; default from the caps.
            track: Look the target up at every tick instead of once at the start.

        Raises:
            InvalidSpecError: The target is at the base (no bearing), or cannot be tracked.
            TransformError: `frame` cannot be looked up.
        """
        goal = self._goal(point, frame, track)
        o = self.observe()
        e = goal() - np.array([o.x, o.y])
        if np.linalg.norm(e) < self.profile.pos_tol:
            raise InvalidSpecError([f"target {tuple(point)} in {frame!r} is at the base"])
        dl = self._deadline(deadline, 0.0, math.pi)
        return self._run("face_target", self._facing(goal, o, track), dl)

    def _facing(self, goal: Callable[[], Vec], o: Odometry, track: bool) -> Turn:
        def bearing(od: Odometry) -> float:
            e = goal() - np.array([od.x, od.y])
            return math.atan2(e[1], e[0])

        rem: Callable[[Odometry], float] = TurnBy(wrap_angle(bearing(o) - o.yaw), o.yaw)
        if track:  # re-aim at the (moving) target every tick
            rem = lambda od: wrap_angle(bearing(od) - od.yaw)  # noqa: E731
        return Turn(self.profile, self.period, rem, np.array([o.x, o.y]))

    def drive_to_target(
        self,
        point: Sequence[float],
        frame: str = ODOM_FRAME,
        deadline: float | None = None,
        track: bool = False,
        face_within: float = 0.0,
    ) -> DriveResult:
        """Drive to `point` as the thesis did.

        Closer than `near_radius` (0.5 m): omnidirectionally, without turning. Farther: face it,
        then drive forward to it (holding the facing heading, correcting sideways).

        Args:
            point: (x, y) or (x, y, z) [m] in `frame` (any frame; z is dropped in odom).
            frame: Frame of `point`.
            deadline: Longest duration of the whole motion [s of simulation time].
            track: Look the target up at every tick instead of once at the start.
            face_within: A far target within this of the base's heading [rad] is driven to
                without stopping to face it first, turning to face it on the way (0: always
                faced first, as the thesis did).
        """
        return self._reach("drive_to_target", point, frame, None, deadline, track, face_within)

    def go_to_pose(
        self,
        x: float,
        y: float,
        yaw: float,
        frame: str = ODOM_FRAME,
        deadline: float | None = None,
        track: bool = False,
        omni: bool = False,
    ) -> DriveResult:
        """Drive to (x, y) as `drive_to_target` does, then turn to the heading `yaw`.

        Args:
            x: Position [m] in `frame`. y: Position [m] in `frame`.
            yaw: Heading [rad] in `frame` (which must be upright).
            frame: Frame of the pose, e.g. `doors` to stand in front of a door facing it.
            deadline: Longest duration of the whole motion [s of simulation time].
            track: Look the pose up at every tick instead of once at the start.
            omni: Drive straight to (x, y) and turn to `yaw` at the same time (`GoToPose`)
                instead of facing the goal, driving, then turning.
        """
        check_finite(x=x, y=y, yaw=yaw)
        self.observe()
        pose_in_odom(self.tree, x, y, yaw, frame)  # checks that the frame is upright
        if omni:
            return self._omni((x, y, 0.0), frame, yaw, deadline, track)
        return self._reach("go_to_pose", (x, y, 0.0), frame, yaw, deadline, track)

    def go_via(
        self,
        via: Sequence[float],
        goal: Sequence[float],
        yaw: float,
        frame: str = ODOM_FRAME,
        deadline: float | None = None,
        *,
        track: bool = False,
        gate: Callable[[], bool] = lambda: True,
        on_via: Callable[[], None] = lambda: None,
        on_tick: Callable[[Odometry], None] = lambda o: None,
    ) -> DriveResult:
        """Drive to `goal` through `via` without stopping there, omnidirectionally, turning
        to the heading `yaw` by the via point (see `GoVia`).

        Args:
            via: (x, y) [m] in `frame`, passed on the way. goal: (x, y) [m] in `frame`.
            yaw: Heading [rad] in `frame` (upright), reached by the via point.
            frame: Frame of the points and heading.
            deadline: Longest duration [s of simulation time]; default from the caps.
            track: Look via, goal and heading up at every tick (e.g. a look on the way
                refines the frame).
            gate: The base passes the via point only once this allows (it waits there).
            on_via: Called once as the base passes the via point.
            on_tick: Called with every odometry reading.
        """
        check_finite(yaw=yaw)
        self.observe()
        pose_in_odom(self.tree, 0.0, 0.0, yaw, frame)  # checks that the frame is upright
        via_odom = self._goal(via, frame, track)
        goal_odom = self._goal(goal, frame, track)
        fixed_yaw, goal_yaw = self._yaw_goal(yaw, frame, track)

        o = self.observe()
        here = np.array([o.x, o.y])
        dist = float(np.linalg.norm(via_odom() - here) + np.linalg.norm(goal_odom() - via_odom()))
        t_end = self._deadline(deadline, dist, abs(wrap_angle(fixed_yaw - o.yaw)))
        ctrl = GoVia(
            self.profile, self.period, via_odom, goal_odom, goal_yaw, gate, on_via, on_tick
        )
        return self._run("go_via", ctrl, t_end)

    def _yaw_goal(self, yaw: float, frame: str, track: bool) -> tuple[float, Callable[[], float]]:
        """The goal heading in `odom_combined` [rad] now, and as a function of time.

        With `track`, the function re-resolves `yaw` in `frame` at each call (the frame may
        move as the detector looks again); without it, it keeps the heading of now.
        """
        fixed_yaw = float(pose_in_odom(self.tree, 0.0, 0.0, yaw, frame)[2])

        def goal_yaw() -> float:
            if not track:
                return fixed_yaw
            return float(pose_in_odom(self.tree, 0.0, 0.0, yaw, frame)[2])

        return fixed_yaw, goal_yaw

    def _omni(
        self,
        point: Sequence[float],
        frame: str,
        yaw: float,
        deadline: float | None,
        track: bool,
    ) -> DriveResult:
        goal = self._goal(point, frame, track)
        fixed_yaw, goal_yaw = self._yaw_goal(yaw, frame, track)

        o = self.observe()
        dist = float(np.linalg.norm(goal() - np.array([o.x, o.y])))
        t_end = self._deadline(deadline, dist, abs(wrap_angle(fixed_yaw - o.yaw)))
        return self._run("go_to_pose", GoToPose(self.profile, self.period, goal, goal_yaw), t_end)

    def _reach(
        self,
        op: str,
        point: Sequence[float],
        frame: str,
        yaw: float | None,
        deadline: float | None,
        track: bool,
        face_within: float = 0.0,
    ) -> DriveResult:
        goal = self._goal(point, frame, track)
        if yaw is None:
            goal_yaw = None
        elif track:
            goal_yaw = lambda: float(pose_in_odom(self.tree, 0.0, 0.0, yaw, frame)[2])  # noqa: E731
        else:
            fixed_yaw = float(pose_in_odom(self.tree, 0.0, 0.0, yaw, frame)[2])
            goal_yaw = lambda: fixed_yaw  # noqa: E731
        o = self.observe()
        e = goal() - np.array([o.x, o.y])
        dist = float(np.linalg.norm(e))
        far = dist >= self.profile.near_radius
        bearing = wrap_angle(math.atan2(e[1], e[0]) - o.yaw) if far else 0.0
        t_end = self._deadline(deadline, dist, abs(bearing) + (math.pi if yaw is not None else 0.0))
        parts: list[DriveResult] = []
        hold = o.yaw
        if far and abs(bearing) > face_within:
            parts.append(self._run(op, self._facing(goal, o, track), t_end))
            o = self.observe()
            e = goal() - np.array([o.x, o.y])
            hold = math.atan2(e[1], e[0])
        elif far:  # turned to on the way, by the heading's feedback
            hold = math.atan2(e[1], e[0])
        if not parts or parts[-1].reached:
            parts.append(self._run(op, GoTo(self.profile, self.period, goal, hold), t_end))
        if goal_yaw is not None and parts[-1].reached:
            o = self.observe()
            rem: Callable[[Odometry], float] = TurnBy(wrap_angle(goal_yaw() - o.yaw), o.yaw)
            if track:
                rem = lambda od: wrap_angle(goal_yaw() - od.yaw)  # noqa: E731
            here = goal()  # hold the goal position while turning
            parts.append(self._run(op, Turn(self.profile, self.period, rem, here), t_end))
        o = self.observe()
        last = parts[-1]
        final_yaw = goal_yaw() if goal_yaw is not None else hold
        return DriveResult(
            op,
            all(r.reached for r in parts),
            last.reason,
            float(np.linalg.norm(goal() - np.array([o.x, o.y]))),
            abs(wrap_angle(final_yaw - o.yaw)),
            sum(r.duration for r in parts),
            max(r.max_speed for r in parts),
            max(r.max_yaw_rate for r in parts),
        )

    def follow_path(
        self, path: TimedPath, frame: str = ODOM_FRAME, deadline: float | None = None
    ) -> DriveResult:
        """Follow a time-parameterised path: feed-forward velocity plus feedback on the error.

        The path's t = 0 is now; after its end the base settles on its last pose. The path is
        mapped into odometry once, at the start.

        Args:
            path: Poses (x [m], y [m], yaw [rad]) in `frame` over time.
            frame: An upright frame.
            deadline: Longest duration [s of simulation time]; default the path's duration
                plus `DEADLINE_MARGIN`.

        Raises:
            InvalidSpecError: The base is farther than `max_path_error` from the path's start.
        """
        return self._follow("follow_path", path, frame, deadline)

    def _follow(self, op: str, path: TimedPath, frame: str, deadline: float | None) -> DriveResult:
        o = self.observe()
        T = pose_in_odom(self.tree, 0.0, 0.0, 0.0, frame)
        c, s = math.cos(T[2]), math.sin(T[2])

        def in_odom(t: float) -> tuple[float, float, float]:
            px, py, pyaw = path.pose(t)
            return T[0] + c * px - s * py, T[1] + s * px + c * py, T[2] + pyaw

        odom_path = TimedPath(in_odom, path.duration)
        start = odom_path.pose(0.0)
        off = math.hypot(start[0] - o.x, start[1] - o.y)
        if off > self.profile.max_path_error:
            raise InvalidSpecError(
                [
                    f"the base is {off:.3f} m from the path's start (more than max_path_error "
                    f"{self.profile.max_path_error} m); drive there first (go_to_pose)"
                ]
            )
        if deadline is None:
            deadline = path.duration + DEADLINE_MARGIN
        dl = self._deadline(deadline, 0.0, 0.0)
        return self._run(op, Track(self.profile, self.period, odom_path, o.stamp), dl)

    def follow_arc(
        self,
        center: Sequence[float],
        radius: float | None,
        start_angle: float | None,
        sweep: float,
        *,
        frame: str = ODOM_FRAME,
        heading: Heading = "rotate",
        speed: float | None = None,
        deadline: float | None = None,
    ) -> DriveResult:
        """Follow a circular arc about `center` (see `arc_path` for the timing and heading).

        Args:
            center: Centre (x, y) or (x, y, z) [m] in `frame`.
            radius: Radius [m]; None for the base's current distance from the centre.
            start_angle: Angle of the start point about the centre in `frame` [rad] (needs an
                upright frame); None for the base's current angle.
            sweep: Signed angle to travel, counter-clockwise positive seen from above [rad].
            frame: Frame of the centre.
            heading: `rotate` (turn with the arc) or `fixed` (keep the start heading).
            speed: Optional cruise speed along the arc below the profile's [m/s].
            deadline: Longest duration [s of simulation time]; default the arc's duration
                plus `DEADLINE_MARGIN`.

        Raises:
            InvalidSpecError: Bad arc values, a non-upright frame with `start_angle`, or the
                base farther than `max_path_error` from the arc's start.
        """
        o = self.observe()
        c = self.tree.transform_point(ODOM_FRAME, frame, point3(center))[:2]
        rel = np.array([o.x, o.y]) - c
        r = float(np.linalg.norm(rel)) if radius is None else radius
        if start_angle is None:
            th0 = math.atan2(rel[1], rel[0])
        else:
            check_finite(start_angle=start_angle)
            th0 = start_angle + float(pose_in_odom(self.tree, 0.0, 0.0, 0.0, frame)[2])
        path = arc_path(c, r, th0, sweep, o.yaw, self.profile, heading, speed)
        return self._follow("follow_arc", path, ODOM_FRAME, deadline)

    def path_follower(self) -> PathFollower:
        """A `PathFollower` sharing this driver's limits, tree and last command."""
        return PathFollower(self)
