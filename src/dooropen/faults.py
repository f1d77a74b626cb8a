"""Fault injection: the world, the perception and the robot side fail; the machine cannot tell.

An `Injection` has three places to act, all outside the state machine:

* `customize(spec)`: the world before it is compiled (a box in the base's way);
* `perceive(tree, description, sim)`: what the detector published (nothing, stale frames);
* `wrap(backend)`: the robot side, through a `BackendWrapper` with the same interface (the
  squeeze drops, odometry jumps, a physics step raises, the lever is stiffer than the door
  as described, the planner or IK fails N times).

`open_door(..., inject=fault)` applies them and calls `close()` at the end (undoing what
patched the planner). `FAULT_CLASSES` names one instance of each class with its default
parameters; `docs/reliability.md` lists what the robot does with each.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from typing import Any

import numpy as np

from dooropen.backend.base import Backend, Odometry, Side
from dooropen.backend.wrapper import BackendWrapper
from dooropen.exceptions import BackendError
from dooropen.frames import FrameTree
from dooropen.ik import UnreachableError
from dooropen.messages import DoorDescription
from dooropen.planning import ArmPlanner, PlanningError

__all__ = [
    "FAULT_CLASSES",
    "BaseBlocked",
    "DetectorEmpty",
    "DetectorStale",
    "GripSlips",
    "IKFails",
    "Injection",
    "OdometryJump",
    "PlannerFails",
    "StepRaises",
    "StiffLever",
    "make_fault",
]

log = logging.getLogger(__name__)


class Injection:
    """No fault: every hook leaves things as they are. Subclasses override one or more."""

    name = "none"

    def customize(self, spec: Any) -> None:
        """Change the world (a `mujoco.MjSpec`) before it is compiled."""

    def perceive(
        self, tree: FrameTree, desc: DoorDescription, sim: Backend
    ) -> tuple[FrameTree, DoorDescription]:
        """Change what perception published: the frames and description the machine gets."""
        return tree, desc

    def wrap(self, backend: Backend) -> Backend:
        """The robot side the machine drives."""
        return backend

    def close(self) -> None:
        """Undo whatever outlives the episode."""


# -- the world ---------------------------------------------------------------------------------
class BaseBlocked(Injection):
    """A box fixed to the floor in the base's way, centred `x` [m] past the doorway plane on
    its centre line (low: the arm in front passes over it, the base does not)."""

    name = "base_blocked"

    def __init__(self, x: float = 0.75, size: float = 0.3) -> None:
        self.x, self.size = x, size

    def customize(self, spec: Any) -> None:
        h = self.size / 2
        spec.worldbody.add_geom(
            name="fault_box",
            type=6,  # mjGEOM_BOX
            pos=[self.x, 0.0, h],
            size=[h, 2 * h, h],
            rgba=[0.8, 0.1, 0.1, 1.0],
            contype=1,
            conaffinity=0,
        )


# -- perception -----------------------------------------------------------------------------------
class DetectorEmpty(Injection):
    """The detector found nothing: no door frames are published."""

    name = "detector_empty"

    def perceive(
        self, tree: FrameTree, desc: DoorDescription, sim: Backend
    ) -> tuple[FrameTree, DoorDescription]:
        return FrameTree(tree.history_s), desc


class DetectorStale(Injection):
    """The door frames are an old detection: stamped `age` seconds before now (dynamic)."""

    name = "detector_stale"

    def __init__(self, age: float = 5.0) -> None:
        self.age = age

    def perceive(
        self, tree: FrameTree, desc: DoorDescription, sim: Backend
    ) -> tuple[FrameTree, DoorDescription]:
        sim.step(round(self.age / sim.timestep))  # time passes, nothing moves
        old = FrameTree(tree.history_s)
        for f in ("ar_code", "doors", "handle_axis", "handle_grip"):
            parent = tree.parent_of(f)
            assert parent is not None
            T = tree.lookup_transform(parent, f)
            old.set_transform(parent, f, T, sim.time - self.age, static=f != "ar_code")
        return old, desc


# -- the robot side ---------------------------------------------------------------------------
class _Wrapped(Injection):
    wrapper: BackendWrapper | None = None

    def wrap(self, backend: Backend) -> Backend:
        self.wrapper = self._make(backend)
        return self.wrapper

    def _make(self, backend: Backend) -> BackendWrapper:
        raise NotImplementedError


class _StepRaisesBackend(BackendWrapper):
    def __init__(self, inner: Backend, at: float) -> None:
        super().__init__(inner)
        self.at = at

    def step(self, n: int = 1) -> None:
        if self.time + n * self.timestep > self.at:
            raise BackendError(f"injected fault: the physics step at {self.time:.2f} s failed")
        self.inner.step(n)


class StepRaises(_Wrapped):
    """A physics step raises `BackendError` once simulation time passes `at` [s]."""

    name = "step_raises"

    def __init__(self, at: float = 12.0) -> None:
        self.at = at

    def _make(self, backend: Backend) -> BackendWrapper:
        return _StepRaisesBackend(backend, self.at)


class _OdometryJumpBackend(BackendWrapper):
    def __init__(self, inner: Backend, at: float, dx: float, dy: float) -> None:
        super().__init__(inner)
        self.at, self.dx, self.dy = at, dx, dy

    def odometry(self) -> Odometry:
        o = self.inner.odometry()
        if o.stamp < self.at:
            return o
        return Odometry(o.stamp, o.x + self.dx, o.y + self.dy, o.yaw, o.vx, o.vy, o.wz)


class OdometryJump(_Wrapped):
    """Odometry jumps by (dx, dy) [m] in `odom_combined` at `at` [s] (a wheel slip, a bump)."""

    name = "odometry_jump"

    def __init__(self, at: float = 6.0, dx: float = 0.05, dy: float = 0.0) -> None:
        self.at, self.dx, self.dy = at, dx, dy

    def _make(self, backend: Backend) -> BackendWrapper:
        return _OdometryJumpBackend(backend, self.at, self.dx, self.dy)


class _GripSlipBackend(BackendWrapper):
    def __init__(self, inner: Backend, delay: float, effort: float) -> None:
        super().__init__(inner)
        self.delay, self.effort = delay, effort
        self._closed_at: tuple[Side, float] | None = None
        self.slipped = False

    def set_gripper(self, side: Side, gap: float, effort: float = 50.0) -> None:
        super().set_gripper(side, gap, effort)
        self._closed_at = (side, self.time) if gap < 0 and not self.slipped else None

    def step(self, n: int = 1) -> None:
        self.inner.step(n)
        c = self._closed_at
        if c is not None and self.time >= c[1] + self.delay:
            log.info("injected fault: the %s gripper's squeeze drops to %.0f N", c[0], self.effort)
            self.inner.set_gripper(c[0], 0.08, self.effort)  # the fingers let go
            self._closed_at, self.slipped = None, True


class GripSlips(_Wrapped):
    """The squeeze on the handle drops `delay` [s] after the fingers close (mid-turn): the
    fingers open and the hand slips off the lever."""

    name = "grip_slips"

    def __init__(self, delay: float = 0.7, effort: float = 1.0) -> None:
        self.delay, self.effort = delay, effort

    def _make(self, backend: Backend) -> BackendWrapper:
        return _GripSlipBackend(backend, self.delay, self.effort)


class StiffLever(_Wrapped):
    """The lever's return spring is `factor` times stiffer than the door's (the description
    says nothing of it): the hand cannot turn it to its unlatch angle."""

    name = "stiff_lever"

    def __init__(self, factor: float = 30.0) -> None:
        self.factor = factor

    def _make(self, backend: Backend) -> BackendWrapper:
        sim: Any = backend.innermost if isinstance(backend, BackendWrapper) else backend
        model = sim.model  # the world's physics (the fault, not the machine, touches it)
        j = model.joint("door_handle").id
        model.jnt_stiffness[j] *= self.factor
        model.dof_frictionloss[model.jnt_dofadr[j]] += 2.0 * self.factor
        return BackendWrapper(backend)


class _Patch(Injection):
    """Replaces a function for the first `n` calls with one that raises (restored on close)."""

    def __init__(self, n: int = 1) -> None:
        self.n, self.raised = n, 0
        self._undo: list[Callable[[], None]] = []

    def _patch(self, owner: Any, attr: str, error: Callable[[int], Exception]) -> None:
        original = getattr(owner, attr)

        def failing(*args: Any, **kwargs: Any) -> Any:
            if self.raised < self.n:
                self.raised += 1
                raise error(self.raised)
            return original(*args, **kwargs)

        setattr(owner, attr, failing)
        self._undo.append(lambda: setattr(owner, attr, original))

    def close(self) -> None:
        while self._undo:
            self._undo.pop()()


class PlannerFails(_Patch):
    """The arm planner fails its first `n` queries (joint or pose goals)."""

    name = "planner_fails"

    def wrap(self, backend: Backend) -> Backend:
        for attr in ("plan_to_joints", "plan_to_pose"):
            self._patch(
                ArmPlanner,
                attr,
                lambda k: PlanningError("TIMEOUT", f"injected planner failure {k} of {self.n}"),
            )
        return backend


class IKFails(_Patch):
    """IK fails its first `n` calls in the machine (it then plans to the pose instead)."""

    name = "ik_fails"

    def wrap(self, backend: Backend) -> Backend:
        import dooropen.opener.context as machine_ik  # where the machine looks solve_ik up
        from dooropen.ik import IKResult

        def err(k: int) -> Exception:
            r = IKResult(np.zeros(7), math.inf, math.inf, 0, 0, False, 0.0)
            return UnreachableError(r, f"injected IK failure {k} of {self.n}")

        self._patch(machine_ik, "solve_ik", err)
        return backend


#: One fault of each class with its default parameters.
FAULT_CLASSES: dict[str, Callable[[], Injection]] = {
    "planner_fails": lambda: PlannerFails(2),
    "ik_fails": lambda: IKFails(3),
    "grip_slips": GripSlips,
    "stiff_lever": StiffLever,
    "odometry_jump": OdometryJump,
    "base_blocked": BaseBlocked,
    "detector_empty": DetectorEmpty,
    "detector_stale": DetectorStale,
    "step_raises": StepRaises,
}


def make_fault(name: str) -> Injection:
    """A fault of a named class with its default parameters.

    Raises:
        KeyError: The name is not one of `FAULT_CLASSES` (the message lists them).
    """
    if name not in FAULT_CLASSES:
        raise KeyError(f"unknown fault {name!r}; available: {sorted(FAULT_CLASSES)}")
    return FAULT_CLASSES[name]()
