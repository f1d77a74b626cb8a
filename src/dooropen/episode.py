"""One episode end to end: `open_door(door_spec, start=...)` and its strict evaluation.

This is the public face of the project. It builds the MuJoCo world, lets the detector publish
the door frames, runs the `DoorOpener`, and measures the outcome from the simulation's ground
truth (never from what the machine believes) with the strict judge of `dooropen.evaluation`:
base past the doorway inside its corridor, the bolt out of the strike before the door moved,
no robot body pushing the wall or frame above 50 N. `status` is SUCCESS only if the machine
said SUCCESS *and* the judge confirms it.
"""

from __future__ import annotations

import dataclasses
import functools
import gc
import logging
import math
import numbers
import time
from collections.abc import Callable
from pathlib import Path
from typing import ParamSpec, TypeVar

from dooropen.backend import Backend, MuJoCoBackend, OdometryNoise
from dooropen.backend.base import TruthSamples
from dooropen.detector import DetectorNoise, DoorDetector
from dooropen.door import DoorSpec
from dooropen.evaluation import (
    MAX_FRAME_CONTACT_N,
    PAST_DOORWAY_M,
    Evaluator,
    LoadMonitor,
    TruthGuard,
)
from dooropen.exceptions import InvalidSpecError
from dooropen.faults import Injection
from dooropen.frames import FrameTree
from dooropen.kinematics import RobotModel
from dooropen.messages import DoorDescription, Progress, ProgressStatus
from dooropen.opener import DoorOpener, OpenerConfig, State
from dooropen.results import EpisodeResult, Trace
from dooropen.safety import SafetyLimits, SafetyMonitor

__all__ = ["MAX_FRAME_CONTACT_N", "PAST_DOORWAY_M", "EpisodeResult", "Trace", "open_door"]

log = logging.getLogger(__name__)


_R = TypeVar("_R")
_P = ParamSpec("_P")


def _collected(fn: Callable[_P, _R]) -> Callable[_P, _R]:
    """Run the cyclic garbage collector after each call of `fn`.

    An episode's objects hold each other in reference cycles (the `transitions` machine and
    its model, the planner and its OMPL callbacks), so only the cyclic collector frees them,
    and with them the ~25 MB of native MuJoCo and OMPL memory an episode holds, which the
    collector does not count: its full pass ran only every ten or so episodes, and a long
    process grew by hundreds of MB (issue 11's soak). The objects that were alive before the
    call are frozen during it (`gc.freeze`), so that pass looks only at the episode's own
    objects: a full pass over the whole heap (the libraries' ~80 000 objects) cost about
    55 ms, a twentieth of a `fast` episode. A caller's own frozen objects are left alone.
    """

    @functools.wraps(fn)
    def run(*args: _P.args, **kwargs: _P.kwargs) -> _R:
        freeze = gc.get_freeze_count() == 0
        if freeze:
            gc.freeze()
        try:
            return fn(*args, **kwargs)
        finally:
            gc.collect()
            if freeze:
                gc.unfreeze()

    return run


