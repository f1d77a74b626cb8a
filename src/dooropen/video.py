"""Video of an episode, off the physics' critical path.

`VideoRecorder` is a step hook. At the video's rate of simulation time it records the scene's
state (`Backend.picture_state`: time and joint positions, a few hundred bytes) and deals the
states in turn to render processes (`dooropen.backend.frame_worker`), started with the
recorder so that their start-up overlaps the episode. They draw the states with the backend's
`FrameRenderer` code while the episode runs on; the first of them interleaves the others'
frames in order and encodes the file, so no picture passes through the episode's process.
A standby render process, started with them, waits idle (no CPU taken from the episode)
until the episode ends; then the first deals it every other frame not drawn yet, so the
frames left are drawn on two cores.
The pictures are the ones the live renderer draws (same model, camera and size). A backend
without `frame_renderer` is rendered inline.

If offscreen rendering is not available, it says so once (how to get it) and records
nothing; `frames` is 0 after `close`.
"""

from __future__ import annotations

import contextlib
import gc
import json
import logging
import math
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING, Any

from dooropen.backend.frame_worker import open_writer as _writer
from dooropen.exceptions import BackendError

if TYPE_CHECKING:
    from dooropen.backend.base import Backend

__all__ = ["VideoRecorder"]

log = logging.getLogger(__name__)

_F_SETPIPE_SZ = 1031  # Linux: a 1 MiB pipe holds thousands of states (the physics never waits)


def _big_pipe(fd: int) -> None:
    with contextlib.suppress(OSError, AttributeError):
        import fcntl

        fcntl.fcntl(fd, _F_SETPIPE_SZ, 1 << 20)


def _can_fork() -> bool:
    """Whether the render processes may be forked from this one (Linux, MuJoCo on EGL, no
    EGL display made here yet: a fork would share its driver's state)."""
    egl = sys.modules.get("mujoco.egl")
    return (
        hasattr(os, "fork")
        and sys.platform.startswith("linux")
        and os.environ.get("MUJOCO_GL") == "egl"
        and egl is not None
        and getattr(egl, "EGL_DISPLAY", True) is None
    )


class _Forked:
    """A forked render process, as much of `subprocess.Popen` as the recorder uses."""

    def __init__(self, pid: int, stdin: int, stdout: int) -> None:
        self.pid = pid
        self.returncode: int | None = None
        self.stdin = os.fdopen(stdin, "wb", buffering=0)
        self.stdout = os.fdopen(stdout, "rb")

    def poll(self) -> int | None:
        if self.returncode is None:
            pid, status = os.waitpid(self.pid, os.WNOHANG)
            if pid:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    def wait(self) -> int:
        if self.returncode is None:
            self.returncode = os.waitstatus_to_exitcode(os.waitpid(self.pid, 0)[1])
        return int(self.returncode)


def _spawn(cfg: dict[str, Any], passed: list[int]) -> subprocess.Popen[bytes]:
    """Worker 0 in a fresh interpreter (`frame_worker` run as a script on the saved model)."""
    from dooropen.backend import frame_worker

    env = dict(os.environ)
    env.setdefault("MUJOCO_GL", "egl")
    env.setdefault("OPENBLAS_NUM_THREADS", "1")  # (and no BLAS threads when it forks)
    script = str(Path(frame_worker.__file__).resolve())
    return subprocess.Popen(
        [sys.executable, script, json.dumps(cfg)],
        stdin=subprocess.PIPE,
        stdout=subprocess.PIPE,
        env=env,
        pass_fds=passed,
    )


