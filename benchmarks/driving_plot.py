#!/usr/bin/env python3
"""Commanded vs achieved base path and speed profile of dooropen.driving, both profiles.

The scenario, from the start (-2.0, 0.0, 0.0) in the doorway frame (facing the wall), with the
door's frames published by the detector (no perception noise, exact odometry):

1. `drive_to_target` to a point given in the `doors` frame 2.0 m away behind the robot's left
   (far branch: face it, then drive forward);
2. `follow_arc`: a 90° clockwise arc of radius 0.8 m whose centre is given in `doors`, the base
   turning with the arc.

The commanded path is the straight line to the target and the reference arc; the achieved path
is the base's true pose (ground truth, read by this script only) after every physics step. The
speeds are every command the driver sent and the measured odometry velocity. It also measures
the accuracy of turns and drives (the cases of tests/test_driving.py). Writes docs/driving.png.

Usage:
    python benchmarks/driving_plot.py [--out docs/driving.png] [--json] [--write-docs]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend, OdometryNoise
from dooropen.detector import DoorDetector
from dooropen.driving import FAST, THESIS, BaseDriver, DriveProfile, arc_path
from dooropen.frames import FrameTree, planar_se3

START = (-2.0, 0.0, 0.0)
TARGET = (-3.2, 1.6)  # doorway frame [m]: 2.0 m from the start, 127° to the left
RADIUS = 0.8


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class Recorder:
    """Every command sent and the true pose and measured speed after every physics step."""

    def __init__(self, b: MuJoCoBackend) -> None:
        self.cmd: list[tuple[float, float, float]] = []  # (t, |v|, |wz|)
        self.meas: list[tuple[float, float, float, float, float, float]] = []  # t, |v|, |wz|, pose
        send = b.set_base_velocity

        def recording(vx: float, vy: float, wz: float) -> None:
            self.cmd.append((b.time, math.hypot(vx, vy), abs(wz)))
            send(vx, vy, wz)

        b.set_base_velocity = recording  # type: ignore[method-assign]
        b.add_step_hook(after=self._after)

    def _after(self, b: MuJoCoBackend) -> None:
        o = b.odometry()
        self.meas.append((b.time, o.speed, abs(o.wz), *b.ground_truth.base_pose()))


def scenario(p: DriveProfile) -> dict[str, Any]:
    """Run the scenario with profile `p`; the paths, speeds and figures."""
    b = MuJoCoBackend(start=START)
    d = BaseDriver(b, FrameTree(), p)
    DoorDetector(b, b.door_spec).detect(d.tree)
    rec = Recorder(b)
    hinge = DoorSpec().geometry.hinge_pos
    target_doors = (TARGET[0] - hinge[0], TARGET[1] - hinge[1], 0.0)
    r1 = d.drive_to_target(target_doors, "doors")
    x1, y1, yaw1 = b.ground_truth.base_pose()
    t_arc = b.time
    # The arc's centre 0.8 m to the right of the planned arrival pose, given in `doors`.
    heading = math.atan2(TARGET[1] - START[1], TARGET[0] - START[0])
    center = np.array(TARGET) + RADIUS * np.array([math.sin(heading), -math.cos(heading)])
    r2 = d.follow_arc((*(center - hinge[:2]), 0.0), RADIUS, None, -math.pi / 2, frame="doors")
    x2, y2, yaw2 = b.ground_truth.base_pose()
    meas = np.array(rec.meas)
    on_arc = meas[:, 0] > t_arc
    radial = np.hypot(meas[on_arc, 3] - center[0], meas[on_arc, 4] - center[1]) - RADIUS
    # Deviation from the commanded path: from the line to the target, then from the arc.
    u = np.array(TARGET) - np.array(START[:2])
    u /= np.linalg.norm(u)
    rel = meas[:, 3:5] - np.array(START[:2])
    deviation = np.abs(rel[:, 0] * u[1] - rel[:, 1] * u[0])
    deviation[on_arc] = np.abs(radial)
    # The reference arc as the driver built it (from where the base stood, in the world).
    th0 = math.atan2(y1 - center[1], x1 - center[0])
    ref = arc_path(center, RADIUS, th0, -math.pi / 2, yaw1, p)
    ref_xy = np.array([ref.pose(t)[:2] for t in np.linspace(0, ref.duration, 200)])
    end = center + RADIUS * np.array([math.cos(th0 - math.pi / 2), math.sin(th0 - math.pi / 2)])
    return {
        "profile": p.name,
        "cmd": np.array(rec.cmd),
        "meas": meas,
        "deviation": deviation,
        "t_arc": t_arc,
        "line": np.array([START[:2], TARGET]),
        "arc": ref_xy,
        "figures": {
            "drive_to_target": {
                "reached": r1.reached,
                "duration_s": round(r1.duration, 2),
                "true_position_error_m": round(math.hypot(x1 - TARGET[0], y1 - TARGET[1]), 4),
                "true_heading_error_deg": round(math.degrees(abs(_wrap(yaw1 - heading))), 3),
                "max_speed_m_s": round(r1.max_speed, 4),
                "max_yaw_rate_rad_s": round(r1.max_yaw_rate, 4),
            },
            "follow_arc": {
                "reached": r2.reached,
                "duration_s": round(r2.duration, 2),
                "max_true_radial_error_m": round(float(np.abs(radial).max()), 4),
                "true_end_error_m": round(math.hypot(x2 - end[0], y2 - end[1]), 4),
                "true_heading_change_deg": round(math.degrees(_wrap(yaw2 - yaw1)), 2),
                "max_speed_m_s": round(r2.max_speed, 4),
            },
            "max_measured_speed_m_s": round(float(meas[:, 1].max()), 4),
            "max_measured_yaw_rate_rad_s": round(float(meas[:, 2].max()), 4),
        },
    }


def accuracy(p: DriveProfile) -> dict[str, Any]:
    """True final errors of the tests' turns and drives (no noise)."""
    out: dict[str, Any] = {}
    for deg in (90, -90, 180, -180):
        b = MuJoCoBackend(start=(-2.0, 0.0, 0.3))
        r = BaseDriver(b, FrameTree(), p).turn(math.radians(deg))
        err = _wrap(b.ground_truth.base_pose()[2] - 0.3 - math.radians(deg))
        out[f"turn {deg:+d}°"] = (round(math.degrees(abs(err)), 3), "deg", round(r.duration, 2))
    s = 0.7 / math.sqrt(2)
    for name, (dx, dy) in {
        "1 m forward": (1.0, 0.0),
        "0.5 m sideways": (0.0, 0.5),
        "0.7 m diagonal": (s, -s),
    }.items():
        start = (-2.0, 0.0, math.pi)
        b = MuJoCoBackend(start=start)
        r = BaseDriver(b, FrameTree(), p).drive(dx, dy)
        x, y, _ = b.ground_truth.base_pose()
        q = planar_se3(*start).actInv(np.array([x, y, 0.0]))
        err = math.hypot(q[0] - dx, q[1] - dy)
        out[f"drive {name}"] = (round(1000 * err, 2), "mm", round(r.duration, 2))
    return out


