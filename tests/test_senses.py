"""The robot's force senses (MuJoCo sensors) and their noise; odometry's noisy velocity."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from _bar import tool_bar
from dooropen.backend import MuJoCoBackend, OdometryNoise, SensorNoise
from dooropen.exceptions import InvalidSpecError


def _held_bar(sensor_noise: SensorNoise | None = None) -> MuJoCoBackend:
    """The left gripper closed on a free bar (gravity-compensated) at its tool frame."""
    _, add_bar = tool_bar(MuJoCoBackend(start=(-1.0, 0.0, 0.0), pose="home"))
    b = MuJoCoBackend(
        start=(-1.0, 0.0, 0.0), pose="home", customize=add_bar, sensor_noise=sensor_noise
    )
    b.set_gripper("left", -0.01, effort=50.0)
    b.step(500)
    return b


def _contact_pad_forces(b: MuJoCoBackend) -> list[float]:
    """The pads' normal forces summed over MuJoCo's contact list (the test's reference)."""
    m, d = b.model, b.data
    out = []
    f6 = np.zeros(6)
    for k in "lr":
        g = m.geom(f"l_gripper_{k}_finger_tip_link_collision").id
        total = 0.0
        for i in range(d.ncon):
            if g in (d.contact[i].geom1, d.contact[i].geom2):
                mujoco.mj_contactForce(m, d, i, f6)
                total += abs(f6[0])
        out.append(total)
    return out


def test_pad_touch_sensors_read_the_pads_contact_forces() -> None:
    b = _held_bar()
    gs = b.gripper_state("left")
    assert gs.in_contact and min(gs.finger_forces) > 30.0
    assert gs.finger_forces == pytest.approx(_contact_pad_forces(b), rel=1e-6, abs=1e-6)
    b.set_gripper("left", 0.08)
    b.step(300)
    assert b.gripper_state("left").finger_forces == (0.0, 0.0)


@pytest.mark.parametrize("axis", [0, 1, 2])
def test_wrist_sensor_reads_a_force_applied_to_the_hand(axis: int) -> None:
    b = MuJoCoBackend(start=(-1.5, 0.0, 0.0), pose="home")
    b.step(300)
    w0 = b.wrist_wrench("left")
    palm = b.model.body("l_gripper_palm_link").id
    R = b.data.xmat[palm].reshape(3, 3)
    b.data.xfrc_applied[palm, :3] = 10.0 * R[:, axis]  # the world pushes the hand
    b.step(200)
    df = b.wrist_wrench("left").force - w0.force
    expected = np.zeros(3)
    expected[axis] = -10.0  # the sensor reads what the hand exerts on the wrist
    np.testing.assert_allclose(df, expected, atol=0.5)


def test_sensor_noise_is_seeded_and_has_its_sigma() -> None:
    noise = SensorNoise(effort_sigma=0.2, pad_sigma=1.0, force_sigma=0.5, torque_sigma=0.05)
    exact = _held_bar()
    truth = exact.wrist_wrench("left").force
    pads = np.array(exact.gripper_state("left").finger_forces)
    a, b = _held_bar(noise), _held_bar(noise)
    fa = np.array([a.wrist_wrench("left").force for _ in range(2000)])
    fb = np.array([b.wrist_wrench("left").force for _ in range(2000)])
    np.testing.assert_array_equal(fa, fb)  # same seed, same readings
    np.testing.assert_allclose(fa.mean(axis=0), truth, atol=0.05)
    np.testing.assert_allclose(fa.std(axis=0), 0.5, rtol=0.1)
    p = np.array([a.gripper_state("left").finger_forces for _ in range(2000)])
    np.testing.assert_allclose(p.mean(axis=0), pads, atol=0.1)
    np.testing.assert_allclose(p.std(axis=0), 1.0, rtol=0.1)
    e = np.array([a.joint_state().effort for _ in range(500)])
    actuated = np.array([n in ("l_elbow_flex_joint",) for n in a.joint_names])
    assert e[:, actuated].std() == pytest.approx(0.2, rel=0.15)
    c = _held_bar(SensorNoise(pad_sigma=1.0, seed=1))
    assert c.wrist_wrench("left").force.tolist() != fa[0].tolist()


def test_open_pads_stay_non_negative_and_untouched_under_noise() -> None:
    b = MuJoCoBackend(pose="home", sensor_noise=SensorNoise(pad_sigma=2.0))
    b.step(10)
    states = [b.gripper_state("left") for _ in range(500)]
    assert min(min(s.finger_forces) for s in states) >= 0.0
    assert not any(s.in_contact for s in states)  # 3 σ threshold: noise is not a touch


@pytest.mark.parametrize("field", ["effort_sigma", "pad_sigma", "force_sigma", "torque_sigma"])
def test_sensor_noise_rejects_bad_sigmas(field: str) -> None:
    with pytest.raises(InvalidSpecError, match=field):
        SensorNoise(**{field: -1.0})


def test_odometry_noise_applies_to_the_reported_velocity() -> None:
    noise = OdometryNoise(scale_sigma=0.05, slip_sigma=0.05, seed=4)
    b = MuJoCoBackend(start=(-2.0, 0.0, 0.0), odometry_noise=noise)
    ratios = []
    for _ in range(1500):
        b.set_base_velocity(0.3, 0.0, 0.0)
        b.step()
        if b.time > 1.0:
            ratios.append(b.odometry().vx / b.ground_truth.base_velocity()[0])
    r = np.array(ratios)
    assert r.std() == pytest.approx(0.05, rel=0.2)  # the per-step slip
    assert abs(r.mean() - 1.0) > 1e-3  # and a per-episode scale bias
    exact = MuJoCoBackend(start=(-2.0, 0.0, 0.0))
    exact.set_base_velocity(0.3, 0.0, 0.0)
    exact.step(500)
    assert exact.odometry().vx == pytest.approx(exact.ground_truth.base_velocity()[0])
