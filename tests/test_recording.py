"""The faces' drawing: video frames at the video's rate of simulation time, and the plot."""

from __future__ import annotations

from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from dooropen.door import DoorSpec
from dooropen.exceptions import BackendError
from dooropen.recording import VideoRecorder, plot_episode
from dooropen.results import EpisodeResult, Trace


class _FakeSim:
    """Just what the recorder uses: a clock and a camera that paints the time."""

    def __init__(self, fail: bool = False) -> None:
        self.time = 0.0
        self.fail = fail
        self.renders = 0

    def render(self, camera: str, width: int, height: int) -> np.ndarray:
        if self.fail:
            raise BackendError("no OpenGL here")
        self.renders += 1
        img = np.zeros((height, width, 3), np.uint8)
        img[..., 0] = min(255, int(self.time * 100))  # red encodes the sim time
        return img


def _run(sim: _FakeSim, rec: VideoRecorder, seconds: float, dt: float = 0.002) -> None:
    for _ in range(round(seconds / dt)):
        sim.time += dt
        rec(sim)
    rec.close()


def test_video_has_one_frame_per_period_of_simulation_time(tmp_path: Path) -> None:
    sim = _FakeSim()
    path = tmp_path / "v.gif"
    rec = VideoRecorder(sim, path, fps=10, size=(32, 24))  # type: ignore[arg-type]
    _run(sim, rec, 0.95)  # frames at 0, 0.1, …, 0.9 s
    assert rec.frames == 10 and rec.error is None
    frames = iio.imread(path, index=None)
    assert frames.shape[0] == 10 and frames.shape[1:3] == (24, 32)
    reds = frames[:, 0, 0, 0].astype(int)
    assert np.all(np.diff(reds) > 0)  # in time order, a frame per 0.1 s
    assert abs(reds[1] - reds[0] - 10) <= 2


def test_video_without_rendering_says_so_and_writes_nothing(tmp_path: Path) -> None:
    sim = _FakeSim(fail=True)
    path = tmp_path / "v.mp4"
    rec = VideoRecorder(sim, path, fps=10, size=(32, 24))  # type: ignore[arg-type]
    _run(sim, rec, 0.5)
    assert rec.frames == 0 and rec.error is not None and "OpenGL" in rec.error
    assert not path.exists()


def _result(status: str = "SUCCESS") -> EpisodeResult:
    return EpisodeResult(
        status=status,
        reason="",
        machine_status=status,
        sim_time_s=2.0,
        wall_time_s=0.5,
        time_from_optimal_s=1.0,
        base_past_doorway_m=0.6,
        inside_corridor=True,
        door_angle_max_rad=1.2,
        handle_angle_max_rad=0.8,
        latch_released=True,
        max_frame_contact_N=0.0,
        max_base_speed_mps=0.2,
        max_base_yaw_rate_radps=0.1,
        states=(),
        progress=(),
        retries=0,
        start=(-1.8, 0.3, 0.0),
        profile="fast",
    )


def test_result_is_json_ready_with_its_realtime_factor() -> None:
    d = _result().to_dict()
    assert d["realtime_factor"] == pytest.approx(4.0)
    assert d["start"] == (-1.8, 0.3, 0.0) and d["status"] == "SUCCESS"


def test_plot_is_written(tmp_path: Path) -> None:
    n = 50
    t = np.linspace(0.0, 2.0, n)
    tr = Trace(
        t=t.tolist(),
        base=[(-1.8 + 1.2 * s, 0.0, 0.0) for s in t / 2.0],
        speed=[0.2] * n,
        yaw_rate=[0.0] * n,
        door=(np.linspace(0, 1.2, n)).tolist(),
        handle=(0.8 * np.sin(np.pi * t / 2.0)).tolist(),
        states=[("approaching", 0.0), ("opening", 1.0)],
    )
    path = tmp_path / "sub" / "p.png"
    plot_episode(tr, DoorSpec(), _result(), path)
    img = iio.imread(path)
    assert img.ndim == 3 and img.shape[0] > 300 and img.shape[1] > 600
    assert img[..., :3].std() > 10  # not blank


def test_worker_renders_the_pictures_the_live_renderer_draws(tmp_path: Path) -> None:
    from dooropen.backend import MuJoCoBackend

    sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
    live = sim.render("overview", 64, 48)
    render = sim.frame_renderer("overview", 64, 48)
    assert np.array_equal(render(sim.picture_state()), live)  # same state, same picture
    # Without multisampling (the video's default): the same scene, only edges differ; the
    # live model keeps its setting.
    hard = sim.frame_renderer("overview", 64, 48, samples=0)(sim.picture_state())
    assert sim.model.vis.quality.offsamples == 4
    diff = np.abs(hard.astype(int) - live.astype(int)).max(axis=2)
    assert 0 < (diff > 8).mean() < 0.1
    path = tmp_path / "w.gif"
    rec = VideoRecorder(sim, path, fps=25, size=(64, 48))
    sim.set_base_velocity(0.3, 0.0, 0.0)
    sim.add_step_hook(after=rec)
    sim.step(90)  # 0.18 s: frames at 0, 0.04, …, 0.16 s
    rec.close()
    assert rec.error is None and rec.frames == 5
    frames = iio.imread(path, index=None)
    assert frames.shape == (5, 48, 64, 3)
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).max() > 0  # the robot moved
    sim.close()


def test_plain_floor_draws_the_floor_mujoco_draws() -> None:
    """The 4x4-quad floor (`plain_floor`) against MuJoCo's own 200x200 tessellation, from
    every camera: the same checker in the same place (a shift of a texture repeat would
    change a tenth of the pixels by up to 45 levels)."""
    import mujoco

    from dooropen.backend import MuJoCoBackend
    from dooropen.backend.frame_worker import plain_floor

    sim = MuJoCoBackend(start=(-1.2, 0.4, 0.3))
    model, data = sim.model, sim.data
    renderer = mujoco.Renderer(model, 150, 200)
    try:
        for camera in sim.cameras:
            renderer.update_scene(data, camera)
            renderer.update_scene(data, camera)  # the plane follows the camera once it is set
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
            exact = renderer.render().copy()
            plain_floor(model, renderer.scene)
            floor = [renderer.scene.geoms[k] for k in range(renderer.scene.ngeom)]
            assert any(
                int(g.type) == int(mujoco.mjtGeom.mjGEOM_PLANE) and g.dataid == -1 for g in floor
            )
            plain = renderer.render()
            diff = np.abs(plain.astype(int) - exact.astype(int)).max(axis=2)
            assert diff.max() <= 2 and (diff > 0).mean() < 0.03, camera
    finally:
        renderer.close()
        sim.close()


def test_video_workers_without_rendering_say_so_and_write_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The render processes cannot make a GL context (an EGL device that does not exist):
    the recorder says why and writes no file; the episode's stepping goes on."""
    from dooropen.backend import MuJoCoBackend

    sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
    monkeypatch.setenv("MUJOCO_EGL_DEVICE_ID", "99")  # the workers' environment only
    path = tmp_path / "none.mp4"
    rec = VideoRecorder(sim, path, fps=25, size=(64, 48))
    sim.add_step_hook(after=rec)
    sim.step(200)
    rec.close()
    assert rec.frames == 0 and rec.error is not None
    assert "offscreen rendering failed" in rec.error and "MUJOCO_GL=egl" in rec.error
    assert not path.exists()
    sim.close()
