"""The safety monitor's batched checks: the trajectories it watches, a joint pinned behind one."""

from __future__ import annotations

import numpy as np
import pytest

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend, arm_joint_names
from dooropen.kinematics import RobotModel
from dooropen.safety import PERIOD_STEPS, SafetyLimits, SafetyMonitor, SafetyStopError, _TrajTable


def test_the_batched_trajectory_positions_equal_np_interp() -> None:
    rng = np.random.default_rng(3)
    times = np.cumsum(rng.uniform(0.01, 0.5, 9))
    q = rng.normal(size=(9, 3))
    later = np.concatenate([[0.0], rng.uniform(0.1, 1.0, 3)])
    traj = {f"j{k}": (times, q[:, k]) for k in range(3)}
    traj["other"] = (later, rng.normal(size=4))
    table = _TrajTable.build(traj, {n: i for i, n in enumerate(reversed(list(traj)))})
    assert table.names == tuple(traj)
    for t in [-1.0, times[0], *rng.uniform(times[0] - 0.2, times[-1] + 0.2, 200), times[-1]]:
        want = [np.interp(t, *traj[n]) for n in table.names]
        assert table.want(float(t)) == pytest.approx(want, abs=1e-12)


def test_an_arm_joint_pinned_behind_its_trajectory_trips_within_one_period() -> None:
    # The trajectory asks the shoulder lift 2 rad past its limit: the encoder stays behind.
    sim = MuJoCoBackend(DoorSpec(), start=(-1.8, 0.0, 0.0))
    lim = SafetyLimits(tracking_time=0.3)
    mon = SafetyMonitor(sim, lim, RobotModel())
    names = arm_joint_names("left")
    q = sim.joint_state().positions(names)
    q[names.index("l_shoulder_lift_joint")] += 3.0
    mon.set_joint_trajectory(names, [0.2], q[None, :])
    with pytest.raises(SafetyStopError, match=r"l_shoulder_lift_joint .* behind its trajectory"):
        mon.step(1000)
    assert mon.t_tripped is not None and mon.t_tripped < 1.5
    assert mon.worst["track:l_shoulder_lift_joint"] > lim.tracking_error
    assert (
        mon.worst["track:l_shoulder_lift_joint_s"]
        <= lim.tracking_time + PERIOD_STEPS * sim.timestep
    )
    assert mon.worst["track:l_shoulder_pan_joint"] < lim.tracking_error  # the others kept up


def test_an_odometry_jump_is_recorded_and_driving_is_not_one() -> None:
    """The base drives at 0.5 m/s with noisy odometry: no jump; odometry jumps 5 cm: one."""
    from dooropen.backend.mujoco_robot import OdometryNoise
    from dooropen.faults import OdometryJump

    sim = MuJoCoBackend(DoorSpec(), start=(-2.0, 0.0, 0.0), odometry_noise=OdometryNoise(seed=1))
    fault = OdometryJump(at=0.6)
    mon = SafetyMonitor(fault.wrap(sim), robot=RobotModel())
    for _ in range(10):  # 0.5 s of driving (the command is renewed: it times out)
        mon.set_base_velocity(0.5, 0.0, 0.2)
        mon.step(25)
    assert mon.odometry_jumps == [] and sim.odometry().speed > 0.4
    mon.step(100)
    assert len(mon.odometry_jumps) == 1, mon.odometry_jumps
    t, d = mon.odometry_jumps[0]
    assert abs(t - 0.6) <= 0.021 and 0.04 < d < 0.07, (t, d)
