"""`PathFollower`: the base tracks a reference pose fed every step by a caller that steps.

Units: m, rad, s; poses in `odom_combined`, commands in `base_footprint`.
"""

from __future__ import annotations

import numpy as np

from dooropen.driving.control import track_command
from dooropen.driving.loop import DriveLoop
from dooropen.driving.results import BaseCommand
from dooropen.driving.targets import check_finite

__all__ = ["PathFollower"]


class PathFollower:
    """Tracks a reference pose fed by the caller every control step; the caller steps the sim.

    For coordinated motion (the hand on the handle while the base pulls the door): each step
    the caller computes the base's reference pose and velocity, calls `step_toward`, commands
    the arm, and steps the backend by about one control period. The command is the reference
    velocity plus proportional feedback on the pose error, limited like every other command
    (the rate limits use the simulation time elapsed since the previous command).

    Args:
        driver: The driver (a `BaseDriver`) whose limits, frame tree and command channel are
            used.

    Attributes:
        position_error: Tracking error at the last call [m] (odometry).
        yaw_error: Absolute heading error at the last call [rad].
        max_position_error: Largest `position_error` so far [m].
    """

    def __init__(self, driver: DriveLoop) -> None:
        self.driver = driver
        self.position_error = 0.0
        self.yaw_error = 0.0
        self.max_position_error = 0.0

    def step_toward(
        self,
        x: float,
        y: float,
        yaw: float,
        vx_ff: float = 0.0,
        vy_ff: float = 0.0,
        wz_ff: float = 0.0,
    ) -> BaseCommand:
        """Send the command toward a reference pose and return it.

        Args:
            x: Reference position [m] in `odom_combined`. y: Likewise [m].
            yaw: Reference heading [rad] in `odom_combined`.
            vx_ff: Reference velocity along odom x [m/s]. vy_ff: Along odom y [m/s].
            wz_ff: Reference yaw rate [rad/s].

        Returns:
            The command sent (base frame, within the caps).
        """
        check_finite(x=x, y=y, yaw=yaw, vx_ff=vx_ff, vy_ff=vy_ff, wz_ff=wz_ff)
        d = self.driver
        o = d.observe()
        d.limiter.start(o)  # keeps the last command if fresh, else starts from the measurement
        p = d.profile
        cmd, ep, ey = track_command(
            o,
            np.array([x, y, yaw]),
            np.array([vx_ff, vy_ff, wz_ff]),
            p.k_path,
            p.k_path_yaw,
            d.period,
        )
        self.position_error, self.yaw_error = ep, ey
        self.max_position_error = max(self.max_position_error, ep)
        return d.send(cmd, o.stamp)

    def stop(self) -> BaseCommand:
        """Send one rate-limited step toward standstill; call each step until it is all zero."""
        d = self.driver
        o = d.observe()
        d.limiter.start(o)  # keeps the last command if fresh, else starts from the measurement
        return d.send(np.zeros(3), o.stamp)
