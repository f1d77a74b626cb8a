"""The robot side of `MuJoCoBackend`: the base's velocity servo and odometry, the joints' servos.

What a PR2's controllers offer: a base that follows a body-frame velocity (and reports wheel
odometry with an error model), position servos on the joints that hold targets or follow
trajectories, and encoders and actuator efforts.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import mujoco
import numpy as np
import pinocchio as pin

from dooropen.backend.base import JointState, Odometry, OdometryNoise
from dooropen.backend.mujoco_senses import ForceSenses
from dooropen.backend.mujoco_truth import base_velocity_in_base, wrap_angle
from dooropen.exceptions import InvalidSpecError, UnknownNameError

__all__ = ["BASE_JOINTS", "LEAD_STEPS", "BaseServo", "JointServos", "planar"]

#: Steps of one `BaseServo.controls` call at most (the heading's extrapolation: 20 ms at 2 ms).
LEAD_STEPS = 10
#: The planar base's joints (x, y, yaw) above `base_footprint`.
BASE_JOINTS = ("base_x", "base_y", "base_yaw")


def planar(x: float, y: float, yaw: float) -> pin.SE3:
    """A planar pose (x [m], y [m], yaw [rad]) as an SE3."""
    c, s = math.cos(yaw), math.sin(yaw)
    return pin.SE3(np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]), np.array([x, y, 0.0]))


class BaseServo:
    """The base's velocity servo (commands time out) and its wheel odometry.

    Args:
        model: The compiled scene. data: Its state.
        noise: Wheel-odometry error model; None for exact odometry.
        command_timeout: A command older than this is dropped [s].
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        noise: OdometryNoise | None,
        command_timeout: float,
    ) -> None:
        self._m, self._d = model, data
        self.noise = noise
        self.command_timeout = float(command_timeout)
        self.qadr = [int(model.joint(n).qposadr[0]) for n in BASE_JOINTS]
        self.dadr = [int(model.joint(n).dofadr[0]) for n in BASE_JOINTS]
        self.act = [int(model.actuator(n).id) for n in BASE_JOINTS]
        a = self.act[0]
        self._cols: slice | list[int] = (
            slice(a, a + 3) if self.act == [a, a + 1, a + 2] else self.act
        )
        self._lead: dict[int, np.ndarray] = {}
        mass = model.body_subtreemass[model.body("base_footprint").id]
        self._tau = float(mass / model.actuator_gainprm[self.act[0], 0])
        self.reset(pin.SE3.Identity())

    def reset(self, T_world_odom: pin.SE3) -> None:
        """Start odometry at the base's current pose (`T_world_odom`) and stop the base."""
        self.T_world_odom = T_world_odom.copy()
        R, t = T_world_odom.rotation, T_world_odom.translation
        # odom's origin in the world, planar: x [m], y [m], cos and sin of its yaw
        self._origin = (float(t[0]), float(t[1]), float(R[0, 0]), float(R[1, 0]))
        self._origin_yaw = math.atan2(R[1, 0], R[0, 0])
        self._odom = np.zeros(3)  # integrated (x, y, yaw) in odom, used with the noise model
        n = self.noise
        self._rng = np.random.default_rng(n.seed if n is not None else 0)
        self._bias = self._rng.normal(0.0, n.scale_sigma, size=2) if n is not None else np.zeros(2)
        self._slip = np.zeros(2)
        self._cmd_xyw = (0.0, 0.0, 0.0)  # the body-frame command (read every step)
        self._moving = False  # the command is not zero
        self._cmd_time = -math.inf
        self._d.ctrl[self.act] = 0.0
        #: Largest commanded planar speed [m/s] and yaw rate [rad/s] since the reset.
        self.max_command = (0.0, 0.0)

    def command(self, vx: float, vy: float, wz: float) -> None:
        """Set the body-frame velocity command [m/s, m/s, rad/s]."""
        vx, vy, wz = float(vx), float(vy), float(wz)
        if not (math.isfinite(vx) and math.isfinite(vy) and math.isfinite(wz)):
            raise InvalidSpecError([f"base velocity must be finite, got {[vx, vy, wz]}"])
        self._cmd_xyw = (vx, vy, wz)
        self._turn = np.array([[vx, vy], [-vy, vx]])  # (cos, sin) @ this: the world x, y
        self._moving = vx != 0.0 or vy != 0.0 or wz != 0.0
        self._cmd_time = float(self._d.time)
        self.max_command = (
            max(self.max_command[0], math.hypot(vx, vy)),
            max(self.max_command[1], abs(wz)),
        )

    @property
    def moving(self) -> bool:
        """A command other than zero holds (it has not timed out)."""
        return self._moving and self._d.time - self._cmd_time <= self.command_timeout

    def controls(self, times: np.ndarray, ctrl: np.ndarray) -> None:
        """Write the base actuators' controls before each of the next steps into `ctrl`.

        Standing still (no command, or one older than `command_timeout` at a step): zeros.
        Moving: the body-frame command turned to the world by the heading, led by the
        servo's time constant, so that a body-frame velocity is tracked while turning (as the
        PR2's wheel-level base controller does). The heading and its rate are read once, now,
        and extrapolated over the steps (at most `LEAD_STEPS` ahead, 20 ms): the lead is
        exact at the first step (`apply`) and off by the change of the yaw rate in between
        (about 1e-3 rad at the acceleration limits: 0.5 mm/s of a 0.5 m/s command).

        Args:
            times: Simulation time before each of the next steps [s], from now.
            ctrl: (len(times), nu) controls of those steps; the base's columns are written.
        """
        d, cols = self._d, self._cols
        if not self._moving or times[0] - self._cmd_time > self.command_timeout:
            ctrl[:, cols] = 0.0
            return
        k = len(times)
        lead = self._lead.get(k)
        if lead is None:  # the lead's time from now: tau + i dt
            lead = self._lead[k] = self._tau + (times - times[0])
        yaw = lead * d.qvel[self.dadr[2]]
        yaw += d.qpos[self.qadr[2]]
        cs = np.empty((k, 2))
        np.cos(yaw, out=cs[:, 0])
        np.sin(yaw, out=cs[:, 1])
        xy = np.empty((k, 3))
        np.matmul(cs, self._turn, out=xy[:, :2])  # (c vx - s vy, s vx + c vy)
        xy[:, 2] = self._cmd_xyw[2]
        if times[-1] - self._cmd_time > self.command_timeout:
            xy[times - self._cmd_time > self.command_timeout] = 0.0
        ctrl[:, cols] = xy

    def apply(self) -> None:
        """Write the command to the actuators before one physics step: `controls` of that
        step alone (the lead read at the step itself)."""
        d = self._d
        ctrl, act = d.ctrl, self.act
        if not self._moving or d.time - self._cmd_time > self.command_timeout:
            ctrl[act[0]] = ctrl[act[1]] = ctrl[act[2]] = 0.0
            return
        yaw = d.qpos[self.qadr[2]] + d.qvel[self.dadr[2]] * self._tau
        c, s = math.cos(yaw), math.sin(yaw)
        vx, vy, wz = self._cmd_xyw
        ctrl[act[0]] = c * vx - s * vy
        ctrl[act[1]] = s * vx + c * vy
        ctrl[act[2]] = wz

    def _measured_velocity(self) -> np.ndarray:
        """The wheels' velocity reading: true velocity with the scale bias and this step's slip."""
        v = base_velocity_in_base(self._d, self.qadr, self.dadr)
        if self.noise is not None:
            v[:2] *= 1.0 + self._bias[0] + self._slip[0]
            v[2] *= 1.0 + self._bias[1] + self._slip[1]
        return v

    def integrate(self, dt: float) -> None:
        """Integrate the noisy odometry over one physics step (after it) [s]."""
        if self.noise is None:
            return
        self._slip = self._rng.normal(0.0, self.noise.slip_sigma, size=2)
        v = self._measured_velocity()
        yaw = self._odom[2]
        c, s = math.cos(yaw), math.sin(yaw)
        self._odom += dt * np.array([c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]])

    def integrate_rows(self, rows: np.ndarray, dt: float) -> None:
        """`integrate` after each of steps already taken, from their state rows (time, qpos,
        qvel first: `mujoco.rollout`'s), with the same slips and arithmetic [s].

        Args:
            rows: One row per step, in order. dt: The physics step [s].
        """
        n = self.noise
        if n is None or len(rows) == 0:
            return
        slips = self._rng.normal(0.0, n.slip_sigma, size=(len(rows), 2))  # (as step by step)
        nq = self._m.nq
        cols = [1 + self.qadr[2], *(1 + nq + a for a in self.dadr)]
        b0, b1 = self._bias.tolist()
        x, y, yaw_o = self._odom.tolist()
        cos, sin = math.cos, math.sin
        for (yaw, vxw, vyw, wz), (s0, s1) in zip(
            rows[:, cols].tolist(), slips.tolist(), strict=True
        ):
            c, s = cos(yaw), sin(yaw)  # the wheels' reading: `_measured_velocity`
            f = 1.0 + b0 + s0
            v0, v1, v2 = (c * vxw + s * vyw) * f, (-s * vxw + c * vyw) * f, wz * (1.0 + b1 + s1)
            c, s = cos(yaw_o), sin(yaw_o)
            x += dt * (c * v0 - s * v1)
            y += dt * (s * v0 + c * v1)
            yaw_o += dt * v2
        self._odom[:] = (x, y, yaw_o)
        self._slip = slips[-1]

    def odometry(self, x: float, y: float, yaw: float) -> Odometry:
        """Odometry given the base's true world pose (used only when the odometry is exact).

        With a noise model, both the pose and the reported velocity carry the wheels' error
        (the scale bias and the last step's slip).
        """
        d = self._d
        if self.noise is None:  # planar: the base's pose relative to odom's origin
            tx, ty, c, s = self._origin
            dx, dy = x - tx, y - ty
            yaw0 = d.qpos.item(self.qadr[2])
            vxw, vyw, wz = (d.qvel.item(a) for a in self.dadr)
            cb, sb = math.cos(yaw0), math.sin(yaw0)
            return Odometry(
                float(d.time),
                c * dx + s * dy,
                -s * dx + c * dy,
                wrap_angle(yaw - self._origin_yaw),
                cb * vxw + sb * vyw,
                -sb * vxw + cb * vyw,
                wz,
            )
        v = self._measured_velocity()
        ox, oy, oyaw = self._odom[0], self._odom[1], wrap_angle(self._odom[2])
        return Odometry(float(d.time), float(ox), float(oy), float(oyaw), *map(float, v))


