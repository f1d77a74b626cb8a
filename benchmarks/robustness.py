#!/usr/bin/env python
"""Robustness benchmark: success against perception noise, handle bias and locked doors.

Runs whole episodes (planning included) at each level, on the default door (hinge right) and
its mirror (hinge left), the `fast` and `thesis` profiles alternating, from start poses around
the door, each episode with its own seed:

* `clean`: no perception noise; `sigma3`: σ 3 cm / 0.087 rad at 2 m; `sigma5`: 5 cm / 0.14 rad;
* `bias4`: a 4 cm handle bias in a random direction (in `doors`), no noise;
* `locked`: a locked door described as latched (FAILURE with `locked` is the right answer).

    python benchmarks/robustness.py [--n N] [--workers W] [--push {default,release,hold,both}]
        [--json] [--write-docs]

`--push` picks the push strategy: the configuration's default, `release` (`push_lever`: let
go, then drive), `hold` (`push_hold`: the hand kept on the handle while the base drives), or
`both`: every episode run by each, paired (same door, start and seed), in the same run.

Writes docs/robustness.md (table and a success-vs-noise plot, docs/robustness.png). With
--json the last line of stdout is one JSON object with success_clean, success_sigma3,
success_sigma5, success_bias4, locked_detected, locked_max_torque_Nm, median_hand_force_N, n
(of the default strategy's episodes, or of `--push`'s), and with `--push both` also `by_push`
(release and hold -> level -> success rate, and their clean optimal -> past medians).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

from dooropen import DoorSpec, open_door

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _docs import stamp

ROOT = Path(__file__).resolve().parents[1]
STARTS = ((-1.8, 0.3, 0.0), (-2.0, -0.4, 0.5), (-2.2, 0.6, -0.4), (-1.6, 0.0, 1.2))
LEVELS = {
    "clean": {"noise": (0.0, 0.0)},
    "sigma3": {"noise": (0.03, 0.087)},
    "sigma5": {"noise": (0.05, 0.14)},
    "bias4": {"bias": 0.04},
    "locked": {"locked": True},
}


#: `--push` -> `open_door(hold_handle=...)` (None: the configuration's default).
PUSH = {"default": None, "release": False, "hold": True}


def episode(level: str, i: int, push: str = "default") -> dict[str, object]:
    """One episode of a level (the i-th: door side, profile, start and seed follow from i),
    with the push strategy `push` (a `PUSH` key)."""
    cfg = LEVELS[level]
    hinge = "right" if i % 2 == 0 else "left"
    profile = "fast" if (i // 2) % 2 == 0 else "thesis"
    x, y, yaw = STARTS[(i // 4) % len(STARTS)]
    start = (x, y, yaw) if hinge == "right" else (x, -y, -yaw)
    seed = 1000 * list(LEVELS).index(level) + i
    kw: dict[str, object] = {}
    if "noise" in cfg:
        kw["noise"] = cfg["noise"]
    if "bias" in cfg:  # a random direction in `doors` (x into the door, y along it, z up)
        d = np.random.default_rng(seed).normal(size=3)
        kw["handle_bias"] = tuple(float(v) for v in cfg["bias"] * d / np.linalg.norm(d))  # type: ignore[operator]
    door = DoorSpec(hinge=hinge, latch="locked" if cfg.get("locked") else "latched")
    if cfg.get("locked"):
        kw["described_latch"] = "latched"
    r = open_door(door, start=start, profile=profile, seed=seed, hold_handle=PUSH[push], **kw)  # type: ignore[arg-type]
    turning = [s for s in r.states if s["name"] == "turning_handle"]
    decided = (turning[-1]["t_end_s"] - turning[-1]["t_start_s"]) if turning else math.inf
    return {
        "level": level,
        "i": i,
        "push": push,
        "strategy": r.strategy,
        "hinge": hinge,
        "profile": profile,
        "seed": seed,
        "status": r.status,
        "reason": r.reason,
        "retries": r.retries,
        "observations": r.observations,
        "max_hand_force_N": r.max_hand_force_N,
        "max_handle_torque_Nm": r.max_handle_torque_Nm,
        "time_from_optimal_s": r.time_from_optimal_s,
        "locked_decided_s": decided,
        "wall_time_s": r.wall_time_s,
        "bias": kw.get("handle_bias"),
    }


def _default_holds() -> bool:
    """Whether the configuration's default push strategy keeps the hand on the handle."""
    from dooropen import OpenerConfig

    return OpenerConfig().hold_handle


