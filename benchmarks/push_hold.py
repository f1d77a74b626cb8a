#!/usr/bin/env python
"""Push doors with the hand kept on the handle (`push_hold`) against releasing it first
(`push_lever`), paired, and closing the door behind (issue 10 items 2 and 7).

The latched push cells of the coverage matrix (hinge left/right × lever/knob × closer none/5
N·m/rad), `--n` doors a cell drawn as `benchmarks/matrix.py` draws them (widths 0.8–1.2 m,
handle heights 0.9–1.1 m, start poses of the thesis' Figure 4.3, perception noise σ 1 cm /
0.02 rad, the profiles alternating): each door is opened by both strategies from the same
start with the same seed, and once more by the default strategy asked to close it behind.
Also the time from the optimal pose to 0.5 m past, starting near the optimal pose (the `thesis`
and `fast` profiles, hinge right and left), for both strategies.

    python benchmarks/push_hold.py [--n 3] [--workers 2] [--json] [--write-docs]

With --json the last line of stdout is one JSON object: n, success_hold, success_release,
cells (name -> {hold, release}), median_optimal_push_{thesis,fast}_s_{hold,release},
closed_behind_rate, median_closing_behind_s_{thesis,fast}, hand_on_handle_s (median).
"""

from __future__ import annotations

import argparse
import itertools
import json
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _docs import median_present, replace_section, stamp
from episode import start_poses

from dooropen import DoorSpec, open_door

CELLS = list(itertools.product(("left", "right"), ("lever", "knob"), (0.0, 5.0)))
#: The start of the episodes that time optimal pose -> 0.5 m past (near it: shorter episodes).
OPTIMAL = (-1.3, 0.0, 0.0)


def _door(rng: np.random.Generator, hinge: str, handle: str, closer: float) -> DoorSpec:
    return DoorSpec(
        width=round(float(rng.uniform(0.8, 1.2)), 3),
        handle_height=round(float(rng.uniform(0.9, 1.1)), 3),
        hinge=hinge,  # type: ignore[arg-type]
        handle_type=handle,  # type: ignore[arg-type]
        handle_backset=0.09 if handle == "knob" else DoorSpec().handle_backset,
        closing_spring=closer,
    )


