"""A safety monitor on the robot side: stop everything when a sense passes its limit.

`SafetyMonitor` wraps the backend the machine drives (same interface). Every control period
(`PERIOD_STEPS` physics steps, 20 ms) it reads only what a PR2 senses — joint efforts, the
wrist force/torque sensors, odometry against the base command, the arm's encoders against the
trajectory it was sent — and when a limit is passed it stops all motion at once (base command
zero, every commanded joint held where it is) and raises `SafetyStopError`, so the episode ends in
FAILURE with the reason `safety: …`. From then on every motion command raises too.

It also watches odometry for jumps it does not stop for: a pose that moved much farther in
one control period than the velocity odometry reports (a wheel slip, a bump, a reset) is
recorded in `odometry_jumps`, so that a FAILURE after it can say so.

The limits sit above what nominal episodes reach (measured: `docs/reliability.md`) and below
what hurts the robot or the door: a stall is the base pushing something it cannot move, a
saturated joint held for seconds is the arm pinned, a wrist force of hundreds of newtons is
the hand caught.
"""

from __future__ import annotations

import logging
import math
from bisect import bisect_right
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from dooropen.backend.base import Backend
from dooropen.backend.wrapper import BackendWrapper
from dooropen.exceptions import DoorOpenError, InvalidSpecError, range_problems
from dooropen.kinematics import RobotModel

__all__ = ["PERIOD_STEPS", "SafetyLimits", "SafetyMonitor", "SafetyStopError"]

log = logging.getLogger(__name__)

# (a C call: `ndarray.any` goes through Python)
try:  # numpy's C function itself: `np.count_nonzero` adds a Python dispatch (~0.3 us a call)
    from numpy._core._multiarray_umath import count_nonzero as _count
except ImportError:  # pragma: no cover (another numpy layout)
    _count = np.count_nonzero
#: Physics steps per check (one control period of the arm and the base, 20 ms at 2 ms).
PERIOD_STEPS = 10
#: A jump of odometry: its pose moved this much farther in one control period than its
#: reported velocity accounts for [m] (the base moves at most ~1 cm in 20 ms).
ODOMETRY_JUMP_M = 0.02


class SafetyStopError(DoorOpenError):
    """The safety monitor stopped the robot; the message starts with `safety: `."""


@dataclass(frozen=True)
class SafetyLimits:
    """Limits of the robot-side senses.

    Attributes:
        wrist_force: Largest force at either wrist sensor [N].
        saturation: Share of a joint's effort limit counted as saturated.
        saturation_time: Longest time an arm joint may stay saturated [s].
        stall_speed: Base commands slower than this are not watched [m/s].
        stall_ratio: The base is stalled below this share of its commanded speed.
        stall_time: Longest stall [s].
        tracking_error: Largest error of an arm joint behind its trajectory [rad].
        tracking_time: Longest time that error may last [s].
    """

    wrist_force: float = 600.0
    saturation: float = 0.98
    saturation_time: float = 10.0
    stall_speed: float = 0.05
    stall_ratio: float = 0.1
    stall_time: float = 2.0
    tracking_error: float = 1.2
    tracking_time: float = 3.0

    def __post_init__(self) -> None:
        problems = range_problems(
            ("wrist_force", self.wrist_force, 1.0, 1e4),
            ("saturation", self.saturation, 0.1, 1.0),
            ("saturation_time", self.saturation_time, 0.0, 60.0),
            ("stall_speed", self.stall_speed, 0.0, 1.0),
            ("stall_ratio", self.stall_ratio, 0.0, 1.0),
            ("stall_time", self.stall_time, 0.0, 60.0),
            ("tracking_error", self.tracking_error, 0.01, 10.0),
            ("tracking_time", self.tracking_time, 0.0, 60.0),
        )
        if problems:
            raise InvalidSpecError(problems)