def _rates(rows: list[dict[str, object]]) -> dict[str, object]:
    """Success per level and the clean optimal -> past medians of some episodes."""
    s = summarise(rows)
    return {k: s[k] for k in s if k.startswith(("success_", "locked_detected", "clean_optimal"))}


def _ok(e: dict[str, object]) -> bool:
    if e["level"] == "locked":
        return e["status"] == "FAILURE" and "locked" in str(e["reason"])
    return e["status"] == "SUCCESS"


def summarise(rows: list[dict[str, object]]) -> dict[str, object]:
    rate = {
        lv: float(np.mean([_ok(e) for e in rows if e["level"] == lv] or [math.nan]))
        for lv in LEVELS
    }
    locked = [e for e in rows if e["level"] == "locked"]
    ok = [e for e in rows if e["status"] == "SUCCESS"]
    forces = [float(e["max_hand_force_N"]) for e in ok]  # type: ignore[arg-type]
    torques = [float(e["max_handle_torque_Nm"]) for e in ok]  # type: ignore[arg-type]
    return {
        "success_clean": rate["clean"],
        "success_sigma3": rate["sigma3"],
        "success_sigma5": rate["sigma5"],
        "success_bias4": rate["bias4"],
        "locked_detected": rate["locked"],
        "locked_max_torque_Nm": max(
            (float(e["max_handle_torque_Nm"]) for e in locked), default=math.nan
        ),  # type: ignore[arg-type]
        "locked_decided_max_s": max(
            (float(e["locked_decided_s"]) for e in locked), default=math.nan
        ),  # type: ignore[arg-type]
        "median_hand_force_N": statistics.median(forces) if forces else math.nan,
        "max_hand_force_N": max(forces, default=math.nan),
        "median_handle_torque_success_Nm": statistics.median(torques) if torques else math.nan,
        "max_handle_torque_success_Nm": max(torques, default=math.nan),
        "clean_optimal_s": {
            p: statistics.median(
                [
                    float(e["time_from_optimal_s"])  # type: ignore[arg-type]
                    for e in rows
                    if e["level"] == "clean"
                    and e["profile"] == p
                    and e["time_from_optimal_s"] is not None
                ]
                or [math.nan]
            )
            for p in ("thesis", "fast")
        },
        "n": len(rows),
        "n_per_level": len(rows) // len(LEVELS),
    }