@_collected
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
    described_latch: str | None = None,
    video: str | Path | None = None,
    video_fps: int = 12,
    video_size: tuple[int, int] = (400, 300),
    plot: str | Path | None = None,
    record: str | Path | None = None,
    viewer: bool = False,
    on_progress: Callable[[Progress], None] | None = None,
    on_state: Callable[[State, float], None] | None = None,
    config: OpenerConfig | None = None,
    safety: SafetyLimits | bool = True,
    inject: Injection | None = None,
    hold_handle: bool | None = None,
    close_behind: bool = False,
) -> EpisodeResult:
    """Open a simulated door with the PR2 and drive through it.

    Args:
        door_spec: The door (default: the thesis' door, push, hinge right, 0.9 m).
        start: Start pose of base_footprint in the doorway frame (x [m], y [m], yaw [rad]);
            x < -0.45 (the robot's side of the wall; nearer is refused).
        profile: `thesis` (base 0.15 m/s, 0.75 rad/s) or `fast` (base 0.5 m/s, 1.0 rad/s,
            and a faster arm: see `OpenerConfig.for_profile`).
        noise: Perception noise of the detector (σ position [m], σ angle [rad]).
        odometry_noise: Turn on the wheel-odometry error model.
        seed: Seed of every noise.
        description: Override the detector's door description (to test BAD_INFO).
        handle_bias: Error of the reported handle position in `doors` [m] (to test failures).
        described_latch: What the description says about the latch (`latched`, `unlatched`,
            `locked`) when it differs from the door's real `latch`; None: the truth.
        video: Write an MP4 (or GIF, by suffix) of the episode from the `overview` camera.
        video_fps: Frames per second of simulation time in the video.
        video_size: (width, height) of the video [px].
        plot: Write a PNG plot of the episode (base path, door and handle, speed, states).
        record: Write a Rerun recording (``.rrd``) of the episode (`dooropen.rerun_recording`).
        viewer: Show the passive MuJoCo viewer while running (needs a display).
        on_progress: Called with each protocol message.
        on_state: Called with each state entered and its simulation time.
        config: Override the opener's configuration (default from `profile`).
        safety: The robot-side safety monitor's limits (True: the defaults; False: off).
        inject: Faults to inject (`dooropen.faults`): into the world, the perception and
            the robot side; the machine cannot tell.
        hold_handle: Latched push doors: keep the hand on the handle while the base drives
            forward (`push_hold`, True: where it is safe, else release first) or let go
            before driving (`push_lever`, False); None: the configuration's `hold_handle`
            (True).
        close_behind: Once through a push door, close it behind (`closed_behind` in the
            result says whether it ended shut with the bolt in the strike).

    Returns:
        The strict, ground-truth result.
    """
    door = door_spec if door_spec is not None else DoorSpec()
    if not isinstance(door, DoorSpec):
        raise InvalidSpecError(
            [f"door_spec must be a DoorSpec (e.g. DoorSpec(width=0.9)), got {door_spec!r}"]
        )
    if isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or not 0 <= seed < 2**32:
        raise InvalidSpecError([f"seed must be an integer in [0, 2**32), got {seed!r}"])
    cfg = config or OpenerConfig.for_profile(profile)
    if hold_handle is not None:
        cfg = dataclasses.replace(cfg, hold_handle=bool(hold_handle))
    if close_behind:
        cfg = dataclasses.replace(cfg, close_behind=True)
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
        customize=inject.customize if inject is not None else None,
    )
    tree = FrameTree()
    detector = DoorDetector(
        sim,
        door,
        DetectorNoise(noise[0], noise[1], seed),
        handle_bias,
        latch_state=described_latch,
    )
    desc = detector.detect(tree)
    if description is not None:
        desc = description
    if inject is not None:
        tree, desc = inject.perceive(tree, desc, sim)
    monitor = Evaluator(door, trace_every=10)  # the judge: reads the ground truth each step
    truth = sim.ground_truth  # the judge's own view: it may always read, so skip the guard
    loads = LoadMonitor()  # wrist load while turning and pushing, handle torque throughout

    def judge(samples: TruthSamples) -> None:  # every physics step, a batch per step call
        monitor.observe_samples(samples)
        loads.observe_samples(samples)

    sim.watch_truth(judge, hand_load=lambda: loads.active)
    guard = TruthGuard()  # while the machine runs, only the judge and perception read it
    rerun = None
    if record is not None:  # an evaluation-side face: it may read the ground truth too
        from dooropen.rerun_recording import RerunRecorder

        guard = TruthGuard((*TruthGuard.ALLOWED, "dooropen.rerun_recording"))
        rerun = RerunRecorder(sim, tree, Path(record))
        rerun.watch_trajectories()
        sim.add_step_hook(after=rerun)
    sim.guard_ground_truth(guard.view)
    recorder = None
    if video is not None:
        from dooropen.recording import VideoRecorder

        recorder = VideoRecorder(sim, Path(video), fps=video_fps, size=video_size)
        sim.add_step_hook(after=recorder, every=0)  # paced: the steps between frames in C
    if viewer:
        sim.open_viewer()

    def state_cb(state: State, t: float) -> None:
        monitor.trace.states.append((state.value, t))
        loads.active = state in (State.TURNING_HANDLE, State.PUSHING_DOOR)
        if rerun is not None:
            rerun.on_state(state.value, t)
        if on_state is not None:
            on_state(state, t)

    def progress_cb(p: Progress) -> None:
        if rerun is not None:
            rerun.on_progress(p.status.value, p.reason, p.stamp)
        if on_progress is not None:
            on_progress(p)

    robot = RobotModel()
    robot_side: Backend = inject.wrap(sim) if inject is not None else sim
    if safety is not False:
        limits = safety if isinstance(safety, SafetyLimits) else SafetyLimits()
        robot_side = SafetyMonitor(robot_side, limits, robot)
    opener = DoorOpener(
        robot_side,
        tree,
        cfg,
        on_progress=progress_cb,
        on_state=state_cb,
        robot=robot,
        perception=inject.perception(detector) if inject is not None else detector,
    )
    try:
        with guard.armed():
            out = opener.run(desc)
    finally:
        if inject is not None:
            inject.close()
    sim.flush_truth()  # the judge has every step before it judges
    if recorder is not None:
        recorder.close()
    wall = time.perf_counter() - wall0
    machine = out.status.value
    verdict = monitor.verdict(out.status is ProgressStatus.SUCCESS, sim.ground_truth.base_pose())
    if out.status is ProgressStatus.SUCCESS:
        status = "SUCCESS" if verdict.success else "FAILURE"
        reason = "" if verdict.success else "ground truth: " + "; ".join(verdict.reasons)
    else:
        status, reason = machine, out.reason
        if out.failed_state:
            reason = f"{out.failed_state}: {out.reason}"
        jumps = robot_side.odometry_jumps if isinstance(robot_side, SafetyMonitor) else []
        if jumps:  # the robot side saw its odometry jump: a failure after it says so
            reason += "; " + ", ".join(
                f"odometry jumped {100 * d:.1f} cm at {t:.2f} s" for t, d in jumps[:3]
            )
    t_opt = out.t_optimal_pose
    closed_behind, closing_s = None, None
    if cfg.close_behind:
        door_now = truth.door()
        # Shut, and latched where the door's bolt can latch (an `unlatched` door's is held
        # back: shut is all it can be).
        latches = door.latch == "latched"
        closed_behind = door_now.hinge_angle < 0.02 and (door_now.latch_engaged or not latches)
        closing_s = next(
            (r.t_end - r.t_start for r in out.states if r.name == "closing_behind"), None
        )
    result = EpisodeResult(
        status=status,
        reason=reason,
        machine_status=machine,
        sim_time_s=sim.time,
        wall_time_s=wall,
        time_from_optimal_s=(
            monitor.t_past - t_opt if monitor.t_past is not None and t_opt is not None else None
        ),
        base_past_doorway_m=verdict.base_past_doorway_m,
        inside_corridor=verdict.inside_corridor,
        door_angle_max_rad=monitor.max_door,
        handle_angle_max_rad=monitor.max_handle,
        latch_released=verdict.latch_released,
        max_frame_contact_N=verdict.max_frame_contact_N,
        max_leaf_contact_N=verdict.max_leaf_contact_N,
        max_leaf_contact_part=verdict.max_leaf_contact_part,
        max_leaf_contact_t_s=verdict.max_leaf_contact_t_s,
        max_base_speed_mps=monitor.max_speed,
        max_base_yaw_rate_radps=monitor.max_yaw_rate,
        states=tuple(
            {"name": r.name, "t_start_s": r.t_start, "t_end_s": r.t_end} for r in out.states
        ),
        progress=tuple(p.to_dict() for p in out.progress),
        retries=out.retries,
        start=tuple(float(v) for v in start),  # type: ignore[arg-type]
        profile=cfg.drive.name,
        door_kind=door.kind,
        strategy=out.strategy,
        hand_on_handle_s=out.hand_on_handle_s,
        max_hand_force_N=loads.max_hand_force,
        max_handle_torque_Nm=loads.max_handle_torque,
        observations=detector.observations,
        max_base_command_mps=sim.max_base_command[0],
        max_base_command_yaw_radps=sim.max_base_command[1],
        closed_behind=closed_behind,
        closing_behind_s=closing_s,
        time_to_past_s=monitor.t_past,
    )
    if rerun is not None:
        rerun.on_result(status, reason)
        rerun.close()
    if plot is not None:
        from dooropen.recording import plot_episode

        plot_episode(monitor.trace, door, result, Path(plot))
    sim.close()
    log.info("episode %s in %.1f s sim / %.1f s wall", status, sim.time, wall)
    return result