class SafetyMonitor(BackendWrapper):
    """Watches the robot's senses every control period and stops it past a limit.

    Args:
        inner: The backend to protect.
        limits: The limits (default `SafetyLimits()`).
        robot: The kinematic model (its URDF effort limits); built if None.
        enforce: False only records the worst values (`worst`), for calibration.
    """

    def __init__(
        self,
        inner: Backend,
        limits: SafetyLimits | None = None,
        robot: RobotModel | None = None,
        enforce: bool = True,
    ) -> None:
        super().__init__(inner)
        self.limits = limits or SafetyLimits()
        self.enforce = enforce
        self.tripped = ""
        self.t_tripped: float | None = None
        self._worst: dict[str, float] = {}  # the scalar ones; per joint in the arrays below
        self._sat_worst = np.zeros(0)
        self._track_worst = np.zeros(0)  # per joint-state index
        model = (robot or RobotModel()).model
        self._effort_limit: dict[str, float] = {}
        for j in range(1, model.njoints):
            name = model.names[j]
            if model.joints[j].nv == 1 and name.startswith(("l_", "r_")) and "gripper" not in name:
                lim = float(model.effortLimit[model.joints[j].idx_v])
                if lim > 0:
                    self._effort_limit[name] = lim
        self._base_cmd = (0.0, 0.0, 0.0)
        self._traj: dict[str, tuple[np.ndarray, np.ndarray]] = {}  # joint -> (times, positions)
        self._since: dict[str, float] = {}
        self._names: tuple[str, ...] | None = None  # the joint-state names indexed below
        self._index: dict[str, int] = {}
        self._sat_names: list[str] = []
        self._sat_keys: list[str] = []
        self._sat_pos: dict[str, int] = {}
        self._sat_idx = np.zeros(0, int)
        self._sat_lim = np.zeros(0)
        self._track_keys: list[str] = []
        self._table: _TrajTable | None = None  # the trajectories by group, rebuilt on change
        self._since_check = 0  # physics steps since the last check
        self._odom: tuple[float, float, float, float] | None = None  # stamp, x, y, speed
        #: Each odometry jump seen: (simulation time [s], its size [m]).
        self.odometry_jumps: list[tuple[float, float]] = []

    def reset(
        self, start: tuple[float, float, float] = (-1.5, 0.0, 0.0), pose: str = "tucked"
    ) -> None:
        super().reset(start, pose)
        self._odom = None  # a reset moves odometry: no jump

    # -- commands: remembered for the checks, refused once stopped ---------------------------
    def _refuse(self) -> None:
        if self.tripped:
            raise SafetyStopError(f"{self.tripped} (robot stopped; no more motion)")

    def set_base_velocity(self, vx: float, vy: float, wz: float) -> None:
        self._refuse()
        super().set_base_velocity(vx, vy, wz)
        self._base_cmd = (float(vx), float(vy), float(wz))

    def set_joint_targets(self, targets: Mapping[str, float]) -> None:
        self._refuse()
        super().set_joint_targets(targets)
        dropped = [n for n in targets if self._traj.pop(n, None) is not None]
        if dropped:  # (the table holds the trajectories only: a servo's targets keep it)
            self._table = None

    def set_joint_trajectory(
        self, names: Sequence[str], times: Sequence[float], positions: np.ndarray
    ) -> None:
        self._refuse()
        super().set_joint_trajectory(names, times, positions)
        t = self.time + np.asarray(times, float)
        q = np.asarray(positions, float).reshape(len(t), len(names))
        for k, n in enumerate(names):
            self._traj[n] = (t, q[:, k])
        self._table = None

    def set_gripper(self, side, gap: float, effort: float = 50.0) -> None:  # type: ignore[no-untyped-def]
        self._refuse()
        super().set_gripper(side, gap, effort)

    def set_head(self, pan: float, tilt: float) -> None:
        self._refuse()
        super().set_head(pan, tilt)

    # -- the checks ---------------------------------------------------------------------------
    def step(self, n: int = 1) -> None:
        self._refuse()
        left = int(n)
        if self._since_check and left >= PERIOD_STEPS and left % PERIOD_STEPS == 0:
            # A caller stepping whole periods off the checks' phase (after a feel loop's
            # 5-step periods or an odd wait): check now, fewer than PERIOD_STEPS steps after
            # the last check, so that the checks fall on its periods' ends and each period is
            # stepped whole (one rollout, not 7 steps and 3 single ones).
            self._since_check = 0
            self._checked()
        while left > 0:
            # every PERIOD_STEPS physics steps, however the caller splits them
            k = min(PERIOD_STEPS - self._since_check, left)
            self.inner.step(k)
            left -= k
            self._since_check += k
            if self._since_check < PERIOD_STEPS:
                continue
            self._since_check = 0
            self._checked()

    def _checked(self) -> None:
        """Run the checks; stop the robot and raise if one failed (`enforce`)."""
        reason = self._check()
        if reason and self.enforce:
            self._stop(reason)
            raise SafetyStopError(reason)

    @property
    def worst(self) -> dict[str, float]:
        """The worst value each check saw (`<check>:<joint>`), and how long each limit was
        passed (`…_s`) [s]: the calibration record."""
        out = dict(self._worst)
        if self._names is not None:
            for keys, values in (
                (self._sat_keys, self._sat_worst),
                (self._track_keys, self._track_worst),
            ):
                out.update(
                    (k, v) for k, v in zip(keys, values.tolist(), strict=True) if v > -math.inf
                )
        return out

    def _over(self, key: str, bad: bool, value: float, limit_s: float) -> bool:
        """Track how long `bad` has held for `key`; True once it held longer than `limit_s`."""
        self._worst[key] = max(self._worst.get(key, -math.inf), value)
        return self._timer(key, bad, limit_s)

    def _timer(self, key: str, bad: bool, limit_s: float) -> bool:
        """The time part of `_over` (the worst value kept by the caller)."""
        if not bad:
            self._since.pop(key, None)
            return False
        t0 = self._since.setdefault(key, self.time)
        self._worst[key + "_s"] = max(self._worst.get(key + "_s", 0.0), self.time - t0)
        return self.time - t0 > limit_s

    def _over_all(
        self, keys: Sequence[str], pos: Mapping[str, int], bad: np.ndarray, limit_s: float
    ) -> int:
        """`_timer` for many keys at once: the index of the first over its time, or -1.

        Only keys that are bad or were bad at the last check go through Python (`pos`: each
        key's index in `keys`).
        """
        since = self._since
        todo = np.flatnonzero(bad).tolist() if _count(bad) else []
        if since:
            todo = sorted({*todo, *(pos[key] for key in since if key in pos)})
        first = -1
        for k in todo:
            if self._timer(keys[k], bool(bad[k]), limit_s) and first < 0:
                first = k
        return first

    def _indices(self, names: tuple[str, ...]) -> None:
        """Index the joint state's names (once: they do not change)."""
        if names is self._names or names == self._names:
            return
        self._names, self._index = names, {n: i for i, n in enumerate(names)}
        have = [n for n in self._effort_limit if n in self._index]
        self._sat_names = have
        self._sat_keys = [f"sat:{n}" for n in have]
        self._sat_pos = {key: k for k, key in enumerate(self._sat_keys)}
        self._sat_worst = np.full(len(have), -math.inf)
        self._track_keys = [f"track:{n}" for n in names]
        self._track_worst = np.full(len(names), -math.inf)
        self._sat_idx = np.array([self._index[n] for n in have], int)
        self._sat_lim = np.array([self._effort_limit[n] for n in have], float)
        self._table = None

    def _check(self) -> str:
        lim = self.limits
        for side in ("left", "right"):
            f = math.hypot(*self.inner.wrist_wrench(side).force.tolist())
            self._worst["wrist_force"] = max(self._worst.get("wrist_force", 0.0), f)
            if f > lim.wrist_force:
                return f"safety: {side} wrist force {f:.0f} N above {lim.wrist_force:.0f} N"
        js = self.inner.joint_state()
        self._indices(js.names)
        share = np.abs(js.effort[self._sat_idx]) / self._sat_lim
        np.fmax(self._sat_worst, share, out=self._sat_worst)
        k = self._over_all(
            self._sat_keys, self._sat_pos, share >= lim.saturation, lim.saturation_time
        )
        if k >= 0:
            name, limit = self._sat_names[k], self._sat_lim[k]
            return (
                f"safety: {name} saturated ({share[k]:.0%} of {limit:.0f}) for more than "
                f"{lim.saturation_time:.1f} s"
            )
        if self._traj:
            table = self._table = self._table or _TrajTable.build(self._traj, self._index)
            err = np.abs(js.position[table.idx] - table.want(self.time))
            tw = self._track_worst
            tw[table.idx] = np.fmax(tw[table.idx], err)
            k = self._over_all(table.keys, table.pos, err > lim.tracking_error, lim.tracking_time)
            if k >= 0:
                return (
                    f"safety: {table.names[k]} {err[k]:.2f} rad behind its trajectory for "
                    f"more than {lim.tracking_time:.1f} s"
                )
        cmd = math.hypot(self._base_cmd[0], self._base_cmd[1])
        watched = cmd > lim.stall_speed
        o = self.inner.odometry()
        speed = o.speed if watched else 0.0
        self._watch_odometry(o.stamp, o.x, o.y, o.speed)
        stalled = watched and speed < lim.stall_ratio * cmd
        ratio = speed / cmd if watched else 1.0
        if self._over("stall", stalled, -ratio, lim.stall_time):
            return (
                f"safety: base stalled ({speed:.2f} m/s of {cmd:.2f} m/s commanded) for more "
                f"than {lim.stall_time:.1f} s"
            )
        return ""

    def _watch_odometry(self, stamp: float, x: float, y: float, speed: float) -> None:
        """Record a jump: the pose moved farther than the reported speed accounts for."""
        last, self._odom = self._odom, (stamp, x, y, speed)
        if last is None or stamp <= last[0]:
            return
        moved = math.hypot(x - last[1], y - last[2])
        jump = moved - max(speed, last[3]) * (stamp - last[0])
        if jump > ODOMETRY_JUMP_M:
            self.odometry_jumps.append((stamp, moved))
            log.warning("odometry jumped %.1f cm at %.2f s", 100 * moved, stamp)

    def _stop(self, reason: str) -> None:
        """Stop all motion now: base command zero, every joint held where it is."""
        self.tripped, self.t_tripped = reason, self.time
        log.warning("%s at %.2f s: stopping", reason, self.time)
        self.inner.set_base_velocity(0.0, 0.0, 0.0)
        js = self.inner.joint_state()
        held = {n: float(p) for n, p in zip(js.names, js.position, strict=True)}
        held = {n: v for n, v in held.items() if n in self._effort_limit or n in self._traj}
        if held:
            self.inner.set_joint_targets(held)
        self._traj.clear()
        self._table = None


