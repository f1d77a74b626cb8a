"""The judge of an episode: the strict success test, on the simulation's ground truth only.

`Evaluator` is a step hook: after every physics step it reads the backend's ground-truth side
(never what the machine believes) and keeps what the verdict needs. An episode is a SUCCESS
only if the machine said SUCCESS *and* all of these hold:

* the base ends at least `PAST_DOORWAY_M` past the doorway plane, inside the doorway corridor
  (|y| below half the clear width);
* the latch was released by the handle: the bolt's true position cleared the strike
  (`bolt <= -(BOLT_THROW - GAP)`, read from the bolt's joint, not inferred from the handle)
  while the door was still closed, i.e. *before* the door moved;
* no robot body pushed the wall or the door frame with more than `MAX_FRAME_CONTACT_N`: the
  contact forces are summed per robot body at every physics step (many small contacts of one
  link count as what they are, one push).

`TruthGuard` makes the ground truth unreadable while the machine runs, except for this module,
simulated perception (the detector) and the backend itself: any other read raises
`GroundTruthAccessError` (a bug, not a failure of the episode).
"""

from __future__ import annotations

import logging
import math
import sys
from collections import deque
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Backend, Contact, DoorTruth, GroundTruth, TruthSamples
from dooropen.backend.truth_samples import leaf_peak_of
from dooropen.door import DoorGeometry, DoorSpec
from dooropen.results import Trace

__all__ = [
    "BOLT_CLEAR_M",
    "DOOR_MOVED_RAD",
    "MAX_FRAME_CONTACT_N",
    "PAST_DOORWAY_M",
    "Evaluator",
    "GroundTruthAccessError",
    "GuardedTruth",
    "LoadMonitor",
    "TruthGuard",
    "Verdict",
]

log = logging.getLogger(__name__)

PAST_DOORWAY_M = 0.5
MAX_FRAME_CONTACT_N = 50.0
#: The door counts as moved once its hinge is this far open [rad] (about 1.7 cm at the latch
#: edge of a 0.9 m leaf: more than the 1.5 mm play of the bolt in the strike allows).
DOOR_MOVED_RAD = 0.02
#: The bolt clears the strike when it is retracted by its overlap with the strike [m].
BOLT_CLEAR_M = -(DoorGeometry.BOLT_THROW - DoorGeometry.GAP)
#: The environment's parts that must not be pushed hard.
FRAME_KINDS = ("wall", "frame")


class GroundTruthAccessError(RuntimeError):
    """The ground truth was read from outside the evaluator while the machine ran (a bug)."""


class TruthGuard:
    """While armed, only the allowed modules may read a backend's ground truth.

    Install it with `backend.guard_ground_truth(guard.view)`; arm it around the machine's run
    with `with guard.armed(): ...`. The caller of each ground-truth method is identified by its
    module name.

    Args:
        allowed: Module-name prefixes that may read (default: this module, the detector, which
            is simulated perception, and the backend itself).
    """

    ALLOWED = ("dooropen.evaluation", "dooropen.detector", "dooropen.backend")

    def __init__(self, allowed: tuple[str, ...] = ALLOWED) -> None:
        self.allowed = allowed
        self.is_armed = False
        self.refused = 0
        self._views: dict[int, GuardedTruth] = {}

    @contextmanager
    def armed(self) -> Iterator[TruthGuard]:
        """Arm the guard for the duration of the block."""
        before = self.is_armed
        self.is_armed = True
        try:
            yield self
        finally:
            self.is_armed = before

    def view(self, truth: GroundTruth) -> GroundTruth:
        """The guarded view of `truth` (what the backend hands out)."""
        v = self._views.get(id(truth))
        if v is None or v.inner is not truth:
            v = self._views[id(truth)] = GuardedTruth(truth, self)
        return v

    def check(self, what: str, depth: int = 2) -> None:
        """Raise if armed and the caller `depth` frames up is not an allowed module."""
        if not self.is_armed:
            return
        caller = sys._getframe(depth).f_globals.get("__name__", "?")
        if not caller.startswith(self.allowed):
            self.refused += 1
            raise GroundTruthAccessError(
                f"{caller} read the ground truth ({what}) while the machine runs; only "
                f"{', '.join(self.allowed)} may (controllers use the robot side)"
            )


