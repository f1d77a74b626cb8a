"""One episode end to end: `open_door(door_spec, start=...)` and its strict evaluation.

This is the public face of the project. It builds the MuJoCo world, lets the detector publish
the door frames, runs the `DoorOpener`, and measures the outcome from the simulation's ground
truth (never from what the machine believes):

* the base is at least 0.5 m past the doorway plane, inside the doorway corridor;
* the latch was released by the handle (the handle went past its unlatch angle and the bolt
  cleared the strike);
* no robot contact with the wall or the door frame exceeded 50 N at any physics step.

`status` is SUCCESS only if the machine said SUCCESS *and* all three hold.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from dooropen.backend import MuJoCoBackend, OdometryNoise
from dooropen.detector import DetectorNoise, DoorDetector
from dooropen.door import DoorSpec
from dooropen.exceptions import InvalidSpecError
from dooropen.frames import FrameTree
from dooropen.messages import DoorDescription, Progress, ProgressStatus
from dooropen.opener import DoorOpener, OpenerConfig, State
from dooropen.results import EpisodeResult, Trace

__all__ = ["MAX_FRAME_CONTACT_N", "PAST_DOORWAY_M", "EpisodeResult", "Trace", "open_door"]

log = logging.getLogger(__name__)

PAST_DOORWAY_M = 0.5
MAX_FRAME_CONTACT_N = 50.0


class _Monitor:
    """Evaluation-side hook: reads the ground truth after every physics step."""

    def __init__(self, sim: MuJoCoBackend, door: DoorSpec, trace_every: int) -> None:
        self.sim, self.door = sim, door
        self.trace = Trace()
        self.every = trace_every
        self.n = 0
        self.max_frame = 0.0
        self.max_door = 0.0
        self.max_handle = 0.0
        self.max_speed = 0.0
        self.max_yaw_rate = 0.0
        self.released = False
        self.t_past: float | None = None
        self.t_optimal: float | None = None

    def __call__(self, sim: Any) -> None:
        gt = self.sim.ground_truth
        for c in gt.robot_contacts():
            if c.kind in ("wall", "frame"):
                self.max_frame = max(self.max_frame, c.force)
        d = gt.door()
        self.max_door = max(self.max_door, d.hinge_angle)
        self.max_handle = max(self.max_handle, d.handle_angle)
        if (
            not d.latch_engaged
            and d.handle_angle >= 0.9 * self.door.unlatch_angle
            and d.hinge_angle > 0.02
        ):
            self.released = True
        v = gt.base_velocity()
        self.max_speed = max(self.max_speed, math.hypot(v[0], v[1]))
        self.max_yaw_rate = max(self.max_yaw_rate, abs(v[2]))
        x, y, yaw = gt.base_pose()
        if self.t_past is None and x >= PAST_DOORWAY_M and abs(y) < self.door.width / 2:
            self.t_past = self.sim.time
        if self.n % self.every == 0:
            tr = self.trace
            tr.t.append(self.sim.time)
            tr.base.append((x, y, yaw))
            tr.speed.append(math.hypot(v[0], v[1]))
            tr.yaw_rate.append(v[2])
            tr.door.append(d.hinge_angle)
            tr.handle.append(d.handle_angle)
        self.n += 1


def open_door(
    door_spec: DoorSpec | None = None,
    *,
    start: tuple[float, float, float] = (-1.8, 0.3, 0.0),
    profile: str = "thesis",
    noise: tuple[float, float] = (0.0, 0.0),
    odometry_noise: bool = False,
    seed: int = 0,
    description: DoorDescription | None = None,
    handle_bias: tuple[float, float, float] = (0.0, 0.0, 0.0),
    video: str | Path | None = None,
    video_fps: int = 12,
    video_size: tuple[int, int] = (400, 300),
    plot: str | Path | None = None,
    viewer: bool = False,
    on_progress: Callable[[Progress], None] | None = None,
    on_state: Callable[[State, float], None] | None = None,
    config: OpenerConfig | None = None,
) -> EpisodeResult:
    """Open a simulated door with the PR2 and drive through it.

    Args:
        door_spec: The door (default: the thesis' door, push, hinge right, 0.9 m).
        start: Start pose of base_footprint in the doorway frame (x [m], y [m], yaw [rad]);
            x < 0 is the robot's side.
        profile: `thesis` (0.15 m/s, 0.75 rad/s) or `fast` (0.5 m/s).
        noise: Perception noise of the detector (σ position [m], σ angle [rad]).
        odometry_noise: Turn on the wheel-odometry error model.
        seed: Seed of every noise.
        description: Override the detector's door description (to test BAD_INFO).
        handle_bias: Error of the reported handle position in `doors` [m] (to test failures).
        video: Write an MP4 (or GIF, by suffix) of the episode from the `overview` camera.
        video_fps: Frames per second of simulation time in the video.
        video_size: (width, height) of the video [px].
        plot: Write a PNG plot of the episode (base path, door and handle, speed, states).
        viewer: Show the passive MuJoCo viewer while running (needs a display).
        on_progress: Called with each protocol message.
        on_state: Called with each state entered and its simulation time.
        config: Override the opener's configuration (default from `profile`).

    Returns:
        The strict, ground-truth result.
    """
    door = door_spec if door_spec is not None else DoorSpec()
    cfg = config or OpenerConfig.for_profile(profile)
    if len(start) != 3 or not all(isinstance(v, (int, float)) and math.isfinite(v) for v in start):
        raise InvalidSpecError([f"start must be three finite numbers x, y, yaw, got {start!r}"])
    if start[0] >= -0.45:
        raise InvalidSpecError(
            [f"start x must be < -0.45 m (the robot's side of the wall), got {start[0]}"]
        )
    wall0 = time.perf_counter()
    sim = MuJoCoBackend(
        door,
        start=start,
        pose="tucked",
        odometry_noise=OdometryNoise(seed=seed) if odometry_noise else None,
    )
    tree = FrameTree()
    detector = DoorDetector(sim, door, DetectorNoise(noise[0], noise[1], seed), handle_bias)
    desc = detector.detect(tree)
    if description is not None:
        desc = description
    monitor = _Monitor(sim, door, trace_every=10)
    sim.add_step_hook(after=monitor)
    recorder = None
    if video is not None:
        from dooropen.recording import VideoRecorder

        recorder = VideoRecorder(sim, Path(video), fps=video_fps, size=video_size)
        sim.add_step_hook(after=recorder)
    if viewer:
        sim.open_viewer()

    def state_cb(state: State, t: float) -> None:
        monitor.trace.states.append((state.value, t))
        if on_state is not None:
            on_state(state, t)

    opener = DoorOpener(sim, tree, cfg, on_progress=on_progress, on_state=state_cb)
    out = opener.run(desc)
    if recorder is not None:
        recorder.close()
    wall = time.perf_counter() - wall0
    x, y, _ = sim.ground_truth.base_pose()
    inside = abs(y) < door.width / 2
    reasons = []
    machine = out.status.value
    if out.status is ProgressStatus.SUCCESS:
        if x < PAST_DOORWAY_M:
            reasons.append(f"base only {x:.2f} m past the doorway (needs {PAST_DOORWAY_M})")
        if not inside:
            reasons.append(f"base outside the doorway corridor (y = {y:.2f} m)")
        if not monitor.released:
            reasons.append("the latch was not released by the handle")
        if monitor.max_frame > MAX_FRAME_CONTACT_N:
            reasons.append(f"robot hit the wall/frame with {monitor.max_frame:.0f} N")
        status = "SUCCESS" if not reasons else "FAILURE"
        reason = "ground truth: " + "; ".join(reasons) if reasons else ""
    else:
        status, reason = machine, out.reason
        if out.failed_state:
            reason = f"{out.failed_state}: {out.reason}"
    t_opt = out.t_optimal_pose
    result = EpisodeResult(
        status=status,
        reason=reason,
        machine_status=machine,
        sim_time_s=sim.time,
        wall_time_s=wall,
        time_from_optimal_s=(
            monitor.t_past - t_opt if monitor.t_past is not None and t_opt is not None else None
        ),
        base_past_doorway_m=x,
        inside_corridor=inside,
        door_angle_max_rad=monitor.max_door,
        handle_angle_max_rad=monitor.max_handle,
        latch_released=monitor.released,
        max_frame_contact_N=monitor.max_frame,
        max_base_speed_mps=monitor.max_speed,
        max_base_yaw_rate_radps=monitor.max_yaw_rate,
        states=tuple(
            {"name": r.name, "t_start_s": r.t_start, "t_end_s": r.t_end} for r in out.states
        ),
        progress=tuple(p.to_dict() for p in out.progress),
        retries=out.retries,
        start=tuple(float(v) for v in start),  # type: ignore[arg-type]
        profile=cfg.drive.name,
    )
    if plot is not None:
        from dooropen.recording import plot_episode

        plot_episode(monitor.trace, door, result, Path(plot))
    sim.close()
    log.info("episode %s in %.1f s sim / %.1f s wall", status, sim.time, wall)
    return result
