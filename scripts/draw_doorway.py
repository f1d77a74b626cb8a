#!/usr/bin/env python3
"""Draw docs/doorway.png: the doorway frame and what "hinge left/right" means, from above.

Two push doors, `hinge="right"` (the default, the thesis' door) and `hinge="left"`, drawn from
`DoorSpec.geometry` (the same numbers the scene is built from): the wall, the closed leaf and
its swing, the handle, the `doors` frame at the hinge, the doorway frame's axes at its origin,
and the PR2's base at the default start pose, looking through the doorway.

Usage:
    python scripts/draw_doorway.py [--out docs/doorway.png]
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Any

import numpy as np

from dooropen import DoorSpec

START = (-1.8, 0.3, 0.0)  # the default start pose of open_door and the CLI
BASE_HALF = 0.335  # half the PR2 base's width [m]


def draw(ax: Any, door: DoorSpec) -> None:
    import matplotlib.patches as mpatches

    g = door.geometry
    hw, tw = door.width / 2, door.wall_thickness / 2
    for y0, y1 in ((hw, 1.6), (-1.6, -hw)):
        ax.fill_between([-tw, tw], [y0, y0], [y1, y1], color="0.6", lw=0)
    hinge = g.hinge_pos[:2]
    leaf_end = hinge + np.array([0.0, g.sy * g.leaf_width])
    ax.plot(*np.column_stack([hinge, leaf_end]), color="saddlebrown", lw=4)
    # The swing: the leaf's free edge opens away from the robot (push).
    a0 = math.atan2(leaf_end[1] - hinge[1], leaf_end[0] - hinge[0])
    sweep = np.linspace(0, math.pi / 2, 30) * (-g.sx * g.sy)
    arc = hinge[:, None] + g.leaf_width * np.array([np.cos(a0 + sweep), np.sin(a0 + sweep)])
    ax.plot(arc[0], arc[1], ls=":", color="saddlebrown", lw=1)
    handle = hinge + g.handle_pos[:2]
    ax.plot(*handle, "o", color="k", ms=6)
    ax.annotate("handle", handle, xytext=(-48, -4), textcoords="offset points", fontsize=8)
    ax.plot(*hinge, "s", color="saddlebrown", ms=6)
    ax.annotate(
        "hinge (doors)", hinge, xytext=(6, -12 * g.sy), textcoords="offset points", fontsize=8
    )
    # The doorway frame.
    for v, c, name in (((0.5, 0.0), "tab:red", "x"), ((0.0, 0.5), "tab:green", "y")):
        ax.annotate(
            "", xy=v, xytext=(0, 0), arrowprops={"arrowstyle": "->", "color": c, "lw": 2}, zorder=5
        )
        ax.text(v[0] + 0.08, v[1] + 0.08, name, color=c, fontsize=10, ha="center", va="center")
    ax.text(0.12, -0.3, "doorway frame\n(origin)", fontsize=7)
    # The robot at the start pose, looking along +x.
    x, y, yaw = START
    ax.add_patch(
        mpatches.Rectangle(
            (x - BASE_HALF, y - BASE_HALF), 2 * BASE_HALF, 2 * BASE_HALF, fill=False, color="b"
        )
    )
    ax.annotate(
        "",
        xy=(x + 0.45 * math.cos(yaw), y + 0.45 * math.sin(yaw)),
        xytext=(x, y),
        arrowprops={"arrowstyle": "->", "color": "b", "lw": 1.5},
    )
    ax.text(x, y - BASE_HALF - 0.12, f"PR2 at start {START}", color="b", fontsize=7, ha="center")
    ax.text(-1.0, -1.45, "robot's side: x < −0.45 m", fontsize=7, ha="center")
    ax.set_xlim(-2.4, 1.3)
    ax.set_ylim(-1.6, 1.6)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    side = "left" if door.hinge == "right" else "right"
    ax.set_title(f'hinge="{door.hinge}": handle on the {side}', fontsize=10)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path(__file__).parents[1] / "docs" / "doorway.png")
    args = ap.parse_args(argv)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 4))
    for ax, hinge in zip(axes, ("right", "left"), strict=True):
        draw(ax, DoorSpec(hinge=hinge))
    fig.suptitle(
        "From above, push doors; the robot looks along +x through the doorway", fontsize=10
    )
    fig.tight_layout()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out, dpi=90)
    plt.close(fig)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