class GuardedTruth(GroundTruth):
    """A `GroundTruth` whose every read is checked by a `TruthGuard`."""

    def __init__(self, inner: GroundTruth, guard: TruthGuard) -> None:
        self.inner, self._guard = inner, guard

    def door(self) -> DoorTruth:
        self._guard.check("door")
        return self.inner.door()

    def base_pose(self) -> tuple[float, float, float]:
        self._guard.check("base_pose")
        return self.inner.base_pose()

    def base_velocity(self) -> tuple[float, float, float]:
        self._guard.check("base_velocity")
        return self.inner.base_velocity()

    def T_world_odom(self) -> pin.SE3:
        self._guard.check("T_world_odom")
        return self.inner.T_world_odom()

    def robot_contacts(self) -> tuple[Contact, ...]:
        self._guard.check("robot_contacts")
        return self.inner.robot_contacts()

    def judge_sample(self) -> tuple[float, float, float, float, float, float, float, float]:
        self._guard.check("judge_sample")
        return self.inner.judge_sample()

    def frame_contact_peak(self) -> tuple[float, str]:
        self._guard.check("frame_contact_peak")
        return self.inner.frame_contact_peak()

    def leaf_contact_peak(self) -> tuple[float, str]:
        self._guard.check("leaf_contact_peak")
        return self.inner.leaf_contact_peak()

    def T_world_frame(self, body: str) -> pin.SE3:
        self._guard.check("T_world_frame")
        return self.inner.T_world_frame(body)

    def handle_torque(self) -> float:
        self._guard.check("handle_torque")
        return self.inner.handle_torque()

    def hand_load(self, side: str) -> float:
        self._guard.check("hand_load")
        return self.inner.hand_load(side)


class LoadMonitor:
    """Step hook: the largest handle torque and the largest wrist load while it is `active`.

    Both are averaged over `window` physics steps (10 ms): the peak of a sustained push, not
    the single-step spike of an impact (a spring-damper contact's first step).

    Attributes:
        max_handle_torque: Largest torque of the robot on the lever about its axis [N·m].
        max_hand_force: Largest wrist force beyond the hand's weight while active [N].
        active: Set by the caller (e.g. while turning and pushing).
    """

    def __init__(self, window: int = 5) -> None:
        self.max_handle_torque = 0.0
        self.max_hand_force = 0.0
        self.active = False
        self._torques: deque[float] = deque(maxlen=window)
        self._loads: deque[float] = deque(maxlen=window)

    def __call__(self, backend: Backend) -> None:
        self.observe(backend.ground_truth)

    def observe_samples(self, s: TruthSamples) -> None:
        """Take the ground truth of a batch of physics steps (as `observe` after each; the
        wrist load counts in the steps it was measured, i.e. those the watch was `active`)."""
        torques = self._torques
        tau = s.handle_torque
        if tau.any() or any(torques):  # the same sums as `observe`, step by step
            for x in tau.tolist():
                torques.append(x)
                self.max_handle_torque = max(self.max_handle_torque, sum(torques) / len(torques))
        else:  # no torque in the window nor the batch: the averages are 0
            torques.extend(tau[-(torques.maxlen or 1) :].tolist())
            self.max_handle_torque = max(self.max_handle_torque, 0.0)
        loads = self._loads
        if np.isnan(s.hand_load).all():  # not active in any of these steps
            loads.clear()
            return
        for x in s.hand_load.tolist():
            if math.isnan(x):
                loads.clear()
            else:
                loads.append(x)
                self.max_hand_force = max(self.max_hand_force, sum(loads) / len(loads))

    def observe(self, gt: GroundTruth) -> None:
        """Read the ground truth after a physics step."""
        self._torques.append(gt.handle_torque())
        self.max_handle_torque = max(
            self.max_handle_torque, sum(self._torques) / len(self._torques)
        )
        if self.active:
            self._loads.append(max(gt.hand_load("left"), gt.hand_load("right")))
            self.max_hand_force = max(self.max_hand_force, sum(self._loads) / len(self._loads))
        else:
            self._loads.clear()


