"""dooropen.arm: executing a joint trajectory on a backend and judging it from the encoders.

Most cases run on `LagArm`, a small stand-in for the backend's joint servos (a first-order lag
behind the trajectory's reference, optional joint limits, a clock that can stop) that lets each
rule of `execute` be set up exactly: the deadline against a tracking failure, the settling
time, the per-chunk callback, the bound on the loop. The last tests run on the MuJoCo backend.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pytest

from dooropen.arm import CHUNK, MotionResult, execute
from dooropen.backend import MuJoCoBackend
from dooropen.backend.base import JointState
from dooropen.kinematics import GROUPS, RobotModel
from dooropen.planning import Trajectory

DT = 0.002  # [s] physics step of the stand-in, as MuJoCo's
NAMES = ("a_joint", "b_joint")


class LagArm:
    """Joint servos as first-order lags (time constant `tau` [s]) behind a linear reference.

    Only what `execute` may use: the clock, `step`, `set_joint_trajectory`, `joint_state`.
    Reading `ground_truth` fails the test (the arm must judge from the encoders).
    """

    def __init__(
        self,
        tau: float = 0.01,
        upper: Sequence[float] = (math.inf, math.inf),
        clock_runs: bool = True,
    ) -> None:
        self.tau, self.upper, self.clock_runs = tau, np.array(upper, dtype=float), clock_runs
        self.t = 0.0
        self.q = np.zeros(len(NAMES))
        self.sent: list[tuple[tuple[str, ...], list[float], np.ndarray]] = []
        self.steps = 0
        self._start = 0.0

    @property
    def time(self) -> float:
        return self.t

    @property
    def timestep(self) -> float:
        return DT

    @property
    def ground_truth(self) -> None:
        raise AssertionError("arm.execute read the ground truth")

    def set_joint_trajectory(
        self, names: Sequence[str], times: Sequence[float], positions: np.ndarray
    ) -> None:
        self.sent.append((tuple(names), list(times), np.array(positions)))
        self._start = self.t

    def _reference(self) -> np.ndarray:
        _, times, pos = self.sent[-1]
        s = self.t - self._start
        ref = [np.interp(s, times, pos[:, k]) for k in range(pos.shape[1])]
        return np.minimum(np.array(ref), self.upper)

    def step(self, n: int = 1) -> None:
        for _ in range(n):
            if self.clock_runs:
                self.t += DT
            self.q += (self._reference() - self.q) * (1.0 - math.exp(-DT / self.tau))
            self.steps += 1

    def joint_state(self) -> JointState:
        z = np.zeros(len(NAMES))
        return JointState(self.t, NAMES, self.q.copy(), z, z)


def _line(goal: Sequence[float], duration: float, start: Sequence[float] = (0.0, 0.0)):
    """A two-sample trajectory from `start` to `goal` over `duration` [s]."""
    pos = np.array([start, goal], dtype=float)
    return Trajectory(NAMES, np.array([0.0, duration]), pos, np.zeros_like(pos))


CHUNK_S = CHUNK * DT


def test_a_followed_trajectory_is_reached_after_the_settling_time() -> None:
    arm = LagArm(tau=0.01)
    traj = _line((0.5, -0.3), 0.5)
    r = execute(arm, traj, deadline=10.0, settle=0.15)
    assert r == MotionResult(True, "reached", r.max_final_error, r.duration)
    assert r.max_final_error < 1e-3
    assert 0.65 <= r.duration < 0.65 + CHUNK_S + 1e-9  # the trajectory, then the settling time
    names, times, positions = arm.sent[0]  # the trajectory went to the servos as planned
    assert names == NAMES and times == [0.0, 0.5]
    np.testing.assert_array_equal(positions, traj.positions)


def test_settling_lets_a_lagging_servo_arrive() -> None:
    # 2 rad/s behind a 60 ms lag: 0.12 rad behind at the end, 0.01 rad after 0.15 s more.
    late = execute(LagArm(tau=0.06), _line((1.0, 0.0), 0.5), deadline=10.0, settle=0.0)
    assert (late.reached, late.reason) == (False, "tracking")
    assert late.max_final_error == pytest.approx(0.12, abs=0.01)
    assert late.duration == pytest.approx(0.5, abs=CHUNK_S)
    settled = execute(LagArm(tau=0.06), _line((1.0, 0.0), 0.5), deadline=10.0, settle=0.15)
    assert (settled.reached, settled.reason) == (True, "reached")
    assert settled.max_final_error < 0.02
    assert settled.duration == pytest.approx(0.65, abs=CHUNK_S)


def test_a_joint_that_cannot_follow_is_a_tracking_failure_not_a_deadline() -> None:
    arm = LagArm(upper=(math.inf, 0.3))  # the second joint stops at 0.3 rad
    r = execute(arm, _line((0.2, 1.0), 0.5), deadline=10.0, tolerance=0.05)
    assert (r.reached, r.reason) == (False, "tracking")
    assert r.max_final_error == pytest.approx(0.7, abs=1e-3)
    assert r.duration == pytest.approx(0.65, abs=CHUNK_S)  # it waited to the end, no longer


def test_the_deadline_cuts_the_motion_short() -> None:
    arm = LagArm()
    r = execute(arm, _line((1.0, 1.0), 0.5), deadline=0.2)
    assert (r.reached, r.reason) == (False, "deadline")
    assert 0.2 <= r.duration < 0.2 + CHUNK_S + 1e-9
    assert r.max_final_error > 0.5  # about 0.6 rad still to go


def test_within_the_tolerance_at_the_deadline_counts_as_reached() -> None:
    r = execute(LagArm(), _line((0.01, 0.0), 1.0), deadline=0.1, tolerance=0.05)
    assert (r.reached, r.reason) == (True, "reached")
    assert r.duration == pytest.approx(0.1, abs=CHUNK_S)


def test_a_deadline_already_past_moves_no_time_and_calls_nothing() -> None:
    arm = LagArm()
    arm.t = 3.0
    calls: list[float] = []
    r = execute(arm, _line((1.0, 0.0), 0.5), deadline=2.0, on_chunk=lambda: calls.append(arm.t))
    assert (r.reason, r.duration, arm.steps, calls) == ("deadline", 0.0, 0, [])


def test_on_chunk_is_called_after_every_chunk_of_physics_steps() -> None:
    arm = LagArm()
    seen: list[tuple[float, int]] = []
    r = execute(arm, _line((0.3, 0.3), 0.5), deadline=10.0, settle=0.1,
                on_chunk=lambda: seen.append((arm.t, arm.steps)))  # fmt: skip
    assert len(seen) == math.ceil(0.6 / CHUNK_S - 1e-9)
    assert [s for _, s in seen] == [CHUNK * (k + 1) for k in range(len(seen))]
    np.testing.assert_allclose([t for t, _ in seen], CHUNK_S * np.arange(1, len(seen) + 1))
    assert seen[-1][0] == pytest.approx(r.duration)  # the last call comes before the check


def test_the_loop_is_bounded_when_the_clock_does_not_run() -> None:
    arm = LagArm(clock_runs=False)  # a broken backend: stepping does not advance time
    r = execute(arm, _line((1.0, 0.0), 0.5), deadline=10.0, settle=0.1)
    assert arm.steps == CHUNK * (math.ceil(0.6 / CHUNK_S - 1e-9) + 1)  # its chunk budget
    assert (r.reached, r.reason, r.duration) == (False, "tracking", 0.0)


# -- on the MuJoCo backend ----------------------------------------------------------------------
ARM = GROUPS["right_arm"]


def _real_line(b: MuJoCoBackend, goal: np.ndarray, duration: float) -> Trajectory:
    q0 = b.joint_state().positions(ARM)
    pos = np.vstack([q0, goal])
    return Trajectory(ARM, np.array([0.0, duration]), pos, np.zeros_like(pos))


def test_on_mujoco_a_wrist_motion_is_reached_and_a_joint_limit_is_a_tracking_failure() -> None:
    b = MuJoCoBackend(start=(-1.5, 0.0, 0.0))
    q0 = b.joint_state().positions(ARM)
    goal = q0 + np.array([0.0, 0.0, 0.0, 0.0, 0.4, -0.1, -0.4])  # forearm roll, wrist
    chunks = []
    r = execute(b, _real_line(b, goal, 1.0), deadline=b.time + 5.0,
                on_chunk=lambda: chunks.append(b.time))  # fmt: skip
    assert (r.reached, r.reason) == (True, "reached")
    assert r.max_final_error < 0.01
    assert r.duration == pytest.approx(1.15, abs=CHUNK * b.timestep)
    assert len(chunks) == round(r.duration / (CHUNK * b.timestep))
    np.testing.assert_allclose(b.joint_state().positions(ARM), goal, atol=0.01)

    # Past the wrist flex's upper limit the servo stops at the limit: a tracking failure.
    hi = RobotModel().limits("right_arm")[1]
    beyond = b.joint_state().positions(ARM)
    beyond[5] = hi[5] + 0.3
    r = execute(b, _real_line(b, beyond, 1.0), deadline=b.time + 5.0)
    assert (r.reached, r.reason) == (False, "tracking")
    assert r.max_final_error == pytest.approx(0.3, abs=0.02)


def test_on_mujoco_the_deadline_stops_a_long_motion() -> None:
    b = MuJoCoBackend(start=(-1.5, 0.0, 0.0))
    goal = b.joint_state().positions(ARM) + np.array([0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0])
    t0 = b.time
    r = execute(b, _real_line(b, goal, 2.0), deadline=t0 + 0.5)
    assert (r.reached, r.reason) == (False, "deadline")
    assert r.duration == pytest.approx(0.5, abs=CHUNK * b.timestep)
    assert r.max_final_error > 0.5  # about three quarters of the roll still to go
