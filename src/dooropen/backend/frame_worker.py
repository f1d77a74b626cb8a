"""A video's render process: recorded states in, encoded frames out, off the episode's core.

Run as a script (``python .../frame_worker.py CONFIG``, not ``-m``: importing the `dooropen`
package would cost a worker more CPU than a hundred frames), it imports only numpy, mujoco
and the encoder, loads the model and forks the other workers (before any GL context), so
only one pays the interpreter's start. Worker k of n reads the raw states dealt to it
(``[time, *qpos]``, float64) from its pipe, draws each with `Painter` (`draw`'s pictures,
the world's still part drawn once) and writes the raw RGB frame to a pipe; worker 0 instead
interleaves its own frames with the others' in the order the states were dealt and encodes
the file. Standby workers (``tail_states``, ``tail_frames``) wait idle until worker 0's input
ends; worker 0 then deals them, in turn with itself, the states it has not drawn yet
(`_Share`). The frames never pass through the episode's process, whose Python thread keeps
its core. On EOF each worker prints one JSON line (``role``, ``frames``, ``error``; worker 0
also ``left``: its states not drawn yet when its input ended) and exits.

This module and `frame_layers`, `frame_cull` import nothing of `dooropen`, so
`FrameRenderer` can share `Painter`.
"""

from __future__ import annotations

import json
import os
import sys
from collections import deque
from pathlib import Path
from typing import Any

if __package__:
    from dooropen.backend.frame_layers import Painter, layered, plain_floor
else:  # run as a script: this folder last on the path (nothing in it may shadow numpy)
    sys.path.append(sys.path.pop(0))
    from frame_layers import Painter, layered, plain_floor  # type: ignore[import-not-found,no-redef]

__all__ = ["Painter", "draw", "drop_still_textures", "layered", "open_writer", "plain_floor"]

# The encoder's settings (imageio's ffmpeg writer): libx264 at imageio's quality 7 (CRF 15),
# its fastest preset without look-ahead: 1.0 instead of 1.6 ms of CPU a 400x300 frame than
# `veryfast`, as faithful (36.2 dB PSNR to the rendered frames vs 35.8; 45 dB between the
# two), a file about 3x larger (1.3 MB for the README's 26 s episode). One thread: x264's
# slice threads cost about 0.15 ms of CPU a frame more (1.1 -> 0.95 ms, 301 frames, same
# size); the render processes keep the other cores busy anyway.
FFMPEG_PARAMS = ["-preset", "ultrafast", "-tune", "zerolatency", "-threads", "1"]
QUALITY = 7
#: Mesa's llvmpipe rasterises in this many threads of a render process (`LP_NUM_THREADS`,
#: unless the user set it): 0 rasterises in the drawing thread itself. Its default, a
#: thread a core, hands each frame's few thousand pixels to threads that then compete with
#: the episode's process and the encoder for the same cores, and waits for them at every
#: read-back: the README episode's 306 frames drew in 4.3 ms of CPU a frame with 0 against
#: 4.4 with 2, and 4.1 against 5.7-10 ms of wall time on a loaded machine (the same pixels:
#: the threads split the work, they do not change it).
RASTER_THREADS: str | None = "0"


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


class _Share:
    """Worker 0's own states, read as they come: at each `next` it takes everything its pipe
    holds (non-blocking), so it sees the end of the episode (EOF) as soon as the episode
    closes the pipe, not once it has drawn the states before it. Then it deals the states
    it has not drawn yet in turn to itself and the standby workers (``standby``: their pipes
    of states, closed once dealt), which waited idle while the episode ran.

    Args:
        fd: The pipe of states (made non-blocking).
        nrec: Bytes a state.
        standby: The standby workers' pipes of states.
    """

    def __init__(self, fd: int, nrec: int, standby: list[int]) -> None:
        self.fd, self.nrec, self.standby = fd, nrec, standby
        self.left: int | None = None  # states not drawn yet when the input ended
        self._eof = False
        self._buf = bytearray()
        self._queue: deque[bytes | int] = deque()
        os.set_blocking(fd, False)

    def next(self) -> bytes | int | None:
        """The next state to draw (bytes), or the standby worker (its index) whose next
        frame comes next, or None: no more."""
        self._pull(wait=not self._queue)
        if self._eof and self.left is None:
            self.left = len(self._queue)
            self._deal()
        return self._queue.popleft() if self._queue else None

    def _pull(self, wait: bool) -> None:
        """Take what the pipe holds; with `wait`, block until a state or EOF is there."""
        import select

        while not self._eof:
            try:
                chunk = os.read(self.fd, 1 << 16)
            except BlockingIOError:
                if not wait or self._queue:
                    return
                select.select([self.fd], [], [])
                continue
            if not chunk:
                self._eof = True
                return
            self._buf += chunk
            n = len(self._buf) // self.nrec * self.nrec
            if n:
                raw = bytes(self._buf[:n])
                del self._buf[:n]
                self._queue.extend(raw[i : i + self.nrec] for i in range(0, n, self.nrec))

    def _deal(self) -> None:
        n = len(self.standby) + 1
        queue: deque[bytes | int] = deque()
        for i, state in enumerate(self._queue):
            if i % n == 0 or isinstance(state, int):
                queue.append(state)
            else:
                _write_all(self.standby[i % n - 1], memoryview(state))
                queue.append(i % n - 1)
        self._queue = queue
        self.close()

    def close(self) -> None:
        """End the standby workers' input (once)."""
        for fd in self.standby:
            os.close(fd)
        self.standby = []


