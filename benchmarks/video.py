#!/usr/bin/env python
"""The README's main job with and without its video, in the same run.

    python benchmarks/video.py [--profile thesis] [--json] [--write-docs]

Runs the episode of examples/open_door.py (default door, start (-1.8, 0.3, 0), 12 fps,
400x300) without a video, with the video rendered in 1 worker process and a standby one
that takes its share of the frames left when the episode ends (the default, no
multisampling), the same with each moving geom bounded by its box for the occlusion test
(the default before), in 1 worker process alone (the default before), in 2 worker processes, in
1 with its standby and 4x multisampling, and rendered inline, alternating, and reports the
wall times and their ratios.
With --json the last line is one JSON object with wall_no_video_s, wall_video_s,
wall_video_1_worker_s (no standby), video_1_worker_ratio, wall_video_2_workers_s, wall_video_aa_s (4x multisampling), wall_video_inline_s, video_ratio
(target <= 1.5), video_2_workers_ratio, video_aa_ratio, video_inline_ratio, each run's
(walls_no_video_s, walls_video_s, video_ratios), where the default video's wall time went
(video_episode_s: until the episode closed its video, video_tail_s: after,
video_left_frames: the frames not drawn yet when it closed, video_standby_frames: those the
standby process drew, video_processes_cpu_s: its render processes' and encoder's CPU as
they counted it, video_2_workers_cpu_s the same with 2; video_1_worker_episode_s,
video_1_worker_tail_s and video_1_worker_left_frames the same without the standby), and the
cost of the
video: render_cpu_ms and encode_cpu_ms a frame, workers_startup_cpu_s, frames, episode_cpu_s,
video_cpu_s, bound_wall_s and bound_ratio (the least 2 cores can do), frame_budget_ms (what a
frame may cost for 1.5x); and whether the pictures are MuJoCo's: frames_identical_to_mujoco
and frames_max_diff (each frame against MuJoCo's full drawing of its state), video_frames,
video_psnr_db and video_psnr_median_db (the decoded video against those drawings); and what
skipping the moving geoms no pixel shows saves, on the same states alternating:
render_all_geoms_cpu_ms (every moving geom drawn), moving_geoms, moving_geoms_drawn,
moving_triangles and moving_triangles_drawn (a frame's mean); and what bounding each geom by
its slabs rather than its box saves (the default before: wall_video_boxes_s,
video_boxes_ratio, video_boxes_ratios; render_boxes_cpu_ms, moving_geoms_drawn_boxes,
moving_triangles_drawn_boxes).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

from dooropen import DoorSpec, open_door
from dooropen import video as video_mod
from dooropen.backend import frame_layers

#: The last video run's timeline and its render processes' reports (`_watch`).
WATCHED: dict[str, object] = {}


def _watch() -> None:
    """Stamp when the episode hands its video to `VideoRecorder.close` (the physics done)
    and when the file is finished, and keep the render processes' reports (their CPU)."""
    close, finish = video_mod.VideoRecorder.close, video_mod.VideoRecorder._finish

    def timed_close(self: video_mod.VideoRecorder) -> None:
        WATCHED["closing"] = time.perf_counter()
        close(self)
        WATCHED["closed"] = time.perf_counter()

    def kept_finish(self: video_mod.VideoRecorder) -> str | None:
        error = finish(self)
        WATCHED["reports"] = self.reports
        return error

    video_mod.VideoRecorder.close = timed_close  # type: ignore[method-assign]
    video_mod.VideoRecorder._finish = kept_finish  # type: ignore[method-assign]