@dataclass(frozen=True)
class Verdict:
    """The strict evaluation of an episode.

    Attributes:
        success: The machine said SUCCESS and the ground truth confirms it.
        reasons: Why the ground truth refuses a claimed SUCCESS (empty otherwise).
        base_past_doorway_m: Final distance of base_footprint past the doorway plane [m].
        inside_corridor: The final base position is within the doorway's width.
        latch_released: The bolt cleared the strike while the door was closed.
        t_bolt_cleared: First time the bolt cleared the strike with the door closed [s].
        t_door_moved: First time the door was open more than `DOOR_MOVED_RAD` [s].
        max_frame_contact_N: Largest per-body, per-step sum of robot↔wall/frame forces [N].
        max_frame_contact_body: The robot body of that largest sum ("" if none).
        max_leaf_contact_N: Largest per-part, per-step robot↔leaf contact force [N]
            (`MuJoCoTruth.leaf_contact_peak`: the leaf's plate and rose, not the handle).
        max_leaf_contact_part: The robot part of that largest force ("" if none).
        max_leaf_contact_t_s: When it was [s] (None if the robot never touched the leaf).
    """

    success: bool
    reasons: tuple[str, ...]
    base_past_doorway_m: float
    inside_corridor: bool
    latch_released: bool
    t_bolt_cleared: float | None
    t_door_moved: float | None
    max_frame_contact_N: float
    max_frame_contact_body: str
    max_leaf_contact_N: float
    max_leaf_contact_part: str
    max_leaf_contact_t_s: float | None


