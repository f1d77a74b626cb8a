"""`Painter`'s layered pictures against MuJoCo's full drawing of the same states."""

from __future__ import annotations

import copy

import mujoco
import numpy as np

from dooropen.backend import MuJoCoBackend
from dooropen.backend.frame_worker import Painter, draw, layered


def _states(sim: MuJoCoBackend) -> list[np.ndarray]:
    """Pictures the robot and the door could be in: base driven and turned, torso up, an
    arm out, the door ajar and its handle turned (qpos set directly: only the picture is
    tested, not the physics)."""
    m = sim.model
    start = sim.picture_state()
    out = [start]
    for k, (dx, dyaw, door, arm) in enumerate(
        [(0.3, 0.2, 0.0, 0.0), (0.9, -0.3, 0.4, 0.6), (1.3, 0.1, 1.2, -0.8)]
    ):
        s = start.copy()
        s[0] = 0.1 * (k + 1)
        for name, value in (
            ("base_x", dx),
            ("base_yaw", dyaw),
            ("torso_lift_joint", 0.1),
            ("r_shoulder_pan_joint", arm),
            ("door_hinge", door),
            ("door_handle", 0.5 * door),
        ):
            s[1 + m.jnt_qposadr[m.joint(name).id]] += value
        out.append(s)
    return out


def _reference(model: mujoco.MjModel, camera: str, states: list[np.ndarray]) -> list[np.ndarray]:
    """`draw` with `mujoco.Renderer`, each scene updated once before (an infinite plane takes
    its place from the camera of the update before)."""
    renderer = mujoco.Renderer(model, 120, 160)
    data = mujoco.MjData(model)
    try:
        draw(renderer, model, data, states[0], camera)
        return [draw(renderer, model, data, s, camera).copy() for s in states]
    finally:
        renderer.close()


def test_layered_pictures_are_the_full_drawings() -> None:
    sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
    model = copy.deepcopy(sim.model)
    model.vis.quality.offsamples = 0  # the video's default
    states = _states(sim)
    for camera in ("overview", "side"):
        assert layered(model, camera)
        painter = Painter(model, camera, 160, 120)
        try:
            pictures = [painter(s) for s in states]
        finally:
            painter.close()
        for got, want in zip(pictures, _reference(model, camera, states), strict=True):
            assert got.shape == (120, 160, 3) and got.dtype == np.uint8
            assert np.array_equal(got, want), camera
        assert np.abs(pictures[0].astype(int) - pictures[-1]).max() > 100  # robot, door moved
    sim.close()


def test_what_moves_with_the_scene_is_drawn_whole() -> None:
    """A tracking camera, a see-through geom or multisampling: every picture drawn whole,
    the same as MuJoCo's."""
    sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
    states = _states(sim)[:2]
    plain = copy.deepcopy(sim.model)
    plain.vis.quality.offsamples = 0
    tracking = copy.deepcopy(plain)
    tracking.cam_mode[tracking.camera("side").id] = mujoco.mjtCamLight.mjCAMLIGHT_TRACK
    glass = copy.deepcopy(plain)
    glass.geom_rgba[glass.geom("wall_left").id, 3] = 0.5
    smooth = copy.deepcopy(plain)
    smooth.vis.quality.offsamples = 4
    for model in (tracking, glass, smooth):
        assert not layered(model, "side")
        painter = Painter(model, "side", 160, 120)
        try:
            pictures = [painter(s) for s in states]
        finally:
            painter.close()
        for got, want in zip(pictures, _reference(model, "side", states), strict=True):
            assert np.array_equal(got, want)
    sim.close()
