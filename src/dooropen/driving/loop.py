"""The driver's closed loop on odometry: observe, command (limited), step, until done.

Every control tick (``DriveProfile.control_period``, 20 ms by default) the loop reads
``backend.odometry()``, publishes ``odom_combined -> base_footprint`` into its `FrameTree`
(dynamic, stamped with the odometry), asks its controller for a command, limits it
(`CommandLimiter`) and sends it with ``backend.set_base_velocity``, then steps the backend for
one control period. It runs against a deadline in simulation time, bounded in ticks, and ends
with ``reached``, ``deadline``, ``stalled`` (no progress for ``stall_time``) or ``diverged``
(a path's tracking error above ``max_path_error``), braking to a standstill.

Units: m, rad, s.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import numpy.typing as npt

from dooropen.backend.base import Backend, Odometry
from dooropen.driving.control import Controller, Track
from dooropen.driving.limiter import CommandLimiter
from dooropen.driving.profiles import THESIS, DriveProfile, as_profile
from dooropen.driving.results import BaseCommand, DriveResult, Reason
from dooropen.driving.targets import BASE_FRAME, ODOM_FRAME
from dooropen.exceptions import InvalidSpecError
from dooropen.frames import FrameTree

__all__ = ["DEADLINE_FACTOR", "DEADLINE_MARGIN", "STALL_RADIUS", "DriveLoop"]

log = logging.getLogger(__name__)

STALL_RADIUS = 0.3  # [m] a radian of remaining yaw counts as this much remaining distance
DEADLINE_FACTOR = 2.0  # default deadline: this many times the nominal duration ...
DEADLINE_MARGIN = 5.0  # ... plus this [s]
Vec = npt.NDArray[np.float64]


class DriveLoop:
    """The command channel and control loop that `BaseDriver` and `PathFollower` share.

    Args:
        backend: The robot (only its robot side is used: odometry and base commands).
        tree: The frame tree to publish `odom_combined -> base_footprint` into; a new one if
            None.
        profile: The limits, a `DriveProfile` or the name of one (`thesis`, `fast`).

    Attributes:
        steps_per_tick: Physics steps per control period.
        period: The control period actually used [s] (a whole number of physics steps).
        limiter: The caps and rate limits, with the last command sent.
    """

    def __init__(
        self,
        backend: Backend,
        tree: FrameTree | None = None,
        profile: DriveProfile | str = THESIS,
    ) -> None:
        self.backend = backend
        self.tree = tree if tree is not None else FrameTree()
        self.profile = as_profile(profile)
        self.steps_per_tick = max(1, round(self.profile.control_period / backend.timestep))
        self.period = self.steps_per_tick * backend.timestep
        self.limiter = CommandLimiter(self.profile)
        self._peak = [0.0, 0.0]

    def observe(self) -> Odometry:
        """Read the odometry and publish `odom_combined -> base_footprint` at its stamp."""
        o = self.backend.odometry()
        self.tree.set_transform(ODOM_FRAME, BASE_FRAME, o.T_odom_base, o.stamp)
        return o

    def send(self, cmd: Vec, stamp: float) -> BaseCommand:
        """Limit `cmd` (vx, vy, wz in the base frame) against the last command and send it."""
        out = self.limiter(cmd, stamp)
        self.backend.set_base_velocity(float(out[0]), float(out[1]), float(out[2]))
        self._peak[0] = max(self._peak[0], math.hypot(out[0], out[1]))
        self._peak[1] = max(self._peak[1], abs(float(out[2])))
        return BaseCommand(float(out[0]), float(out[1]), float(out[2]))

    def stop(self) -> None:
        """Brake to a standstill at the acceleration limits (steps the backend, bounded)."""
        p = self.profile
        ticks = (
            math.ceil(max(p.max_lin / p.max_lin_acc, p.max_ang / p.max_ang_acc) / self.period) + 2
        )
        for _ in range(ticks):
            o = self.observe()
            if self.limiter.stamp is None:
                self.limiter.start(o)
            if not any(self.send(np.zeros(3), o.stamp)):
                return
            self.backend.step(self.steps_per_tick)

    def _deadline(self, deadline: float | None, dist: float, angle: float) -> float:
        """Absolute deadline [s]: `deadline` from now, or a default from the nominal time."""
        if deadline is None:
            p = self.profile
            deadline = DEADLINE_FACTOR * (dist / p.max_lin + angle / p.max_ang) + DEADLINE_MARGIN
        elif not (math.isfinite(deadline) and deadline > 0):
            raise InvalidSpecError([f"deadline must be finite and > 0 s, got {deadline!r}"])
        return self.backend.time + deadline

    def _run(self, op: str, ctrl: Controller, deadline: float) -> DriveResult:
        """Run `ctrl` until it is done, aborts, stalls or `deadline` [s] passes; then brake."""
        p = self.profile
        o = self.observe()
        t0 = o.stamp
        self.limiter.start(o)
        self._peak = [0.0, 0.0]
        best, best_t = math.inf, t0
        reason: Reason = "deadline"
        for _ in range(max(0, math.ceil((deadline - t0) / self.period)) + 2):
            tick = ctrl.update(o)
            if tick.done:
                reason = "reached"
                break
            if tick.abort is not None:
                reason = tick.abort
                break
            if o.stamp >= deadline - 1e-9:
                break
            metric = tick.pos_err + STALL_RADIUS * tick.yaw_err
            waiting = getattr(ctrl, "waiting", False)  # holding on purpose: not a stall
            if waiting or metric < best - p.stall_progress:
                best, best_t = metric, o.stamp
            elif o.stamp - best_t >= p.stall_time and not isinstance(ctrl, Track):
                reason = "stalled"
                break
            self.send(tick.cmd, o.stamp)
            self.backend.step(self.steps_per_tick)
            o = self.observe()
        self.stop()
        o = self.observe()
        tick = ctrl.update(o)
        res = DriveResult(
            op,
            reason == "reached",
            reason,
            tick.pos_err,
            tick.yaw_err,
            o.stamp - t0,
            self._peak[0],
            self._peak[1],
            ctrl.max_error if isinstance(ctrl, Track) else None,
        )
        log.log(logging.DEBUG if res.reached else logging.INFO, "%s", res)
        return res
