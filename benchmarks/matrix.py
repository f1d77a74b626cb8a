#!/usr/bin/env python
"""The coverage matrix of door kinds (issue 10): opening (push, pull) × hinge (left, right) ×
handle (lever, knob) × latch (latched, unlatched) × closer (none, 5 N·m/rad) = 32 cells.

Each cell runs `--n` seeded episodes with random widths 0.8–1.2 m, handle heights 0.9–1.1 m,
start poses of the thesis' Figure 4.3 (`benchmarks/episode.py`'s 24) and perception noise
σ 1 cm / 0.02 rad, the profiles alternating (`thesis`, `fast`). Success is the strict,
ground-truth success of `open_door`. Knob doors use a 0.09 m backset (see
docs/state-machine.md: at 0.065 m the rolled fingers come within the planner's margin of the
jamb). Kinds no strategy opens yet end in `FAILURE: unsupported` and count as failures.
The largest contact with the wall/frame is reported with the episode that made it.

    python benchmarks/matrix.py [--n 5] [--workers 2] [--push {default,release,hold}]
                                [--json] [--write-docs]

`--push` picks the strategy of the push doors with a handle: the configuration's default
(`release`), `release` (let go, then drive: the thesis' sequence, the peer)
or `hold` (the hand kept on the handle while the base drives, issue 10's "push doors (hand on
the handle)" times). `--push release` and `--push hold` runs write their own docs sections
(`matrix-release`, `matrix-hold`); the pull doors and the handle-less ajar push doors run the
same way in each.

With --json the last line of stdout is one JSON object with n, success_rate,
min_cell_success, cells (name -> success rate), median_optimal_push_thesis_s,
median_optimal_push_fast_s, median_optimal_pull_thesis_s, median_optimal_pull_fast_s,
closed_behind_rate, closed_behind_20s_rate, median_closing_behind_s (None where nothing was
measured), median_state_s (opening/handle/profile -> state -> median time in it [s], over the
successful episodes: where the time goes).
"""

from __future__ import annotations

import argparse
import fnmatch
import itertools
import json
import math
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _docs import median_present, replace_section
from episode import start_poses

from dooropen import DoorSpec, open_door

AXES = {
    "opening": ("push", "pull"),
    "hinge": ("left", "right"),
    "handle": ("lever", "knob"),
    "latch": ("latched", "unlatched"),
    "closer": (0.0, 5.0),
}


def cells() -> list[tuple[str, str, str, str, float]]:
    return list(itertools.product(*AXES.values()))  # type: ignore[arg-type]


def cell_name(c: tuple[str, str, str, str, float]) -> str:
    opening, hinge, handle, latch, closer = c
    return f"{opening}/{hinge}/{handle}/{latch}/" + ("closer5" if closer else "noclose")


#: `--push` -> `open_door(hold_handle=...)` (None: the configuration's default).
PUSH = {"default": None, "release": False, "hold": True}


def door_of(width: float, height: float, c: tuple[str, str, str, str, float]) -> DoorSpec:
    """The door of an episode of cell `c` (opening, hinge, handle, latch, closer [N·m/rad]):
    its width and handle height [m]; a knob on a 0.09 m backset (the seed regression tests
    build the matrix's doors with it too, `tests/_matrix.py`)."""
    opening, hinge, handle, latch, closer = c
    return DoorSpec(
        width=width,
        handle_height=height,
        hinge=hinge,  # type: ignore[arg-type]
        opening=opening,  # type: ignore[arg-type]
        handle_type=handle,  # type: ignore[arg-type]
        handle_backset=0.09 if handle == "knob" else DoorSpec().handle_backset,
        latch=latch,  # type: ignore[arg-type]
        closing_spring=closer,
    )


