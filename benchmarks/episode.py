#!/usr/bin/env python
"""End-to-end benchmark: the thesis' test (start poses around the door) and door variants.

Runs whole episodes on MuJoCo (planning included, one process, one core) and reports success,
simulation time from the optimal pose to 0.5 m past the doorway (the thesis: ~54 s), time from
the start pose, time per state, wall time and real-time factor.

    python benchmarks/episode.py [--quick] [--json] [--write-docs]

With --json the last line of stdout is one JSON object with n, success_rate,
median_sim_time_optimal_s (thesis profile), median_sim_time_optimal_fast_s, realtime_factor,
raw_physics_realtime_factor (the same scene stepped as many steps as each episode, no control,
no hooks, right after it: median), realtime_ratio (median of each episode's ratio of the two;
target >= 0.7), realtime_ratio_cpu (the same on CPU time),
median_sim_time_start_s and median_sim_time_start_fast_s (start pose -> 0.5 m past the doorway,
over the start poses), median_sim_time_episode_s and median_sim_time_episode_fast_s (the whole
episode).
"""

from __future__ import annotations

import argparse
import json
import math
import os
import statistics
import sys
import time
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

from dooropen import DoorSpec, open_door


def start_poses() -> list[tuple[float, float, float]]:
    """24 start poses as in the thesis' Figure 4.3: within 2.5 m of the doorway on the robot's
    side, lateral offsets up to ±1 m, headings from facing the door to facing away."""
    poses = []
    headings = (0.0, math.pi / 2, math.pi, -math.pi / 2, 0.7, -2.4)
    k = 0
    for x in (-1.2, -1.8, -2.4):
        for y in (-1.0, -0.35, 0.35, 1.0):
            for _ in range(2):
                poses.append((x, y, headings[k % len(headings)]))
                k += 1
    return poses


VARIANTS = [
    DoorSpec(hinge="right"),
    DoorSpec(hinge="left"),
    DoorSpec(hinge="right", width=0.75),
    DoorSpec(hinge="left", width=0.75),
    DoorSpec(hinge="right", width=1.1, unlatch_angle=0.8),
    DoorSpec(hinge="left", width=1.1, handle_height=0.9),
    DoorSpec(hinge="right", handle_height=0.9, unlatch_angle=1.2),
    DoorSpec(hinge="left", handle_height=1.1, unlatch_angle=1.2),
    DoorSpec(hinge="right", handle_height=1.1, width=0.8),
    DoorSpec(hinge="left", unlatch_angle=0.8, width=1.0),
]


def run(door: DoorSpec, start, profile: str) -> dict:
    t0, c0 = time.perf_counter(), time.process_time()
    r = open_door(door, start=start, profile=profile)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    per_state: dict[str, float] = {}
    for s in r.states:
        per_state[s["name"]] = per_state.get(s["name"], 0.0) + s["t_end_s"] - s["t_start_s"]
    out = {
        "door": f"{door.hinge}/{door.width}/{door.handle_height}/{door.unlatch_angle}",
        "start": start,
        "profile": profile,
        "status": r.status,
        "reason": r.reason,
        "sim_time_s": r.sim_time_s,
        "wall_time_s": wall,
        "optimal_s": r.time_from_optimal_s,
        "past_s": r.time_to_past_s,
        "states": per_state,
        "frame_N": r.max_frame_contact_N,
        "leaf_N": r.max_leaf_contact_N,
        "cpu_time_s": cpu,
    }
    # the scene alone, the same number of steps, right after (the same load)
    out["raw_rtf"], out["raw_rtf_cpu"] = raw_physics(r.sim_time_s)
    return out


def raw_physics(sim_time_s: float) -> tuple[float, float]:
    """Simulation time per wall time (and per CPU time) of the scene alone: `mj_step` as many
    steps as `sim_time_s` takes, from the episode's start state, no controller, no hooks."""
    import mujoco

    from dooropen.backend import MuJoCoBackend

    sim = MuJoCoBackend(DoorSpec(), start=(-1.8, 0.3, 0.0))
    m, d = sim.model, sim.data
    n = max(1, round(sim_time_s / m.opt.timestep))
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(n):
        mujoco.mj_step(m, d)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    sim.close()
    return n * m.opt.timestep / wall, n * m.opt.timestep / max(cpu, 1e-9)


