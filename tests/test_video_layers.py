"""`Painter`'s layered pictures against MuJoCo's full drawing of the same states."""

from __future__ import annotations

import copy
import subprocess
import sys
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pytest

from dooropen.backend import MuJoCoBackend
from dooropen.backend.frame_cull import DIRECTIONS, slabs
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


def _reference(
    model: mujoco.MjModel,
    camera: str,
    states: list[np.ndarray],
    size: tuple[int, int] = (120, 160),
) -> list[np.ndarray]:
    """`draw` with `mujoco.Renderer` ((height, width) `size`), each scene updated once
    before (an infinite plane takes its place from the camera of the update before)."""
    renderer = mujoco.Renderer(model, *size)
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


_FORK_THEN_SPAWN = r"""
import os, sys
os.environ["MUJOCO_GL"] = "egl"
from pathlib import Path
import numpy as np
from dooropen.backend import MuJoCoBackend
import dooropen.video as video

class Replay:  # the recorder's view of a backend: a clock, states and their renderer
    def __init__(self, sim, states):
        self.sim, self.states, self.k = sim, states, 0
    @property
    def time(self):
        return float(self.states[self.k][0])
    def picture_state(self):
        return self.states[self.k]
    def frame_renderer(self, *a, **k):
        return self.sim.frame_renderer(*a, **k)

sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
sim.set_base_velocity(0.3, 0.0, 0.4)
states = []
for _ in range(12):
    sim.step(20)
    states.append(sim.picture_state())
out = Path(sys.argv[1])
# (the states come at once: worker 0 is still starting when they end, so the standby
# worker takes every other one)
for name, fork, workers in (("fork", True, 1), ("fork2", True, 2), ("spawn", False, 1)):
    assert video._can_fork() == fork, name  # no EGL display here before the first video
    if not fork:
        video._can_fork = lambda: False
    replay = Replay(sim, states)
    rec = video.VideoRecorder(replay, out / f"{name}.gif", fps=25, size=(64, 48), workers=workers)
    for k in range(len(states)):
        replay.k = k
        rec(replay)
    rec.close()
    assert rec.error is None and rec.frames == 12, (name, rec.error, rec.frames)
    drew = [r["frames"] for r in rec.reports]
    assert len(drew) == workers + 1 and drew[0] == 12 and drew[-1] > 0, (name, rec.reports)
    if name == "fork2":
        sim.render("overview", 32, 24)  # an EGL display in this process: no forking now
try:
    os.waitpid(-1, os.WNOHANG)
    raise AssertionError("a render process was left behind")
except ChildProcessError:
    pass
import copy, mujoco  # MuJoCo's full drawing of the same states, encoded alike
from dooropen.backend.frame_worker import draw, open_writer
model = copy.deepcopy(sim.model)
model.vis.quality.offsamples = 0
renderer, data = mujoco.Renderer(model, 48, 64), mujoco.MjData(model)
draw(renderer, model, data, states[0], "overview")
writer = open_writer(out / "mujoco.gif", 25)
for s in states:
    writer.append_data(draw(renderer, model, data, s, "overview"))
writer.close()
print("ok")
"""