def write_docs(summary: dict[str, object], rows: list[dict[str, object]]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sig = [("clean", 0.0), ("sigma3", 3.0), ("sigma5", 5.0)]
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.plot([s for _, s in sig], [100 * float(summary[f"success_{k}"]) for k, _ in sig], "o-")  # type: ignore[arg-type]
    ax.axhline(95, ls=":", c="g", lw=1)
    ax.axhline(80, ls=":", c="orange", lw=1)
    ax.set_xlabel("perception σ at 2 m [cm] (angle σ 0, 0.087, 0.14 rad)")
    ax.set_ylabel("success [%]")
    ax.set_ylim(0, 105)
    ax.set_title(f"success vs perception noise ({summary['n_per_level']} episodes per level)")
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "robustness.png", dpi=110)
    fails = [e for e in rows if not _ok(e)]

    def count(lv: str) -> str:
        es = [e for e in rows if e["level"] == lv]
        k = sum(_ok(e) for e in es)
        return f"{100 * k / max(len(es), 1):.0f} % ({k} of {len(es)})"

    def f(key: str) -> str:
        return f"{float(summary[key]):.1f}"  # type: ignore[arg-type]

    opt = summary["clean_optimal_s"]
    lines = [
        "# Robustness: perception error, handle bias, locked doors",
        "",
        f"{summary['machine']}",
        "",
        "Written by `benchmarks/robustness.py --write-docs` (issue 9). Each level runs the default",
        "door and its mirror, `fast` and `thesis` alternating, from four start poses, one seed per",
        "episode. Perception: the head-camera detector (σ grows with distance, σ(d) = σ₂ₘ·(0.25 +",
        "0.75·d/2 m)); the machine looks again at the staging and the optimal pose.",
        f"{summary['workers']} workers, load average {summary['load_average']:.1f} at the end,",
        f"{summary['wall_s'] / 60:.0f} min wall.",
        "",
        "| level | target | measured |",
        "|---|---|---|",
        f"| clean (σ 0) | 100 % | {count('clean')} |",
        f"| σ 3 cm / 0.087 rad | ≥ 95 % | {count('sigma3')} |",
        f"| σ 5 cm / 0.14 rad | ≥ 80 % | {count('sigma5')} |",
        f"| 4 cm handle bias, random direction | ≥ 95 % | {count('bias4')} |",
        f"| locked, described latched: FAILURE `locked` | 100 % | {count('locked')} |",
        f"| locked: largest true handle torque | ≤ 5 N·m | {float(summary['locked_max_torque_Nm']):.2f} N·m |",  # type: ignore[arg-type]
        f"| locked: decided after turning starts | ≤ 5 s | {float(summary['locked_decided_max_s']):.2f} s |",  # type: ignore[arg-type]
        f"| largest wrist force while turning and pushing, median | ≤ 40 N | {f('median_hand_force_N')} N "
        f"(largest {f('max_hand_force_N')} N) |",
        f"| true handle torque in successes, median (largest) | — | "
        f"{f('median_handle_torque_success_Nm')} N·m ({f('max_handle_torque_success_Nm')} N·m) |",
        "| clean: optimal pose → 0.5 m past, median | ≤ 16 s thesis, ≤ 9 s fast | "
        f"{opt['thesis']:.1f} s thesis, {opt['fast']:.1f} s fast |",  # type: ignore[index]
        "",
        f"{summary['n']} episodes in all"
        + (f" of the default push strategy (`{summary['push']}`)" if "by_push" in summary else "")
        + ". ![success vs noise](robustness.png)",
        "",
        *_by_push_lines(summary),
        "## What the robot feels, and how it was tuned",
        "",
        "Only robot-side senses (MuJoCo sensors, seeded noise): joint efforts, the fingertip pads'",
        "touch sensors and the wrist force/torque sensor; the ground truth above is the judge's.",
        "",
        "* **Grasp** (`opener/touch.py`): the fingers close gently (20 N; fast to a 5 cm gap, then",
        "  the gap at 0.12 m/s), the hand follows the wrist's force across the fingers (600 N·s/m,",
        "  at most 3 cm / 0.5 s, until below 2.5 N) so the bar sits centred and the lever is not",
        "  pressed into its rest stop, then the 60 N squeeze. Regrasps feel for the bar: a guarded",
        "  approach (3 cm/s, 5 N), a vertical search, the pads for depth, and a slide along the bar",
        "  (8 N, 5 cm/s) to its free end, taking it 4.5 cm in (the frames are as wrong along the",
        "  bar as across it; a grip on its last centimetre lost the lever as it turned).",
        "* **Turn** (`opener/turn.py`): a compliant arc about the handle's axis (stiff 3000 N/m",
        "  along, 150 radial, 300 axial), the axis fitted to the hand's path after 0.25 rad;",
        "  locked when the lever resists 3.5 N·m before min(0.6 × unlatch angle, 30°).",
        "* **Push** (`opener/push_feel.py`): the planner checks the arc about the described hinge",
        "  (how far before the jamb); the hand pushes along it compliantly (4000 N/m along, 150",
        "  across). The unlatch is felt as the door giving way (6 mm of travel); 45 N along the arc",
        "  with less travel is `still latched`. The hinge is estimated from the hand's path",
        "  (`estimation/hinge.py`: the path's direction with the described radius, moved toward",
        "  the circle by how well its sagitta is known against a grip that slides 3 mm along the",
        "  bar: past about a radian) and the rest of the arc turns about it.",
        "* **Release**: the lever is turned back to 0.15 rad short of its rest and let go; its",
        "  spring does the rest (turned all the way about an axis known to millimetres, the hand",
        "  pressed it into its rest stop).",
        "",
        "## What failed",
        "",
    ]
    lines += [
        f"- {e['level']} #{e['i']} ({e['hinge']}, {e['profile']}): {e['status']} {e['reason']}"
        for e in fails
    ] or ["- nothing"]
    (ROOT / "docs" / "robustness.md").write_text("\n".join(lines) + "\n")