def episode(
    job: tuple[int, int, tuple[str, str, str, str, float]]
    | tuple[int, int, tuple[str, str, str, str, float], str],
) -> dict[str, Any]:
    k, i, c = job[:3]
    push = job[3] if len(job) > 3 else "default"  # type: ignore[misc]
    opening = c[0]
    rng = np.random.default_rng(1000 * k + i)
    width = round(float(rng.uniform(0.8, 1.2)), 3)
    door = door_of(width, round(float(rng.uniform(0.9, 1.1)), 3), c)
    poses = start_poses()
    start = poses[int(rng.integers(len(poses)))]
    profile = ("thesis", "fast")[i % 2]
    t0 = time.perf_counter()
    # The push doors of the `fast` episodes are also closed behind (`closed_behind_rate`).
    close = opening == "push" and profile == "fast"
    r = open_door(
        door,
        start=start,
        profile=profile,
        noise=(0.01, 0.02),
        seed=1000 * k + i,
        close_behind=close,
        hold_handle=PUSH[push],
    )
    return {
        "cell": cell_name(c),
        "seed": 1000 * k + i,
        "strategy": r.strategy,
        "push": push,
        "opening": opening,
        "profile": profile,
        "width": door.width,
        "start": start,
        "status": r.status,
        "reason": r.reason,
        "optimal_s": r.time_from_optimal_s,
        "frame_N": r.max_frame_contact_N,
        "leaf_N": r.max_leaf_contact_N,
        "leaf_part": r.max_leaf_contact_part,
        "leaf_t": r.max_leaf_contact_t_s,
        "closed": r.closed_behind,
        "closing_s": r.closing_behind_s,
        "wall_s": time.perf_counter() - t0,
        # where the time went (out/matrix_episodes.jsonl): each state and its duration [s]
        "states": [[s["name"], round(s["t_end_s"] - s["t_start_s"], 3)] for s in r.states],
    }


def _state_medians(rows: list[dict[str, Any]]) -> dict[str, dict[str, float]]:
    """Where the time goes: for each opening/handle/profile, the median time [s] of each state
    over its successful episodes (a state passed twice counts its total)."""
    out: dict[str, dict[str, list[float]]] = {}
    for r in rows:
        if r["status"] != "SUCCESS":
            continue
        per: dict[str, float] = {}
        for name, dt in r["states"]:
            per[name] = per.get(name, 0.0) + dt
        group = out.setdefault(f"{r['opening']}/{r['cell'].split('/')[2]}/{r['profile']}", {})
        for name, dt in per.items():
            group.setdefault(name, []).append(dt)
    return {
        g: {name: round(float(np.median(v)), 3) for name, v in states.items()}
        for g, states in sorted(out.items())
    }


def _state_table(medians: dict[str, dict[str, float]]) -> list[str]:
    """`median_state_s` as a markdown table: a row per opening/handle/profile, a column per
    state (in the order the machines pass them; states of no time anywhere left out)."""
    names: list[str] = []
    for states in medians.values():
        names += [n for n in states if n not in names]
    names = [n for n in names if any(m.get(n, 0.0) > 0.0 for m in medians.values())]
    out = ["| doors | " + " | ".join(names) + " |", "|---|" + "---|" * len(names)]
    for g, states in medians.items():
        cells = ["" if n not in states else f"{states[n]:.2f}" for n in names]
        out.append(f"| {g} | " + " | ".join(cells) + " |")
    return out