def test_forked_render_processes_make_the_spawned_ones_video(tmp_path: Path) -> None:
    """Render processes forked from the episode's (a fresh interpreter: no EGL display in
    it yet) write the same file, byte for byte, as those started as a new interpreter and as
    MuJoCo's full drawings of the same states (the other workers given the still layer by
    the first, their floor and sky textures dropped; the standby worker drawing every other
    frame left when the states end, with one worker or two), and none is left behind; once
    the process has an EGL display, they are spawned."""
    run = subprocess.run(
        [sys.executable, "-c", _FORK_THEN_SPAWN, str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0 and run.stdout.strip().endswith("ok"), run.stderr[-3000:]
    fork, spawn = (tmp_path / "fork.gif").read_bytes(), (tmp_path / "spawn.gif").read_bytes()
    assert fork == spawn == (tmp_path / "fork2.gif").read_bytes() and len(fork) > 1000
    assert fork == (tmp_path / "mujoco.gif").read_bytes()  # the pictures MuJoCo draws


def test_a_paced_video_takes_the_frames_of_an_every_step_one() -> None:
    """The recorder added with ``every=0`` (the steps between its frames stepped in C) takes
    its frames at the same steps as one run after every step, of the same states (to the
    rounding of MuJoCo's rollout against stepping one by one, ~1e-11)."""
    from dooropen.video import VideoRecorder

    taken: dict[int, list[np.ndarray]] = {1: [], 0: []}
    for every in (1, 0):
        sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
        rec = VideoRecorder(sim, Path("unused.mp4"), fps=12, worker=False)
        rec._frame = lambda sim=sim, every=every: taken[every].append(sim.picture_state())  # type: ignore[method-assign]
        sim.add_step_hook(after=rec, every=every)
        sim.set_base_velocity(0.3, 0.0, 0.4)
        for n in (5, 37, 1, 120, 250, 3):  # the episode's calls are of any length
            sim.step(n)
        sim.close()
    assert len(taken[1]) == 10  # 416 steps, 0.832 s: frames at 0.002, 1/12, ..., 9/12 s
    for a, b in zip(taken[1], taken[0], strict=True):
        assert a[0] == b[0] and np.abs(a - b).max() < 1e-8


def test_a_paced_hook_runs_after_the_steps_it_asks_for() -> None:
    sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
    ran: list[float] = []

    def hook(backend: MuJoCoBackend) -> int:
        ran.append(round(backend.time / backend.timestep))
        return 3

    sim.add_step_hook(after=hook, every=0)
    sim.step(11)
    assert ran == [1, 4, 7, 10]
    sim.close()


def test_what_occlusion_skips_never_shows() -> None:
    """Every moving geom `Occlusion` finds hidden behind the other moving geoms (or out of
    view) leaves the picture the same when left out, and it finds some (the PR2's casters
    under the base, sensor frames inside the head): a layered picture skips them."""
    sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
    model = copy.deepcopy(sim.model)
    model.vis.quality.offsamples = 0
    states = _states(sim)
    painter = Painter(model, "overview", 320, 240)
    cats = mujoco.mjtCatBit
    rgb0, depth0 = painter.background()

    def still() -> tuple[np.ndarray, np.ndarray]:  # (`_layer` draws on what it is given)
        return rgb0.copy(), depth0.copy()

    try:
        shown = 0
        for s in states:
            painter(s)
            view = painter._view()
            everything = np.ones(len(view.ids), bool)
            rgb, depth = painter._layer(everything, int(cats.mjCAT_DYNAMIC), *still())
            hidden = view.hidden(depth, everything)
            assert 0 < hidden.sum() < len(view.ids)
            without, _ = painter._layer(~hidden, int(cats.mjCAT_DYNAMIC), *still())
            assert np.array_equal(without, rgb)
            for k in np.flatnonzero(~hidden)[::4]:  # and a geom it keeps can show
                keep = ~hidden
                keep[k] = False
                other, _ = painter._layer(keep, int(cats.mjCAT_DYNAMIC), *still())
                shown += int(not np.array_equal(other, rgb))
        assert painter.drawn.max() == painter.pictures == len(states)
        assert painter.drawn.min() < len(states)  # some geom skipped in some picture
        assert shown > 0
    finally:
        painter.close()
    sim.close()


_THREADS = """
import os, sys
os.environ["MUJOCO_GL"] = "egl"
os.environ.pop("LP_NUM_THREADS", None)
from pathlib import Path
from dooropen.backend import MuJoCoBackend
import dooropen.backend.frame_worker as frame_worker
import dooropen.video as video
out = Path(sys.argv[1])
sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
for raster in ("0", None):  # the default; Mesa's own (a rasteriser thread a core)
    frame_worker.RASTER_THREADS = raster  # (the forked render processes see it)
    rec = video.VideoRecorder(sim, out / f"{raster}.mp4", fps=25, size=(64, 48))
    sim.add_step_hook(after=rec, every=0)
    sim.step(60)
    rec.close()
    sim.remove_step_hook(rec)
    assert rec.error is None and rec.frames >= 3, (rec.error, rec.frames)
    print(raster, *(r["threads"] for r in rec.reports))
"""


def test_render_processes_rasterise_in_their_own_thread(tmp_path: Path) -> None:
    """The render processes draw with llvmpipe's rasteriser in their drawing thread
    (`frame_worker.RASTER_THREADS`): fewer threads than with Mesa's default, one a core."""
    run = subprocess.run(
        [sys.executable, "-c", _THREADS, str(tmp_path)], capture_output=True, text=True, timeout=300
    )
    assert run.returncode == 0, run.stderr[-3000:]
    rows = [line.split() for line in run.stdout.splitlines()]
    counts = {row[0]: [int(n) for n in row[1:]] for row in rows}
    assert len(counts["0"]) == len(counts["None"]) == 2  # both render processes reported
    assert max(counts["0"]) < min(counts["None"])


def _episode_states(monkeypatch: pytest.MonkeyPatch, every_s: float) -> list[np.ndarray]:
    """The README episode's states (`picture_state`), one every `every_s` of sim time."""
    import dooropen.episode as episode
    from dooropen import DoorSpec, open_door

    states: list[np.ndarray] = []

    class Keep(MuJoCoBackend):
        def __init__(self, *a: Any, **k: Any) -> None:
            super().__init__(*a, **k)
            due = [self.time]

            def keep(b: MuJoCoBackend) -> None:
                if b.time + 1e-9 >= due[0]:
                    due[0] += every_s
                    states.append(b.picture_state())

            self.add_step_hook(after=keep)

    monkeypatch.setattr(episode, "MuJoCoBackend", Keep)
    result = open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), profile="fast")
    assert result.status == "SUCCESS", result.reason
    return states