def median(xs):
    xs = [x for x in xs if x is not None]
    return statistics.median(xs) if xs else None


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="6 starts, 4 variants")
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--write-docs", action="store_true", help="update docs/benchmarks.md")
    args = ap.parse_args()
    load0 = os.getloadavg()[0]
    starts = start_poses()
    variants = VARIANTS
    if args.quick:
        starts, variants = starts[::4], VARIANTS[:4]
    from dooropen.backend import MuJoCoBackend

    for door in (DoorSpec(), *variants):  # compiled once per process (sweeps reuse them)
        MuJoCoBackend(door).close()
    runs = []
    t_all = time.perf_counter()
    for profile in ("thesis", "fast"):
        for s in starts:
            runs.append(run(DoorSpec(), s, profile))
            r = runs[-1]
            r["start_pose"] = True
            print(
                f"{profile:6s} start {tuple(round(v, 2) for v in s)}: {r['status']} "
                f"opt->past {r['optimal_s'] or float('nan'):.1f} s, sim {r['sim_time_s']:.1f} s, "
                f"wall {r['wall_time_s']:.1f} s {r['reason']}",
                flush=True,
            )
        for d in variants:
            runs.append(run(d, (-1.8, 0.3, 0.0), profile))
            r = runs[-1]
            r["start_pose"] = False
            print(
                f"{profile:6s} door {r['door']}: {r['status']} opt->past "
                f"{r['optimal_s'] or float('nan'):.1f} s {r['reason']}",
                flush=True,
            )
    total = time.perf_counter() - t_all
    raw = median([r["raw_rtf"] for r in runs])
    ok = [r for r in runs if r["status"] == "SUCCESS"]
    thesis = [r for r in runs if r["profile"] == "thesis"]
    fast = [r for r in runs if r["profile"] == "fast"]
    states = sorted({k for r in runs for k in r["states"]})
    summary = {
        "n": len(runs),
        "success_rate": len(ok) / len(runs),
        "median_sim_time_optimal_s": median([r["optimal_s"] for r in thesis]),
        "median_sim_time_optimal_fast_s": median([r["optimal_s"] for r in fast]),
        "max_sim_time_optimal_s": max((r["optimal_s"] or math.inf) for r in thesis),
        "max_sim_time_optimal_fast_s": max((r["optimal_s"] or math.inf) for r in fast),
        # start pose -> 0.5 m past the doorway, over the thesis' start poses (default door)
        "median_sim_time_start_s": median([r["past_s"] for r in thesis if r["start_pose"]]),
        "median_sim_time_start_fast_s": median([r["past_s"] for r in fast if r["start_pose"]]),
        "median_sim_time_episode_s": median([r["sim_time_s"] for r in thesis]),
        "median_sim_time_episode_fast_s": median([r["sim_time_s"] for r in fast]),
        "realtime_factor": median([r["sim_time_s"] / r["wall_time_s"] for r in runs]),
        "raw_physics_realtime_factor": raw,
        "realtime_ratio": median([r["sim_time_s"] / r["wall_time_s"] / r["raw_rtf"] for r in runs]),
        # the same on CPU time (less sensitive to other jobs on a shared machine)
        "realtime_ratio_cpu": median(
            [r["sim_time_s"] / r["cpu_time_s"] / r["raw_rtf_cpu"] for r in runs]
        ),
        "load_average_before": load0,
        "load_average": os.getloadavg()[0],
        "median_wall_time_s": median([r["wall_time_s"] for r in runs]),
        "state_median_s": {
            p: {k: median([r["states"].get(k) for r in rs]) for k in states}
            for p, rs in (("thesis", thesis), ("fast", fast))
        },
        "failures": [
            {k: r[k] for k in ("door", "start", "profile", "reason")}
            for r in runs
            if r["status"] != "SUCCESS"
        ],
        "max_frame_contact_N": max(r["frame_N"] for r in runs),
        "total_wall_s": total,
    }
    if args.write_docs:
        write_docs(summary, len(starts), len(variants))
    if args.json:
        print(json.dumps(summary))
    return 0


