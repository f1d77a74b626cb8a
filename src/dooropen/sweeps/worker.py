"""One episode of a sweep, run the same way on every engine.

Each episode runs in a fresh child process forked from a clean server process (multiprocessing's
``forkserver``, the library preloaded), whichever engine asked for it: a local pool's thread or
a Ray task. OMPL's random numbers come from one process-wide seed generator that can be seeded
only before it first draws, so a fresh process per episode is what lets the planner be seeded
from the episode's seed, and an episode's outcome not depend on which worker ran it or what ran
there before. Forking from the preloaded server costs a few milliseconds, not an import.
"""

from __future__ import annotations

import logging
import multiprocessing as mp
import os
import time
import traceback
from multiprocessing.connection import Connection
from pathlib import Path
from typing import Any

from dooropen.sweeps.spec import EpisodeSpec

__all__ = ["run_episode", "run_isolated"]

log = logging.getLogger(__name__)

_PRELOAD = ["dooropen.sweeps.worker", "dooropen.episode"]
_CTX: Any = None


def _context() -> Any:
    global _CTX
    if _CTX is None:
        _CTX = mp.get_context("forkserver")
        _CTX.set_forkserver_preload(_PRELOAD)
    return _CTX


def run_episode(spec: EpisodeSpec, record: Path | None = None) -> dict[str, Any]:
    """Run one episode in this process and return its JSON-ready record.

    Args:
        spec: The episode.
        record: Rerun recording to write (kept only if the episode fails); None for none.

    Returns:
        ``{"index", "spec", "result", "wall_time_s", "recording", "error"}``; ``error`` is None
        unless the episode raised (then ``result`` is None).
    """
    os.environ.setdefault("MUJOCO_GL", "egl")
    from dooropen.episode import open_door

    t0 = time.perf_counter()
    kwargs: dict[str, Any] = {}
    if record is not None:
        kwargs["record"] = record
    try:
        res = open_door(**spec.open_door_kwargs(), **kwargs)
        result, error = res.to_dict(), None
    except Exception as exc:  # a sweep reports every episode, whatever happened
        result, error = None, f"{type(exc).__name__}: {exc}"
        log.debug("episode %d raised:\n%s", spec.index, traceback.format_exc())
    kept = None
    if record is not None and record.exists():
        if result is not None and result["status"] == "SUCCESS":
            record.unlink()
        else:
            kept = str(record)
    return {
        "index": spec.index,
        "spec": spec.to_dict(),
        "result": result,
        "wall_time_s": time.perf_counter() - t0,
        "recording": kept,
        "error": error,
    }


def _child(conn: Connection, spec: dict[str, Any], record: str | None) -> None:
    from ompl import util as ou

    ou.RNG.setSeed(int(spec["seed"]) + 1)  # OMPL refuses 0
    out = run_episode(EpisodeSpec.from_dict(spec), Path(record) if record else None)
    conn.send(out)
    conn.close()


def run_isolated(spec: dict[str, Any], record: str | None = None) -> dict[str, Any]:
    """Run one episode (an `EpisodeSpec.to_dict()`) in a fresh child process; see the module.

    Returns:
        The episode's record (see `run_episode`); if the child died, a record with ``error``.
    """
    ctx = _context()
    recv, send = ctx.Pipe(duplex=False)
    p = ctx.Process(target=_child, args=(send, spec, record), daemon=True)
    t0 = time.perf_counter()
    p.start()
    send.close()
    try:
        out: dict[str, Any] = recv.recv()
    except EOFError:
        out = {
            "index": spec["index"],
            "spec": spec,
            "result": None,
            "wall_time_s": time.perf_counter() - t0,
            "recording": None,
            "error": "the episode's process died",
        }
    finally:
        recv.close()
        p.join()
    if p.exitcode not in (0, None) and out.get("error") is None:
        out["error"] = f"the episode's process exited with {p.exitcode}"
    return out