@dataclass(frozen=True)
class _TrajTable:
    """The watched trajectories as matrices: one group per trajectory command.

    Attributes:
        names: The joints, in the order they were commanded.
        keys: Their keys in `SafetyMonitor.worst` (`track:<joint>`).
        pos: Each key's index in `keys`.
        idx: Their indices in the joint state.
        groups: Per command: its times [s] (a list), positions (n, k) [rad], each segment's
            slope (n - 1, k) [rad/s] and its columns in `names` (None: all, in order).
    """

    names: tuple[str, ...]
    keys: tuple[str, ...]
    pos: Mapping[str, int]
    idx: np.ndarray
    groups: tuple[tuple[list[float], np.ndarray, np.ndarray, np.ndarray | None], ...]

    @staticmethod
    def build(
        traj: Mapping[str, tuple[np.ndarray, np.ndarray]], index: Mapping[str, int]
    ) -> _TrajTable:
        """The table of `traj` (joint -> (times, positions)), joints indexed by `index`."""
        names = tuple(n for n in traj if n in index)
        cols: dict[int, tuple[np.ndarray, list[np.ndarray], list[int]]] = {}
        for c, n in enumerate(names):
            t, q = traj[n]
            g = cols.setdefault(id(t), (t, [], []))
            g[1].append(q)
            g[2].append(c)
        groups = []
        for t, qs, cs in cols.values():
            q = np.stack(qs, axis=1)
            # (each segment's slope as `want` computed it per call: the same numbers)
            slope = (q[1:] - q[:-1]) / (t[1:] - t[:-1])[:, None]
            whole = len(cols) == 1 and cs == list(range(len(names)))
            groups.append((t.tolist(), q, slope, None if whole else np.array(cs, int)))
        keys = tuple(f"track:{n}" for n in names)
        pos = {key: k for k, key in enumerate(keys)}
        return _TrajTable(names, keys, pos, np.array([index[n] for n in names], int), tuple(groups))

    def want(self, t: float) -> np.ndarray:
        """Every joint's trajectory position at time `t`, as `np.interp` gives it [rad]."""
        out = None
        for times, q, slope, cols in self.groups:
            if t <= times[0]:
                v = q[0]
            elif t >= times[-1]:
                v = q[-1]
            else:
                j = bisect_right(times, t) - 1
                v = slope[j] * (t - times[j]) + q[j]
            if cols is None:
                return v.copy() if v.base is q else v
            if out is None:
                out = np.empty(len(self.names))
            out[cols] = v
        return out if out is not None else np.empty(0)