NOTE = """Where an episode's time goes (CPU time per state, warm process, the default door
from (-1.8, 0.3, 0); the physics timed around `mujoco.rollout` and `mj_step`, the rest is
Python): besides the physics, Python took 0.30 s of a 15.5 s `fast` episode and 0.44 s of a
25.0 s `thesis` one (0.36 and 0.48 s with the code before issue 12's fourth round, measured
in the same run; 0.43 and 0.59 s before its third). `MuJoCoBackend.step`
computes a call's controls at once (the arm's trajectories sampled at every step's time, the
base's command turned by its heading extrapolated over the call) and steps them in C in one
`mujoco.rollout`, the judge's rows taken from its state and sensor rows (frame sensors give
the lever's axis and the palms' attitude; a call that touches the wall or frame before its
last step is stepped again one by one for the per-body sums); noisy wheel odometry is
integrated from the rollout's state rows after the call (the same slips and arithmetic);
the drive-through's arm watch is a hook every 10 steps, no longer one every step. The feel
loops (turning the handle, pushing the door) sense, check and command once per 10 ms period
and step singly only where a step matters. The frame tree answers a lookup of an unchanged
chain from its last one (the driver's goals in `doors` every tick), and the IK seed library
and the self-collision pruning are built once a process. What is left per simulated
second: the driver's 20 ms ticks (controller, frame tree, odometry, limits, the safety
monitor's checks every 20 ms: about 10-11 ms of Python, ~200 us a tick), the feel loops'
periods (IK, wrist readings: 40-52 ms while turning and pushing), the stepping's per call
work, planning (about 30 ms before the approach); and the contacts: an episode's physics
costs about 1.2-1.45x the raw stepping's, so even without any Python the ratio would stay
near 0.8. Issue 12's fifth round: the safety monitor's 20 ms checks fall on the caller's
20 ms ticks (a check at the start of a call of whole periods that comes off their phase),
so a tick is one rollout, not 7 steps rolled and 3 stepped singly (a `thesis` episode
stepped 1518 steps singly in releasing, arm_forward and driving_through, now none); numpy's
generic dispatch out of the per-tick paths (norms, clips, all/any, isin), the forward
kinematics without the joint Jacobians unless one is asked for, a reading's odometry pose
made once, the drive-through's arm watch interpolated at once. Python per physics, CPU
time, the default door, the old and the new code interleaved in one run (5 processes each,
medians; load 6-10 on 2 cores): `fast` 1.17 -> 1.03, `thesis` 1.01 -> 0.92 (other start
poses: within the run's spread of about 10 %); per state, `fast`: approaching 0.24 -> 0.22,
driving_through 0.19 -> 0.15, pushing 0.18 -> 0.15, turning 0.14 -> 0.13, releasing
0.09 -> 0.07; `thesis`: approaching 0.24 -> 0.18, driving_through 0.23 -> 0.22. The
results stay to the bit (8 episodes: push, pull, knob, hold, noisy, thesis and fast) except
the check alignment's: the same states, times and messages, floats within 1e-4. Issue 12's
sixth round measured where the rest goes (py-spy at 500 Hz over about 30 warm episodes a
profile, the default door): physics 45 % of a `fast` episode's time (49 % `thesis`); the
stepping under the opener (safety checks 6 %, the judge's rows 4 %, the controls 3.5-4 %,
the rest of the layers 3 %: 18 % together) is the largest block of Python, then the feel
loops (9-11 %), planning and collision checks (6-9 %), the driver's controller (6-7 %), the
opener's other per-tick work (5 %). By instruction count (callgrind) an episode's physics is
1.11x the raw stepping's (548 k against 495 k instructions a step), so the ratio without any
Python would be about 0.9; without the stepping's Python about 0.53, and also without the
driver's and the feel loops' about 0.67-0.68: 0.7 needs every per-tick path out of Python,
not only the monitors. The steps that are open loop (an arm trajectory followed, a wait) are
12 % of a `fast` episode's step calls and about 3 % of its time: stepping them several ticks
a call would save at most about 2 %. Landed: the judge's sensor rows copied whole and read at
`flush`, the safety monitor's trajectory table with its slopes precomputed (2 % fewer
instructions outside the physics, the same physics instructions to the one, 10 episodes'
JSON identical). Issue 12's seventh round (cProfile on CPU time, the default door `fast`
and `thesis` and a pull door, before and after interleaved): the planning world's upkeep.
The world keeps its last 4 compiled geometries and each checker its data of them (a pull
door's fold check switched obstacle sets a dozen times: 54 compiles and 74 data rebuilds of
6 ms an episode, now 6 and 12), an allowance change toggles only the pairs it changes, many
rows are checked in one call, the door's boxes are made once per door in its own frames (the
same products: the same poses to the bit), obstacles are validated without numpy's dispatch.
Python per raw physics (CPU, 3 interleaved processes each, load ~6): `fast` 1.83 -> 1.77,
`thesis` 1.64 -> 1.43, a variant 1.56 -> 1.52, the pull door 8.5 -> 6.4; 18 episodes'
whole results byte-identical. Issue 12's eighth round (the eighteenth session): half of a pull
door's CPU went to choosing the last fold's route (`pull_through.clear_to_pass` on each of
`PASS_FOLD_PLANS` = 36 routes: 6.6 of 13.3 s, the default pull door `fast`; 8.2 of 17.2 s
`thesis`); a route is now checked only as far as it may still beat the best so far (the first
sample short of what a start by then needs ends its check: the same route chosen). That part
6.6 -> 1.6 s and 8.2 -> 2.0 s; whole episodes' CPU, before and after interleaved on a loaded
machine (load 6): `fast` 18.8 -> 14.9 s, `thesis` 24.5 -> 17.1 s; 16 pull matrix episodes
(one a cell, `thesis`) and the default pull door in both profiles give the same JSON to the
bit (wall times aside)."""


