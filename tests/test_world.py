"""The simulated world: scenes, base, odometry, gripper, latch physics, rendering."""

from __future__ import annotations

import itertools
import math

import mujoco
import numpy as np
import pytest

from _bar import tool_bar
from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend, OdometryNoise
from dooropen.backend.scene import build_door_spec

VARIANTS = list(
    itertools.product(("left", "right"), ("push", "pull"), ("latched", "unlatched", "locked"))
)


def _warnings(b: MuJoCoBackend) -> dict[int, int]:
    return {i: int(w.number) for i, w in enumerate(b.data.warning) if w.number}


@pytest.mark.parametrize(("hinge", "opening", "latch"), VARIANTS)
def test_every_scene_compiles_and_steps_without_warning(
    hinge: str, opening: str, latch: str
) -> None:
    door = DoorSpec(hinge=hinge, opening=opening, latch=latch)  # type: ignore[arg-type]
    b = MuJoCoBackend(door, start=(-1.5, 0.0, 0.0), pose="home")
    b.step(int(1.0 / b.timestep))
    assert b.time == pytest.approx(1.0)
    assert _warnings(b) == {}
    assert b.ground_truth.robot_contacts() == ()
    assert abs(b.ground_truth.door().hinge_angle) < 1e-3
    # The door alone (assets/doors) compiles too.
    build_door_spec(door).compile()


@pytest.mark.parametrize(("vx", "vy", "wz"), [(0.3, 0.0, 0.0), (0.0, -0.2, 0.0), (0.2, 0.1, 0.4)])
def test_base_velocity_is_tracked_within_2_percent(vx: float, vy: float, wz: float) -> None:
    b = MuJoCoBackend(start=(-2.0, 0.5, 0.3))
    settle, T = 0.5, 2.0
    for _ in range(int(settle / b.timestep)):
        b.set_base_velocity(vx, vy, wz)
        b.step()
    o0 = b.odometry()
    x0 = b.ground_truth.base_pose()
    for _ in range(int(T / b.timestep)):
        b.set_base_velocity(vx, vy, wz)
        b.step()
    o1 = b.odometry()
    x1 = b.ground_truth.base_pose()
    # Velocity in the base frame, checked as displacement over 2 s.
    assert o1.vx == pytest.approx(vx, abs=0.02 * max(abs(vx), 0.05))
    assert o1.vy == pytest.approx(vy, abs=0.02 * max(abs(vy), 0.05))
    assert x1[2] - x0[2] == pytest.approx(wz * T, abs=0.02 * max(abs(wz) * T, 0.05))
    dist = math.hypot(x1[0] - x0[0], x1[1] - x0[1])
    expected = (
        math.hypot(vx, vy) * T if wz == 0 else 2 * math.hypot(vx, vy) / wz * math.sin(wz * T / 2)
    )
    assert dist == pytest.approx(expected, rel=0.02)
    # Without noise, odometry is exactly the true motion relative to the start.
    T_wo = b.ground_truth.T_world_odom()
    p_true = T_wo.actInv(np.array([x1[0], x1[1], 0.0]))
    assert np.allclose([o1.x, o1.y], p_true[:2], atol=1e-9)
    assert o0.stamp < o1.stamp


def test_base_command_times_out() -> None:
    b = MuJoCoBackend(start=(-2.0, 0.0, 0.0))
    b.set_base_velocity(0.3, 0.0, 0.0)
    b.step(int(1.5 / b.timestep))
    assert abs(b.odometry().vx) < 1e-3


def test_odometry_noise_stays_within_its_model() -> None:
    dist_err = []
    for seed in range(4):
        b = MuJoCoBackend(
            start=(-2.0, 0.0, math.pi), odometry_noise=OdometryNoise(0.01, 0.05, seed)
        )
        for _ in range(int(4.0 / b.timestep)):
            b.set_base_velocity(0.4, 0.0, 0.0)
            b.step()
        o = b.odometry()
        x, y, _ = b.ground_truth.base_pose()
        true = b.ground_truth.T_world_odom().actInv(np.array([x, y, 0.0]))
        travelled = float(np.linalg.norm(true[:2]))
        err = float(np.linalg.norm(np.array([o.x, o.y]) - true[:2]))
        dist_err.append(err)
        assert err > 0  # the noise is on
        assert err < 4 * 0.01 * travelled + 0.01, (seed, err, travelled)


def _tool_bar(b0: MuJoCoBackend):
    """The bar touches the fingers only (contype 1, conaffinity 0)."""
    return tool_bar(b0, contype=1, conaffinity=0)