def noise_and_wall(seeds: range = range(5)) -> dict[str, Any]:
    """Thesis profile: true errors with the odometry noise model; a drive into the wall."""
    out: dict[str, Any] = {}
    for seed in seeds:
        start = (-2.0, 0.0, math.pi)
        b = MuJoCoBackend(start=start, odometry_noise=OdometryNoise(0.01, 0.05, seed))
        d = BaseDriver(b, FrameTree(), THESIS)
        d.drive(1.0, 0.0)
        x, y, yaw0 = b.ground_truth.base_pose()
        q = planar_se3(*start).actInv(np.array([x, y, 0.0]))
        d.turn(math.pi / 2)
        turned = _wrap(b.ground_truth.base_pose()[2] - yaw0)
        out[f"noise seed {seed}"] = {
            "drive_1m_true_error_mm": round(1000 * math.hypot(q[0] - 1.0, q[1]), 1),
            "turn_90_true_error_deg": round(math.degrees(abs(turned - math.pi / 2)), 3),
        }
    for stall in (THESIS.stall_time, math.inf):
        b = MuJoCoBackend(start=(-1.0, 1.5, 0.0))
        p = dataclasses.replace(THESIS, stall_time=stall)
        r = BaseDriver(b, FrameTree(), p).drive(1.5, 0.0, deadline=10.0)
        out[f"into the wall, stall_time={stall}"] = {
            "reason": r.reason,
            "duration_s": round(r.duration, 2),
            "position_error_m": round(r.position_error, 3),
        }
    return out