def run(mode: str, profile: str, tmp: Path) -> dict[str, float]:
    """One episode in `mode`: its wall time [s]; with a video in worker processes also the
    wall time until the episode closed its video (`episode_s`), the video's tail after that
    (`tail_s`) and the render processes' CPU time with their encoder's (`processes_cpu_s`)."""
    video = None if mode == "none" else tmp / f"{mode}.mp4"
    WATCHED.clear()
    old = video_mod.VideoRecorder.__init__.__defaults__
    assert old is not None
    fps, size, camera, _worker, _antialias, workers, standby = old
    if mode == "inline":  # `worker` off: render in the episode's process (as before)
        video_mod.VideoRecorder.__init__.__defaults__ = (fps, size, camera, False, True, 1, 0)
    elif mode == "worker_aa":  # in the workers, with the live renderer's 4x multisampling
        video_mod.VideoRecorder.__init__.__defaults__ = (
            *(fps, size, camera, True, True, workers, standby),
        )
    elif mode == "worker1":  # one worker process, no standby (the default before)
        video_mod.VideoRecorder.__init__.__defaults__ = (fps, size, camera, True, False, 1, 0)
    elif mode == "worker2":  # two worker processes, no standby (the default before that)
        video_mod.VideoRecorder.__init__.__defaults__ = (fps, size, camera, True, False, 2, 0)
    elif mode == "worker_boxes":  # the default, each geom bounded by its box (as before)
        frame_layers.SLABS = False  # (the forked render processes see it)
    try:
        if mode == "inline":  # its GL context in a child: this process forks the workers
            wall, sim_s = _in_child(lambda: _episode(profile, video))
        else:
            t0 = time.perf_counter()
            wall, sim_s = _episode(profile, video)
    finally:
        video_mod.VideoRecorder.__init__.__defaults__ = old
        frame_layers.SLABS = True
    out = {"wall_s": wall}
    reports = WATCHED.get("reports")
    if mode != "inline" and isinstance(reports, list) and reports:
        out["episode_s"] = float(WATCHED["closing"]) - t0  # type: ignore[arg-type]
        out["tail_s"] = float(WATCHED["closed"]) - float(WATCHED["closing"])  # type: ignore[arg-type]
        out["processes_cpu_s"] = sum(float(r["cpu_s"]) + float(r["encoder_cpu_s"]) for r in reports)
        out["threads"] = max(int(r.get("threads") or 0) for r in reports)
        first = [r for r in reports if r.get("role") == 0]
        out["left_frames"] = float(first[0].get("left") or 0) if first else 0.0
        out["standby_frames"] = float(
            sum(int(r.get("frames") or 0) for r in reports if r.get("role", 0) != 0)
        )
    extra = "".join(f", {k} {v:.2f}" for k, v in out.items() if k != "wall_s")
    print(f"{mode:9s}: wall {wall:6.2f} s for {sim_s:.1f} s sim{extra}", flush=True)
    return out


def _episode(profile: str, video: Path | None) -> tuple[float, float]:
    """The README's episode: its wall time [s] (video included) and simulated time [s]."""
    t0 = time.perf_counter()
    r = open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), profile=profile, video=video)
    wall = time.perf_counter() - t0
    assert r.status == "SUCCESS", r.reason
    return wall, r.sim_time_s


def _in_child(job: Callable[[], tuple[float, float]]) -> tuple[float, float]:
    """`job` in a forked child (what it leaves behind, such as a GL context, stays there)."""
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # pragma: no cover
        try:
            os.write(write, json.dumps(job()).encode())
        finally:
            os._exit(0)
    os.close(write)
    with os.fdopen(read) as f:
        out = f.read()
    os.waitpid(pid, 0)
    wall, sim_s = json.loads(out)
    return float(wall), float(sim_s)


def _children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def workers_startup_cpu(tmp: Path) -> float:
    """CPU [s] of the default render processes (1 and its standby) that start (forked from this process, or
    an interpreter started and importing, a GL context each) and get no state: the video's
    cost before any frame. Measured before this process makes a GL context of its own."""
    from dooropen.backend import MuJoCoBackend

    sim = MuJoCoBackend(DoorSpec(), start=(-1.8, 0.3, 0.0))
    c0 = _children_cpu()
    rec = video_mod.VideoRecorder(sim, tmp / "none.mp4", fps=12, size=(400, 300))
    rec.close()
    cpu = _children_cpu() - c0
    sim.close()
    return cpu