def _run(idx: np.ndarray) -> slice | np.ndarray:
    """`idx` as a slice if it is a run of consecutive indices, else itself."""
    a = int(idx[0]) if len(idx) else 0
    return slice(a, a + len(idx)) if np.array_equal(idx, np.arange(a, a + len(idx))) else idx


@dataclass
class _Trajectory:
    act: np.ndarray  # actuator ids
    times: np.ndarray  # absolute sim times, shape (n,)
    positions: np.ndarray  # (n, k)
    lo: np.ndarray  # the actuators' control range (k,)
    hi: np.ndarray
    last: np.ndarray = field(init=False)  # the last sample, clipped
    cols: slice | np.ndarray = field(init=False)  # `act` as a slice where it is one

    def __post_init__(self) -> None:
        self.last = self.positions[-1].clip(self.lo, self.hi)
        a = int(self.act[0]) if len(self.act) else 0
        run = np.array_equal(self.act, np.arange(a, a + len(self.act)))
        self.cols = slice(a, a + len(self.act)) if run else self.act


class JointServos:
    """Position servos of the robot's joints (torso, head, arms), their encoders and efforts.

    Args:
        model: The compiled scene. data: Its state.
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self._m, self._d = model, data
        self.names = tuple(
            model.joint(i).name
            for i in range(model.njnt)
            if not model.joint(i).name.startswith(("base_", "door_"))
        )
        self._jq = np.array([model.joint(n).qposadr[0] for n in self.names])
        self._jd = np.array([model.joint(n).dofadr[0] for n in self.names])
        # the same as slices where they are runs (the PR2's are: a slice's copy costs less)
        self._jq_at: slice | np.ndarray = _run(self._jq)
        self._jd_at: slice | np.ndarray = _run(self._jd)
        self.act: dict[str, int] = {}
        for a in range(model.nu):
            if model.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT:
                self.act[model.joint(model.actuator_trnid[a, 0]).name] = a
        effort_act = np.array([self.act.get(n, -1) for n in self.names])
        self._actuated = effort_act >= 0
        self._unactuated = np.flatnonzero(~self._actuated)
        self._effort_idx = np.maximum(effort_act, 0)
        limited = model.actuator_ctrllimited.astype(bool)
        self._lo = np.where(limited, model.actuator_ctrlrange[:, 0], -np.inf)
        self._hi = np.where(limited, model.actuator_ctrlrange[:, 1], np.inf)
        self._trajectories: list[_Trajectory] = []
        self._plan_times = np.zeros(0)
        self._act_of: dict[tuple[str, ...], np.ndarray] = {}  # `actuators`, by names

    def reset(self) -> None:
        """Drop all trajectories."""
        self._trajectories = []

    def state(self, senses: ForceSenses | None = None) -> JointState:
        """Encoders and actuator efforts [N·m or N] (0 for unactuated joints).

        Args:
            senses: Adds their effort noise, if any.
        """
        d = self._d
        effort = d.actuator_force[self._effort_idx]  # (indexing copies)
        effort[self._unactuated] = 0.0
        if senses is not None:
            effort = senses.efforts(effort, self._actuated)
        return JointState(
            float(d.time),
            self.names,
            d.qpos[self._jq_at].copy(),
            d.qvel[self._jd_at].copy(),
            effort,
        )

    def actuators(self, names: Sequence[str]) -> np.ndarray:
        """Actuator ids of named joints.

        Raises:
            UnknownNameError: A joint has no servo (the message lists those that do).
        """
        key = tuple(names)
        act = self._act_of.get(key)  # (a servo commands the same joints every period)
        if act is None:
            missing = [n for n in names if n not in self.act]
            if missing:
                raise UnknownNameError("actuated joint", missing[0], tuple(self.act))
            act = self._act_of[key] = np.array([self.act[n] for n in names], int)
            act.setflags(write=False)
        return act

    def _cancel(self, act: np.ndarray) -> None:
        if not self._trajectories:
            return
        cancel = set(act.tolist())
        keep = []
        for tr in self._trajectories:
            mask = np.array([a not in cancel for a in tr.act.tolist()], bool)  # (~np.isin)
            if mask.all():
                keep.append(tr)
            elif mask.any():
                keep.append(
                    _Trajectory(
                        tr.act[mask], tr.times, tr.positions[:, mask], tr.lo[mask], tr.hi[mask]
                    )
                )
        self._trajectories = keep

    def set_targets(self, targets: Mapping[str, float]) -> None:
        """Hold position targets (cancels the joints' trajectories)."""
        names = list(targets)
        act = self.actuators(names)
        vals = np.array([targets[n] for n in names], float)
        if not np.isfinite(vals).all():
            raise InvalidSpecError([f"joint targets must be finite, got {dict(targets)}"])
        self._cancel(act)
        self._d.ctrl[act] = self._clip(act, vals)

    def set_trajectory(
        self, names: Sequence[str], times: Sequence[float], positions: np.ndarray
    ) -> None:
        """Follow `positions[i]` at `times[i]` seconds from now, linear between."""
        act = self.actuators(list(names))
        t = np.asarray(times, float)
        q = np.asarray(positions, float).reshape(len(t), len(act))
        if len(t) == 0 or (np.diff(t) <= 0).any() or t[0] < 0 or not np.isfinite(q).all():
            raise InvalidSpecError(
                ["trajectory times must be >= 0 and increasing, positions finite"]
            )
        self._cancel(act)
        self._trajectories.append(
            _Trajectory(act, float(self._d.time) + t, q, self._lo[act], self._hi[act])
        )

    def _clip(self, act: np.ndarray, vals: np.ndarray) -> np.ndarray:
        return vals.clip(self._lo[act], self._hi[act])  # ±inf where not limited

    def plan(self, times: np.ndarray, ctrl: np.ndarray) -> None:
        """Sample the trajectories at the times of the next steps at once (vectorised).

        Linear between samples; before the first sample its value, past the last one the
        last (and `finish` then drops the trajectory: the servo holds it, nothing else writes
        these controls, and it no longer keeps `done` waiting); clipped to the control range.

        Args:
            times: Simulation time before each of the next steps [s].
            ctrl: (len(times), nu) controls of those steps: the trajectories' columns are
                written.
        """
        self._plan_times = times
        for tr in self._trajectories:
            tt, p = tr.times, tr.positions
            if len(tt) == 1 or times[0] >= tt[-1]:
                ctrl[:, tr.cols] = tr.last
                continue
            i = tt.searchsorted(times) - 1
            j, last = int(i[0]), int(i[-1])
            if j >= 0 and last <= len(tt) - 2 and j == last:  # one segment: rows broadcast
                lo = tt[j]
                a = ((times - lo) / (tt[j + 1] - lo))[:, None]
                q = (1 - a) * p[j] + a * p[j + 1]
            else:
                np.maximum(i, 0, out=i)
                np.minimum(i, len(tt) - 2, out=i)
                lo = tt[i]
                a = ((times - lo) / (tt[i + 1] - lo))[:, None]
                q = (1 - a) * p[i] + a * p[i + 1]
            if times[-1] >= tt[-1]:
                q[times >= tt[-1]] = p[-1]
            if times[0] <= tt[0]:
                q[(times <= tt[0]) & (times < tt[-1])] = p[0]
            ctrl[:, tr.cols] = q.clip(tr.lo, tr.hi)

    def finish(self, applied: int) -> None:
        """After planned steps: drop the trajectories whose last sample was written.

        Args:
            applied: Index of the last planned step taken (-1: none).
        """
        if applied >= 0 and self._trajectories:
            t = float(self._plan_times[applied])
            self._trajectories = [tr for tr in self._trajectories if t < tr.times[-1]]

    def apply(self) -> None:
        """Write the trajectories' samples before one physics step (`plan` of that step alone;
        a trajectory past its last sample is dropped once written)."""
        if not self._trajectories:
            return
        t = float(self._d.time)
        ctrl = self._d.ctrl
        finished = False
        for tr in self._trajectories:
            times = tr.times
            if t >= times[-1]:
                ctrl[tr.act] = tr.last
                finished = True
                continue
            if t <= times[0]:
                q = tr.positions[0]
            else:
                i = int(times.searchsorted(t)) - 1
                a = (t - times[i]) / (times[i + 1] - times[i])
                q = (1 - a) * tr.positions[i] + a * tr.positions[i + 1]
            ctrl[tr.act] = q.clip(tr.lo, tr.hi)
        if finished:
            self._trajectories = [tr for tr in self._trajectories if t < tr.times[-1]]

    def done(self, names: Sequence[str] | None = None) -> bool:
        """Whether the trajectories of `names` (default all) have reached their last sample."""
        act = None if names is None else set(self.actuators(list(names)).tolist())
        t = float(self._d.time)
        for tr in self._trajectories:
            if (act is None or act & set(tr.act.tolist())) and t < tr.times[-1]:
                return False
        return True