@pytest.mark.parametrize("direction", [0, 2])
def test_gripper_holds_a_handle_sized_bar_against_20_N(direction: int) -> None:
    T, add_bar = _tool_bar(MuJoCoBackend(start=(-1.0, 0.0, 0.0), pose="home"))
    b = MuJoCoBackend(start=(-1.0, 0.0, 0.0), pose="home", customize=add_bar)
    b.set_gripper("left", -0.01, effort=50.0)
    b.step(500)
    gs = b.gripper_state("left")
    assert gs.in_contact and gs.gap == pytest.approx(0.022, abs=0.002)
    assert 35.0 < gs.finger_forces[0] < 70.0
    bar = b.model.body("bar").id
    rel0 = b.ground_truth.T_world_frame("l_gripper_tool_frame").actInv(
        b.ground_truth.T_world_frame("bar")
    )
    for _ in range(
        1000
    ):  # 2 s of a 20 N pull out of the open end of the grip (+x) or along the bar (z)
        b.data.xfrc_applied[bar, :3] = 20.0 * T.rotation[:, direction]
        b.step()
    rel = b.ground_truth.T_world_frame("l_gripper_tool_frame").actInv(
        b.ground_truth.T_world_frame("bar")
    )
    assert np.linalg.norm(rel.translation - rel0.translation) < 0.002
    assert b.gripper_state("left").in_contact


def test_open_gripper_lets_the_bar_go() -> None:
    T, add_bar = _tool_bar(MuJoCoBackend(start=(-1.0, 0.0, 0.0), pose="home"))
    b = MuJoCoBackend(start=(-1.0, 0.0, 0.0), pose="home", customize=add_bar)
    bar = b.model.body("bar").id
    for _ in range(500):
        b.data.xfrc_applied[bar, :3] = 5.0 * T.rotation[:, 0]
        b.step()
    assert not b.gripper_state("left").in_contact
    assert np.linalg.norm(b.data.xpos[bar] - T.translation) > 0.05


def _push_leaf(
    b: MuJoCoBackend,
    force: float,
    seconds: float,
    handle_torque: float = 0.0,
    handle_hold: float | None = None,
) -> float:
    """Apply `force` [N] normal to the leaf near its latch edge (+ opens); return max angle."""
    door = b.door_spec
    g = door.geometry
    leaf = b.model.body("door_leaf").id
    handle_dof = b.model.joint("door_handle").dofadr[0]
    handle_q = b.model.joint("door_handle").qposadr[0]
    p_leaf = np.array([sum(g.leaf_x) / 2, g.sy * 0.9 * g.leaf_width, door.handle_height])
    worst = 0.0
    for _ in range(int(seconds / b.timestep)):
        b.data.qfrc_applied[:] = 0.0
        R = b.data.xmat[leaf].reshape(3, 3)
        mujoco.mj_applyFT(
            b.model,
            b.data,
            R @ np.array([g.sx * force, 0, 0]),
            np.zeros(3),
            b.data.xpos[leaf] + R @ p_leaf,
            leaf,
            b.data.qfrc_applied,
        )
        tau = handle_torque
        if handle_hold is not None:  # a stiff hand holding the handle at an angle
            tau += 40.0 * (handle_hold - b.data.qpos[handle_q]) - 1.0 * b.data.qvel[handle_dof]
        b.data.qfrc_applied[handle_dof] += tau
        b.step()
        worst = max(worst, b.ground_truth.door().hinge_angle)
    return worst


@pytest.mark.parametrize(
    ("hinge", "opening"), list(itertools.product(("left", "right"), ("push", "pull")))
)
def test_latch_holds_until_the_handle_is_turned(hinge: str, opening: str) -> None:
    door = DoorSpec(hinge=hinge, opening=opening, unlatch_angle=0.6)  # type: ignore[arg-type]
    b = MuJoCoBackend(door, start=(-2.0, 0.0, 0.0))
    edge = door.geometry.leaf_width
    assert b.ground_truth.door().latch_engaged
    # 50 N, handle untouched: the latch edge moves less than 1 cm.
    assert _push_leaf(b, 50.0, 1.0) * edge < 0.01
    # The handle held just short of its unlatch angle still holds.
    assert _push_leaf(b, 50.0, 1.0, handle_hold=0.75 * door.unlatch_angle) * edge < 0.01
    # Past the unlatch angle, the same force swings the door open.
    assert _push_leaf(b, 50.0, 1.5, handle_hold=door.unlatch_angle + 0.1) > 0.5
    assert not b.ground_truth.door().latch_engaged


@pytest.mark.parametrize(
    ("hinge", "opening"), list(itertools.product(("left", "right"), ("push", "pull")))
)
def test_the_bolt_holds_a_forced_door_like_a_real_latch(hinge: str, opening: str) -> None:
    # Steel on steel: 100 N and 1 kN at the latch edge with the handle untouched give under
    # 3 mm there (1.5 mm of it the strike's play), and the bolt stays out.
    door = DoorSpec(hinge=hinge, opening=opening)  # type: ignore[arg-type]
    b = MuJoCoBackend(door, start=(-2.0, 0.0, 0.0))
    for force in (100.0, 1000.0):
        assert _push_leaf(b, force, 1.0) * door.geometry.leaf_width < 0.003
        assert b.ground_truth.door().bolt > -0.001


