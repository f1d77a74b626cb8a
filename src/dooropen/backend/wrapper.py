"""`BackendWrapper`: a `Backend` that forwards to another one, for monitors and fault injection.

A wrapper has the same interface as what it wraps, so the state machine cannot tell it from
the robot. Subclasses override what they watch or change (a safety monitor checks the robot's
senses after each step; a fault injector makes commands or senses fail). Every command through
a wrapper is counted in its own `commands_sent`, so a test can prove that nothing was
commanded *through it*, whatever the inner backend does.

Step hooks are registered on the innermost backend (they run around every physics step there)
and receive it as their argument.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from dooropen.backend.base import (
    Backend,
    GripperState,
    GroundTruth,
    JointState,
    Odometry,
    Side,
    StepHook,
    TruthWatcher,
    Wrench,
)

__all__ = ["BackendWrapper"]


class BackendWrapper(Backend):
    """Forwards every call to `inner`.

    Args:
        inner: The backend to wrap (possibly another wrapper).
    """

    def __init__(self, inner: Backend) -> None:
        super().__init__()
        self.inner = inner

    @property
    def innermost(self) -> Backend:
        """The backend at the bottom of the wrappers."""
        b = self.inner
        while isinstance(b, BackendWrapper):
            b = b.inner
        return b

    # -- exclusive control and lifecycle -----------------------------------------------------
    def claim(self, owner: str) -> None:
        self.inner.claim(owner)

    def release(self, owner: str) -> None:
        self.inner.release(owner)

    @property
    def owner(self) -> str | None:
        return self.inner.owner

    def reset(
        self, start: tuple[float, float, float] = (-1.5, 0.0, 0.0), pose: str = "tucked"
    ) -> None:
        self.inner.reset(start, pose)
        self.commands_sent = 0

    @property
    def time(self) -> float:
        return self.inner.time

    @property
    def timestep(self) -> float:
        return self.inner.timestep

    def step(self, n: int = 1) -> None:
        self.inner.step(n)

    def add_step_hook(
        self, before: StepHook | None = None, after: StepHook | None = None, every: int = 1
    ) -> None:
        self.inner.add_step_hook(before, after, every)

    def remove_step_hook(self, hook: StepHook) -> None:
        self.inner.remove_step_hook(hook)

    def watch_truth(
        self, watcher: TruthWatcher, hand_load: Callable[[], bool] = lambda: False
    ) -> None:
        self.inner.watch_truth(watcher, hand_load)

    def flush_truth(self) -> None:
        self.inner.flush_truth()

    # -- robot side --------------------------------------------------------------------------
    def set_base_velocity(self, vx: float, vy: float, wz: float) -> None:
        self.commands_sent += 1
        self.inner.set_base_velocity(vx, vy, wz)

    def odometry(self) -> Odometry:
        return self.inner.odometry()

    @property
    def joint_names(self) -> tuple[str, ...]:
        return self.inner.joint_names

    def joint_state(self) -> JointState:
        return self.inner.joint_state()

    def set_joint_targets(self, targets: Mapping[str, float]) -> None:
        self.commands_sent += 1
        self.inner.set_joint_targets(targets)

    def set_joint_trajectory(
        self, names: Sequence[str], times: Sequence[float], positions: np.ndarray
    ) -> None:
        self.commands_sent += 1
        self.inner.set_joint_trajectory(names, times, positions)

    def trajectory_done(self, names: Sequence[str] | None = None) -> bool:
        return self.inner.trajectory_done(names)

    def set_gripper(self, side: Side, gap: float, effort: float = 50.0) -> None:
        self.commands_sent += 1
        self.inner.set_gripper(side, gap, effort)

    def gripper_state(self, side: Side) -> GripperState:
        return self.inner.gripper_state(side)

    def set_head(self, pan: float, tilt: float) -> None:
        self.commands_sent += 1
        self.inner.set_head(pan, tilt)

    def wrist_wrench(self, side: Side) -> Wrench:
        return self.inner.wrist_wrench(side)

    # -- evaluation and pictures -------------------------------------------------------------
    @property
    def ground_truth(self) -> GroundTruth:
        return self.inner.ground_truth

    def render(
        self, camera: str = "overview", width: int = 640, height: int = 480, pretty: bool = False
    ) -> np.ndarray:
        return self.inner.render(camera, width, height, pretty)
