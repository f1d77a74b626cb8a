"""Fault injection: the world, the perception and the robot side fail; the machine cannot tell.

An `Injection` has three places to act, all outside the state machine:

* `customize(spec)`: the world before it is compiled (a box in the base's way);
* `perceive(tree, description, sim)`: what the detector published (nothing, stale frames);
* `perception(detector)`: what the machine's later looks see (the marker occluded);
* `wrap(backend)`: the robot side, through a `BackendWrapper` with the same interface (the
  squeeze drops, odometry jumps, a physics step raises, the lever is stiffer than the door
  as described, the planner or IK fails N times).

`open_door(..., inject=fault)` applies them and calls `close()` at the end (undoing what
patched the planner). `FAULT_CLASSES` names one instance of each class with its default
parameters; `docs/reliability.md` lists what the robot does with each.

After the episode `report()` says whether the fault fired at all (a step failure scheduled
after the episode ended, a box the base never reached, a handle never touched did not), when,
how often, and whether the machine got past it where that can be seen from outside the
machine (a failed query answered by the next one, a lost grasp closed again on the handle).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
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
    "FaultReport",
    "GripSlips",
    "IKFails",
    "Injection",
    "MarkerOccluded",
    "OdometryJump",
    "PlannerFails",
    "StepRaises",
    "StiffLever",
    "make_fault",
]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class FaultReport:
    """What an injected fault did in an episode.

    Attributes:
        name: The fault class.
        fired: Whether it acted at all.
        fired_at_s: Simulation time of its first action [s] (None: it never fired).
        count: How many times it acted (failed calls, steps raised, ...).
        passed: Whether the machine got past it: True once a failed planner or IK query was
            answered by a later successful query, or a slipped grasp closed again on the
            handle with both pads touching; False if it fired and nothing of that followed;
            None for faults that persist (a box, a stiff lever, an odometry offset, missing
            or stale frames, a dead simulation), where only the outcome tells.
    """

    name: str
    fired: bool
    fired_at_s: float | None
    count: int
    passed: bool | None


class Injection:
    """No fault: every hook leaves things as they are. Subclasses override one or more."""

    name = "none"
    #: Whether `passed` can be seen from outside the machine (else it stays None).
    passable = False
    fired_at: float | None = None
    count = 0
    passed: bool | None = None

    def _fire(self, t: float) -> None:
        """Record that the fault acted at simulation time `t` [s]."""
        if self.fired_at is None:
            self.fired_at = t
            log.info("injected fault %s fired at %.2f s", self.name, t)
        self.count += 1
        if self.passable:
            self.passed = False  # until the machine gets past this firing

    def report(self) -> FaultReport:
        """Whether and when the fault fired, and whether the machine got past it."""
        return FaultReport(
            self.name, self.fired_at is not None, self.fired_at, self.count, self.passed
        )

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

    def perception(self, detector: Any) -> Any:
        """What the machine looks through after the first detection (its `look`)."""
        return detector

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

    def wrap(self, backend: Backend) -> Backend:
        return _TouchWatch(backend, self, lambda m: m.geom("fault_box").id)


class _TouchWatch(BackendWrapper):
    """Fires `fault` when the robot first touches the geoms `geoms(model)` chooses (the
    world's contacts, read by the fault, never by the machine)."""

    def __init__(self, inner: Backend, fault: Injection, geoms: Callable[[Any], Any]) -> None:
        super().__init__(inner)
        sim: Any = self.innermost
        self._sim, self._fault = sim, fault
        m = sim.model
        self._mine = np.zeros(m.ngeom, bool)
        self._mine[geoms(m)] = True
        from dooropen.backend.mujoco_backend import ROBOT_CONTYPE

        self._robot = m.geom_contype == ROBOT_CONTYPE

    def step(self, n: int = 1) -> None:
        self.inner.step(n)
        if self._fault.fired_at is None:
            d = self._sim.data
            g = d.contact.geom[: d.ncon]
            if len(g) and np.any(
                (self._mine[g[:, 0]] & self._robot[g[:, 1]])
                | (self._mine[g[:, 1]] & self._robot[g[:, 0]])
            ):
                self._fault._fire(self.time)


# -- perception -----------------------------------------------------------------------------------
class DetectorEmpty(Injection):
    """The detector found nothing: no door frames are published."""

    name = "detector_empty"

    def perceive(
        self, tree: FrameTree, desc: DoorDescription, sim: Backend
    ) -> tuple[FrameTree, DoorDescription]:
        self._fire(sim.time)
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
        self._fire(sim.time)
        old = FrameTree(tree.history_s)
        for f in ("ar_code", "doors", "handle_axis", "handle_grip"):
            parent = tree.parent_of(f)
            assert parent is not None
            T = tree.lookup_transform(parent, f)
            old.set_transform(parent, f, T, sim.time - self.age, static=f != "ar_code")
        return old, desc


class MarkerOccluded(Injection):
    """After the first detection the marker is never seen again (something stands between it
    and the camera), so the frames drift with odometry from the first look on.

    Until the twentieth session the detector took a pull door's marker for facing away
    (`DoorDetector.visibility`), so every pull door ran so; the soaks' pull doors found then
    replay those conditions with it (the looks see nothing and draw no noise: the same episode
    to the bit). Not in `FAULT_CLASSES`.
    """

    name = "marker_occluded"

    def perception(self, detector: Any) -> Any:
        return _Occluded(detector, self)


class _Occluded:
    """A detector whose looks see nothing (`MarkerOccluded`)."""

    def __init__(self, detector: Any, fault: MarkerOccluded) -> None:
        self._detector = detector
        self._fault = fault

    def look(self, tree: FrameTree, odom_to_base: Any = None) -> Any:
        from dooropen.detector import Visibility

        b = self._detector.backend
        self._fault._fire(b.time)
        log.info("look at t=%.2f s: marker not seen (occluded)", b.time)
        return Visibility(False, "occluded", math.nan)


# -- the robot side ---------------------------------------------------------------------------
class _Wrapped(Injection):
    wrapper: BackendWrapper | None = None

    def wrap(self, backend: Backend) -> Backend:
        self.wrapper = self._make(backend)
        return self.wrapper

    def close(self) -> None:
        self.wrapper = None  # the wrapper refers to the fault: no cycle outlives the episode

    def _make(self, backend: Backend) -> BackendWrapper:
        raise NotImplementedError


class _StepRaisesBackend(BackendWrapper):
    def __init__(self, inner: Backend, fault: StepRaises) -> None:
        super().__init__(inner)
        self.fault = fault

    def step(self, n: int = 1) -> None:
        if self.time + n * self.timestep > self.fault.at:
            self.fault._fire(self.time)
            raise BackendError(f"injected fault: the physics step at {self.time:.2f} s failed")
        self.inner.step(n)


class StepRaises(_Wrapped):
    """A physics step raises `BackendError` once simulation time passes `at` [s] (it does
    not fire in an episode that ends before)."""

    name = "step_raises"

    def __init__(self, at: float = 12.0) -> None:
        self.at = at

    def _make(self, backend: Backend) -> BackendWrapper:
        return _StepRaisesBackend(backend, self)


class _OdometryJumpBackend(BackendWrapper):
    def __init__(self, inner: Backend, fault: OdometryJump) -> None:
        super().__init__(inner)
        self.fault = fault

    def odometry(self) -> Odometry:
        o = self.inner.odometry()
        f = self.fault
        if o.stamp < f.at:
            return o
        if f.fired_at is None:
            f._fire(o.stamp)
        return Odometry(o.stamp, o.x + f.dx, o.y + f.dy, o.yaw, o.vx, o.vy, o.wz)


class OdometryJump(_Wrapped):
    """Odometry jumps by (dx, dy) [m] in `odom_combined` at `at` [s] (a wheel slip, a bump)."""

    name = "odometry_jump"

    def __init__(self, at: float = 6.0, dx: float = 0.05, dy: float = 0.0) -> None:
        self.at, self.dx, self.dy = at, dx, dy

    def _make(self, backend: Backend) -> BackendWrapper:
        return _OdometryJumpBackend(backend, self)


#: A grasp closed again after the slip counts as the machine getting past it once both pads
#: still touch this long after the close [s].
REGRASP_HOLD_S = 0.5


class _GripSlipBackend(BackendWrapper):
    def __init__(self, inner: Backend, fault: GripSlips) -> None:
        super().__init__(inner)
        self.fault = fault
        self._closed_at: tuple[Side, float] | None = None
        self.slipped = False

    def set_gripper(self, side: Side, gap: float, effort: float = 50.0) -> None:
        super().set_gripper(side, gap, effort)
        self._closed_at = (side, self.time) if gap < 0 else None

    def step(self, n: int = 1) -> None:
        self.inner.step(n)
        c, f = self._closed_at, self.fault
        if c is None:
            return
        if not self.slipped and self.time >= c[1] + f.delay:
            log.info("injected fault: the %s gripper's squeeze drops to %.0f N", c[0], f.effort)
            self.inner.set_gripper(c[0], 0.08, f.effort)  # the fingers let go
            self._closed_at, self.slipped = None, True
            f._fire(self.time)
        elif self.slipped and not f.passed and self.time >= c[1] + REGRASP_HOLD_S:
            f.passed = self.inner.gripper_state(c[0]).in_contact  # grasped again
            self._closed_at = None


class GripSlips(_Wrapped):
    """The squeeze on the handle drops `delay` [s] after the fingers close (mid-turn): the
    fingers open and the hand slips off the lever. The machine got past it once a later
    grasp holds (both pads touching `REGRASP_HOLD_S` after the fingers closed)."""

    name = "grip_slips"
    passable = True

    def __init__(self, delay: float = 0.7, effort: float = 1.0) -> None:
        self.delay, self.effort = delay, effort

    def _make(self, backend: Backend) -> BackendWrapper:
        return _GripSlipBackend(backend, self)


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
        # It fires when the robot first touches the handle (it then meets the stiff spring).
        body = model.body("door_handle").id
        return _TouchWatch(backend, self, lambda m: np.flatnonzero(m.geom_bodyid == body))


class _Patch(Injection):
    """Replaces a function for the first `n` calls with one that raises (restored on close).
    The machine got past the failures once a patched (or only watched) function returns
    after the last one."""

    passable = True

    def __init__(self, n: int = 1) -> None:
        self.n, self.raised = n, 0
        self._undo: list[Callable[[], None]] = []
        self._clock: Backend | None = None

    def _now(self) -> float:
        return self._clock.time if self._clock is not None else 0.0

    def _patch(self, owner: Any, attr: str, error: Callable[[int], Exception] | None) -> None:
        """Make `owner.attr` raise `error(k)` on its first `n` calls (None: only watch it)."""
        original = getattr(owner, attr)

        def failing(*args: Any, **kwargs: Any) -> Any:
            if error is not None and self.raised < self.n:
                self.raised += 1
                self._fire(self._now())
                raise error(self.raised)
            out = original(*args, **kwargs)
            if self.passed is False:
                self.passed = True  # a query after the failure succeeded
            return out

        setattr(owner, attr, failing)
        self._undo.append(lambda: setattr(owner, attr, original))

    def close(self) -> None:
        while self._undo:
            self._undo.pop()()
        self._clock = None


class PlannerFails(_Patch):
    """The arm planner fails its first `n` queries (joint or pose goals)."""

    name = "planner_fails"

    def wrap(self, backend: Backend) -> Backend:
        self._clock = backend
        for attr in ("plan_to_joints", "plan_to_pose"):
            self._patch(
                ArmPlanner,
                attr,
                lambda k: PlanningError("TIMEOUT", f"injected planner failure {k} of {self.n}"),
            )
        return backend


class IKFails(_Patch):
    """IK fails its first `n` calls in the machine (it then plans to the pose instead: a
    pose query that succeeds after the failure is the machine getting past it)."""

    name = "ik_fails"

    def wrap(self, backend: Backend) -> Backend:
        self._clock = backend
        self._patch(ArmPlanner, "plan_to_pose", None)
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
