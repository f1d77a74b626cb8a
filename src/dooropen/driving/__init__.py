r"""Base driving on odometry: turn, drive, face or reach a target, follow a path.

The thesis drove the base with its own small driver (``RobotDriver``: ``turnOdom``,
``driveOmnidirOdom``, ``faceTarget``, ``driveToTarget``) instead of the ROS navigation stack.
`BaseDriver` does the same on the `Backend` interface, closed-loop on the odometry (the pose of
``base_footprint`` in ``odom_combined``), and adds what the thesis planned but did not build:
the base following a time-parameterised path (a circular arc about a door's hinge, say), either
run to the end by the driver (`BaseDriver.follow_path`, `BaseDriver.follow_arc`) or fed a
reference pose every control step by a caller that steps the backend itself (`PathFollower`,
for coordinated arm and base motion).

Every control tick (``DriveProfile.control_period``, 20 ms by default) the driver reads
``backend.odometry()``, publishes ``odom_combined -> base_footprint`` into its `FrameTree`
(dynamic, stamped with the odometry), computes a command, limits it and sends it with
``backend.set_base_velocity``, then steps the backend for one control period. The limits are
applied to every command, in this order: planar speed :math:`\|(v_x, v_y)\| \le v_{max}`,
:math:`|\omega_z| \le \omega_{max}`, then the rate limits
:math:`\|\Delta(v_x, v_y)\| \le a_{max}\,\Delta t` and :math:`|\Delta\omega_z| \le
\alpha_{max}\,\Delta t` (a convex step between two commands inside the caps stays inside them).
Point-to-point motions slow down near the goal with

.. math:: v = \max\bigl(v_{min},\ \min(v_{max},\ \sqrt{a_{max} d},\ k d)\bigr)

(the same for the yaw rate), which brakes at half the acceleration limit, approaches the goal
exponentially and keeps a floor speed so that it does not stall short of the tolerance.

**Targets in other frames are resolved once**, at the start of the operation, with
``tree.lookup_transform("odom_combined", frame)`` at the latest common time: the goal is then a
fixed point of ``odom_combined``. That is right for the detector's frames (static children of
``odom_combined``) and for targets given relative to the robot (``base_footprint``: "0.5 m ahead
of where I am now"). With ``track=True`` the target is looked up again at every tick instead, so
a re-detection that moves the door's frames moves the goal; a target whose frame hangs below
``base_footprint`` cannot be tracked (it would move with the robot) and is refused. Points may
be given in any frame; poses, angles and paths need an upright frame (z axis within 8° of
vertical, e.g. ``doors`` or ``odom_combined``; not ``ar_code``, whose z is horizontal).

Every operation runs against a deadline in **simulation time** and returns a `DriveResult`
(``reached``, ``reason`` in `REASONS`, the final errors, the duration and the largest commanded
speeds); ``result.check()`` raises `DriveError` unless it reached its goal. Loops are bounded
by the deadline. The driver never reads the backend's ground truth and ignores obstacles, as
the thesis' driver did: a blocked base ends with ``stalled`` (no progress for
``stall_time``), ``diverged`` (a path's tracking error above ``max_path_error``) or
``deadline``.

Units: m, rad, s. Poses in this package are planar (x [m], y [m], yaw [rad]).

The rooms of the package, from the bottom up: `profiles` (`DriveProfile`, `THESIS`, `FAST`),
`results` (`BaseCommand`, `DriveResult`, `DriveError`), `limiter` (the caps and rate limits),
`paths` (`TimedPath`, `sampled_path`, `arc_path`), `control` (the per-tick control laws),
`targets` (goals in any frame resolved into odometry), `loop` (the closed loop on odometry),
`follower` (`PathFollower`) and `driver` (`BaseDriver`, the facade). Import from
`dooropen.driving`; the modules' names may change.
"""

from __future__ import annotations

from dooropen.driving.driver import BaseDriver
from dooropen.driving.follower import PathFollower
from dooropen.driving.loop import DEADLINE_FACTOR, DEADLINE_MARGIN, STALL_RADIUS
from dooropen.driving.paths import Heading, TimedPath, arc_path, sampled_path
from dooropen.driving.profiles import FAST, PROFILES, THESIS, DriveProfile, profile
from dooropen.driving.results import REASONS, BaseCommand, DriveError, DriveResult, Reason
from dooropen.driving.targets import BASE_FRAME, ODOM_FRAME

__all__ = [
    "BASE_FRAME",
    "DEADLINE_FACTOR",
    "DEADLINE_MARGIN",
    "FAST",
    "ODOM_FRAME",
    "PROFILES",
    "REASONS",
    "STALL_RADIUS",
    "THESIS",
    "BaseCommand",
    "BaseDriver",
    "DriveError",
    "DriveProfile",
    "DriveResult",
    "Heading",
    "PathFollower",
    "Reason",
    "TimedPath",
    "arc_path",
    "profile",
    "sampled_path",
]
