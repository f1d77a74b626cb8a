"""Video of an episode, off the physics' critical path.

`VideoRecorder` is a step hook. At the video's rate of simulation time it records the scene's
state (`Backend.picture_state`: time and joint positions) and sends it to a worker process
(``python -m dooropen.video``), which renders each state with the backend's `FrameRenderer`
and encodes the file while the episode runs on. The pictures are the ones the live renderer
draws (same model, camera and size). A backend without `frame_renderer` is rendered inline.

If offscreen rendering is not available, it says so once (how to get it) and records
nothing; `frames` is then 0 after `close`.
"""

from __future__ import annotations

import json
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
    return imageio.get_writer(path, fps=fps, codec="libx264", quality=7, macro_block_size=2)


class VideoRecorder:
    """A step hook that films a camera at `fps` of simulation time (see the module).

    Args:
        backend: The simulation (`picture_state` + `frame_renderer`, or `render`).
        path: Output file; `.mp4` (ffmpeg from imageio-ffmpeg) or `.gif`.
        fps: Frames per second of simulation time.
        size: (width, height) [px].
        camera: Camera name.
        worker: Render in a worker process when the backend can (False: inline).
        antialias: Multisample the worker's frames as the live renderer does (about 3x the
            CPU time per frame); False draws the same scene with hard edges.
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
    ) -> None:
        self.backend, self.path, self.fps, self.size, self.camera = backend, path, fps, size, camera
        self.period = 1.0 / fps
        self._next = backend.time
        self._writer: Any = None
        self._proc: subprocess.Popen[bytes] | None = None
        self._pipe: IO[bytes] | None = None
        self.frames = 0
        self.error: str | None = None
        make = getattr(backend, "frame_renderer", None) if worker else None
        if make is not None:
            self._start_worker(make(camera, *size, samples=None if antialias else 0))

    def _start_worker(self, renderer: Any) -> None:
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in sys.path if p)
        env.setdefault("MUJOCO_GL", "egl")
        self._proc = subprocess.Popen(
            [sys.executable, "-m", "dooropen.video"],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            env=env,
        )
        self._pipe = self._proc.stdin
        # A thread feeds the pipe, so a full pipe never holds up the physics.
        self._queue: queue.SimpleQueue[Any] = queue.SimpleQueue()
        self._feeder = threading.Thread(target=self._feed, name="dooropen-video", daemon=True)
        self._feeder.start()
        self._send((renderer, str(self.path), self.fps))

    def _send(self, obj: Any) -> None:
        self._queue.put(obj)

    def _feed(self) -> None:
        assert self._pipe is not None
        while True:
            obj = self._queue.get()
            try:
                pickle.dump(obj, self._pipe, protocol=pickle.HIGHEST_PROTOCOL)
                if obj is None:
                    self._pipe.flush()
            except (BrokenPipeError, OSError) as exc:
                self.error = f"the video worker stopped ({exc})"
                log.warning("video skipped: %s", self.error)
                return
            if obj is None:
                return

    def __call__(self, backend: Any) -> None:
        if self.error is not None or self.backend.time + 1e-9 < self._next:
            return
        self._next += self.period
        if self._proc is not None:
            self._send(self.backend.picture_state())  # type: ignore[attr-defined]
            return
        try:
            img = self.backend.render(self.camera, *self.size)
        except BackendError as exc:
            self.error = str(exc)
            log.warning("video skipped: %s", exc)
            return
        if self._writer is None:
            self._writer = _writer(self.path, self.fps)
        self._writer.append_data(img)
        self.frames += 1

    def close(self) -> None:
        """Finish the file (waits for the worker to render the last frames)."""
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        if self._proc is not None:
            self._send(None)
            self._feeder.join()
            out, _ = self._proc.communicate()
            try:
                report = json.loads(out.decode().strip().splitlines()[-1])
            except (ValueError, IndexError):
                report = {
                    "frames": 0,
                    "error": f"the video worker exited with {self._proc.returncode}",
                }
            self.frames = int(report["frames"])
            if report["error"] and self.error is None:
                self.error = report["error"]
                log.warning("video skipped: %s", self.error)
            self._proc = None


def _serve(inp: IO[bytes], out: IO[str]) -> None:
    """The worker: read (renderer, path, fps), then states until None; render and encode."""
    renderer, path, fps = pickle.load(inp)
    writer, frames, error = None, 0, None
    while True:
        try:
            state = pickle.load(inp)
        except EOFError:
            break
        if state is None:
            break
        if error is not None:
            continue
        try:
            img = renderer(state)
        except BackendError as exc:
            error = str(exc)
            continue
        if writer is None:
            writer = _writer(Path(path), fps)
        writer.append_data(img)
        frames += 1
    if writer is not None:
        writer.close()
    renderer.close()
    out.write(json.dumps({"frames": frames, "error": error}) + "\n")
    out.flush()


if __name__ == "__main__":
    _serve(sys.stdin.buffer, sys.stdout)