def episode(job: tuple[str, int, int, str]) -> dict[str, Any]:
    """One episode: (kind, cell index, i, variant) with variant `hold`, `release`, `close`."""
    kind, k, i, variant = job
    seed = 1000 * k + i
    rng = np.random.default_rng(seed)
    if kind == "optimal":
        hinge = ("right", "left")[i % 2]
        door = DoorSpec(hinge=hinge)  # type: ignore[arg-type]
        start, profile, noise = OPTIMAL, ("thesis", "fast")[k], (0.0, 0.0)
        name = f"optimal/{profile}/{hinge}"
    else:
        hinge, handle, closer = CELLS[k]
        door = _door(rng, hinge, handle, closer)
        poses = start_poses()
        start = poses[int(rng.integers(len(poses)))]
        profile, noise = ("thesis", "fast")[i % 2], (0.01, 0.02)
        name = f"push/{hinge}/{handle}/latched/" + ("closer5" if closer else "noclose")
    t0 = time.perf_counter()
    r = open_door(
        door,
        start=start,
        profile=profile,
        noise=noise,
        seed=seed,
        hold_handle=variant == "hold",
        close_behind=variant == "close",
    )
    return {
        "kind": kind,
        "cell": name,
        "variant": variant,
        "profile": profile,
        "width": door.width,
        "status": r.status,
        "reason": r.reason,
        "optimal_s": r.time_from_optimal_s,
        "hold_s": r.hand_on_handle_s,
        "closed": r.closed_behind,
        "closing_s": r.closing_behind_s,
        "frame_N": r.max_frame_contact_N,
        "leaf_N": r.max_leaf_contact_N,
        "wall_s": time.perf_counter() - t0,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=3, help="doors per cell")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--write-docs", action="store_true")
    args = ap.parse_args()
    jobs = [
        ("cell", k, i, v)
        for k in range(len(CELLS))
        for i in range(args.n)
        for v in ("hold", "release", "close")
    ]
    jobs += [("optimal", k, i, v) for k in (0, 1) for i in (0, 1) for v in ("hold", "release")]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        rows = list(pool.map(episode, jobs))
    wall = time.perf_counter() - t0
    cells = [r for r in rows if r["kind"] == "cell"]

    def rate(rs: list[dict[str, Any]]) -> float:
        return sum(r["status"] == "SUCCESS" for r in rs) / len(rs) if rs else float("nan")

    per_cell: dict[str, dict[str, float]] = {}
    for name in dict.fromkeys(r["cell"] for r in cells):
        per_cell[name] = {
            v: rate([r for r in cells if r["cell"] == name and r["variant"] == v])
            for v in ("hold", "release", "close")
        }
    closing = [r for r in cells if r["variant"] == "close" and r["status"] == "SUCCESS"]

    def opt(profile: str, variant: str) -> float | None:
        return median_present(
            [
                r["optimal_s"]
                for r in rows
                if r["kind"] == "optimal"
                and r["profile"] == profile
                and r["variant"] == variant
                and r["status"] == "SUCCESS"
            ]
        )

    asked = [r for r in cells if r["variant"] == "close"]
    summary = {
        "n": len(rows),
        "success_hold": rate([r for r in cells if r["variant"] == "hold"]),
        "success_release": rate([r for r in cells if r["variant"] == "release"]),
        "cells": per_cell,
        "median_optimal_push_thesis_s_hold": opt("thesis", "hold"),
        "median_optimal_push_thesis_s_release": opt("thesis", "release"),
        "median_optimal_push_fast_s_hold": opt("fast", "hold"),
        "median_optimal_push_fast_s_release": opt("fast", "release"),
        "closed_behind_rate": sum(bool(r["closed"]) for r in asked) / len(asked),
        "median_closing_behind_s_thesis": median_present(
            [r["closing_s"] for r in closing if r["profile"] == "thesis"]
        ),
        "median_closing_behind_s_fast": median_present(
            [r["closing_s"] for r in closing if r["profile"] == "fast"]
        ),
        "hand_on_handle_s": median_present(
            [r["hold_s"] for r in rows if r["variant"] == "hold" and r["status"] == "SUCCESS"]
        ),
        "max_frame_contact_N": max(r["frame_N"] for r in rows),
        "max_leaf_contact_N": max(r["leaf_N"] for r in rows),
        "wall_s": wall,
    }
    for r in rows:  # every episode on stderr, the summary on stdout
        print(
            f"{r['cell']:36s} {r['variant']:7s} {r['profile']:6s} {r['status']:8s} "
            f"{r['optimal_s'] or 0:5.1f} s {r['frame_N']:5.0f} N closed={r['closed']} "
            f"{r['reason'][:110]}",
            file=sys.stderr,
        )
    if args.write_docs:

        def f(v: float | None) -> str:
            return "—" if v is None else f"{v:.1f} s"

        lines = [
            "| cell | hand kept on the handle | released first | closed behind |",
            "|---|---|---|---|",
        ]
        n_cell = args.n
        for name, rs in per_cell.items():
            lines.append(f"| {name} | {rs['hold']:.0%} | {rs['release']:.0%} | {rs['close']:.0%} |")
        fails = sorted(
            {
                f"{r['variant']}: {r['reason'][:90]}"
                for r in rows
                if r["status"] != "SUCCESS" or (r["variant"] == "close" and not r["closed"])
            }
        )
        replace_section(
            "push_hold",
            f"""## Push doors: the hand kept on the handle, and closed behind (`benchmarks/push_hold.py`)

{stamp()}

The latched push cells of the matrix, {n_cell} doors a cell drawn as `benchmarks/matrix.py`
draws them (widths 0.8–1.2 m, handle heights 0.9–1.1 m, start poses of the thesis' Figure 4.3,
perception noise σ 1 cm / 0.02 rad, profiles alternating); each door opened by `push_hold` and
by `push_lever` from the same start and seed, and by the default strategy asked to close it
behind. Strict success; `closed behind` counts episodes that ended SUCCESS with the door shut
(hinge < 0.02 rad) and the bolt in the strike (ground truth).

- Success: hand kept on the handle **{summary["success_hold"]:.0%}**, released first
  **{summary["success_release"]:.0%}** (paired, {len(CELLS) * n_cell} doors each); closed behind
  **{summary["closed_behind_rate"]:.0%}** of {len(asked)}.
- Optimal pose → 0.5 m past (the default door, hinge right and left, no noise): hand kept
  on the handle {f(summary["median_optimal_push_thesis_s_hold"])} (`thesis`),
  {f(summary["median_optimal_push_fast_s_hold"])} (`fast`); released first
  {f(summary["median_optimal_push_thesis_s_release"])} / {f(summary["median_optimal_push_fast_s_release"])}.
- The hand held the handle while the base drove {f(summary["hand_on_handle_s"])} (median);
  closing behind took {f(summary["median_closing_behind_s_thesis"])} (`thesis`) /
  {f(summary["median_closing_behind_s_fast"])} (`fast`) after driving through.
- Largest frame contact {summary["max_frame_contact_N"]:.0f} N; wall time {wall / 60:.0f} min
  ({args.workers} worker processes).

"""
            + "\n".join(lines)
            + "\n\nFailures: "
            + ("; ".join(fails) if fails else "none")
            + "\n",
        )
    if args.json:
        print(json.dumps(summary))
    else:
        print(json.dumps({k: v for k, v in summary.items() if k != "cells"}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
