"""Controllers: the guarded move (stops on contact within a force bound), the admittance, and
the Cartesian servo with the wrist's felt force on the simulated PR2."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from dooropen.backend import MuJoCoBackend
from dooropen.control import (
    Admittance,
    AdmittanceGains,
    CartesianServo,
    GuardedMove,
    GuardLimits,
    HandForce,
    guarded_approach,
)
from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import RobotModel


def _spring_wall_run(limits: GuardLimits, wall: float, k_wall: float, k_servo: float):  # type: ignore[no-untyped-def]
    """A hand behind a servo spring (k_servo) approaching a wall spring at x = wall."""
    move = GuardedMove(np.zeros(3), [1.0, 0.0, 0.0], limits)
    x, dt, forces, step = 0.0, 0.002, [], None
    for i in range(5000):
        f_ext = -k_wall * max(x - wall, 0.0)
        forces.append(-f_ext)
        if i % 5 == 0:  # the controller runs at 100 Hz, the physics at 500 Hz
            step = move.update(i * dt, [x, 0, 0], [f_ext, 0, 0])
            if step.done and step.state != "moving" and i > 0 and abs(x - step.target[0]) < 1e-6:
                break
        # the hand follows the target through the servo's spring against the wall (quasi-static)
        x = (k_servo * step.target[0] + k_wall * wall * (x > wall)) / (
            k_servo + k_wall * (x > wall)
        )
        x = min(x, step.target[0]) if x > wall else x
    return step, max(forces)


@pytest.mark.parametrize("k_wall", [2e3, 2e4])
def test_guarded_move_stops_on_contact_within_its_force_bound(k_wall: float) -> None:
    limits = GuardLimits(speed=0.05, contact_force=4.0, max_force=25.0, max_travel=0.2)
    step, f_max = _spring_wall_run(limits, wall=0.05, k_wall=k_wall, k_servo=3e3)
    assert step.state == "contact"
    assert 0.049 < step.target[0] < 0.06
    assert f_max <= limits.max_force


def test_guarded_move_without_contact_is_exhausted_at_its_travel() -> None:
    move = GuardedMove([0, 0, 0], [0, 2.0, 0], GuardLimits(speed=0.1, max_travel=0.05))
    for t in np.arange(0.0, 1.0, 0.01):
        step = move.update(float(t), move.last.target if move.last else [0, 0, 0], np.zeros(3))
    assert step.state == "exhausted" and step.target[1] == pytest.approx(0.05, abs=2e-3)


def test_guarded_move_overload_ends_at_once_and_force_along_other_axes_is_ignored() -> None:
    move = GuardedMove([0, 0, 0], [1, 0, 0], GuardLimits())
    assert move.update(0.1, [0.004, 0, 0], [0.0, -30.0, 0.0]).state == "moving"
    assert move.update(0.2, [0.008, 0, 0], [-50.0, 0.0, 0.0]).state == "overload"
    assert move.update(0.3, [0.009, 0, 0], [0.0, 0.0, 0.0]).done  # stays ended


@pytest.mark.parametrize(
    "kw", [{"speed": 0.0}, {"contact_force": 30.0, "max_force": 20.0}, {"max_travel": np.nan}]
)
def test_guard_limits_are_validated(kw: dict[str, float]) -> None:
    with pytest.raises(InvalidSpecError):
        GuardLimits(**kw)


def test_admittance_settles_at_force_over_stiffness_and_respects_its_limits() -> None:
    g = AdmittanceGains(
        stiffness=(500.0, 0.0, 500.0),
        damping=(100.0, 100.0, 100.0),
        max_offset=0.05,
        max_speed=0.2,
        deadband=1.0,
    )
    a = Admittance(g)
    for _ in range(2000):
        x = a.update(0.002, [11.0, 0.0, 0.5])
    assert x[0] == pytest.approx(10.0 / 500.0, rel=1e-3)  # (11 - deadband) / K
    assert x[2] == 0.0  # inside the deadband
    a.reset()
    for _ in range(200):
        x = a.update(0.002, [0.0, 300.0, 0.0])  # a free axis follows at F/D, speed-capped
        assert np.linalg.norm(x) <= g.max_offset + 1e-12
    assert x[1] == pytest.approx(min(0.2 * 0.4, 0.05))
    a.reset()
    x1 = a.update(0.01, [0.0, 5000.0, 0.0])
    assert np.linalg.norm(x1) <= g.max_speed * 0.01 + 1e-12
    # A desired push moves the hand towards the world until the world pushes back as much.
    a.reset()
    for _ in range(2000):
        x = a.update(0.002, [-9.0, 0, 0], desired=[10.0, 0, 0])
    assert abs(x[0]) < 1e-9


def test_admittance_gains_are_validated() -> None:
    with pytest.raises(InvalidSpecError, match="damping"):
        AdmittanceGains(damping=(0.0, 1.0, 1.0))
    with pytest.raises(InvalidSpecError, match="stiffness"):
        AdmittanceGains(stiffness=(-1.0, 1.0, 1.0))


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel()


def _probe_scene() -> tuple[MuJoCoBackend, pin.SE3]:
    probe = MuJoCoBackend(start=(-1.0, 0.0, 0.0), pose="home")
    T = probe.ground_truth.T_world_frame("l_gripper_tool_frame")
    face = T.translation + 0.06 * T.rotation[:, 0]

    def add_wall(spec: mujoco.MjSpec) -> None:
        body = spec.worldbody.add_body(name="probe", pos=face + 0.05 * T.rotation[:, 0])
        body.add_geom(
            name="wall_probe",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.05] * 3,
            quat=pin.Quaternion(T.rotation).coeffs()[[3, 0, 1, 2]],
        )

    return MuJoCoBackend(start=(-1.0, 0.0, 0.0), pose="home", customize=add_wall), T


def test_hand_force_reads_zero_after_turning_the_wrist_and_the_push_of_the_world(
    robot: RobotModel,
) -> None:
    b = MuJoCoBackend(start=(-1.5, 0.0, 0.0), pose="home")
    b.step(200)
    hand = HandForce(b, robot, "left")
    hand.zero()
    q = b.joint_state()
    b.set_joint_targets(
        {
            "l_wrist_flex_joint": q["l_wrist_flex_joint"] - 0.5,
            "l_forearm_roll_joint": q["l_forearm_roll_joint"] + 0.8,
        }
    )
    b.step(600)
    assert np.linalg.norm(hand.force()) < 1.0  # the hand's weight turned with it
    palm = b.model.body("l_gripper_palm_link").id
    b.data.xfrc_applied[palm, :3] = [0.0, 0.0, 8.0]  # the world lifts the hand (world frame)
    b.step(200)
    np.testing.assert_allclose(hand.force(), [0.0, 0.0, 8.0], atol=1.0)  # base is level


@pytest.mark.parametrize("speed", [0.005, 0.01])
def test_guarded_approach_on_the_robot_stops_at_the_wall_within_the_bound(
    robot: RobotModel, speed: float
) -> None:
    b, _ = _probe_scene()
    b.step(200)
    servo, hand = CartesianServo(b, robot, "left"), HandForce(b, robot, "left")
    hand.zero()
    servo.sync()
    T0 = servo.measured_pose()
    limits = GuardLimits(speed=speed, contact_force=4.0, max_force=40.0, max_travel=0.15)
    move = GuardedMove(T0.translation, T0.rotation[:, 0], limits, b.time)
    true = []
    b.add_step_hook(
        after=lambda s: true.append(
            sum(c.force for c in s.ground_truth.robot_contacts() if c.env_geom == "wall_probe")
        )
    )
    step = guarded_approach(servo, hand, move, T0.rotation, deadline=b.time + 12.0, settle=0.3)
    assert step.state == "contact", step
    assert step.travelled == pytest.approx(0.05, abs=0.01)  # the fingertips reach the face
    assert max(true) <= limits.max_force  # the true contact force, impact included
    assert np.mean(true[-50:]) < limits.contact_force  # and it does not keep pressing


class _RecordingServo:
    """Stands in for a CartesianServo: keeps what it was commanded."""

    def __init__(self) -> None:
        self.targets: list[pin.SE3] = []

    def command(self, target: pin.SE3) -> None:
        self.targets.append(target)


def test_arc_step_follows_the_circle_and_only_the_force_across_it_moves_the_hand() -> None:
    from dooropen.control.arc import arc_step, rotate_about

    g = AdmittanceGains(
        stiffness=(500.0, 500.0, 500.0),
        damping=(100.0, 100.0, 100.0),
        max_offset=0.05,
        max_speed=0.2,
        deadband=0.0,
    )
    centre, axis = np.array([0.2, -0.1, 1.0]), np.array([0.0, 0.0, 1.0])
    p0, R0 = np.array([0.7, -0.1, 1.0]), pin.rpy.rpyToMatrix(0.1, 0.2, 0.3)
    angle = 0.6
    p = rotate_about(p0, centre, axis, angle)
    assert np.linalg.norm(p - centre) == pytest.approx(0.5)
    radial = (p - centre) / np.linalg.norm(p - centre)
    tangent = np.cross(axis, radial)
    kw = dict(radial=radial, tangent=tangent, dt=0.002, p0=p0, R0=R0, centre=centre, axis=axis)
    # A push along the arc (the mechanism's resistance) leaves the hand on the circle.
    adm, servo = Admittance(g), _RecordingServo()
    for _ in range(200):
        cmd = arc_step(adm, servo, force=30.0 * tangent, angle=angle, **kw)  # type: ignore[arg-type]
    np.testing.assert_allclose(cmd, p, atol=1e-12)
    np.testing.assert_allclose(servo.targets[-1].translation, p, atol=1e-12)
    np.testing.assert_allclose(
        servo.targets[-1].rotation, pin.AngleAxis(angle, axis).matrix() @ R0, atol=1e-12
    )
    # A push across it (radially) moves the hand off the circle, along the force only.
    adm, servo = Admittance(g), _RecordingServo()
    for _ in range(2000):
        cmd = arc_step(adm, servo, force=5.0 * radial + 30.0 * tangent, angle=angle, **kw)  # type: ignore[arg-type]
    off = cmd - p
    assert off @ radial == pytest.approx(5.0 / 500.0, rel=1e-3)
    assert abs(off @ tangent) < 1e-9 and abs(off @ axis) < 1e-9


def test_cross3_is_np_cross_to_the_bit() -> None:
    from dooropen.control.arc import cross3

    rng = np.random.default_rng(7)
    for _ in range(200):
        a, b = rng.normal(size=3) * 10.0 ** rng.integers(-6, 6), rng.normal(size=3)
        np.testing.assert_array_equal(cross3(a, b), np.cross(a, b))
    np.testing.assert_array_equal(cross3([1, 0, 0], [0, 1, 0]), [0.0, 0.0, 1.0])
