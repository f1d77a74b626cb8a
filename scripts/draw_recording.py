#!/usr/bin/env python
"""Draw what a Rerun recording of an episode holds, read back from the ``.rrd`` file.

    python scripts/draw_recording.py [--rrd ep.rrd] [--out docs/recording.png]

Without --rrd it records the README's quick-start episode first (`open --record`). The picture
is made from the file alone (``rerun.chunk.RrdReader``): the bodies' positions from above at a
few instants with the executed base and gripper paths, the wrist and contact forces with the
states as bands, one arm joint planned against executed, and the recording's entity tree. The
Rerun viewer (``rerun ep.rrd``) shows the same entities in 3D on the ``sim_time`` timeline.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np


def read(path: Path) -> dict[str, dict[str, list]]:
    """Entity path -> {"t": [s], column: [values]} of every chunk on the sim_time timeline."""
    import rerun.chunk as rrc

    out: dict[str, dict[str, list]] = defaultdict(lambda: defaultdict(list))
    for ch in rrc.RrdReader(path).stream():
        b = ch.to_record_batch()
        names = b.schema.names
        e = out[ch.entity_path]
        if "sim_time" in names:
            e["t"] += [v.value / 1e9 for v in b.column("sim_time")]
        for n in names:
            if ":" in n:
                e[n] += b.column(n).to_pylist()
        e["rows"].append(b.num_rows)
    return out


def draw(rec: dict[str, dict[str, list]], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig = plt.figure(figsize=(13, 7.5))
    ax = fig.add_subplot(2, 2, 1)
    bodies = [p for p in rec if p.startswith("/world/bodies/") and p.count("/") == 3]
    t_all = np.array(rec["/world/bodies/base_footprint"]["t"])
    picks = np.linspace(0, len(t_all) - 1, 6).astype(int)
    cmap = plt.cm.viridis
    for k, i in enumerate(picks):
        pts = []
        for b in bodies:
            tr = rec[b].get("Transform3D:translation", [])
            if len(tr) > i and tr[i]:
                pts.append(tr[i][0])
        p = np.array(pts)
        ax.scatter(p[:, 0], p[:, 1], s=4, color=cmap(k / 5), label=f"bodies at {t_all[i]:.1f} s")
    for name, style in (("base", "b-"), ("left_gripper", "g-"), ("right_gripper", "m-")):
        strips = rec.get(f"/world/paths/{name}", {}).get("LineStrips3D:strips", [])
        if strips and strips[-1]:
            xy = np.array(strips[-1][0])
            ax.plot(xy[:, 0], xy[:, 1], style, lw=1, label=f"world/paths/{name}")
    ax.set_aspect("equal")
    ax.set_title("world/bodies/* from above, world/paths/*", fontsize=9)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=6, loc="lower left")

    states = rec.get("/log/states", {})
    texts = [s[0] for s in states.get("TextLog:text", [])]
    bands = list(zip(states.get("t", []), texts, strict=True))
    ax2 = fig.add_subplot(2, 2, 2)
    colors = plt.cm.tab20(np.linspace(0, 1, 20))
    t_end = float(t_all[-1])
    for k, (t0, name) in enumerate(bands):
        t1 = bands[k + 1][0] if k + 1 < len(bands) else t_end
        ax2.axvspan(t0, t1, color=colors[k % 20], alpha=0.25, lw=0)
        if t1 - t0 > 0.03 * t_end:
            ax2.text(
                (t0 + t1) / 2,
                0.98,
                name,
                rotation=90,
                fontsize=6,
                ha="center",
                va="top",
                transform=ax2.get_xaxis_transform(),
            )
    for p in sorted(rec):
        if p.startswith("/forces/"):
            vals = [v[0] if v else np.nan for v in rec[p].get("Scalars:scalars", [])]
            if vals and np.nanmax(vals) > 0:
                ax2.plot(rec[p]["t"], vals, lw=1, label=p[1:])
    ax2.set_title("forces/* [N] and log/states", fontsize=9)
    ax2.set_xlabel("sim_time [s]")
    ax2.legend(fontsize=6, loc="center right")

    ax3 = fig.add_subplot(2, 2, 4)
    # the joints planned most often: the working arm's
    joints = sorted((p for p in rec if p.endswith("/planned")), key=lambda p: -len(rec[p]["t"]))
    shown = 0
    for p in joints:
        plan = rec[p]
        if len(plan.get("t", [])) < 5 or shown >= 3:
            continue
        exe = rec.get(p.replace("/planned", "/executed"), {})
        name = p.split("/")[2]
        ax3.plot(
            plan["t"], [v[0] for v in plan["Scalars:scalars"]], ".", ms=2, label=f"{name} planned"
        )
        if exe:
            ax3.plot(
                exe["t"],
                [v[0] for v in exe["Scalars:scalars"]],
                "-",
                lw=1,
                label=f"{name} executed",
            )
        shown += 1
    ax3.set_title("joints/*/planned against joints/*/executed [rad]", fontsize=9)
    ax3.set_xlabel("sim_time [s]")
    ax3.legend(fontsize=6)

    ax4 = fig.add_subplot(2, 2, 3)
    ax4.axis("off")
    groups: dict[str, int] = defaultdict(int)
    for p in rec:
        parts = p.strip("/").split("/")
        key = "/".join(parts[:2]) if parts[0] in ("world", "forces", "log") else parts[0]
        if not (parts[0] == "world" and "geom_" in p):
            groups[key] += 1
    geoms = sum(1 for p in rec if "/geom_" in p)
    lines = [f"{k}/…  {n} entit{'y' if n == 1 else 'ies'}" for k, n in sorted(groups.items())]
    lines.append(f"world/bodies/*/geom_*  {geoms} static shapes")
    rows = sum(sum(e["rows"]) for e in rec.values())
    ax4.text(
        0,
        1,
        "entity tree (timeline sim_time)\n\n" + "\n".join(lines) + f"\n\n{rows} rows",
        va="top",
        family="monospace",
        fontsize=8,
    )
    fig.suptitle(
        "What a Rerun recording of an episode holds, read back from the .rrd "
        "(scripts/draw_recording.py; `rerun ep.rrd` opens it)",
        fontsize=10,
    )
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=100)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rrd", type=Path)
    ap.add_argument("--out", type=Path, default=Path("docs/recording.png"))
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = args.rrd
        if path is None:
            from dooropen import DoorSpec, open_door

            path = Path(tmp) / "ep.rrd"
            door = DoorSpec(width=0.8, hinge="left", opening="push")
            r = open_door(door, start=(-2.0, 0.5, 3.1), profile="fast", record=path)
            print(r.status, r.reason)
        draw(read(path), args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