@pytest.mark.parametrize("hinge", ["left", "right"])
def test_the_base_cannot_drive_a_latched_door_open(hinge: str) -> None:
    b = MuJoCoBackend(DoorSpec(hinge=hinge), start=(-0.9, 0.0, 0.0))  # type: ignore[arg-type]
    worst = 0.0
    for _ in range(150):  # 3 s at 0.2 m/s into the leaf: the base stalls against it
        b.set_base_velocity(0.2, 0.0, 0.0)
        b.step(10)
        worst = max(worst, b.ground_truth.door().hinge_angle)
    assert worst < 0.005 and b.ground_truth.door().latch_engaged


def test_locked_door_never_opens() -> None:
    door = DoorSpec(latch="locked")
    b = MuJoCoBackend(door, start=(-2.0, 0.0, 0.0))
    assert _push_leaf(b, 50.0, 1.0, handle_torque=8.0) * door.geometry.leaf_width < 0.01
    assert _push_leaf(b, 200.0, 1.0, handle_torque=20.0) * door.geometry.leaf_width < 0.01
    assert b.ground_truth.door().handle_angle < 0.02


@pytest.mark.parametrize("opening", ["push", "pull"])
def test_unlatched_door_swings_freely(opening: str) -> None:
    b = MuJoCoBackend(DoorSpec(latch="unlatched", opening=opening), start=(-2.0, 0.0, 0.0))  # type: ignore[arg-type]
    assert not b.ground_truth.door().latch_engaged
    assert _push_leaf(b, 50.0, 1.5) > 0.5


@pytest.mark.parametrize(
    ("hinge", "opening"), list(itertools.product(("left", "right"), ("push", "pull")))
)
def test_latch_reengages_when_the_door_closes(hinge: str, opening: str) -> None:
    """A spring latch: a gentle close (3 N at the latch edge) cams the bolt in on its bevel,
    it snaps out into the strike, and the door holds again."""
    door = DoorSpec(hinge=hinge, opening=opening)  # type: ignore[arg-type]
    b = MuJoCoBackend(door, start=(-2.0, 0.0, 0.0))
    b.data.qpos[b.model.joint("door_hinge").qposadr[0]] = 0.3
    mujoco.mj_forward(b.model, b.data)
    bolts = []
    b.add_step_hook(after=lambda be: bolts.append(be.ground_truth.door().bolt))
    assert _push_leaf(b, -3.0, 3.0) < 0.31  # swing it shut: the bevel pushes the bolt in
    truth = b.ground_truth.door()
    assert truth.hinge_angle < 0.005 and truth.latch_engaged
    assert min(bolts) < -(door.geometry.BOLT_THROW - door.geometry.GAP)  # it was cammed in
    assert _push_leaf(b, 50.0, 1.0) * door.geometry.leaf_width < 0.01


def test_offscreen_render_is_not_blank() -> None:
    b = MuJoCoBackend(start=(-1.2, 0.0, 0.0))
    for cam in b.cameras:
        img = b.render(cam, 320, 240)
        assert img.shape == (240, 320, 3) and img.dtype == np.uint8
        assert img.std() > 10.0  # not one flat colour
        assert len(np.unique(img.reshape(-1, 3), axis=0)) > 50
    b.close()


def test_gripper_and_wrist_sensors_report() -> None:
    b = MuJoCoBackend(start=(-1.5, 0.0, 0.0), pose="home")
    b.set_gripper("right", 0.08)
    b.step(400)
    assert b.gripper_state("right").gap == pytest.approx(0.08, abs=0.003)
    w = b.wrist_wrench("right")
    assert w.force.shape == (3,) and np.isfinite(w.torque).all()
    # At rest the wrist carries the hand's weight (about 13 N), as a real F/T sensor does.
    assert 5.0 < np.linalg.norm(w.force) < 25.0


def test_joint_trajectory_is_followed() -> None:
    b = MuJoCoBackend(start=(-1.5, 0.0, 0.0), pose="home")
    q0 = b.joint_state()["l_elbow_flex_joint"]
    b.set_joint_trajectory(["l_elbow_flex_joint"], [0.0, 1.0], np.array([[q0], [q0 + 0.5]]))
    assert not b.trajectory_done()
    b.step(int(1.5 / b.timestep))
    assert b.trajectory_done()
    assert b.joint_state()["l_elbow_flex_joint"] == pytest.approx(q0 + 0.5, abs=0.01)
