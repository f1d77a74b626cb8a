"""A video's render process: recorded states in, encoded frames out, off the episode's core.

Run as a script (``python .../frame_worker.py CONFIG``, not ``-m``: importing the `dooropen`
package would cost a worker more CPU than a hundred frames), it imports only numpy, mujoco
and the encoder, loads the model and forks the other workers (before any GL context), so
only one pays the interpreter's start. Worker k of n reads the raw states dealt to it
(``[time, *qpos]``, float64) from its pipe, draws each with `Painter` (`draw`'s pictures,
the world's still part drawn once) and writes the raw RGB frame to a pipe; worker 0 instead
interleaves its own frames with the others' in the order the states were dealt and encodes
the file. The frames never pass through the episode's process, whose Python thread keeps its
core. On EOF each worker prints one JSON line (``role``, ``frames``, ``error``) and exits.

This module imports nothing of `dooropen`, so `FrameRenderer` can share `Painter`.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path
from typing import Any

__all__ = ["Painter", "draw", "drop_still_textures", "layered", "open_writer", "plain_floor"]

# The encoder's settings (imageio's ffmpeg writer): libx264 at imageio's quality 7 (CRF 15),
# its fastest preset without look-ahead: 1.0 instead of 1.6 ms of CPU a 400x300 frame than
# `veryfast`, as faithful (36.2 dB PSNR to the rendered frames vs 35.8; 45 dB between the
# two), a file about 3x larger (1.3 MB for the README's 26 s episode).
FFMPEG_PARAMS = ["-preset", "ultrafast", "-tune", "zerolatency"]
QUALITY = 7


def open_writer(path: Path, fps: int) -> Any:
    """An imageio writer for `path` (`.gif` by Pillow, otherwise ffmpeg's libx264)."""
    import imageio.v2 as imageio

    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".gif":
        return imageio.get_writer(path, mode="I", duration=1000 / fps, loop=0)
    return imageio.get_writer(
        path,
        fps=fps,
        codec="libx264",
        quality=QUALITY,
        macro_block_size=2,
        ffmpeg_params=list(FFMPEG_PARAMS),
    )


def plain_floor(model: Any, scene: Any) -> None:
    """Draw an infinite textured floor as 4x4 quads instead of MuJoCo's 200x200 (in place).

    MuJoCo tessellates an infinite plane into 200x200 quads so that per-vertex lighting can
    vary over it: 160 000 vertices, about 8 ms of a 400x300 frame on the CPU (llvmpipe).
    Under directional lights only (no fog, no reflection) the light on a flat floor is the
    same at every vertex, so the model's plain 4x4 plane of the same extent draws the same
    floor; its texture is anchored at its corner, so it is centred on a whole number of
    texture repeats, half a repeat off MuJoCo's (measured: tests/test_recording.py). Pixels
    differ by at most 2 of 255 (about 1 % of a frame's). Other floors are left alone.
    """
    import math

    import mujoco
    import numpy as np

    if scene.flags[mujoco.mjtRndFlag.mjRND_FOG] or scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION]:
        return
    if any(
        int(scene.lights[i].type) != int(mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
        for i in range(scene.nlight)
    ):
        return
    plane, geom_obj = int(mujoco.mjtGeom.mjGEOM_PLANE), int(mujoco.mjtObj.mjOBJ_GEOM)
    zfar = float(model.vis.map.zfar * model.stat.extent)
    for k in range(scene.ngeom):
        g = scene.geoms[k]
        if int(g.type) != plane or int(g.objtype) != geom_obj or g.dataid < 0:
            continue
        if (model.geom_size[g.objid, :2] > 0).any() or g.matid < 0:
            continue
        rep = model.mat_texrepeat[g.matid]
        tex = int(model.mat_texid[g.matid, int(mujoco.mjtTextureRole.mjTEXROLE_RGB)])
        if tex < 0 or int(model.tex_type[tex]) != int(mujoco.mjtTexture.mjTEXTURE_2D):
            continue
        if not model.mat_texuniform[g.matid] or (rep <= 0).any():
            continue
        period = 2.0 / rep  # [m] one texture repeat
        half = (2.1 * zfar + 2.0 * float(period.max())) / 2.0  # MuJoCo's grid reaches this far
        axes = np.array(g.mat).reshape(3, 3)  # columns: the plane's x, y, normal
        shift = -axes[:, 0] / rep[0] + axes[:, 1] / rep[1]
        g.pos[:] = np.array(g.pos) + shift
        g.size[0] = math.ceil(half / period[0]) * period[0]
        g.size[1] = math.ceil(half / period[1]) * period[1]
        g.dataid = -1  # the model's plain plane list


def draw(renderer: Any, model: Any, data: Any, state: Any, camera: str) -> Any:
    """Place the scene at `state` (``[time, *qpos]``) and draw it: the RGB image (h, w, 3).

    Args:
        renderer: A `mujoco.Renderer` of `model`.
        model: The compiled scene.
        data: Scratch `MjData` of `model` (overwritten).
        state: ``[time, *qpos]`` [s, qpos].
        camera: Camera name.
    """
    import mujoco

    data.time = float(state[0])
    data.qpos[:] = state[1:]
    mujoco.mj_forward(model, data)  # bodies, cameras, lights, tendons
    renderer.update_scene(data, camera)
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = False  # as `SceneViewer.render`
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = False
    plain_floor(model, renderer.scene)
    return renderer.render()


def layered(model: Any, camera: str) -> bool:
    """Whether `Painter` may draw what is welded to the world once (see `Painter`).

    True when nothing but the moving bodies changes between pictures: the camera and every
    light fixed in the world, no multisampling (its edges blend with what is behind them),
    every visible geom opaque.
    """
    import mujoco

    fixed = int(mujoco.mjtCamLight.mjCAMLIGHT_FIXED)
    cam = model.camera(camera)
    if model.body_weldid[cam.bodyid[0]] != 0 or int(model.cam_mode[cam.id]) != fixed:
        return False
    for i in range(model.nlight):
        if model.body_weldid[model.light_bodyid[i]] != 0 or int(model.light_mode[i]) != fixed:
            return False
    shown = model.geom_group < 3  # MuJoCo's default visible groups 0, 1, 2
    if (model.geom_rgba[shown, 3] < 1).any() or (model.mat_rgba[:, 3] < 1).any():
        return False
    return int(model.vis.quality.offsamples) == 0


class Painter:
    """Draws recorded states (``[time, *qpos]``) from a named camera: `draw`'s pictures.

    When `layered` holds, what is welded to the world (walls, frame, floor, sky) looks the
    same in every picture, so it is drawn once with its depth; each picture then draws only
    the moving geoms (MuJoCo's `mjCAT_DYNAMIC`) and keeps, pixel by pixel, the nearer of the
    two, which is what the depth test of one full drawing keeps: the same pixels (measured:
    tests/test_video_layers.py; the README's episode's 297 frames identical), without
    rasterising the textured floor and the sky every frame (about 2.5 of 7.3 ms a 400x300
    frame on the CPU). Otherwise every picture is drawn whole.

    Args:
        model: The compiled scene (its `vis.quality.offsamples` multisamples).
        camera: Camera name.
        width: Image width [px].
        height: Image height [px].

    Raises:
        ValueError: The picture is larger than the model's offscreen buffer.
        RuntimeError: No GL context (from MuJoCo's `GLContext`).
    """

    def __init__(self, model: Any, camera: str, width: int, height: int) -> None:
        import mujoco
        import numpy as np

        buffer = (int(model.vis.global_.offwidth), int(model.vis.global_.offheight))
        if width > buffer[0] or height > buffer[1]:
            raise ValueError(
                f"a {width}x{height} picture needs an offscreen buffer at least as large; "
                f"the model's is {buffer[0]}x{buffer[1]} (<visual><global offwidth=... "
                "offheight=.../>)"
            )
        self.model, self.camera, self.width, self.height = model, camera, width, height
        self.layered = layered(model, camera)
        self._data = mujoco.MjData(model)
        self._gl = mujoco.GLContext(width, height)
        self._gl.make_current()
        self._con = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._con.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR  # as `mujoco.Renderer`
        self._scene = mujoco.MjvScene(model, maxgeom=10000)
        self._option = mujoco.MjvOption()
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = model.camera(camera).id
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._rgb = np.empty((height, width, 3), np.uint8)
        self._depth = np.empty((height, width), np.float32)
        self._near = np.empty((height, width), bool)
        self._back: tuple[Any, Any] | None = None
        self._updated = False

    def _place(self, state: Any, categories: int, sky: bool) -> None:
        import mujoco

        data, scene = self._data, self._scene
        data.time = float(state[0])
        data.qpos[:] = state[1:]
        mujoco.mj_forward(self.model, data)  # bodies, cameras, lights, tendons
        for _ in range(1 if self._updated else 2):  # an infinite plane is placed by the
            mujoco.mjv_updateScene(  # camera of the update before: the first one misplaces it
                self.model, data, self._option, None, self._cam, categories, scene
            )
        self._updated = True
        flags = mujoco.mjtRndFlag
        scene.flags[flags.mjRND_SHADOW] = False  # as `SceneViewer.render`
        scene.flags[flags.mjRND_REFLECTION] = False
        scene.flags[flags.mjRND_SKYBOX] = sky
        plain_floor(self.model, scene)

    def _draw(self, depth: Any) -> None:
        import mujoco

        mujoco.mjr_render(self._rect, self._scene, self._con)
        mujoco.mjr_readPixels(self._rgb, depth, self._rect, self._con)

    def __call__(self, state: Any) -> Any:
        """The RGB image (height, width, 3) uint8 of `state`, top row first (a new array)."""
        import mujoco
        import numpy as np

        self._gl.make_current()
        cats = mujoco.mjtCatBit
        if not self.layered:
            self._place(state, int(cats.mjCAT_ALL), True)
            self._draw(None)
            return self._rgb[::-1].copy()
        rgb, depth = self.background()
        self._place(state, int(cats.mjCAT_DYNAMIC | cats.mjCAT_DECOR), False)
        self._draw(self._depth)
        np.greater(self._depth, depth, out=self._near)  # nearer (depth 0 is far)
        out = rgb.copy()
        pixel = np.dtype((np.void, 3))  # a pixel's 3 bytes at once: 3x faster than per byte
        np.copyto(out.view(pixel)[..., 0], self._rgb.view(pixel)[..., 0], where=self._near)
        return out[::-1].copy()

    def background(self) -> tuple[Any, Any]:
        """The still layer, drawn the first time it is asked for (`layered` only): RGB
        (height, width, 3) uint8 and depth (height, width) float32 (0: far), bottom row
        first (GL's order)."""
        import mujoco
        import numpy as np

        if self._back is None:
            self._gl.make_current()
            qpos0 = np.concatenate([[0.0], self.model.qpos0])  # the still part is anywhere
            self._place(qpos0, int(mujoco.mjtCatBit.mjCAT_STATIC), True)
            self._draw(self._depth)
            self._back = (self._rgb.copy(), self._depth.copy())
        return self._back

    def set_background(self, rgb: Any, depth: Any) -> None:
        """Take the still layer another `Painter` of the same model, camera and size drew
        (`background`), instead of drawing it."""
        self._back = (rgb, depth)

    def close(self) -> None:
        """Release the GL context."""
        if self._gl is not None:
            with self._gl.as_current():
                self._con.free()
            self._gl.free()
            self._gl = None


def drop_still_textures(model: Any) -> None:
    """Shrink to one texel (in place) every texture no moving geom, tendon or skin uses: a
    worker given the still layer (`Painter.set_background`) never draws the others, and
    MuJoCo's GL context then skips their upload and mipmaps (about 0.14 s of CPU on llvmpipe
    for the floor's and the sky's)."""
    moving = model.body_weldid[model.geom_bodyid] != 0
    mats = [*model.geom_matid[moving], *model.tendon_matid, *model.skin_matid]
    used = {int(t) for m in mats if m >= 0 for t in model.mat_texid[m] if t >= 0}
    for t in range(model.ntex):
        if t not in used:
            model.tex_width[t] = model.tex_height[t] = 1


def _read_exactly(fd: int, n: int) -> bytes | None:
    """`n` bytes from `fd`, or None at EOF."""
    parts, got = [], 0
    while got < n:
        chunk = os.read(fd, n - got)
        if not chunk:
            return None
        parts.append(chunk)
        got += len(chunk)
    return b"".join(parts)


def _write_all(fd: int, data: memoryview) -> None:
    while len(data):
        data = data[os.write(fd, data) :]


def _render(model: Any, cfg: dict[str, Any]) -> dict[str, Any]:
    """One worker's loop: draw the states read from ``stdin_fd``; write the frames to
    ``frames_fd``, or (worker 0) interleave them with those read from ``inputs`` and encode."""
    import numpy as np

    nrec = 8 * (int(cfg["nq"]) + 1)
    w, h = int(cfg["width"]), int(cfg["height"])
    inputs = [int(fd) for fd in cfg.get("inputs", [])]  # worker 0: the others' frames
    out_fd = cfg.get("frames_fd")  # the others: where their frames go
    backs = [int(fd) for fd in cfg.get("backs", [])]  # worker 0: the still layer to them
    back = cfg.get("back_fd")  # the others: the still layer from worker 0
    if back is not None and layered(model, cfg["camera"]):
        drop_still_textures(model)  # (this worker's copy of the model)
    try:
        painter = Painter(model, cfg["camera"], w, h)
    except Exception as exc:  # no GL context: say how to get one
        for fd in backs:  # (the others then stop at once)
            os.close(fd)
        return {
            "frames": 0,
            "error": f"offscreen rendering failed ({exc}); install the EGL libraries "
            "(apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri) and set "
            "MUJOCO_GL=egl before importing mujoco",
        }
    writer, frames, error = None, 0, None
    stdin = int(cfg.get("stdin_fd", 0))
    k = 0
    try:
        if backs:
            if painter.layered:
                rgb, depth = painter.background()
                layer = memoryview(rgb.tobytes() + depth.tobytes())
                for fd in backs:
                    _write_all(fd, layer)
            for fd in backs:
                os.close(fd)
            backs = []
        if back is not None:
            if painter.layered:
                raw = _read_exactly(int(back), w * h * 7)
                if raw is None:
                    raise RuntimeError("the first video worker stopped")
                painter.set_background(
                    np.frombuffer(raw[: w * h * 3], np.uint8).reshape(h, w, 3),
                    np.frombuffer(raw[w * h * 3 :], np.float32).reshape(h, w),
                )
            os.close(int(back))
        while True:
            src = k % (len(inputs) + 1)
            if src == 0:
                rec = _read_exactly(stdin, nrec)
                if rec is None:
                    break
                img = painter(np.frombuffer(rec, np.float64))
                if out_fd is not None:
                    _write_all(int(out_fd), memoryview(img.tobytes()))
                    frames += 1
                    k += 1
                    continue
            else:
                raw = _read_exactly(inputs[src - 1], w * h * 3)
                if raw is None:
                    break
                img = np.frombuffer(raw, np.uint8).reshape(h, w, 3)
            if writer is None:
                writer = open_writer(Path(cfg["path"]), int(cfg["fps"]))
            writer.append_data(img)
            frames += 1
            k += 1
    except Exception as exc:  # a broken pipe or encoder ends the video, not the episode
        error = f"the video could not be made ({exc})"
    finally:
        for fd in backs:
            os.close(fd)
        if writer is not None:
            writer.close()
        painter.close()
    return {"frames": frames, "error": error}


def _report(role: int, result: dict[str, Any], fd: int = 1) -> None:
    """One line on `fd`, in one write (the workers share the pipe; under PIPE_BUF bytes),
    with the worker's CPU time and its encoder's [s]."""
    import resource

    own, enc = (resource.getrusage(w) for w in (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN))
    result = {
        **result,
        "cpu_s": own.ru_utime + own.ru_stime,
        "encoder_cpu_s": enc.ru_utime + enc.ru_stime,  # (ffmpeg's: worker 0's child)
    }
    if result.get("error"):
        result = {**result, "error": str(result["error"])[:2000]}
    os.write(fd, (json.dumps({"role": role, **result}) + "\n").encode())


def serve(model: Any, cfg: dict[str, Any]) -> None:
    """Worker 0's work on its copy of the model: fork the other workers (``helpers``: their
    ``stdin_fd`` and ``frames_fd``; they skip the interpreter's start, the imports and the
    model), then render and encode; each worker reports its result on ``report_fd``
    (default stdout). Called in a fresh interpreter (`main`) or in a process forked from the
    episode's (`dooropen.video`), before any GL context exists in it."""
    if cfg["samples"] is not None:
        model.vis.quality.offsamples = int(cfg["samples"])
    # Only what the video draws: an offscreen buffer of its size and no shadow map (shadows
    # are off): the same pictures, each GL context about 0.04 s of CPU sooner.
    model.vis.global_.offwidth, model.vis.global_.offheight = int(cfg["width"]), int(cfg["height"])
    model.vis.quality.shadowsize = 0
    report = int(cfg.get("report_fd", 1))
    helpers = cfg.get("helpers", [])
    ends = ("stdin_fd", "frames_fd", "back_fd")
    mine = {int(h[e]) for h in helpers for e in ends if e in h}
    theirs = mine | {int(fd) for key in ("inputs", "backs") for fd in cfg.get(key, [])}
    theirs.add(int(cfg.get("stdin_fd", 0)))
    pids = []
    for role, helper in enumerate(helpers, start=1):
        pid = os.fork()  # before any GL context exists in this process
        if pid == 0:
            for fd in theirs - {int(helper[e]) for e in ends if e in helper}:
                os.close(fd)
            _report(role, _render(model, {**cfg, **helper, "inputs": [], "backs": []}), report)
            os._exit(0)
        pids.append(pid)
    for fd in mine:  # the helpers hold their ends now
        os.close(fd)
    _report(0, _render(model, {**cfg, "frames_fd": None}), report)
    for pid in pids:
        os.waitpid(pid, 0)


def main(argv: list[str]) -> int:
    """Worker 0 in a fresh interpreter: load the model saved by `FrameRenderer.worker_config`
    and `serve`."""
    cfg = json.loads(argv[1])
    import mujoco

    try:
        model = mujoco.MjModel.from_binary_path(cfg["model"])
    except Exception as exc:
        _report(0, {"frames": 0, "error": f"the video's model could not be read ({exc})"})
        return 0
    serve(model, cfg)
    return 0


if __name__ == "__main__":
    del sys.path[0]  # this file's folder: nothing of it may shadow numpy's or mujoco's imports
    sys.exit(main(sys.argv))