def _by_push_lines(summary: dict[str, object]) -> list[str]:
    """With `--push both`: each push strategy on the same doors, starts and seeds."""
    by = summary.get("by_push")
    if not isinstance(by, dict):
        return []
    lines = [
        "Each push strategy on the same doors, start poses and seeds, in this run (`--push both`):",
        "",
        "| strategy | clean | σ 3 cm | σ 5 cm | 4 cm bias | locked | clean optimal → past (thesis / fast) |",
        "|---|---|---|---|---|---|---|",
    ]
    for p, r in by.items():
        opt = r.get("clean_optimal_s") or {}
        lines.append(
            f"| {p} | "
            + " | ".join(
                f"{100 * r[k]:.1f} %"
                for k in (
                    "success_clean",
                    "success_sigma3",
                    "success_sigma5",
                    "success_bias4",
                    "locked_detected",
                )
            )
            + f" | {opt.get('thesis', float('nan')):.1f} / {opt.get('fast', float('nan')):.1f} s |"
        )
    return [*lines, ""]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=40, help="episodes per level")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--levels", default=",".join(LEVELS))
    ap.add_argument("--push", choices=(*PUSH, "both"), default="default")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--write-docs", action="store_true")
    args = ap.parse_args()
    bad = [lv for lv in args.levels.split(",") if lv not in LEVELS]
    if bad:
        ap.error(f"unknown levels {bad}; available: {list(LEVELS)}")
    pushes = ("release", "hold") if args.push == "both" else (args.push,)
    jobs = [(lv, i, p) for lv in args.levels.split(",") for i in range(args.n) for p in pushes]
    rows: list[dict[str, object]] = []
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        for row in pool.map(episode, *zip(*jobs, strict=True)):
            rows.append(row)
            print(json.dumps(row), file=sys.stderr, flush=True)
    # The headline figures: the default strategy's episodes (or the one `--push` asked for).
    main_push = "default" if args.push == "default" else pushes[0]
    if args.push == "both":
        main_push = "hold" if PUSH["hold"] == _default_holds() else "release"
    summary = summarise([r for r in rows if r["push"] == main_push])
    summary["push"] = main_push
    if args.push == "both":
        summary["by_push"] = {p: _rates([r for r in rows if r["push"] == p]) for p in pushes}
    summary["machine"] = stamp()
    summary["workers"] = args.workers
    summary["load_average"] = os.getloadavg()[0]
    summary["wall_s"] = time.perf_counter() - t0
    out = ROOT / "out"
    out.mkdir(exist_ok=True)
    (out / "robustness_rows.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    if args.write_docs:
        write_docs(summary, [r for r in rows if r["push"] == main_push])
    if args.json:
        print(json.dumps(summary))
    else:
        print(summary)


if __name__ == "__main__":
    main()
