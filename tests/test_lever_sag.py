"""A lever with a weak or no return spring sags under its bar's weight (`handle_spring` 0 of
the wide sampler): where it rests (`DoorGeometry.handle_rest_angle`), the detector's frames of
it as a camera sees it, the fingers closing across the sagging bar, and the turn the
description asks for from there. Doors whose spring holds the lever up are unchanged, to the
bit: their frames, description and grasp are those of a lever at its design angle."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from tests._at_door import context_at

from dooropen import DoorSpec, FrameTree, open_door
from dooropen.backend import MuJoCoBackend
from dooropen.backend.scene import build_door_spec
from dooropen.detector import DoorDetector
from dooropen.opener import handle

SAGGING = DoorSpec(handle_spring=0.0, lever_length=0.2)


def _settled_handle_angle(door: DoorSpec, seconds: float = 3.0) -> float:
    model = build_door_spec(door).compile()
    data = mujoco.MjData(model)
    while data.time < seconds:
        mujoco.mj_step(model, data)
    return float(data.joint("door_handle").qpos[0])


@pytest.mark.parametrize(
    ("door", "tol"),
    [
        (SAGGING, 0.01),
        (DoorSpec(handle_spring=0.0), 0.01),  # 0.12 m: the bolt's spring holds it part way
        (DoorSpec(handle_spring=0.0, opening="pull", unlatch_angle=0.25, lever_length=0.08), 0.01),
        (DoorSpec(handle_spring=0.3, lever_length=0.2), 0.01),  # a spring weaker than the bar
        # An unlatched door's bolt rests pressed 0.8 mm into its (soft) retracted stop, so the
        # handle takes it 0.02 rad sooner than the balance reckons.
        (DoorSpec(handle_spring=0.0, latch="unlatched", lever_length=0.1157), 0.025),
    ],
)
def test_a_weak_spring_s_lever_rests_where_the_model_settles(door: DoorSpec, tol: float) -> None:
    rest = door.geometry.handle_rest_angle
    assert rest > 0.05
    assert rest == pytest.approx(_settled_handle_angle(door), abs=tol)


@pytest.mark.parametrize(
    "door",
    [
        DoorSpec(),
        DoorSpec(handle_spring=0.7, lever_length=0.2),  # preload 0.21 N·m > the bar's 0.196
        DoorSpec(handle_spring=0.0, handle_type="knob", handle_backset=0.09),
    ],
)
def test_a_lever_held_up_by_its_spring_and_a_knob_rest_at_their_design_angle(
    door: DoorSpec,
) -> None:
    g = door.geometry
    assert g.handle_rest_angle == 0.0
    assert _settled_handle_angle(door) < 0.01
    T, T0 = g.T_hinge_handle_rest, g.T_hinge_handle_axis
    assert np.array_equal(T.rotation, T0.rotation)  # bit for bit: nothing changes
    assert np.array_equal(T.translation, T0.translation)
    turn = min(door.unlatch_angle + 0.15, door.handle_stop - 0.02)
    assert door.description().handle_rot_angle == turn


def test_the_detector_publishes_the_sagging_lever_where_it_rests() -> None:
    sim = MuJoCoBackend(SAGGING, start=(-1.8, 0.3, 0.0))
    sim.step(1500)  # 3 s: the lever has sagged since the door was built
    true = sim.ground_truth.door().handle_angle
    assert true > 0.4
    tree = FrameTree()
    desc = DoorDetector(sim, SAGGING).detect(tree)
    gt = sim.ground_truth
    T_true = gt.T_world_odom().actInv(gt.T_world_frame("door_handle"))
    T_axis = tree.lookup_transform("odom_combined", "handle_axis")
    np.testing.assert_allclose(T_axis.translation, T_true.translation, atol=1e-6)
    err = pin.log3(T_true.rotation.T @ T_axis.rotation)
    assert float(np.linalg.norm(err)) < 0.01  # the bar as it rests, not level
    grip = tree.lookup_transform("odom_combined", "handle_grip").translation
    T_grip = T_true * SAGGING.geometry.T_handle_axis_grip
    assert float(np.linalg.norm(grip - T_grip.translation)) < 0.002
    # The unlatching turn from there: the lever is part way already.
    g = SAGGING.geometry
    want = min(SAGGING.unlatch_angle + 0.15, SAGGING.handle_stop - 0.02)
    assert desc.handle_rot_angle == pytest.approx(want - g.handle_rest_angle)
    assert g.handle_rest_angle + desc.handle_rot_angle > SAGGING.unlatch_angle


def test_the_fingers_close_across_a_sagging_bar_and_level_on_a_level_one() -> None:
    ctx = context_at(SAGGING)
    rest = SAGGING.geometry.handle_rest_angle
    assert handle.rest_angle(ctx) == pytest.approx(rest, abs=1e-9)
    bar = ctx.T_base("handle_axis").rotation[:, 1]
    for flip in (False, True):
        ctx.flip = flip
        R = handle.grasp_pose(ctx, 0.0).rotation
        assert abs(float(R[:, 1] @ bar)) < 1e-9  # the closing direction across the bar
        assert abs(float(R[:, 1] @ R[:, 0])) < 1e-9
        tilt = math.acos(min(1.0, abs(float(R[:, 1] @ ctx.T_base("doors").rotation[:, 2]))))
        assert tilt == pytest.approx(rest, abs=1e-6)
    level = context_at(DoorSpec())
    assert handle.rest_angle(level) == 0.0
    level.flip = False
    R = handle.grasp_pose(level, 0.0).rotation
    assert np.array_equal(R[:, 1], level.T_base("doors").rotation[:, 2])


@pytest.mark.parametrize(
    ("door", "before"),
    [
        (DoorSpec(handle_spring=0.0), "grasping: grasp by touch: the grasp did not verify"),
        (DoorSpec(handle_spring=0.0, lever_length=0.2, hinge="left"), "grasping: approach"),
        (DoorSpec(handle_spring=0.0, lever_length=0.2, opening="pull"), "pregrasping: Pl"),
    ],
)
def test_a_door_whose_lever_sags_is_opened(door: DoorSpec, before: str) -> None:
    # `before`: how the episode ended with the frames of a level bar (the fingers closed on
    # nothing below it; a hand reaching for a bar 0.49 rad above where it was).
    res = open_door(door, profile="fast", seed=1)
    assert res.status == "SUCCESS", (res.reason, before)
    assert res.max_frame_contact_N <= 50.0