def _render(model: Any, cfg: dict[str, Any]) -> dict[str, Any]:
    """One worker's loop: draw the states read from ``stdin_fd``; write the frames to
    ``frames_fd``, or (worker 0) interleave them with those read from ``inputs`` and encode.

    Worker 0 deals, once its input ends, the states it has not drawn yet in turn to itself
    and the standby workers (``tail_states``: each one's pipe of states; ``tail_frames``:
    their frames), which waited idle until then, and takes their frames in order."""
    import numpy as np

    nrec = 8 * (int(cfg["nq"]) + 1)
    w, h = int(cfg["width"]), int(cfg["height"])
    inputs = [int(fd) for fd in cfg.get("inputs", [])]  # worker 0: the others' frames
    out_fd = cfg.get("frames_fd")  # the others: where their frames go
    backs = [int(fd) for fd in cfg.get("backs", [])]  # worker 0: the still layer to them
    back = cfg.get("back_fd")  # the others: the still layer from worker 0
    tail_states = [int(fd) for fd in cfg.get("tail_states", [])]  # worker 0: standby workers'
    tail_frames = [int(fd) for fd in cfg.get("tail_frames", [])]
    if back is not None and layered(model, cfg["camera"]):
        drop_still_textures(model)  # (this worker's copy of the model)
    try:
        painter = Painter(model, cfg["camera"], w, h)
    except Exception as exc:  # no GL context: say how to get one
        for fd in backs + tail_states:  # (the others then stop at once)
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
    share = _Share(stdin, nrec, tail_states) if out_fd is None else None  # worker 0's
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
            if src == 0 and share is not None:  # worker 0's own share
                item = share.next()
                if item is None:
                    break
                if isinstance(item, int):  # a standby worker's frame
                    raw = _read_exactly(tail_frames[item], w * h * 3)
                    if raw is None:
                        raise RuntimeError("a standby video worker stopped")
                    img = np.frombuffer(raw, np.uint8).reshape(h, w, 3)
                else:
                    img = painter(np.frombuffer(item, np.float64))
            elif src == 0 and out_fd is not None:  # a worker beside worker 0
                rec = _read_exactly(stdin, nrec)
                if rec is None:
                    break
                img = painter(np.frombuffer(rec, np.float64))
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
        threads = _threads()  # (its GL driver's among them)
        for fd in backs:
            os.close(fd)
        if share is not None:
            share.close()
        if writer is not None:
            writer.close()
        painter.close()
    left = share.left if share is not None else None
    return {"frames": frames, "error": error, "threads": threads, "left": left}


def _deal(own: list[Any], tail_states: list[int]) -> list[Any]:
    """Deal worker 0's states not drawn yet in turn to itself and the standby workers
    (writing theirs to their pipes, which then end): what worker 0 takes in order, its own
    states (bytes) or the index of the standby worker whose next frame is the one."""
    n = len(tail_states) + 1
    order: list[Any] = []
    for i, item in enumerate(own):
        if isinstance(item, int) or i % n == 0:
            order.append(item)
        else:
            _write_all(tail_states[i % n - 1], memoryview(item))
            order.append(i % n - 1)
    for fd in tail_states:
        os.close(fd)
    return order


def _threads() -> int | None:
    """This process' threads (Linux; else None)."""
    try:
        return len(os.listdir("/proc/self/task"))
    except OSError:
        return None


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
    episode's (`dooropen.video`), before any GL context exists in it (Mesa reads
    `RASTER_THREADS` when it makes the first)."""
    if RASTER_THREADS is not None:  # (a user's own LP_NUM_THREADS stays)
        os.environ.setdefault("LP_NUM_THREADS", RASTER_THREADS)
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
    worker0 = ("inputs", "backs", "tail_states", "tail_frames")
    theirs = mine | {int(fd) for key in worker0 for fd in cfg.get(key, [])}
    theirs.add(int(cfg.get("stdin_fd", 0)))
    pids = []
    for role, helper in enumerate(helpers, start=1):
        pid = os.fork()  # before any GL context exists in this process
        if pid == 0:
            for fd in theirs - {int(helper[e]) for e in ends if e in helper}:
                os.close(fd)
            alone: dict[str, list[int]] = {key: [] for key in worker0}
            _report(role, _render(model, {**cfg, **helper, **alone}), report)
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
    sys.exit(main(sys.argv))
