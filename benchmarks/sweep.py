#!/usr/bin/env python
"""Sweep throughput: the same episodes on 1 and 2 pool workers, and on a local Ray cluster.

    python benchmarks/sweep.py [--episodes N] [--json] [--write-docs]

With --json the last line of stdout is one JSON object with episodes_per_min_1,
episodes_per_min_2, speedup (2 workers over 1), ray_identical (every per-episode record equal
to the pool's, wall times aside), ray_same_outcome (status, reason, states and messages equal)
and the load average of the machine before and after (it is shared: read the speed-up with it).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

from dooropen import SweepSpec, sweep

WALL_KEYS = ("wall_time_s", "realtime_factor")


def spec(n: int) -> SweepSpec:
    """`n` episodes of the fast profile on the default door from start poses around it."""
    starts = [[-1.8, 0.3, 0.0], [-1.2, -0.35, 1.57], [-2.4, 1.0, 3.14], [-1.8, -1.0, -1.57]]
    params = {"start": starts, "hinge": ["right", "left"], "profile": ["fast"]}
    return SweepSpec(params, mode="random", n=n, seed=0)


def strip(rec: dict) -> dict:
    out = {k: v for k, v in rec.items() if k not in ("wall_time_s", "recording")}
    if rec["result"] is not None:
        out["result"] = {k: v for k, v in rec["result"].items() if k not in WALL_KEYS}
    return out


def outcome(rec: dict) -> tuple:
    r = rec["result"] or {}
    return (
        r.get("status"),
        r.get("reason"),
        tuple(s["name"] for s in r.get("states", ())),
        tuple(p["status"] for p in r.get("progress", ())),
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--episodes", type=int, default=8)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--write-docs", action="store_true")
    ap.add_argument("--no-ray", action="store_true")
    args = ap.parse_args()
    s = spec(args.episodes)
    load0 = os.getloadavg()
    res = {}
    with tempfile.TemporaryDirectory() as tmp:
        runs = [("pool", 1), ("pool", 2)] + ([] if args.no_ray else [("ray", 2)])
        for engine, w in runs:
            t0 = time.perf_counter()
            rep = sweep(
                s, Path(tmp) / f"{engine}{w}", workers=w, engine=engine, progress=False, plots=False
            )
            wall = time.perf_counter() - t0
            res[(engine, w)] = (rep, wall)
            print(
                f"{engine} x{w}: {rep.summary['successes']}/{rep.summary['n']} in {wall:.1f} s "
                f"({60 * len(rep.records) / wall:.2f} episodes/min), load {os.getloadavg()[0]:.1f}",
                flush=True,
            )
    load1 = os.getloadavg()
    (p1, w1), (p2, w2) = res[("pool", 1)], res[("pool", 2)]
    n = len(p1.records)
    summary = {
        "episodes": n,
        "episodes_per_min_1": 60 * n / w1,
        "episodes_per_min_2": 60 * n / w2,
        "speedup": w1 / w2,
        "pool_1_vs_2_identical": [strip(a) for a in p1.records] == [strip(b) for b in p2.records],
        "success_rate": p2.summary["success_rate"],
        "load_average_before": load0[0],
        "load_average_after": load1[0],
        "cpus": os.cpu_count(),
    }
    if ("ray", 2) in res:
        r, wr = res[("ray", 2)]
        summary["episodes_per_min_ray_2"] = 60 * n / wr
        same = [strip(a) == strip(b) for a, b in zip(p2.records, r.records, strict=True)]
        summary["ray_identical"] = all(same)
        summary["ray_identical_episodes"] = sum(same)
        summary["ray_same_outcome"] = [outcome(a) for a in p2.records] == [
            outcome(b) for b in r.records
        ]
    if args.write_docs:
        write_docs(summary)
    if args.json:
        print(json.dumps(summary))
    return 0


def write_docs(s: dict) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _docs import machine, replace_section

    ray = (
        f"| Ray, local cluster of 2 CPUs [episodes/min] | {s['episodes_per_min_ray_2']:.2f} | |\n"
        f"| Ray's records identical to the pool's (wall times aside) | "
        f"{s['ray_identical_episodes']}/{s['episodes']} | all |\n"
        f"| Ray's outcomes (status, reason, states, messages) equal the pool's | "
        f"{s['ray_same_outcome']} | yes |\n"
        if "ray_identical" in s
        else ""
    )
    text = f"""## Sweeps (benchmarks/sweep.py)

Machine: {machine()}; run on {time.strftime("%Y-%m-%d")}, load average {s["load_average_before"]:.1f}
before and {s["load_average_after"]:.1f} after (the machine is shared: other jobs take cores, which
lowers the speed-up). The same {s["episodes"]} episodes (fast profile, default door, random draw of
start poses and hinge sides, seed 0) on the local pool with 1 and 2 workers, and on Ray.

| measure | value | target |
|---|---|---|
| 1 worker [episodes/min] | {s["episodes_per_min_1"]:.2f} | |
| 2 workers [episodes/min] | {s["episodes_per_min_2"]:.2f} | |
| speed-up, 2 workers over 1 | {s["speedup"]:.2f}× | ≥ 1.8× |
| pool records with 1 and with 2 workers identical | {s["pool_1_vs_2_identical"]} | |
{ray}
Identity of the records needs the planner to depend on nothing but its seed and counted
budgets (its wall-clock limits are only a safety net).
"""
    replace_section("sweep", text)


if __name__ == "__main__":
    sys.exit(main())