class Evaluator:
    """Step hook that reads the ground truth after every physics step and judges the episode.

    Args:
        door: The door the scene was built from.
        trace_every: Sample the plot trace every this many steps.
    """

    def __init__(self, door: DoorSpec, trace_every: int = 10) -> None:
        self.door = door
        self.trace = Trace()
        self.every = max(1, int(trace_every))
        self.n = 0
        self.max_frame = 0.0
        self.max_frame_body = ""
        self.max_leaf = 0.0
        self.max_leaf_part = ""
        self.t_max_leaf: float | None = None
        self.max_door = 0.0
        self.max_handle = 0.0
        self.max_speed = 0.0
        self.max_yaw_rate = 0.0
        self.t_bolt_cleared: float | None = None
        self.t_door_moved: float | None = None
        self.t_past: float | None = None
        self.pose: tuple[float, float, float] | None = None

    def __call__(self, backend: Backend) -> None:
        self.observe(backend.ground_truth, backend.time)

    def observe_samples(self, s: TruthSamples) -> None:
        """Take the ground truth of a batch of physics steps, row by row as `observe` would
        (vectorised: the same maxima, first times and trace)."""
        k = len(s)
        if k == 0:
            return
        f = s.frame_peak
        j = int(f.argmax())
        if f[j] > self.max_frame:
            self.max_frame, self.max_frame_body = float(f[j]), s.frame_body[j]
        leaf = s.leaf_peak
        j = int(leaf.argmax())
        if leaf[j] > self.max_leaf:
            self.max_leaf, self.max_leaf_part = float(leaf[j]), s.leaf_part[j]
            self.t_max_leaf = float(s.t[j])
        hinge, handle, bolt, x, y = (s.judge[:, c] for c in range(5))
        speed, wz = s.judge[:, 6], s.judge[:, 7]
        self.max_door = max(self.max_door, float(hinge.max()))
        self.max_handle = max(self.max_handle, float(handle.max()))
        if self.t_door_moved is None:
            moved = np.flatnonzero(hinge > DOOR_MOVED_RAD)
            last = int(moved[0]) if len(moved) else k - 1  # the bolt counts up to that step
            if self.t_bolt_cleared is None:
                cleared = np.flatnonzero(bolt[: last + 1] <= BOLT_CLEAR_M)
                if len(cleared):
                    self.t_bolt_cleared = float(s.t[cleared[0]])
            if len(moved):
                self.t_door_moved = float(s.t[last])
        self.max_speed = max(self.max_speed, float(speed.max()))
        self.max_yaw_rate = max(self.max_yaw_rate, float(np.abs(wz).max()))
        self.pose = (float(x[-1]), float(y[-1]), float(s.judge[-1, 5]))
        if self.t_past is None:
            past = np.flatnonzero((x >= PAST_DOORWAY_M) & (np.abs(y) < self.door.width / 2))
            if len(past):
                self.t_past = float(s.t[past[0]])
        first = (-self.n) % self.every
        if first < k:
            tr = self.trace
            rows = s.judge[first :: self.every]
            tr.t.extend(s.t[first :: self.every].tolist())
            tr.base.extend(map(tuple, rows[:, 3:6].tolist()))
            tr.speed.extend(rows[:, 6].tolist())
            tr.yaw_rate.extend(rows[:, 7].tolist())
            tr.door.extend(rows[:, 0].tolist())
            tr.handle.extend(rows[:, 1].tolist())
        self.n += k

    def observe(self, gt: GroundTruth, t: float) -> None:
        """Take one physics step's ground truth at simulation time `t` [s]."""
        f, body = gt.frame_contact_peak()  # summed per robot body, this step
        if f > self.max_frame:
            self.max_frame, self.max_frame_body = f, body
        leaf, leaf_part = leaf_peak_of(gt)  # (0 where not measured, as the batches have it)
        if leaf > self.max_leaf:
            self.max_leaf, self.max_leaf_part, self.t_max_leaf = leaf, leaf_part, t
        hinge, handle, bolt, x, y, yaw, speed, wz = gt.judge_sample()
        if hinge > self.max_door:
            self.max_door = hinge
        if handle > self.max_handle:
            self.max_handle = handle
        if self.t_door_moved is None:
            if self.t_bolt_cleared is None and bolt <= BOLT_CLEAR_M:
                self.t_bolt_cleared = t  # (a door unlatched from the start clears at once)
            if hinge > DOOR_MOVED_RAD:
                self.t_door_moved = t
        if speed > self.max_speed:
            self.max_speed = speed
        if abs(wz) > self.max_yaw_rate:
            self.max_yaw_rate = abs(wz)
        self.pose = (x, y, yaw)
        if self.t_past is None and x >= PAST_DOORWAY_M and abs(y) < self.door.width / 2:
            self.t_past = t
        if self.n % self.every == 0:
            tr = self.trace
            tr.t.append(t)
            tr.base.append((x, y, yaw))
            tr.speed.append(speed)
            tr.yaw_rate.append(wz)
            tr.door.append(hinge)
            tr.handle.append(handle)
        self.n += 1

    @property
    def latch_released(self) -> bool:
        """The bolt cleared the strike before the door moved."""
        return self.t_bolt_cleared is not None

    def verdict(self, machine_success: bool, final_pose: tuple[float, float, float]) -> Verdict:
        """Judge the episode.

        Args:
            machine_success: The machine reported SUCCESS.
            final_pose: True final (x, y, yaw) of the base in the doorway frame.
        """
        x, y, _ = final_pose
        inside = abs(y) < self.door.width / 2
        reasons = []
        if machine_success:
            if x < PAST_DOORWAY_M:
                reasons.append(f"base only {x:.2f} m past the doorway (needs {PAST_DOORWAY_M})")
            if not inside:
                reasons.append(f"base outside the doorway corridor (y = {y:.2f} m)")
            if not self.latch_released:
                reasons.append(
                    "the latch was not released by the handle (the bolt never cleared the "
                    "strike with the door closed)"
                    if self.t_door_moved is None
                    else f"the door moved at {self.t_door_moved:.2f} s with the bolt still in "
                    "the strike (forced, not unlatched)"
                )
            if self.max_frame > MAX_FRAME_CONTACT_N:
                reasons.append(
                    f"robot hit the wall/frame with {self.max_frame:.0f} N "
                    f"({self.max_frame_body}; limit {MAX_FRAME_CONTACT_N:.0f} N)"
                )
        return Verdict(
            success=machine_success and not reasons,
            reasons=tuple(reasons),
            base_past_doorway_m=x,
            inside_corridor=inside,
            latch_released=self.latch_released,
            t_bolt_cleared=self.t_bolt_cleared,
            t_door_moved=self.t_door_moved,
            max_frame_contact_N=self.max_frame,
            max_frame_contact_body=self.max_frame_body,
            max_leaf_contact_N=self.max_leaf,
            max_leaf_contact_part=self.max_leaf_part,
            max_leaf_contact_t_s=self.t_max_leaf,
        )
