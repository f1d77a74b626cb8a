"""`sweep(...)`: run many episodes on a pool or Ray, with a progress bar, and write the results.

Output in `out_dir`: ``episodes.jsonl`` (one record per episode, by index: its spec, its
`EpisodeResult.to_dict()`, its wall time, its recording if kept, its error if it raised),
``summary.json`` and the plots ``success_by_parameter.png`` and ``time_histogram.png``.
"""

from __future__ import annotations

import json
import logging
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from dooropen.exceptions import InvalidSpecError
from dooropen.sweeps.engines import ENGINES, run_pool, run_ray
from dooropen.sweeps.report import plot_sweep, summarize
from dooropen.sweeps.spec import SweepSpec

__all__ = ["SweepReport", "sweep"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SweepReport:
    """What a sweep produced.

    Attributes:
        records: One record per episode, by index (see `dooropen.sweeps.worker.run_episode`).
        summary: The summary (also in ``summary.json``).
        episodes_path: The JSON Lines file.
        summary_path: The summary file.
        plots: The plot files (empty with ``plots=False``).
    """

    records: tuple[dict[str, Any], ...]
    summary: dict[str, Any]
    episodes_path: Path
    summary_path: Path
    plots: tuple[Path, ...]


def sweep(
    spec: SweepSpec | str | Path,
    out_dir: str | Path = "out/sweep",
    *,
    workers: int | None = None,
    engine: str = "pool",
    address: str | None = None,
    progress: bool = True,
    record_failures: bool = False,
    plots: bool = True,
) -> SweepReport:
    """Run a sweep of episodes and write its results.

    Args:
        spec: The sweep, or a TOML file describing it (see `dooropen.sweeps.spec`).
        out_dir: Directory of the outputs (created).
        workers: Episodes at a time (default: the CPUs of this machine).
        engine: `pool` (local processes) or `ray` (needs the `ray` extra).
        address: Ray cluster to join (``auto``, ``ray://host:10001``); default a local one.
        progress: Show a progress bar (successes so far, ETA) on stderr.
        record_failures: Keep a Rerun recording (``failed/episode_N.rrd``) of every episode
            that does not succeed (needs the `rerun` extra).
        plots: Write the plots (needs matplotlib).

    Returns:
        The records, the summary and the paths written.

    Raises:
        InvalidSpecError: For an invalid sweep, engine or worker count (nothing runs).
    """
    if not isinstance(spec, SweepSpec):
        spec = SweepSpec.from_toml(spec)
    problems = []
    if engine not in ENGINES:
        problems.append(f"engine must be one of {list(ENGINES)}, got {engine!r}")
    n_workers = workers if workers is not None else (os.cpu_count() or 1)
    if not (isinstance(n_workers, int) and n_workers >= 1):
        problems.append(f"workers must be an integer >= 1, got {workers!r}")
    if address is not None and engine != "ray":
        problems.append("address is for engine = 'ray'")
    if problems:
        raise InvalidSpecError(problems)
    episodes = spec.episodes()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rec_dir = out / "failed"
    if record_failures:
        rec_dir.mkdir(exist_ok=True)
    jobs = [
        (e.to_dict(), str(rec_dir / f"episode_{e.index}.rrd") if record_failures else None)
        for e in episodes
    ]
    t0 = time.perf_counter()
    stream = run_pool(jobs, n_workers) if engine == "pool" else run_ray(jobs, n_workers, address)
    bar = _bar(len(jobs), engine, n_workers) if progress else None
    records: list[dict[str, Any]] = []
    ok = 0
    with (out / "episodes.jsonl").open("w") as f:
        for rec in stream:
            records.append(rec)
            f.write(json.dumps(rec) + "\n")
            f.flush()
            ok += rec["result"] is not None and rec["result"]["status"] == "SUCCESS"
            if bar is not None:
                bar.set_postfix_str(f"success {ok}/{len(records)}")
                bar.update(1)
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - t0
    records.sort(key=lambda r: r["index"])
    episodes_path = out / "episodes.jsonl"
    episodes_path.write_text("".join(json.dumps(r) + "\n" for r in records))
    summary = summarize(records, spec.varied(), wall, engine, n_workers)
    summary_path = out / "summary.json"
    summary_path.write_text(json.dumps(summary, indent=2) + "\n")
    pics = tuple(plot_sweep(records, spec.varied(), out)) if plots else ()
    log.info("sweep: %d/%d succeeded in %.1f s", ok, len(records), wall)
    return SweepReport(tuple(records), summary, episodes_path, summary_path, pics)


def _bar(total: int, engine: str, workers: int) -> Any:
    from tqdm import tqdm

    return tqdm(total=total, desc=f"sweep ({engine}, {workers} workers)", unit="ep", smoothing=0.1)