def _rate(xs: list[bool]) -> float | None:
    return sum(xs) / len(xs) if xs else None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=5, help="episodes per cell")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--write-docs", action="store_true")
    ap.add_argument(
        "--only",
        nargs="+",
        metavar="GLOB",
        help="run only the cells whose name matches one of these globs, e.g. 'pull/*/closer5'"
        " (a partial run never writes the docs)",
    )
    ap.add_argument(
        "--first",
        type=int,
        default=0,
        help="index of each cell's first episode (another set of doors and seeds than 0..n-1)",
    )
    ap.add_argument(
        "--push",
        choices=tuple(PUSH),
        default="default",
        help="strategy of the push doors with a handle (default: the configuration's)",
    )
    args = ap.parse_args()
    jobs = [
        (k, i, c, args.push)
        for k, c in enumerate(cells())
        if not args.only or any(fnmatch.fnmatchcase(cell_name(c), g) for g in args.only)
        for i in range(args.first, args.first + args.n)
    ]
    if not jobs:
        ap.error(f"--only {args.only} matches no cell; cells are e.g. {cell_name(cells()[0])}")
    if args.write_docs and (args.only or args.first):
        ap.error("--write-docs needs the whole matrix from episode 0 (no --only, no --first)")
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.workers) as pool:
        rows = list(pool.map(episode, jobs))
    wall = time.perf_counter() - t0
    out = Path(__file__).resolve().parents[1] / "out"
    out.mkdir(exist_ok=True)
    with open(out / "matrix_episodes.jsonl", "w") as fh:  # every episode, for a closer look
        for r in rows:
            fh.write(json.dumps(r) + "\n")
    per_cell: dict[str, list[dict[str, Any]]] = {}
    for r in rows:
        per_cell.setdefault(r["cell"], []).append(r)
    rates = {
        name: sum(r["status"] == "SUCCESS" for r in rs) / len(rs) for name, rs in per_cell.items()
    }

    def opt(opening: str, profile: str) -> float | None:
        return median_present(
            [
                r["optimal_s"]
                for r in rows
                if r["opening"] == opening and r["profile"] == profile and r["status"] == "SUCCESS"
            ]
        )

    summary = {
        "n": len(rows),
        "push": args.push,
        "success_rate": sum(r["status"] == "SUCCESS" for r in rows) / len(rows),
        "min_cell_success": min(rates.values()),
        "cells": rates,
        "median_optimal_push_thesis_s": opt("push", "thesis"),
        "median_optimal_push_fast_s": opt("push", "fast"),
        "median_optimal_pull_thesis_s": opt("pull", "thesis"),
        "median_optimal_pull_fast_s": opt("pull", "fast"),
        "closed_behind_rate": _rate([r["closed"] for r in rows if r["closed"] is not None]),
        # Closed behind within 20 s of passing (issue 10's target), of those asked to.
        "closed_behind_20s_rate": _rate(
            [
                bool(r["closed"]) and (r["closing_s"] or math.inf) <= 20.0
                for r in rows
                if r["closed"] is not None
            ]
        ),
        "median_closing_behind_s": median_present(
            [r["closing_s"] for r in rows if r["closed"] and r["closing_s"] is not None]
        ),
        "max_frame_contact_N": max(r["frame_N"] for r in rows),
        "max_frame_contact_episode": max(rows, key=lambda r: r["frame_N"])["cell"]
        + f" seed {max(rows, key=lambda r: r['frame_N'])['seed']}",
        "max_leaf_contact_N": max(r.get("leaf_N", 0.0) for r in rows),
        "median_state_s": _state_medians(rows),
        "wall_s": wall,
    }
    lines = ["| cell | success | median optimal → 0.5 m past [s] | failures |", "|---|---|---|---|"]
    for name, rs in per_cell.items():
        fails = sorted(
            {
                r["reason"].split(":")[0] + ": " + r["reason"].split(":")[1].strip()[:60]
                for r in rs
                if r["status"] != "SUCCESS" and ":" in r["reason"]
            }
        )
        m = median_present([r["optimal_s"] for r in rs if r["status"] == "SUCCESS"])
        lines.append(
            f"| {name} | {rates[name]:.0%} of {len(rs)} | {'' if m is None else f'{m:.1f}'} | "
            f"{'; '.join(fails)} |"
        )
    kinds: dict[str, list[dict[str, Any]]] = {}
    for r in rows:  # a kind: the cells of one opening, latch and closer (both hinges, handles)
        _, _, _, latch, closer = r["cell"].split("/")
        kinds.setdefault(f"{r['opening']}/{latch}/{closer}", []).append(r)
    kind_lines = [
        "| kind (both hinges, lever and knob) | success | median optimal → 0.5 m past, "
        "`thesis` / `fast` [s] |",
        "|---|---|---|",
    ]
    for name, rs in sorted(kinds.items()):
        ok = [r for r in rs if r["status"] == "SUCCESS"]

        def med(prof: str, ok: list[dict[str, Any]] = ok) -> str:
            m = median_present([r["optimal_s"] for r in ok if r["profile"] == prof])
            return "—" if m is None else f"{m:.1f}"

        kind_lines.append(
            f"| {name} | {len(ok) / len(rs):.0%} of {len(rs)} | {med('thesis')} / {med('fast')} |"
        )
    for r in rows:  # every episode on stderr, the summary on stdout
        print(
            f"{r['cell']:40s} {r['profile']:6s} {r['status']:8s} "
            f"{r['frame_N']:6.0f} N {r['reason'][:120]}",
            file=sys.stderr,
        )
    if args.write_docs:

        def f(v: float | None) -> str:
            return "—" if v is None else f"{v:.1f} s"

        def f_rate(v: float | None) -> str:
            return "—" if v is None else f"{v:.0%}"

        hold = args.push == "hold"
        release = args.push == "release"
        text = (
            (
                "## The coverage matrix with the hand kept on the handle (`benchmarks/matrix.py --push hold`)\n\n"
                "The same doors, starts and seeds as the matrix above; the push doors with a handle\n"
                "keep the hand on it while the base drives (`push_hold`).\n"
                if hold
                else "## The coverage matrix releasing the handle first (`benchmarks/matrix.py --push release`)\n\n"
                "The same doors, starts and seeds as the matrix above; the push doors with a handle\n"
                "let go of it before the base drives (`push_lever`, the thesis' sequence).\n"
                if release
                else "## Door kinds: the coverage matrix (`benchmarks/matrix.py`)\n"
            )
            + f"""

{args.n} episodes a cell, random widths 0.8–1.2 m and handle heights 0.9–1.1 m,
start poses of the thesis' Figure 4.3, perception noise σ 1 cm / 0.02 rad, profiles
alternating; strict success. Knob doors with a 0.09 m backset. The push doors of the `fast`
episodes are also closed behind: {f_rate(summary["closed_behind_rate"])} of them ended shut and
latched, {f_rate(summary["closed_behind_20s_rate"])} within 20 s of passing (median
{f(summary["median_closing_behind_s"])}).

- **{summary["success_rate"]:.0%}** of {len(rows)} episodes overall; lowest cell
  {summary["min_cell_success"]:.0%}; largest frame contact {summary["max_frame_contact_N"]:.0f} N
  ({summary["max_frame_contact_episode"]}).
- Optimal pose → 0.5 m past, push doors: {f(summary["median_optimal_push_thesis_s"])} (`thesis`),
  {f(summary["median_optimal_push_fast_s"])} (`fast`); pull doors:
  {f(summary["median_optimal_pull_thesis_s"])} / {f(summary["median_optimal_pull_fast_s"])}.
- Wall time of the run {wall / 60:.0f} min ({args.workers} worker processes).

By kind:

"""
            + "\n".join(kind_lines)
            + "\n\nBy cell:\n\n"
            + "\n".join(lines)
            + "\n\nWhere the time goes: median seconds in each state (successful episodes):\n\n"
            + "\n".join(_state_table(summary["median_state_s"]))
        )
        if hold:
            replace_section("matrix-hold", text)
        elif release:
            replace_section("matrix-release", text)
        else:
            replace_section("matrix", text)
    if args.json:
        print(json.dumps(summary))
    else:
        print(json.dumps({k: v for k, v in summary.items() if k != "cells"}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