def test_slabs_hold_every_vertex_and_cut_the_boxes() -> None:
    """Each geom's slabs hold all its mesh's vertices, its box's axes are its box, and the
    diagonal ones cut off the empty corners of a wheel's box."""
    model = MuJoCoBackend(start=(-1.6, 0.2, 0.4)).model
    meshes = np.flatnonzero(model.geom_type == mujoco.mjtGeom.mjGEOM_MESH)
    lo, hi = slabs(model, meshes)
    for k, g in enumerate(meshes):
        i = model.geom_dataid[g]
        v = model.mesh_vert[model.mesh_vertadr[i] : model.mesh_vertadr[i] + model.mesh_vertnum[i]]
        along = (v - model.geom_aabb[g, :3]) @ DIRECTIONS.T
        assert (along >= lo[k] - 1e-12).all() and (along <= hi[k] + 1e-12).all()
        np.testing.assert_allclose(hi[k, :3], model.geom_aabb[g, 3:], atol=1e-9)
    wheel = list(meshes).index(model.geom("fl_caster_l_wheel_link_urdf0").id)
    corner = np.abs(DIRECTIONS[9:]) @ model.geom_aabb[meshes[wheel], 3:]  # the box's reach
    assert (hi[wheel, 9:] < 0.95 * corner).all()


def test_an_episodes_pictures_with_slabs_are_mujocos(monkeypatch: pytest.MonkeyPatch) -> None:
    """A recorded episode's states drawn with each geom bounded by its slabs: every picture
    MuJoCo's full drawing, with fewer geoms drawn than bounded by their boxes (the same
    pictures too)."""
    sim = MuJoCoBackend(start=(-1.8, 0.3, 0.0))
    states = _episode_states(monkeypatch, 0.75)
    model = copy.deepcopy(sim.model)
    model.vis.quality.offsamples = 0
    painters = [Painter(model, "overview", 200, 150) for _ in range(2)]
    painters[1].slabs = False
    try:
        drawn = [[p(s) for s in states] for p in painters]
        want = _reference(model, "overview", states, (150, 200))
        for slab, box, ref in zip(*drawn, want, strict=True):
            assert np.array_equal(slab, ref) and np.array_equal(box, ref)
        slab_drawn, box_drawn = (int(p.drawn.sum()) for p in painters)
        assert slab_drawn < box_drawn
    finally:
        for p in painters:
            p.close()
    sim.close()


def test_a_picture_keeps_nothing_of_the_one_before() -> None:
    """The canvas is made over only where the picture before drew (`Painter._fresh`): a
    picture after one with the robot elsewhere, an arm out or the door open is still
    MuJoCo's, and the pictures handed out before stay as they were."""
    sim = MuJoCoBackend(start=(-1.6, 0.2, 0.4))
    model = copy.deepcopy(sim.model)
    model.vis.quality.offsamples = 0
    states = _states(sim)
    order = [states[3], states[0], states[2], states[0], states[1], states[3]]
    painter = Painter(model, "overview", 160, 120)
    try:
        pictures = [painter(s) for s in order]
        kept = [p.copy() for p in pictures]
        painter(states[2])  # (drawing on must not change what was handed out)
    finally:
        painter.close()
    want = _reference(model, "overview", order)
    for got, copied, ref in zip(pictures, kept, want, strict=True):
        assert np.array_equal(got, ref) and np.array_equal(got, copied)
    assert not np.array_equal(pictures[0], pictures[1])  # (the robot and the door moved)
    sim.close()


def test_row_reductions_and_ray_entries_are_numpys() -> None:
    """`frame_cull`'s column-by-column row reductions give numpy's `max`/`min` (NaN
    included) whatever the shape, and `_enters` the straightforward formula's answers,
    rays parallel to a slab (division by zero) and NaN included."""
    from dooropen.backend import frame_cull

    rng = np.random.default_rng(7)
    for rows, cols in ((5, 3), (24, 3), (25, 3), (600, 3), (40, 13), (105, 13), (800, 13)):
        x = rng.normal(size=(rows, cols))
        x[rng.random(size=x.shape) < 0.02] = np.nan
        np.testing.assert_array_equal(frame_cull._row_max(x), x.max(axis=1))
        np.testing.assert_array_equal(frame_cull._row_min(x), x.min(axis=1))
        d, o = rng.normal(size=(rows, cols)), rng.normal(size=(rows, cols))
        d[rng.random(size=d.shape) < 0.05] = 0.0
        o[rng.random(size=o.shape) < 0.01] = np.nan
        lo, hi = -np.abs(rng.normal(size=(rows, cols))), np.abs(rng.normal(size=(rows, cols)))
        z = 3 * np.abs(rng.normal(size=rows))
        with np.errstate(divide="ignore", invalid="ignore"):
            t1, t2 = (lo - o) / d, (hi - o) / d
        enter = np.maximum(np.minimum(t1, t2).max(axis=1), 0.0)
        want = ~(np.maximum(t1, t2).min(axis=1) < enter) & ~(z < enter - frame_cull.MARGIN)
        got = frame_cull._enters(d, o, lo, hi, z)
        np.testing.assert_array_equal(got, want)
        assert 0 < got.sum() < rows  # (both answers occur)
