"""`BaseDriver.go_via`: through a via point without stopping, turning on the way."""

from __future__ import annotations

import math

import pytest

from dooropen.backend import MuJoCoBackend
from dooropen.driving import THESIS, BaseDriver


@pytest.mark.parametrize("gate_time", [0.0, 6.0])
def test_go_via_passes_the_via_point_turned_without_stopping_unless_gated(
    gate_time: float,
) -> None:
    sim = MuJoCoBackend(start=(-2.4, -1.0, 0.0))  # odom = world shifted by the start
    driver = BaseDriver(sim, profile=THESIS)
    passed: list[tuple[float, float, float]] = []  # time, speed, yaw at the via point
    speeds: list[float] = []
    sim.add_step_hook(after=lambda b: speeds.append(b.odometry().speed))

    def on_via() -> None:
        o = sim.odometry()
        passed.append((sim.time, o.speed, o.yaw))

    res = driver.go_via(
        (0.5, 0.5), (0.9, 0.5), math.pi / 2, gate=lambda: sim.time >= gate_time, on_via=on_via
    )
    assert res.reached, res
    assert len(passed) == 1
    t, speed, yaw = passed[0]
    assert abs(yaw - math.pi / 2) <= 0.05  # turned by the via point
    if gate_time == 0.0:
        assert speed > 0.5 * THESIS.max_lin  # passed moving
    else:
        assert t >= gate_time and speed < 0.02  # held there (not a stall), then went on
    x, y, yaw = sim.ground_truth.base_pose()
    assert math.hypot(x - (-1.5), y - (-0.5)) < 0.01
    assert abs(yaw - math.pi / 2) < 0.01
    assert max(speeds) <= THESIS.max_lin * 1.01
