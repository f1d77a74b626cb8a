"""The head-camera door detector: truth at zero noise, noise statistics and seeding, bias,
distance model, field of view, range and occlusion, upright frames and fusion of looks."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend
from dooropen.detector import DetectorNoise, DoorDetector
from dooropen.exceptions import InvalidSpecError
from dooropen.frames import FrameTree
from dooropen.messages import LatchState

DOOR = DoorSpec()


@pytest.fixture(scope="module")
def sim() -> MuJoCoBackend:
    return MuJoCoBackend(DOOR, start=(-1.8, 0.3, 0.0))


def _true_T_odom(b: MuJoCoBackend, body: str, T_body_x: pin.SE3 | None = None) -> pin.SE3:
    gt = b.ground_truth
    T = gt.T_world_frame(body) * (T_body_x or pin.SE3.Identity())
    return gt.T_world_odom().actInv(T)


def _ar_error(b: MuJoCoBackend, tree: FrameTree) -> tuple[np.ndarray, np.ndarray]:
    truth = _true_T_odom(b, "door_leaf", DOOR.geometry.T_hinge_marker)
    seen = tree.lookup_transform("odom_combined", "ar_code")
    return seen.translation - truth.translation, pin.log3(truth.rotation.T @ seen.rotation)


def test_at_zero_noise_the_frames_are_the_truth(sim: MuJoCoBackend) -> None:
    tree = FrameTree()
    desc = DoorDetector(sim, DOOR).detect(tree)
    assert desc == DOOR.description()
    dp, dw = _ar_error(sim, tree)
    assert np.abs(dp).max() < 1e-9 and np.abs(dw).max() < 1e-9
    g = DOOR.geometry
    for frame, T_leaf in (
        ("doors", pin.SE3.Identity()),
        ("handle_axis", g.T_hinge_handle_axis),
        ("handle_grip", g.T_hinge_handle_axis * g.T_handle_axis_grip),
    ):
        T_true = _true_T_odom(sim, "door_leaf", T_leaf)
        T = tree.lookup_transform("odom_combined", frame)
        np.testing.assert_allclose(T.translation, T_true.translation, atol=1e-9)
        np.testing.assert_allclose(T.rotation, T_true.rotation, atol=1e-9)


def test_noise_has_its_sigma_at_its_distance_and_is_seeded(sim: MuJoCoBackend) -> None:
    noise = DetectorNoise(sigma_pos=0.02, sigma_ang=0.05, seed=0)
    d = DoorDetector(sim, DOOR, noise).visibility().distance
    errs = []
    for seed in range(300):
        tree = FrameTree()
        DoorDetector(sim, DOOR, DetectorNoise(0.02, 0.05, seed)).detect(tree)
        errs.append(np.concatenate(_ar_error(sim, tree)))
    e = np.array(errs)
    k = noise.scale(d)
    assert k == pytest.approx(0.25 + 0.75 * d / 2.0)
    np.testing.assert_allclose(e[:, :3].std(axis=0), 0.02 * k, rtol=0.2)
    np.testing.assert_allclose(e[:, 3:].std(axis=0), 0.05 * k, rtol=0.2)
    np.testing.assert_allclose(e.mean(axis=0), 0.0, atol=4 * 0.05 * k / math.sqrt(300))
    a, b = FrameTree(), FrameTree()
    DoorDetector(sim, DOOR, noise).detect(a)
    DoorDetector(sim, DOOR, noise).detect(b)
    assert a.lookup_transform("odom_combined", "doors") == b.lookup_transform(
        "odom_combined", "doors"
    )


def test_the_distance_model_keeps_sigma_at_two_metres() -> None:
    n = DetectorNoise(0.03, 0.087)
    assert n.scale(2.0) == pytest.approx(1.0)
    assert n.scale(0.0) == pytest.approx(0.25)
    assert n.scale(4.0) == pytest.approx(1.75)


def test_doors_is_upright_even_under_large_angle_noise(sim: MuJoCoBackend) -> None:
    for seed in range(20):
        tree = FrameTree()
        DoorDetector(sim, DOOR, DetectorNoise(0.03, 0.15, seed)).detect(tree)
        z = tree.lookup_transform("odom_combined", "doors").rotation[:, 2]
        np.testing.assert_allclose(z, [0.0, 0.0, 1.0], atol=1e-9)


def test_handle_bias_is_validated_and_applied_in_doors(sim: MuJoCoBackend) -> None:
    for bad in ((0.0, 0.0), (np.nan, 0.0, 0.0)):
        with pytest.raises(InvalidSpecError, match="handle_bias"):
            DoorDetector(sim, DOOR, handle_bias=bad)  # type: ignore[arg-type]
    tree = FrameTree()
    DoorDetector(sim, DOOR, handle_bias=(0.0, 0.04, -0.02)).detect(tree)
    p = tree.lookup_transform("doors", "handle_axis").translation
    np.testing.assert_allclose(p - DOOR.geometry.T_hinge_handle_axis.translation, [0, 0.04, -0.02])
    with pytest.raises(InvalidSpecError, match="latch_state"):
        DoorDetector(sim, DOOR, latch_state="ajar")


def test_described_latch_overrides_the_description(sim: MuJoCoBackend) -> None:
    desc = DoorDetector(sim, DOOR, latch_state="unlatched").detect(FrameTree())
    assert desc.latch_state is LatchState.UNLATCHED


@pytest.mark.parametrize(
    ("start", "pan", "reason"),
    [
        ((-1.8, 0.3, 0.0), 0.0, ""),
        ((-1.8, 0.3, math.pi), 0.0, "out of view"),  # facing away
        ((-1.8, 0.3, 0.0), 1.4, "out of view"),  # head turned to the side
        ((-1.2, 4.0, -0.6), 0.0, "obliquely"),
        ((0.8, -0.2, math.pi), 0.0, "behind the leaf"),  # on the far side of the door
    ],
)
def test_the_camera_sees_only_in_view_in_range_and_not_through_the_leaf(
    start: tuple[float, float, float], pan: float, reason: str
) -> None:
    b = MuJoCoBackend(DOOR, start=start)
    b.set_head(pan, 0.0)
    b.step(300)
    det = DoorDetector(b, DOOR)
    vis = det.visibility()
    assert vis.visible == (reason == ""), vis
    assert reason in vis.reason
    tree = FrameTree()
    seen = det.look(tree)
    assert seen == vis
    assert det.observations == (1 if vis.visible else 0)
    assert tree.can_transform("odom_combined", "doors") == vis.visible


@pytest.mark.parametrize("opening", ["push", "pull"])
def test_the_marker_faces_the_robots_side_for_either_opening(opening: str) -> None:
    """The marker is printed on the leaf's robot-side face: seen from the robot's side of a
    pull door as of a push door (its frame's z points away on a pull door), never from the far
    side."""
    door = DoorSpec(opening=opening)  # type: ignore[arg-type]
    for start, seen in (((-1.8, 0.3, 0.0), True), ((0.8, -0.2, math.pi), False)):
        b = MuJoCoBackend(door, start=start)
        b.step(300)
        vis = DoorDetector(b, door).visibility()
        assert vis.visible == seen, (opening, start, vis)
        if not seen:
            assert "behind the leaf" in vis.reason


def test_out_of_range() -> None:
    b = MuJoCoBackend(DOOR, start=(-4.6, 0.3, 0.0))
    vis = DoorDetector(b, DOOR).visibility()
    assert not vis.visible and "out of range" in vis.reason and vis.distance > 4.0


def test_looks_are_fused_and_shrink_the_error(sim: MuJoCoBackend) -> None:
    single, fused = [], []
    for seed in range(60):
        det = DoorDetector(sim, DOOR, DetectorNoise(0.03, 0.0, seed))
        tree = FrameTree()
        det.detect(tree)
        single.append(np.linalg.norm(_ar_error(sim, tree)[0]))
        for _ in range(3):
            assert det.look(tree).visible
        fused.append(np.linalg.norm(_ar_error(sim, tree)[0]))
        assert det.observations == 4
    assert np.mean(fused) < 0.65 * np.mean(single)  # 4 looks: about half the error


def test_a_look_far_from_the_fused_estimate_restarts_it(sim: MuJoCoBackend) -> None:
    # The robot's odometry jumped 5 cm since the first look: the new look (placed in odom by
    # that odometry) is the truth now, not to be averaged with the stale estimate.
    T_ob = sim.odometry().T_odom_base
    shift = pin.SE3(np.eye(3), np.array([0.05, 0.0, 0.0]))
    det = DoorDetector(sim, DOOR)
    tree = FrameTree()
    det.detect(tree)
    before = tree.lookup_transform("odom_combined", "ar_code").translation
    assert det.look(tree, shift * T_ob).visible
    moved = tree.lookup_transform("odom_combined", "ar_code").translation - before
    assert moved == pytest.approx([0.05, 0.0, 0.0], abs=1e-9)
    # 1 cm (within the 2 cm floor at zero noise) is fused: the estimate moves part of the way.
    det.detect(tree)
    assert det.look(tree, pin.SE3(np.eye(3), np.array([0.01, 0.0, 0.0])) * T_ob).visible
    moved = tree.lookup_transform("odom_combined", "ar_code").translation - before
    assert 0.001 < moved[0] < 0.009
