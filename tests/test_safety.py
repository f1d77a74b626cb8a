"""The robot-side safety monitor stops all motion within one control period past a limit."""

from __future__ import annotations

import numpy as np
import pytest

from dooropen import DoorSpec, InvalidSpecError
from dooropen.backend import MuJoCoBackend, arm_joint_names
from dooropen.backend.wrapper import BackendWrapper
from dooropen.kinematics import RobotModel
from dooropen.safety import PERIOD_STEPS, SafetyLimits, SafetyMonitor, SafetyStopError

ROBOT = RobotModel()


def test_limits_are_checked() -> None:
    with pytest.raises(InvalidSpecError, match="wrist_force"):
        SafetyLimits(wrist_force=float("nan"))


def test_a_wrapper_forwards_and_counts_its_commands() -> None:
    sim = MuJoCoBackend(DoorSpec())
    w = BackendWrapper(BackendWrapper(sim))
    assert w.innermost is sim and w.joint_names == sim.joint_names
    w.set_base_velocity(0.1, 0.0, 0.0)
    w.set_head(0.1, 0.2)
    w.step(5)
    assert w.commands_sent == 2 and sim.commands_sent == 2 and w.time == pytest.approx(0.01)


def test_a_trip_stops_everything_within_one_control_period() -> None:
    sim = MuJoCoBackend(DoorSpec(), start=(-1.8, 0.0, 0.0))
    # A wrist-force limit below the hand's own weight trips at the first check.
    mon = SafetyMonitor(sim, SafetyLimits(wrist_force=1.0), ROBOT)
    mon.set_base_velocity(0.3, 0.0, 0.0)
    names = arm_joint_names("left")
    q0 = sim.joint_state().positions(names)
    mon.set_joint_trajectory(names, [2.0], (q0 + 0.5)[None, :])
    with pytest.raises(SafetyStopError, match=r"safety: \w+ wrist force"):
        mon.step(500)
    assert mon.t_tripped is not None
    assert mon.t_tripped <= PERIOD_STEPS * sim.timestep + 1e-9  # the first control period
    assert sim.time == pytest.approx(mon.t_tripped)
    with pytest.raises(SafetyStopError):  # no more motion through the monitor
        mon.set_base_velocity(0.3, 0.0, 0.0)
    q_stop = sim.joint_state().positions(names)
    sim.step(250)  # half a second later: the base has stopped, the arm held where it was
    assert sim.odometry().speed < 0.01
    assert np.max(np.abs(sim.joint_state().positions(names) - q_stop)) < 0.05


def test_a_stalled_base_trips_the_monitor() -> None:
    sim = MuJoCoBackend(DoorSpec(), start=(-0.9, 1.5, 0.0))  # 0.52 m from the wall
    mon = SafetyMonitor(sim, SafetyLimits(stall_time=0.5), ROBOT)
    with pytest.raises(SafetyStopError, match="base stalled"):
        for _ in range(200):  # 4 s of driving into the wall
            mon.set_base_velocity(0.2, 0.0, 0.0)
            mon.step(PERIOD_STEPS)
    assert mon.t_tripped is not None and mon.t_tripped < 4.0
    sim.step(250)
    assert sim.odometry().speed < 0.01
