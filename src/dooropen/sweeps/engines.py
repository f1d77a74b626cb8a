"""Where a sweep's episodes run: a local pool (default) or a Ray cluster (the `ray` extra).

Both engines hand each episode to `dooropen.sweeps.worker.run_isolated`, so an episode's record
does not depend on the engine. Each yields the records as the episodes finish.
"""

from __future__ import annotations

import logging
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from typing import Any

from dooropen.exceptions import InvalidSpecError
from dooropen.sweeps.worker import run_isolated

__all__ = ["ENGINES", "run_pool", "run_ray"]

log = logging.getLogger(__name__)

ENGINES = ("pool", "ray")

Job = tuple[dict[str, Any], str | None]  # (EpisodeSpec.to_dict(), recording path or None)


def run_pool(jobs: Sequence[Job], workers: int) -> Iterator[dict[str, Any]]:
    """Run the jobs on `workers` local processes at a time; yield records as they finish."""
    with ThreadPoolExecutor(max_workers=workers, thread_name_prefix="dooropen-sweep") as ex:
        pending = {ex.submit(run_isolated, spec, rec) for spec, rec in jobs}
        try:
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in done:
                    yield f.result()
        finally:
            for f in pending:
                f.cancel()


def _ray_task(spec: dict[str, Any], record: str | None) -> dict[str, Any]:
    return run_isolated(spec, record)


def run_ray(
    jobs: Sequence[Job], workers: int, address: str | None = None
) -> Iterator[dict[str, Any]]:
    """Run the jobs as Ray tasks (one CPU each); yield records as they finish.

    Joins the cluster at `address` (e.g. ``auto`` or ``ray://host:10001``), or the one this
    process already joined, or starts a local one with `workers` CPUs.

    Raises:
        InvalidSpecError: If Ray is not installed (the message says how to get it).
    """
    try:
        import ray
    except ImportError:
        raise InvalidSpecError(
            ['--engine ray needs Ray: pip install "dooropen[ray]" (valid engines: pool, ray)']
        ) from None
    if not ray.is_initialized():
        if address is not None:
            ray.init(address=address, log_to_driver=False)
        else:
            ray.init(num_cpus=workers, include_dashboard=False, log_to_driver=False)
    task = ray.remote(num_cpus=1, max_retries=0)(_ray_task)
    pending = [task.remote(spec, rec) for spec, rec in jobs]
    try:
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                yield ray.get(ref)
    finally:
        for ref in pending:
            ray.cancel(ref)
