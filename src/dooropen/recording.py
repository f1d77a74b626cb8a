"""Faces: the plot of an episode (and its video, from `dooropen.video`); needs the `viz` extra
(imageio, matplotlib)."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from dooropen.door import DoorSpec
from dooropen.video import VideoRecorder

if TYPE_CHECKING:
    from dooropen.results import EpisodeResult, Trace

__all__ = ["VideoRecorder", "plot_episode"]

log = logging.getLogger(__name__)


def _leaf_line(door: DoorSpec, angle: float) -> np.ndarray:
    g = door.geometry
    T = g.T_doorway_leaf(angle)
    x = g.leaf_x[0]
    ends = [np.array([x, g.leaf_y[0], 0.0]), np.array([x, g.leaf_y[1], 0.0])]
    return np.array([T.act(p)[:2] for p in ends])


def plot_episode(trace: Trace, door: DoorSpec, result: EpisodeResult, path: Path) -> None:
    """Plot the episode: base path from above with the door's swing; door and handle angles,
    base speed over time, with the states as bands."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = np.array(trace.t)
    base = np.array(trace.base)
    fig = plt.figure(figsize=(12, 6.5))
    ax = fig.add_subplot(1, 2, 1)
    hw, tw = door.width / 2, door.wall_thickness / 2
    for y0, y1 in ((hw, 2.0), (-2.0, -hw)):
        ax.fill_between([-tw, tw], [y0, y0], [y1, y1], color="0.6")
    door_t = np.array(trace.door)
    for k in np.linspace(0, len(door_t) - 1, 8).astype(int):
        line = _leaf_line(door, float(door_t[k]))
        ax.plot(line[:, 0], line[:, 1], color=plt.cm.copper(k / max(1, len(door_t) - 1)), lw=2)
    ax.plot(base[:, 0], base[:, 1], "b-", lw=1.5, label="base_footprint (true)")
    step = max(1, len(base) // 15)
    ax.quiver(
        base[::step, 0],
        base[::step, 1],
        np.cos(base[::step, 2]),
        np.sin(base[::step, 2]),
        scale=25,
        width=0.004,
        color="b",
    )
    ax.axvline(0.5, color="g", ls="--", lw=1, label="0.5 m past the doorway")
    ax.set_aspect("equal")
    ax.set_xlim(min(-2.7, base[:, 0].min() - 0.3), 1.3)
    ax.set_ylim(-1.6, 1.6)
    ax.set_xlabel("x [m] (doorway frame)")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{result.status}: {door.hinge} hinge, {door.opening}, {door.width:.2f} m")
    ax.legend(loc="lower left", fontsize=8)

    bands = [*trace.states, ("end", float(t[-1]) if len(t) else 0.0)]
    colors = plt.cm.tab20(np.linspace(0, 1, 20))
    axes = [fig.add_subplot(3, 2, 2), fig.add_subplot(3, 2, 4), fig.add_subplot(3, 2, 6)]
    series = (
        (trace.door, "door angle [rad]"),
        (trace.handle, "handle angle [rad]"),
        (trace.speed, "base speed [m/s]"),
    )
    for ax2, (y, label) in zip(axes, series, strict=True):
        for i in range(len(bands) - 1):
            ax2.axvspan(bands[i][1], bands[i + 1][1], color=colors[i % 20], alpha=0.25, lw=0)
        ax2.plot(t, y, "k-", lw=1.2)
        ax2.set_ylabel(label, fontsize=8)
        ax2.grid(alpha=0.3)
    axes[1].axhline(door.unlatch_angle, color="r", ls=":", lw=1)
    for i in range(len(bands) - 1):
        mid = 0.5 * (bands[i][1] + bands[i + 1][1])
        if bands[i + 1][1] - bands[i][1] > 0.02 * max(1.0, float(t[-1]) if len(t) else 1.0):
            axes[0].text(
                mid,
                max(trace.door or [0]) * 1.05 + 0.02,
                bands[i][0].replace("_", " "),
                fontsize=6,
                ha="center",
                va="bottom",
                rotation=90,
            )
    axes[2].set_xlabel("simulation time [s]")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