def _fork(model: Any, cfg: dict[str, Any], passed: list[int]) -> _Forked:
    """Worker 0 forked from this process: numpy, mujoco and the model are here already
    (about 0.3 s of CPU a fresh interpreter spends on them). The child keeps only its pipes,
    never collects this process' garbage (its finalisers are this process'), and leaves by
    `os._exit`."""
    from dooropen.backend import frame_worker

    states_r, states_w = os.pipe()
    report_r, report_w = os.pipe()
    cfg = {**cfg, "stdin_fd": states_r, "report_fd": report_w}
    keep = {0, 1, 2, states_r, report_w, *passed}
    collecting = gc.isenabled()
    gc.disable()
    try:
        pid = os.fork()
        if pid == 0:  # pragma: no cover (the child; its frames and report are tested)
            try:
                for name in os.listdir("/proc/self/fd"):
                    if int(name) not in keep:
                        with contextlib.suppress(OSError):
                            os.close(int(name))
                frame_worker.serve(model, cfg)
            finally:
                os._exit(0)
    finally:
        if collecting:
            gc.enable()
    os.close(states_r)
    os.close(report_w)
    return _Forked(pid, states_w, report_r)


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
        workers: Render processes while the episode runs (states dealt to them in turn;
            the first encodes the frames in order, its encoder in a process of its own).
            One by default: with the episode on one core, it and its encoder take the
            other; a second would take CPU from the episode.
        standby: Render processes that wait idle while the episode runs; once it ends,
            the first deals its frames not drawn yet in turn to itself and to them (one by
            default: the frames left drawn on two cores; benchmarks/video.py measures 1
            with and without it and 2 in the same run).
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
        workers: int = 1,
        standby: int = 1,
    ) -> None:
        self.backend, self.path, self.fps, self.size, self.camera = backend, path, fps, size, camera
        self.period = 1.0 / fps
        self._next = backend.time
        self._writer: Any = None
        self._procs: list[Any] = []  # subprocess.Popen or _Forked
        self._tmp: str | None = None
        self.frames = 0
        self.error: str | None = None
        self.reports: list[dict[str, Any]] = []  # each render process': role, frames, CPU
        self._sent = 0
        make = getattr(backend, "frame_renderer", None) if worker else None
        if make is not None:
            renderer = make(camera, *size, samples=None if antialias else 0)
            self._start_workers(renderer, max(1, int(workers)), max(0, int(standby)))

    def _start_workers(self, renderer: Any, n: int, standby: int = 0) -> None:
        helpers: list[dict[str, int]] = []
        passed: list[int] = []
        inputs, backs, self._fds = [], [], []
        tail_states, tail_frames = [], []
        for _ in range(n - 1):  # worker 0 forks the others; states to each, frames to 0
            states_r, states_w = os.pipe()
            frames_r, frames_w = os.pipe()
            back_r, back_w = os.pipe()  # the still layer (frame_worker.Painter), from 0
            for fd in (states_w, frames_r, back_w):
                _big_pipe(fd)
            helpers.append({"stdin_fd": states_r, "frames_fd": frames_w, "back_fd": back_r})
            inputs.append(frames_r)
            backs.append(back_w)
            passed += [states_r, frames_r, frames_w, back_r, back_w]
            self._fds.append(states_w)
        for _ in range(standby):  # idle until worker 0's input ends, then its share of the rest
            states_r, states_w = os.pipe()
            frames_r, frames_w = os.pipe()
            back_r, back_w = os.pipe()
            for fd in (states_w, frames_r, back_w):
                _big_pipe(fd)
            helpers.append({"stdin_fd": states_r, "frames_fd": frames_w, "back_fd": back_r})
            tail_states.append(states_w)
            tail_frames.append(frames_r)
            backs.append(back_w)
            passed += [states_r, states_w, frames_r, frames_w, back_r, back_w]
        fork = _can_fork()
        self._tmp = None if fork else tempfile.mkdtemp(prefix="dooropen-video-")
        cfg = {
            **renderer.worker_config(self._tmp),
            "path": str(self.path),
            "fps": self.fps,
            "inputs": inputs,
            "backs": backs,
            "helpers": helpers,
            "tail_states": tail_states,
            "tail_frames": tail_frames,
        }
        proc = _fork(renderer.model, cfg, passed) if fork else _spawn(cfg, passed)
        for fd in passed:  # the workers hold them now
            os.close(fd)
        assert proc.stdin is not None
        _big_pipe(proc.stdin.fileno())
        self._fds.insert(0, proc.stdin.fileno())
        self._procs.append(proc)

    def _fail(self, error: str) -> None:
        if self.error is None:
            self.error = error
            log.warning("video skipped: %s", error)

    def __call__(self, backend: Any) -> int:
        """Take the frame if one is due; return the steps until the next one is (a hook
        added with ``every=0`` runs then: the steps in between stay in C)."""
        if self.error is None and self.backend.time + 1e-9 >= self._next:
            self._next += self.period
            self._frame()
        return self.steps_to_next()

    def steps_to_next(self) -> int:
        """Physics steps until the next frame is due (at least 1; never once it failed)."""
        if self.error is not None:
            return 1 << 30
        dt = getattr(self.backend, "timestep", None)
        if not dt:
            return 1
        # The first step at which `time + 1e-9 >= _next`, never later (a step early is
        # checked again).
        return max(1, math.ceil((self._next - 1e-9 - self.backend.time) / dt - 1e-6))

    def _frame(self) -> None:
        if self._procs:
            state = self.backend.picture_state()  # type: ignore[attr-defined]
            try:  # a few hundred bytes: complete at once unless 1 MiB of states wait
                os.write(self._fds[self._sent % len(self._fds)], state.tobytes())
            except OSError as exc:
                self._fail(self._worker_error() or f"the video worker stopped ({exc})")
                return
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

    def _worker_error(self) -> str | None:
        """The first worker's error, once they have all ended (else None)."""
        if any(p.poll() is None for p in self._procs):
            return None
        return self._finish()

    def _finish(self) -> str | None:
        """Wait for the workers; take the frame count from the first; return an error."""
        for p in self._procs:  # every worker's input ends before any is waited for
            if p.stdin is not None:
                with contextlib.suppress(OSError):
                    p.stdin.close()
        for fd in self._fds[1:]:  # the forked workers' (the first is worker 0's stdin)
            with contextlib.suppress(OSError):
                os.close(fd)
        reports: list[dict[str, Any]] = []
        for p in self._procs:
            out = p.stdout.read() if p.stdout is not None else b""  # every worker's lines
            p.wait()
            for line in out.decode(errors="replace").splitlines():
                with contextlib.suppress(ValueError):
                    reports.append(json.loads(line))
        self.reports = sorted(reports, key=lambda r: int(r.get("role", -1)))
        errors = [str(r["error"]) for r in reports if r.get("error")]
        first = [r for r in reports if r.get("role") == 0]
        if first:
            self.frames = int(first[0].get("frames", 0))
        else:
            errors.append("the video worker exited early")
        self._procs, self._fds = [], []
        if self._tmp is not None:
            shutil.rmtree(self._tmp, ignore_errors=True)
        return errors[0] if errors else None

    def close(self) -> None:
        """Finish the file (waits for the workers to render the last frames)."""
        if self._procs:
            error = self._finish()
            if error is not None:
                self._fail(error)
        if self._writer is not None:
            self._writer.close()
            self._writer = None
