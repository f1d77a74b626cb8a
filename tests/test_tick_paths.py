"""The per-tick paths' shortcuts: the same numbers and the same schedule as the long way round."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend
from dooropen.backend.base import Odometry
from dooropen.kinematics import Configuration, RobotModel
from dooropen.safety import PERIOD_STEPS, SafetyMonitor
from dooropen.vec import norm

_FLOATS = st.floats(-1e6, 1e6, allow_nan=False, width=64)


@settings(max_examples=300, deadline=None)
@given(arrays(np.float64, st.integers(1, 7), elements=_FLOATS))
def test_vec_norm_is_np_linalg_norm_to_the_bit(v: np.ndarray) -> None:
    assert norm(v) == float(np.linalg.norm(v))
    assert norm(v[::2]) == float(np.linalg.norm(v[::2]))  # a strided view too


def test_checks_fall_on_a_callers_whole_periods_after_an_odd_step() -> None:
    sim = MuJoCoBackend(DoorSpec(), start=(-1.8, 0.0, 0.0))
    mon = SafetyMonitor(sim)
    calls: list[int] = []
    step = sim.step
    sim.step = lambda n=1: (calls.append(n), step(n))[1]  # type: ignore[method-assign]
    checks: list[int] = []
    check = mon._check
    mon._check = lambda: (checks.append(round(sim.time / sim.timestep)), check())[1]  # type: ignore[method-assign]
    mon.step(3)  # off the checks' phase
    for _ in range(3):
        mon.step(PERIOD_STEPS)
    # each period stepped whole (not 7 and 3), checked at its end; the first check came
    # early, at the call's start, never late: no two checks more than a period apart
    assert calls == [3, PERIOD_STEPS, PERIOD_STEPS, PERIOD_STEPS]
    assert checks == [3, 3 + PERIOD_STEPS, 3 + 2 * PERIOD_STEPS, 3 + 3 * PERIOD_STEPS]
    mon.step(5)
    mon.step(5)  # a feel loop's half periods: checked every PERIOD_STEPS as before
    assert calls[-2:] == [5, 5] and checks[-1] == 3 + 4 * PERIOD_STEPS


def test_a_readings_pose_is_made_once_and_handed_out_as_copies() -> None:
    o = Odometry(1.0, 0.5, -0.2, 0.7, 0.1, 0.0, 0.2)
    T = o.T_odom_base
    T.translation[:] = 9.0  # a consumer changing its copy changes nothing else
    again = o.T_odom_base
    assert again.translation.tolist() == [0.5, -0.2, 0.0]
    c, s = np.cos(0.7), np.sin(0.7)
    assert np.array_equal(again.rotation, [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def test_lazy_jacobians_equal_the_eager_ones() -> None:
    robot = RobotModel()
    rng = np.random.default_rng(5)
    lazy, eager = Configuration(robot), Configuration(robot)
    for _ in range(5):
        q = robot.reference_joints() + rng.normal(0.0, 0.5, robot.nv)
        lazy.update(q)
        eager.update(q, jacobians=True)
        for f in ("l_gripper_tool_frame", "r_wrist_roll_link", "head_tilt_link"):
            assert np.array_equal(
                lazy.T_base_frame(f).homogeneous, eager.T_base_frame(f).homogeneous
            )
            assert np.array_equal(
                lazy.frame_jacobian(f, "local_world_aligned"),
                eager.frame_jacobian(f, "local_world_aligned"),
            )
        T = lazy.T_base_frame("l_gripper_tool_frame")
        T_world = lazy.T_world_frame("base_footprint").actInv(
            lazy.T_world_frame("l_gripper_tool_frame")
        )
        assert isinstance(T, pin.SE3) and np.array_equal(T.homogeneous, T_world.homogeneous)


def test_the_public_rollout_call_steps_to_the_same_bits_as_its_c_function() -> None:
    def run(public: bool) -> np.ndarray:
        sim = MuJoCoBackend(DoorSpec(), start=(-1.8, 0.0, 0.0))
        q0.append(sim.data.qpos.copy())
        if public:  # as with a mujoco whose rollout has no private C function
            sim._stepper._rollout_c = None
        sim.set_base_velocity(0.2, 0.0, 0.1)
        for _ in range(5):
            sim.step(PERIOD_STEPS)
        return np.concatenate([sim.data.qpos, sim.data.qvel])

    q0: list[np.ndarray] = []
    c, public = run(False), run(True)
    assert np.abs(c[: len(q0[0])] - q0[0]).max() > 1e-3  # it moved
    assert np.array_equal(c, public)
