"""Video of an episode, off the physics' critical path.

`VideoRecorder` is a step hook. At the video's rate of simulation time it records the scene's
state (`Backend.picture_state`: time and joint positions) and deals the states in turn to
worker processes (``python -m dooropen.video``), which render them with the backend's
`FrameRenderer` while the episode runs on; a thread takes the pictures back in order and
encodes the file. The pictures are the ones the live renderer draws (same model, camera and
size). A backend without `frame_renderer` is rendered inline.

If offscreen rendering is not available, it says so once (how to get it) and records
nothing; `frames` is then 0 after `close`.
"""

from __future__ import annotations

import logging
import os
import pickle
import queue
import subprocess
import sys
import threading
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any

from dooropen.exceptions import BackendError

if TYPE_CHECKING:
    from dooropen.backend.base import Backend

__all__ = ["VideoRecorder"]

log = logging.getLogger(__name__)


def _writer(path: Path, fps: int) -> Any:
    import imageio.v2 as imageio

    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".gif":
        return imageio.get_writer(path, mode="I", duration=1000 / fps, loop=0)
    return imageio.get_writer(
        path,
        fps=fps,
        codec="libx264",
        quality=7,
        macro_block_size=2,
        ffmpeg_params=["-preset", "veryfast"],  # the encoder keeps up with the renderers
    )


class VideoRecorder:
    """A step hook that films a camera at `fps` of simulation time (see the module).

    Args:
        backend: The simulation (`picture_state` + `frame_renderer`, or `render`).
        path: Output file; `.mp4` (ffmpeg from imageio-ffmpeg) or `.gif`.
        fps: Frames per second of simulation time.
        size: (width, height) [px].
        camera: Camera name.
        worker: Render in worker processes when the backend can (False: inline).
        antialias: Multisample the workers' frames as the live renderer does (about 3x the
            CPU time per frame); False draws the same scene with hard edges.
        workers: Render processes (frames dealt to them in turn and encoded in order here):
            the episode's core alone cannot draw a frame in the 2 ms steps it takes to
            simulate one, so once the episode ends every core renders what is left.
    """

    def __init__(
        self,
        backend: Backend,
        path: Path,
        fps: int = 20,
        size: tuple[int, int] = (480, 360),
        camera: str = "overview",
        worker: bool = True,
        antialias: bool = False,
        workers: int = 2,
    ) -> None:
        self.backend, self.path, self.fps, self.size, self.camera = backend, path, fps, size, camera
        self.period = 1.0 / fps
        self._next = backend.time
        self._writer: Any = None
        self._procs: list[subprocess.Popen[bytes]] = []
        self.frames = 0
        self.error: str | None = None
        self._sent = 0
        make = getattr(backend, "frame_renderer", None) if worker else None
        if make is not None:
            renderer = make(camera, *size, samples=None if antialias else 0)
            self._start_workers(renderer, max(1, int(workers)))

    def _start_workers(self, renderer: Any, n: int) -> None:
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
        env.setdefault("MUJOCO_GL", "egl")
        self._queues: list[queue.SimpleQueue[Any]] = []
        self._threads: list[threading.Thread] = []
        for k in range(n):
            proc = subprocess.Popen(
                [sys.executable, "-m", "dooropen.video"],
                stdin=subprocess.PIPE,
                stdout=subprocess.PIPE,
                env=env,
            )
            self._procs.append(proc)
            # A thread feeds each pipe, so a full pipe never holds up the physics.
            q: queue.SimpleQueue[Any] = queue.SimpleQueue()
            self._queues.append(q)
            t = threading.Thread(target=self._feed, args=(proc, q), name=f"video-feed-{k}")
            t.daemon = True
            t.start()
            self._threads.append(t)
            q.put(renderer)
        collector = threading.Thread(target=self._collect, name="video-encode", daemon=True)
        collector.start()
        self._threads.append(collector)

    def _feed(self, proc: subprocess.Popen[bytes], q: queue.SimpleQueue[Any]) -> None:
        pipe = proc.stdin
        assert pipe is not None
        while True:
            obj = q.get()
            try:
                pickle.dump(obj, pipe, protocol=pickle.HIGHEST_PROTOCOL)
                if obj is None:
                    pipe.close()
            except (BrokenPipeError, OSError) as exc:
                self._fail(f"the video worker stopped ({exc})")
                return
            if obj is None:
                return

    def _fail(self, error: str) -> None:
        if self.error is None:
            self.error = error
            log.warning("video skipped: %s", error)

    def _collect(self) -> None:
        """Take the frames from the workers in the order they were dealt; encode them."""
        outs = [p.stdout for p in self._procs]
        k = 0
        while True:
            src = outs[k % len(outs)]
            assert src is not None
            try:
                obj = pickle.load(src)
            except (EOFError, pickle.UnpicklingError, OSError):
                self._fail("a video worker exited early")
                return
            if isinstance(obj, str):  # the worker's last word: it has no frame k
                return
            k += 1
            if isinstance(obj, tuple):  # ("error", why): no picture for this state
                self._fail(str(obj[1]))
                continue
            try:
                if self._writer is None:
                    self._writer = _writer(self.path, self.fps)
                self._writer.append_data(obj)
                self.frames += 1
            except Exception as exc:  # a broken encoder ends the video, not the episode
                self._fail(f"the video could not be encoded ({exc})")

    def __call__(self, backend: Any) -> None:
        if self.error is not None or self.backend.time + 1e-9 < self._next:
            return
        self._next += self.period
        if self._procs:
            q = self._queues[self._sent % len(self._queues)]
            q.put(self.backend.picture_state())  # type: ignore[attr-defined]
            self._sent += 1
            return
        try:
            img = self.backend.render(self.camera, *self.size)
        except BackendError as exc:
            self._fail(str(exc))
            return
        if self._writer is None:
            self._writer = _writer(self.path, self.fps)
        self._writer.append_data(img)
        self.frames += 1

    def close(self) -> None:
        """Finish the file (waits for the workers to render the last frames)."""
        if self._procs:
            for q in self._queues:
                q.put(None)
            for t in self._threads:
                t.join()
            for p in self._procs:  # (the others' last words)
                if p.stdout is not None:
                    p.stdout.read()
                    p.stdout.close()
                p.wait()
            self._procs = []
        if self._writer is not None:
            self._writer.close()
            self._writer = None


def _serve(inp: IO[bytes], out: IO[bytes]) -> None:
    """A worker: read a renderer, then states until None; send back each state's picture
    (or ("error", why)), then "end"."""
    renderer = pickle.load(inp)
    error = None
    while True:
        try:
            state = pickle.load(inp)
        except EOFError:
            break
        if state is None:
            break
        if error is None:
            try:
                reply: Any = renderer(state)
            except BackendError as exc:
                error = str(exc)
        pickle.dump(reply if error is None else ("error", error), out, pickle.HIGHEST_PROTOCOL)
        out.flush()
    renderer.close()
    pickle.dump("end", out)
    out.flush()


if __name__ == "__main__":
    _serve(sys.stdin.buffer, sys.stdout.buffer)