def plot(runs: list[dict[str, Any]], out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colors = {"thesis": "tab:blue", "fast": "tab:orange"}
    fig = plt.figure(figsize=(13, 7.5))
    grid = fig.add_gridspec(1, 2)
    left = grid[0].subgridspec(2, 1, height_ratios=[2.2, 1], hspace=0.35)
    right = grid[1].subgridspec(2, 1)
    ax = fig.add_subplot(left[0])
    for run in runs:
        c = colors[run["profile"]]
        m = run["meas"]
        ax.plot(m[:, 3], m[:, 4], color=c, lw=2.0, label=f"{run['profile']}: achieved (true)")
        ax.plot(run["arc"][:, 0], run["arc"][:, 1], "--", color="k", lw=1.0)
    line = runs[0]["line"]
    ax.plot(line[:, 0], line[:, 1], "--", color="k", lw=1.0, label="commanded path")
    ax.plot(*START[:2], "ko")
    ax.annotate("start", START[:2], textcoords="offset points", xytext=(6, -12))
    ax.plot(*TARGET, "kx", ms=9)
    ax.annotate("target (in doors)", TARGET, textcoords="offset points", xytext=(8, -4))
    ax.axvspan(-0.05, 0.05, color="0.6", alpha=0.6, label="wall (x = 0)")
    ax.set_xlim(-4.0, 0.3)
    ax.set_ylim(-0.3, 3.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x in the doorway frame [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("drive_to_target (face, then forward), then a 90° arc, r = 0.8 m")
    ax.legend(loc="lower left", fontsize=8)
    dev = fig.add_subplot(left[1])
    for run in runs:
        c, m = colors[run["profile"]], run["meas"]
        dev.plot(m[:, 0], 1000 * run["deviation"], color=c, lw=1.2, label=run["profile"])
        dev.axvline(run["t_arc"], color=c, ls=":", lw=0.8)
    dev.set_xlabel("simulation time [s] (dotted: the arc starts)")
    dev.set_ylabel("deviation [mm]")
    dev.set_title("true deviation from the commanded path (line, then arc)", fontsize=10)
    dev.legend(fontsize=8)
    for k, run in enumerate(runs):
        c, m, cmd = colors[run["profile"]], run["meas"], run["cmd"]
        p = THESIS if run["profile"] == "thesis" else FAST
        a = fig.add_subplot(right[k])
        a.plot(m[:, 0], m[:, 1], color=c, lw=3.0, alpha=0.6, label="measured speed")
        a.plot(
            cmd[:, 0], cmd[:, 1], drawstyle="steps-post", color="k", lw=0.8, label="commanded speed"
        )
        a.axhline(p.max_lin, color=c, ls=":", lw=1.0, label=f"cap {p.max_lin} m/s")
        a.set_ylabel("planar speed [m/s]")
        a2 = a.twinx()
        a2.plot(
            cmd[:, 0],
            cmd[:, 2],
            drawstyle="steps-post",
            color="0.5",
            lw=0.8,
            ls="--",
            label="commanded |yaw rate|",
        )
        a2.plot(m[:, 0], m[:, 2], color="tab:green", lw=1.0, alpha=0.7, label="measured |yaw rate|")
        a2.set_ylabel("|yaw rate| [rad/s]")
        a2.set_ylim(0, 1.15 * max(THESIS.max_ang, FAST.max_ang))
        a.set_ylim(0, 1.15 * max(THESIS.max_lin, FAST.max_lin))
        a.set_title(f"{run['profile']} profile ({p.max_lin} m/s, {p.max_ang} rad/s)")
        if k == 1:
            a.set_xlabel("simulation time [s]")
        h1, l1 = a.get_legend_handles_labels()
        h2, l2 = a2.get_legend_handles_labels()
        a.legend(h1 + h2, l1 + l2, loc="upper right", fontsize=7, ncol=2)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)


def write_docs(figures: dict[str, Any], acc: dict[str, Any], other: dict[str, Any]) -> None:
    """Write the driving section of docs/benchmarks.md from this run."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _docs import replace_section, stamp

    t, f = figures["thesis"], figures["fast"]

    def both(get: Any) -> str:
        return f"{get(t, acc['thesis'])} | {get(f, acc['fast'])}"

    def case(names: tuple[str, ...]) -> Any:
        return lambda _fig, a: " / ".join(
            f"{a[n][0]}{' ' if a[n][1] == 'mm' else ''}{'°' if a[n][1] == 'deg' else a[n][1]}, {a[n][2]} s"
            for n in names
        )

    dt, arc = "drive_to_target", "follow_arc"
    noise = [v for k, v in other.items() if k.startswith("noise seed")]
    wall = {k.split("=")[1]: v for k, v in other.items() if k.startswith("into the wall")}
    rows = [
        ("turn +90° / −90°: true error, time", case(("turn +90°", "turn -90°"))),
        ("turn +180° / −180°: true error, time", case(("turn +180°", "turn -180°"))),
        ("drive 1 m forward: true error, time", case(("drive 1 m forward",))),
        ("drive 0.5 m sideways: true error, time", case(("drive 0.5 m sideways",))),
        ("drive 0.7 m diagonally: true error, time", case(("drive 0.7 m diagonal",))),
        (
            "`drive_to_target` 2.0 m at 127° (face, then forward): time / position / heading error",
            lambda g, _a: (
                f"{g[dt]['duration_s']} s / {1000 * g[dt]['true_position_error_m']:.1f} mm / {g[dt]['true_heading_error_deg']:.2f}°"
            ),
        ),
        (
            "90° arc, r = 0.8 m, turning with it: time / largest radial error / end error",
            lambda g, _a: (
                f"{g[arc]['duration_s']} s / {1000 * g[arc]['max_true_radial_error_m']:.1f} mm / {1000 * g[arc]['true_end_error_m']:.1f} mm"
            ),
        ),
        (
            "largest measured speed / yaw rate",
            lambda g, _a: (
                f"{g['max_measured_speed_m_s']:.4f} m/s / {g['max_measured_yaw_rate_rad_s']:.4f} rad/s"
            ),
        ),
    ]
    table = "\n".join(f"| {name} | {both(get)} |" for name, get in rows)
    drives = ", ".join(f"{n['drive_1m_true_error_mm']}" for n in noise)
    turns = ", ".join(f"{n['turn_90_true_error_deg']:.2f}" for n in noise)
    blocked = "; ".join(
        f"stall_time={k}: `{v['reason']}` after {v['duration_s']} s" for k, v in wall.items()
    )
    replace_section(
        "driving",
        f"""
## Base driving (benchmarks/driving_plot.py)

{stamp()}
MuJoCo backend, true errors from the ground truth, exact odometry unless said
(`python benchmarks/driving_plot.py --json --write-docs`, which also draws `docs/driving.png`);
details in [driving.md](driving.md).

| case | thesis ({THESIS.max_lin} m/s, {THESIS.max_ang} rad/s) | fast ({FAST.max_lin} m/s, {FAST.max_ang} rad/s) |
|---|---|---|
{table}

With the odometry noise model (`OdometryNoise(0.01, 0.05)`, thesis profile, seeds
0–{len(noise) - 1}): true error of a 1 m drive [mm] {drives};
of a 90° turn [°] {turns}.
Driving 1.5 m into the wall (deadline 10 s): {blocked}.
""",
    )


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path(__file__).parents[1] / "docs" / "driving.png")
    ap.add_argument("--json", action="store_true", help="print the figures as one JSON line")
    ap.add_argument("--write-docs", action="store_true", help="update docs/benchmarks.md")
    args = ap.parse_args(argv)
    runs = [scenario(p) for p in (THESIS, FAST)]
    plot(runs, args.out)
    figures = {r["profile"]: r["figures"] for r in runs}
    acc = {p.name: accuracy(p) for p in (THESIS, FAST)}
    other = noise_and_wall()
    if args.write_docs:
        write_docs(figures, acc, other)
    if args.json:
        print(json.dumps({"scenario": figures, "accuracy": acc, "other": other}))
    else:
        for name, f in figures.items():
            print(f"[{name}]")
            for k, v in f.items():
                print(f"  {k}: {v}")
        print("accuracy (true final error, unit, duration [s]):")
        for name, a in acc.items():
            for k, v in a.items():
                print(f"  {name:6s} {k:20s} {v[0]:>7} {v[1]:3s} {v[2]:>6} s")
        for k, v in other.items():
            print(f"  {k}: {v}")
    print(f"wrote {args.out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