def write_docs(s: dict, n_starts: int, n_variants: int) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _docs import machine as describe

    machine = describe()
    rows = "\n".join(
        f"| {k} | {s['state_median_s']['thesis'][k] or 0:.2f} | {s['state_median_s']['fast'][k] or 0:.2f} |"
        for k in s["state_median_s"]["thesis"]
    )
    text = f"""<!-- episode:start -->
## Episodes (benchmarks/episode.py)

Machine: {machine}; one episode per process at a time, planning included (the scenes
compiled before); run on
{time.strftime("%Y-%m-%d")}. {n_starts} start poses (the thesis' Figure 4.3: up to 2.5 m from the
doorway, ±1 m sideways, headings from facing the door to facing away) on the default door, and
{n_variants} push-door variants (hinge left/right, widths 0.75–1.1 m, handle heights 0.9–1.1 m,
unlatch angles 0.5–1.2 rad) from (-1.8, 0.3, 0), each with the `thesis` and the `fast` profile.

| measure | thesis profile | fast profile | target |
|---|---|---|---|
| episodes | {s["n"] // 2} | {s["n"] // 2} | |
| success rate (all) | {s["success_rate"]:.1%} | | 100 % |
| optimal pose → 0.5 m past, median [s] | {s["median_sim_time_optimal_s"]:.1f} | {s["median_sim_time_optimal_fast_s"]:.1f} | ≤ 20 / ≤ 10 (thesis: ~54) |
| optimal pose → 0.5 m past, worst [s] | {s["max_sim_time_optimal_s"]:.1f} | {s["max_sim_time_optimal_fast_s"]:.1f} | |
| start pose → 0.5 m past, median over the start poses [s] | {s["median_sim_time_start_s"]:.1f} | {s["median_sim_time_start_fast_s"]:.1f} | ≤ 25 / ≤ 15 |
| start → end of episode, median [s] | {s["median_sim_time_episode_s"]:.1f} | {s["median_sim_time_episode_fast_s"]:.1f} | |
| real-time factor, median (sim/wall) | {s["realtime_factor"]:.1f}× | | ≥ 10× |
| raw physics real-time factor, same scene and steps right after each episode, no control | {s["raw_physics_realtime_factor"]:.1f}× | | |
| ratio of the two (median per episode) | {s["realtime_ratio"]:.2f} | | ≥ 0.7 |
| the same ratio on CPU time (episode's process vs the raw stepping's) | {s["realtime_ratio_cpu"]:.2f} | | |
| wall time per episode, median [s] | {s["median_wall_time_s"]:.2f} | | |
| largest robot↔wall/frame contact [N] | {s["max_frame_contact_N"]:.0f} | | ≤ 50 |

Median time per state [s]:

| state | thesis | fast |
|---|---|---|
{rows}

Failures: {s["failures"] if s["failures"] else "none"}.

Load average {s["load_average_before"]:.1f} before and {s["load_average"]:.1f} after the run
(the machine is shared: wall times are several times an idle machine's under load; the ratios
compare each episode with the raw physics stepped right after it, under the same load).
{NOTE}
<!-- episode:end -->"""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _docs import replace_section

    body = text.replace("<!-- episode:start -->", "").replace("<!-- episode:end -->", "")
    replace_section("episode", body)


if __name__ == "__main__":
    sys.exit(main())