def _psnr(a: np.ndarray, b: np.ndarray) -> float:
    """Peak signal-to-noise ratio [dB] of two uint8 pictures (inf: identical)."""
    mse = float(np.mean((a.astype(np.float64) - b.astype(np.float64)) ** 2))
    return float("inf") if mse == 0 else 10 * np.log10(255**2 / mse)


def frame_cost(profile: str, tmp: Path, video: Path) -> dict[str, float]:
    """CPU per frame of rendering (in this process, no multisampling) and of encoding
    (ffmpeg's) [ms], the video's frames and the episode's CPU time [s], measured on all the
    states of the episode itself; whether the pictures are MuJoCo's: each frame against
    MuJoCo's full drawing of the same state (`frame_worker.draw`, `mujoco.Renderer`), and
    `video` (the episode's, made by the render processes) decoded against the same drawings."""
    import imageio.v3 as iio
    import mujoco

    from dooropen.backend import MuJoCoBackend, frame_worker
    from dooropen.backend.frame_worker import draw

    if frame_worker.RASTER_THREADS is not None:  # as the render processes draw (before the
        os.environ.setdefault("LP_NUM_THREADS", frame_worker.RASTER_THREADS)  # first context)
    startup = workers_startup_cpu(tmp)
    states: list[np.ndarray] = []

    class Keep(MuJoCoBackend):  # the episode's states at the video's rate, as the video has
        def __init__(self, *a, **k) -> None:  # type: ignore[no-untyped-def]
            super().__init__(*a, **k)
            due = [self.time]

            def keep(b: MuJoCoBackend) -> None:  # `VideoRecorder`'s clock
                if b.time + 1e-9 >= due[0]:
                    due[0] += 1.0 / 12
                    states.append(b.picture_state())

            self.add_step_hook(after=keep)
            self.renderer = self.frame_renderer("overview", 400, 300, samples=0)

    import dooropen.episode as episode

    made = episode.MuJoCoBackend
    episode.MuJoCoBackend = Keep  # type: ignore[misc]
    try:
        c0 = time.process_time()
        r = open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), profile=profile)
        cpu = time.process_time() - c0
    finally:
        episode.MuJoCoBackend = made  # type: ignore[misc]
    sim = Keep(DoorSpec(), start=(-1.8, 0.3, 0.0))
    vis = sim.model.vis  # the render processes' settings (`frame_worker.serve`)
    vis.global_.offwidth, vis.global_.offheight, vis.quality.shadowsize = 400, 300, 0
    sim.renderer(states[0])  # the GL context
    painter = sim.renderer._renderer  # frame_layers.Painter
    c0 = time.process_time()
    imgs = [sim.renderer(st) for st in states]
    culled = [(time.process_time() - c0) / len(states) * 1e3]
    drawn, pictures = painter.drawn.copy(), painter.pictures
    boxes = frame_layers.Painter(painter.model, "overview", 400, 300)  # each geom by its box
    boxes.slabs = False
    boxes.set_background(*painter.background())
    boxes(states[0])
    boxes.drawn[:], boxes.pictures = 0, 0
    by_box: list[float] = []
    every: list[float] = []  # the same states with every moving geom drawn, alternating
    for k in range(2):
        for mode, times in (("all", every), ("box", by_box), ("slabs", culled))[:: 1 - 2 * k]:
            painter.cull = mode != "all"
            draw_one = boxes if mode == "box" else sim.renderer
            c0 = time.process_time()
            for st in states:
                draw_one(st)
            times.append((time.process_time() - c0) / len(states) * 1e3)
    boxes.close()
    render_ms, render_all_ms = statistics.median(culled), statistics.median(every)
    render_box_ms = statistics.median(by_box)
    model = sim.model
    ids = painter._view().ids
    tris = np.where(model.geom_type[ids] == mujoco.mjtGeom.mjGEOM_MESH, 1, 0) * np.array(
        [model.mesh_facenum[model.geom_dataid[g]] for g in ids]
    )
    c0, t0 = _children_cpu(), time.process_time()
    w = video_mod._writer(tmp / "cost.mp4", 12)
    for img in imgs:
        w.append_data(img)
    w.close()
    encode_ms = (_children_cpu() - c0 + time.process_time() - t0) / len(states) * 1e3
    sim.renderer.close()
    model = sim.model
    model.vis.quality.offsamples = 0  # as the video's
    full = mujoco.Renderer(model, 300, 400)
    data = mujoco.MjData(model)
    draw(full, model, data, states[0], "overview")  # (an infinite plane: see `Painter`)
    ref = [draw(full, model, data, st, "overview").copy() for st in states]
    full.close()
    sim.close()
    diff = [
        int(np.abs(a.astype(int) - b.astype(int)).max()) for a, b in zip(imgs, ref, strict=True)
    ]
    decoded = iio.imread(video, index=None)
    n = min(len(decoded), len(ref))
    return {
        "render_cpu_ms": render_ms,
        "render_all_geoms_cpu_ms": render_all_ms,
        "render_boxes_cpu_ms": render_box_ms,
        "moving_geoms_drawn_boxes": float(boxes.drawn.sum() / boxes.pictures),
        "moving_triangles_drawn_boxes": float((boxes.drawn * tris).sum() / boxes.pictures),
        "moving_geoms": float(len(ids)),
        "moving_geoms_drawn": float(drawn.sum() / pictures),
        "moving_triangles": float(tris.sum()),
        "moving_triangles_drawn": float((drawn * tris).sum() / pictures),
        "encode_cpu_ms": encode_ms,
        "workers_startup_cpu_s": startup,
        "frames": float(len(states)),
        "episode_cpu_s": cpu,
        "sim_s": r.sim_time_s,
        "frames_identical_to_mujoco": float(sum(d == 0 for d in diff)),
        "frames_max_diff": float(max(diff)),
        "video_frames": float(len(decoded)),
        "video_psnr_db": min(_psnr(decoded[k], ref[k]) for k in range(n)),
        "video_psnr_median_db": float(np.median([_psnr(decoded[k], ref[k]) for k in range(n)])),
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--profile", default="thesis")
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--no-inline", action="store_true", help="skip the inline rendering")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--write-docs", action="store_true")
    args = ap.parse_args()
    modes = ["none", "worker", "worker_boxes", "worker1", "worker2", "worker_aa"]
    modes += [] if args.no_inline else ["inline"]
    runs: dict[str, list[dict[str, float]]] = {m: [] for m in modes}
    load0 = os.getloadavg()[0]
    _watch()
    with tempfile.TemporaryDirectory() as tmp:
        open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), profile=args.profile)  # compiles the scene
        for k in range(args.repeats):  # each variant after each other one, in turn
            for m in modes if k % 2 == 0 else modes[::-1]:
                runs[m].append(run(m, args.profile, Path(tmp)))
        load1 = os.getloadavg()[0]
        cost = frame_cost(args.profile, Path(tmp), Path(tmp) / "worker.mp4")
    med = {m: statistics.median(r["wall_s"] for r in rs) for m, rs in runs.items()}
    parts = {  # the default video's runs: where its wall time went
        f"video_{k}": statistics.median(r[k] for r in runs["worker"])
        for k in ("episode_s", "tail_s", "processes_cpu_s", "left_frames", "standby_frames")
    }
    parts |= {  # the same without the standby process
        f"video_1_worker_{k}": statistics.median(r[k] for r in runs["worker1"])
        for k in ("episode_s", "tail_s", "left_frames")
    }
    s = {
        "profile": args.profile,
        "repeats": args.repeats,
        "walls_no_video_s": [r["wall_s"] for r in runs["none"]],
        "walls_video_s": [r["wall_s"] for r in runs["worker"]],
        "video_ratios": [
            v["wall_s"] / n["wall_s"] for v, n in zip(runs["worker"], runs["none"], strict=True)
        ],
        **parts,
        "video_2_workers_cpu_s": statistics.median(r["processes_cpu_s"] for r in runs["worker2"]),
        "video_render_threads": max(r.get("threads", 0) for r in runs["worker"]),
        "wall_no_video_s": med["none"],
        "wall_video_s": med["worker"],
        "video_ratio": med["worker"] / med["none"],
        "wall_video_boxes_s": med["worker_boxes"],
        "video_boxes_ratio": med["worker_boxes"] / med["none"],
        "video_boxes_ratios": [
            v["wall_s"] / n["wall_s"]
            for v, n in zip(runs["worker_boxes"], runs["none"], strict=True)
        ],
        "wall_video_1_worker_s": med["worker1"],
        "video_1_worker_ratio": med["worker1"] / med["none"],
        "video_1_worker_ratios": [
            v["wall_s"] / n["wall_s"] for v, n in zip(runs["worker1"], runs["none"], strict=True)
        ],
        "wall_video_2_workers_s": med["worker2"],
        "video_2_workers_ratio": med["worker2"] / med["none"],
        "wall_video_aa_s": med["worker_aa"],
        "video_aa_ratio": med["worker_aa"] / med["none"],
        **cost,
        "load_average_before": load0,
        "load_average_after": load1,
    }
    # The least 2 idle cores can do: the episode's CPU time on one core, the video's beside it
    # and after it on both (the shared machine's load only adds to this).
    e, startup = s["episode_cpu_s"], s["workers_startup_cpu_s"]
    s["video_cpu_s"] = startup + s["frames"] * (s["render_cpu_ms"] + s["encode_cpu_ms"]) / 1000
    s["bound_wall_s"] = max(e, (e + s["video_cpu_s"]) / 2)
    s["bound_ratio"] = s["bound_wall_s"] / e
    s["frame_budget_ms"] = 1000 * (2 * 1.5 * e - e - startup) / s["frames"]
    if "inline" in med:
        s["wall_video_inline_s"] = med["inline"]
        s["video_inline_ratio"] = med["inline"] / med["none"]
    if args.write_docs:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from _docs import machine, replace_section

        fits = s["render_cpu_ms"] + s["encode_cpu_ms"] <= s["frame_budget_ms"]
        reach = "within" if fits else "over (a GPU, fewer frames or a smaller picture would fit)"
        inline = (
            f"| with the video rendered inline (before) | {s['wall_video_inline_s']:.1f} | "
            f"{s['video_inline_ratio']:.2f}× | |\n"
            if "inline" in med
            else ""
        )
        ratios = ", ".join(f"{r:.2f}×" for r in s["video_ratios"])
        ratios_1 = ", ".join(f"{r:.2f}×" for r in s["video_1_worker_ratios"])
        ratios_box = ", ".join(f"{r:.2f}×" for r in s["video_boxes_ratios"])
        replace_section(
            "video",
            f"""## Video off the critical path (benchmarks/video.py)

Machine: {machine()}; run on {time.strftime("%Y-%m-%d")}, load average {s["load_average_before"]:.1f}
before, {s["load_average_after"]:.1f} after (shared machine). The README's main job
(examples/open_door.py: default door, start (-1.8, 0.3, 0), `{args.profile}` profile, 12 fps,
400×300), median of {args.repeats}, each variant in the same run.

| episode | wall [s] | ratio to no video | target |
|---|---|---|---|
| without video | {s["wall_no_video_s"]:.1f} | 1 | |
| with the video rendered in 1 worker process and a standby one for the frames left (the default: no multisampling) | {s["wall_video_s"]:.1f} | {s["video_ratio"]:.2f}× | ≤ 1.5× |
| the same, each moving geom bounded by its box for the occlusion test (the default before) | {s["wall_video_boxes_s"]:.1f} | {s["video_boxes_ratio"]:.2f}× | |
| the same in 1 worker process alone (the default before that) | {s["wall_video_1_worker_s"]:.1f} | {s["video_1_worker_ratio"]:.2f}× | |
| the same in 2 worker processes, no standby (the default before that) | {s["wall_video_2_workers_s"]:.1f} | {s["video_2_workers_ratio"]:.2f}× | |
| 1 worker and its standby with 4× multisampling (`antialias=True`, as the live renderer) | {s["wall_video_aa_s"]:.1f} | {s["video_aa_ratio"]:.2f}× | |
{inline}
Each run's ratio (no video and the default video alternating): {ratios} (each geom bounded
by its box: {ratios_box}; 1 worker process alone: {ratios_1}). Where the default
video's wall time went (medians of its runs): the episode until it handed its video to
`VideoRecorder.close` {s["video_episode_s"]:.2f} s (without a video the whole episode took
{s["wall_no_video_s"]:.2f} s: the difference is CPU the render processes took from the
episode's process, and on a loaded machine the other jobs' share), then {s["video_tail_s"]:.2f} s until the render processes had drawn and encoded the
{s["video_left_frames"]:.0f} frames left, the standby process {s["video_standby_frames"]:.0f} of them (1 worker alone: {s["video_1_worker_episode_s"]:.2f} s, then
{s["video_1_worker_tail_s"]:.2f} s for {s["video_1_worker_left_frames"]:.0f} frames left); the render processes and their encoder counted {s["video_processes_cpu_s"]:.2f} s of CPU
({s["video_2_workers_cpu_s"]:.2f} s with two render processes). CPU counts inflate when the cores are
shared with other jobs (caches, switches), so the same work counted on a quiet machine is less.

What the video costs, measured in the same run on the episode's own {s["frames"]:.0f} frames
(CPU time; 2 cores): rendering {s["render_cpu_ms"]:.1f} ms a frame (Mesa's llvmpipe, no
multisampling, the render processes' settings: a 400×300 offscreen buffer, no shadow map,
llvmpipe rasterising in the drawing thread; in this process, with nothing else of the benchmark running), encoding {s["encode_cpu_ms"]:.1f} ms a frame (ffmpeg, libx264 `ultrafast`, `zerolatency`, one thread), and
{s["workers_startup_cpu_s"]:.2f} s for the render processes to start (forked from the episode's
process: the first's GL context, with the floor's and sky's textures, and the standby's), so
{s["video_cpu_s"]:.1f} s of CPU besides the episode's own {s["episode_cpu_s"]:.1f} s. Two idle cores cannot
finish both in less than {s["bound_wall_s"]:.1f} s, {s["bound_ratio"]:.2f}× the episode's {s["episode_cpu_s"]:.1f} s: ≤ 1.5× would need
all of a frame (drawing and encoding) in about {s["frame_budget_ms"]:.1f} ms of CPU. A frame draws only what
moves (the robot and the leaf: {s["moving_geoms"]:.0f} geoms, the PR2's meshes {s["moving_triangles"]:.0f} triangles; on llvmpipe
about 40 us of CPU a geom and 0.1 us a triangle), and of that only what may show: the geoms
`frame_cull.Occlusion` cannot prove out of view or hidden behind the others (the casters
under the base, the far arm, the sensor frames inside the head, the robot behind the wall),
on average {s["moving_geoms_drawn"]:.1f} geoms and {s["moving_triangles_drawn"]:.0f} triangles a frame: {s["render_cpu_ms"]:.1f} ms a frame against
{s["render_all_geoms_cpu_ms"]:.1f} ms drawing every moving geom, and {s["render_boxes_cpu_ms"]:.1f} ms with each geom bounded by its box
in the occlusion test ({s["moving_geoms_drawn_boxes"]:.1f} geoms and {s["moving_triangles_drawn_boxes"]:.0f} triangles a frame; the same states, alternating, in this run). It reads back
colour and depth only in the rectangle round the spans of the geoms a layer draws (29 % of the
picture on average) and keeps there the nearest of its layers and the still one, pixel by pixel:
{s["render_cpu_ms"] + s["encode_cpu_ms"]:.1f} ms in all with the encoding, {reach}
the budget in this run. The wall times above are
on a shared machine: when other jobs hold most of a core (load average above 2), the video
gets less than the second core and the ratios measure the load as much as the video; the
bound is for 2 idle cores.

The same pictures, checked in the run: {s["frames_identical_to_mujoco"]:.0f} of the {s["frames"]:.0f} frames identical
to MuJoCo's full drawing of the same state (largest difference {s["frames_max_diff"]:.0f} of 255;
`frame_worker.draw` with `mujoco.Renderer`: same camera, size and look), and the video the
render processes wrote, decoded, {s["video_psnr_db"]:.1f} dB PSNR against those drawings at its worst frame
({s["video_psnr_median_db"]:.1f} dB median: libx264's loss alone).

Where a frame's time went, and what changed (issue 12): the render processes start with the
recorder, before the episode, and the first forks the second once it has the model; the
episode's step hook writes each state's raw bytes to a worker's pipe (no feeding threads, no
pickling) and the first worker interleaves the others' frames and encodes them, so no picture
passes through the episode's process (before, a collector thread there took the GIL for every
360 kB frame); the infinite floor is drawn as MuJoCo's plain 4×4-quad plane instead of its
200×200 tessellation (`plain_floor`: about 8 of the 19 ms a frame took, the same floor within
2 of 255 levels). Then: what is welded to the world (walls, frame, floor, sky)
is drawn once with its depth and each frame draws only MuJoCo's dynamic geoms
(`frame_layers.Painter`: the same pixels, about 7.3 -> 4.6 ms a frame); the render processes
fork from the episode's process (no interpreter start, no numpy and mujoco imports, no saved
model: 0.59 -> about 0.35 s of CPU with the next change), the second takes the still layer
from the first and skips the floor's and sky's textures (its GL context 0.16 -> 0.02 s); and
the recorder runs only at the steps its frames fall on (`every=0`), so the steps between stay
in `mujoco.rollout` (with a video every step ran in Python before). An earlier run of this
benchmark, before the third session's changes (and before the episode itself got faster: 1.85 s
then): 7.7× with 2 workers, 5.5× with 1, 19 ms of CPU a frame. Since then the
moving geoms no pixel can show are skipped (`frame_cull`; the frames still identical to
MuJoCo's) and x264 runs in one thread (0.15 ms of CPU a frame less than its slice threads).
Then (seventh session): a layer reads back and composites only the rectangle round its geoms'
spans (29 % of the picture on average in this episode; the frames still identical), and one
render process is the default: in the earlier runs of this benchmark and in this session's
interleaved ones one process was faster than two (last session 1.51× against 1.57×), and it
counts less CPU (no second GL context, no frames passed between the processes).
Then (eighth session): the render processes rasterise in their drawing thread
(`frame_worker.RASTER_THREADS`: `LP_NUM_THREADS=0` unless the user set it; a render process
ran {s["video_render_threads"]:.0f} threads in this run). Mesa's default, a rasteriser thread a core, handed
each frame's pixels to threads competing with the episode's process and the encoder for the
same 2 cores and waited for them at every read-back (the same pixels; measured on this
episode's frames under load: 4.3 against 4.4 ms of CPU a frame, 4.1 against 5.7-10 ms of
wall time); and `frame_cull.Occlusion.hidden` takes the tiles' farthest depths only round the
geoms it tests, not the whole picture at every call (1.10 -> 0.65 ms of CPU a call, about
1.2 calls a frame; the same answers in all 714 calls of two passes over this episode's
frames). Not worth it, measured: a tighter test of what is hidden (each mesh's projected
vertices instead of its box) proves the casters' and the far arm's hidden only in some
frames: 9000 of the 15900 triangles drawn a frame show no pixel (MuJoCo's segmentation),
mostly the casters, whose boxes reach into the gap under the base; `mj_kinematics` instead
of `mj_forward` for a state saves 0.05 ms a frame.
Then (eleventh session): `frame_cull.Occlusion` bounds each geom by 13 slabs instead of its box
(its box's 3 and the 10 face and corner diagonals, each as thin as the mesh's vertices allow:
`frame_cull.slabs`), tested on the rays the box alone lets show: about 3 800 more triangles a
frame proven hidden, mostly the casters' wheels (the frames still identical to MuJoCo's;
measured on this episode's frames, interleaved frame by frame under load: 18 100 -> 14 200
triangles drawn a frame, llvmpipe's part 3.60 -> 3.20 ms, the test 0.73 -> 0.89 ms, 5.26 ->
5.01 ms a frame in all). The wall ratios above cannot show a change of this size (about 70 ms
of the video's 1.7-2.1 s of CPU): their spread from run to run is larger; and the render times
measured pass by pass (above) move with the load between the passes, so the frame-by-frame
interleaved ones are the measure. Still drawn though no pixel shows them: about 6 400 triangles
a frame (the casters' swivel housings, the roll links inside the forearms), whose slabs reach
past what hides them; 25 or 37 slab directions leave 6 200 and 5 900 and cost more in the test.
Not worth it, measured: keeping a layer of the moving geoms that stood still since the last
frame (the camera is fixed, so they would give the same pixels): no geom of the robot stands
still from one frame to the next (the base on its casters moves at least 0.1 um a frame, and
every link with it); exactly still are only the door's leaf, bolt, rose and marker while it is
shut (6 of the 18 100 triangles drawn a frame), and even at a 1 mm tolerance (not the same
pixels) the geoms standing still hold 2 800 of them. Nor libx264's other settings: `quality` 6
instead of 7 (CRF 20 instead of 15) makes a 26 % smaller file at about the same worst PSNR
(34.5 against 34.7 dB: mostly the chroma subsampling's loss) but no less CPU (1.08 against 1.05
ms a frame, 1.13 with `quality` 5; medians of 5 encodes of the 259 frames, ffmpeg's 25 ms start
included); `superfast` costs about 2 ms a frame, CABAC about 0.3 ms more. Nor skipping textures
in the first render process (its GL context 0.2 s of CPU, about 0.1 s of it the sky's 512×3072
texture): the sky shows in 1 721 pixels of the still layer.
Then (thirteenth session): `frame_cull`'s ray test takes each ray's nearest and farthest
slab crossing column by column (numpy reduces a few columns of a (600, 3) array row by row,
about 5x slower), and a picture's canvas is made over from the still layer only where the
picture before drew, not copied whole at every layer: the same pixels and the same geoms
drawn; measured on this episode's 255 frames, the passes interleaved under load (load
average 3.4): 3.88 -> 3.68 ms of CPU a frame (medians of 10 passes each; the occlusion test
0.88 -> 0.66 ms). Not worth it, measured: the render processes at nice 5 (their weight
beside the episode's: 335 against 1024) took the episode's process from 1.07 to 0.95 s of CPU
with its video (0.88 s without; medians of 6 interleaved runs under load average 4-5) but
made the video's wall time longer whenever other jobs ran (their share shrinks): under load
average 4, 4.7 against 4.1 s (medians of 8 runs, alternating with main's). Where the
first render process' 0.2 s of start-up goes: its MuJoCo context 0.15 s, of which 0.12 s is
llvmpipe compiling (LLVM) the blits that make the mipmaps of the floor's and the sky's
textures (0.06 s each: one a 2D, one a cube texture; Mesa's shader cache keeps the drawing's
shaders, 0.19 -> 0.02 s for the still layer, but not these), 0.02 s without them.
""",
        )
    if args.json:
        print(json.dumps(s))
    return 0


if __name__ == "__main__":
    sys.exit(main())
