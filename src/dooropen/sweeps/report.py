"""A sweep's summary (success overall and by parameter, times) and its plots."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["param_value", "plot_sweep", "summarize"]

_BINS = 5  # bins of a numeric parameter that takes many values


def param_value(record: dict[str, Any], name: str) -> Any:
    """The value an episode had for a sweep parameter (door fields fall back to the default)."""
    spec = record["spec"]
    if name in spec["door"]:
        return spec["door"][name]
    if name == "start":
        return list(spec["start"])
    if name in ("start_x", "start_y", "start_yaw"):
        return spec["start"][("start_x", "start_y", "start_yaw").index(name)]
    if name in spec:
        return spec[name]
    from dataclasses import fields

    from dooropen.door import DoorSpec

    return {f.name: f.default for f in fields(DoorSpec)}[name]


def _ok(record: dict[str, Any]) -> bool:
    return record["result"] is not None and record["result"]["status"] == "SUCCESS"


def _groups(records: Sequence[dict[str, Any]], name: str) -> list[tuple[str, list[bool]]]:
    """(label, successes) per value of a parameter; numeric values with many levels binned."""
    vals = [param_value(r, name) for r in records]
    numeric = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in vals)
    if numeric and len(set(vals)) > _BINS:
        edges = np.linspace(min(vals), max(vals), _BINS + 1)
        idx = np.clip(np.searchsorted(edges, vals, side="right") - 1, 0, _BINS - 1)
        labels = [f"{edges[k]:.3g}–{edges[k + 1]:.3g}" for k in range(_BINS)]
        oks = [_ok(r) for r in records]
        out = [
            (labels[k], [ok for ok, i in zip(oks, idx, strict=True) if i == k])
            for k in range(_BINS)
        ]
        return [(lab, g) for lab, g in out if g]
    keys: dict[str, list[bool]] = {}
    for r, v in zip(records, vals, strict=True):
        keys.setdefault(str(v), []).append(_ok(r))
    return list(keys.items())


def _median(xs: list[float | None]) -> float | None:
    ys = [x for x in xs if x is not None]
    return statistics.median(ys) if ys else None


def summarize(
    records: Sequence[dict[str, Any]],
    varied: Sequence[str],
    wall_s: float,
    engine: str,
    workers: int,
) -> dict[str, Any]:
    """The sweep's summary (JSON-ready).

    Args:
        records: The episodes' records, by index.
        varied: The parameters that took several values.
        wall_s: Wall time of the whole sweep [s].
        engine: `pool` or `ray`.
        workers: Episodes at a time.
    """
    res = [r["result"] for r in records if r["result"] is not None]
    n_ok = sum(_ok(r) for r in records)
    return {
        "n": len(records),
        "successes": n_ok,
        "success_rate": n_ok / len(records) if records else 0.0,
        "errors": sum(r["error"] is not None for r in records),
        "by_parameter": {
            name: {lab: {"n": len(g), "successes": sum(g)} for lab, g in _groups(records, name)}
            for name in varied
        },
        "median_sim_time_s": _median([r["sim_time_s"] for r in res]),
        "median_time_from_optimal_s": _median([r["time_from_optimal_s"] for r in res]),
        "max_frame_contact_N": max((r["max_frame_contact_N"] for r in res), default=None),
        "max_leaf_contact_N": max((r.get("max_leaf_contact_N", 0.0) for r in res), default=None),
        "wall_time_s": wall_s,
        "episodes_per_min": 60.0 * len(records) / wall_s if wall_s > 0 else None,
        "engine": engine,
        "workers": workers,
        "failures": [
            {
                "index": r["index"],
                "reason": r["error"] or r["result"]["reason"],
                "recording": r["recording"],
            }
            for r in records
            if not _ok(r)
        ],
    }


def plot_sweep(
    records: Sequence[dict[str, Any]], varied: Sequence[str], out_dir: Path
) -> list[Path]:
    """Write `success_by_parameter.png` and `time_histogram.png`; return their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out_dir.mkdir(parents=True, exist_ok=True)
    names = list(varied) or ["profile"]
    fig, axes = plt.subplots(1, len(names), figsize=(3.2 * len(names) + 1, 3.4), squeeze=False)
    for ax, name in zip(axes[0], names, strict=True):
        groups = _groups(records, name)
        labels = [lab for lab, _ in groups]
        rates = [100.0 * sum(oks) / len(oks) for _, oks in groups]
        ax.bar(range(len(groups)), rates, color="tab:green")
        for k, (_, oks) in enumerate(groups):
            ax.text(k, 2, f"{sum(oks)}/{len(oks)}", ha="center", fontsize=7)
        ax.set_xticks(range(len(groups)), labels, rotation=30, ha="right", fontsize=7)
        ax.set_ylim(0, 105)
        ax.set_title(name, fontsize=9)
    axes[0][0].set_ylabel("success [%]")
    fig.tight_layout()
    p1 = out_dir / "success_by_parameter.png"
    fig.savefig(p1, dpi=100)
    plt.close(fig)

    res = [r["result"] for r in records if r["result"] is not None]
    fig, ax = plt.subplots(figsize=(5.5, 3.4))
    series = (
        ([r["sim_time_s"] for r in res], "start → end of episode"),
        (
            [r["time_from_optimal_s"] for r in res if r["time_from_optimal_s"] is not None],
            "optimal pose → 0.5 m past",
        ),
    )
    for xs, label in series:
        if xs:
            ax.hist(xs, bins=min(20, max(3, len(xs))), alpha=0.6, label=label)
    ax.set_xlabel("simulation time [s]")
    ax.set_ylabel("episodes")
    ax.legend(fontsize=8)
    fig.tight_layout()
    p2 = out_dir / "time_histogram.png"
    fig.savefig(p2, dpi=100)
    plt.close(fig)
    return [p1, p2]
