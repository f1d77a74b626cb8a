#!/usr/bin/env python3
"""Benchmark of dooropen's arm IK, with pink (pin-pink) measured in the same run as a peer.

Targets are the tool-frame poses (in ``base_footprint``) of uniformly random configurations
within the joint limits (continuous joints in +-pi), for both arms, from a seeded RNG. Every
solve starts from the same fixed seed (mid-range of the bounded joints, zero for continuous
ones), never from the target's configuration. A solve succeeds if it ends within 1 mm and
0.01 rad in at most 5 ms of wall time; median and p95 are over all solves (failures included).

pink runs the standard differential-IK loop on the 7-joint arm model (the other joints locked,
as for ours): a FrameTask on the tool frame, ``pink.solve_ik`` with the joint position limits
and a QP solver (daqp if installed, else the first available), integrated with dt = 1 until
converged, 5 ms spent or 200 iterations.

Usage:
    python benchmarks/ik.py [--n 500] [--seed 12345] [--json]
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys
import time
import warnings
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

try:
    import dooropen  # noqa: F401
except ImportError:  # run from a source checkout without installing
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from dooropen.kinematics import GROUPS, TOOL_FRAMES, RobotModel, solve_ik

ARMS = ("left_arm", "right_arm")
TOL_POS, TOL_ROT, BUDGET_S = 1e-3, 0.01, 0.005
PINK_MAX_ITERS = 200


def residuals(T_target: pin.SE3, T: pin.SE3) -> tuple[float, float]:
    """Return (position [m], rotation [rad]) residuals between two poses."""
    d = T_target.actInv(T)
    return float(np.linalg.norm(d.translation)), float(np.linalg.norm(pin.log3(d.rotation)))


def summary(times_s: list[float], ok: list[bool]) -> dict[str, Any]:
    """Return n, success_rate, median_ms, p95_ms."""
    t = np.array(times_s) * 1e3
    return {
        "n": len(ok),
        "success_rate": float(np.mean(ok)),
        "median_ms": round(float(np.median(t)), 4),
        "p95_ms": round(float(np.percentile(t, 95)), 4),
    }


def fixed_seed(robot: RobotModel, group: str) -> np.ndarray:
    """Mid-range of the bounded joints, zero for the continuous ones."""
    lo, hi = robot.limits(group, sampling=True)
    return np.where(robot.continuous(group), 0.0, 0.5 * (lo + hi))


def make_targets(robot: RobotModel, n: int, seed: int) -> list[tuple[str, pin.SE3]]:
    """Return n targets per arm: (group, T_base_tool) of random configurations."""
    rng = np.random.default_rng(seed)
    return [
        (g, robot.fk(TOOL_FRAMES[g], robot.random_configuration(g, rng), group=g))
        for g in ARMS
        for _ in range(n)
    ]


def run_ours(robot: RobotModel, targets: list[tuple[str, pin.SE3]]) -> dict[str, Any]:
    """Solve every target with dooropen.kinematics.solve_ik."""
    seeds = {g: fixed_seed(robot, g) for g in ARMS}
    for g in ARMS:  # warm-up: builds the chains and their seed libraries
        solve_ik(robot, g, None, targets[0][1], seeds[g], raise_on_failure=False)
    times, ok, restarts = [], [], []
    for group, T in targets:
        t0 = time.perf_counter()
        res = solve_ik(robot, group, None, T, seeds[group], time_limit_s=BUDGET_S,
                       raise_on_failure=False)  # fmt: skip
        dt = time.perf_counter() - t0
        pos, rot = residuals(T, robot.fk(TOOL_FRAMES[group], res.q, group=group))
        times.append(dt)
        ok.append(res.success and pos <= TOL_POS and rot <= TOL_ROT and dt <= BUDGET_S)
        restarts.append(res.restarts)
    out = summary(times, ok)
    out["mean_restarts"] = round(float(np.mean(restarts)), 3)
    return out


def run_pink(robot: RobotModel, targets: list[tuple[str, pin.SE3]]) -> dict[str, Any]:
    """Solve every target with pink's differential IK loop."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            import pink
            import qpsolvers
            from pink.limits import ConfigurationLimit
            from pink.tasks import FrameTask
    except ImportError:
        return {"error": "pink not installed"}
    solvers = list(qpsolvers.available_solvers)
    if not solvers:
        return {"error": "no QP solver for pink (pip install daqp)"}
    solver = "daqp" if "daqp" in solvers else solvers[0]
    full = robot.model
    setups = {}
    for g in ARMS:
        keep = set(GROUPS[g])
        lock = [j for j in range(1, full.njoints) if full.names[j] not in keep]
        model = pin.buildReducedModel(full, lock, pin.neutral(full))
        q0 = np.empty(model.nq)
        for name, value in zip(GROUPS[g], fixed_seed(robot, g), strict=True):
            joint = model.joints[model.getJointId(name)]
            if joint.nq == 2:
                q0[joint.idx_q : joint.idx_q + 2] = math.cos(value), math.sin(value)
            else:
                q0[joint.idx_q] = value
        setups[g] = (model, model.createData(), q0, [ConfigurationLimit(model)])
    times, ok, iters = [], [], []
    logging.disable(logging.WARNING)  # safety_break=False logs every tiny limit overshoot
    for group, T in targets:
        model, data, q0, limits = setups[group]
        frame = TOOL_FRAMES[group]
        t0 = time.perf_counter()
        conf = pink.Configuration(model, data, q0)
        task = FrameTask(frame, position_cost=1.0, orientation_cost=0.2, lm_damping=1e-2)
        task.set_target(T)
        success, k = False, 0
        for k in range(1, PINK_MAX_ITERS + 1):  # noqa: B007
            pos, rot = residuals(T, conf.get_transform_frame_to_world(frame))
            if pos <= TOL_POS and rot <= TOL_ROT:
                success = True
                break
            if time.perf_counter() - t0 > BUDGET_S:
                break
            v = pink.solve_ik(conf, [task], 1.0, solver=solver, damping=1e-6, limits=limits,
                               safety_break=False)  # fmt: skip
            conf.integrate_inplace(v, 1.0)
        dt = time.perf_counter() - t0
        times.append(dt)
        ok.append(success and dt <= BUDGET_S)
        iters.append(k)
    logging.disable(logging.NOTSET)
    out = summary(times, ok)
    out["solver"] = solver
    out["median_iterations"] = float(np.median(iters))
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=500, help="targets per arm (default 500)")
    parser.add_argument("--seed", type=int, default=12345, help="RNG seed of the targets")
    parser.add_argument("--json", action="store_true", help="print one JSON object last")
    parser.add_argument("--write-docs", action="store_true", help="update docs/benchmarks.md")
    args = parser.parse_args(argv)
    robot = RobotModel()
    targets = make_targets(robot, args.n, args.seed)
    result = run_ours(robot, targets)
    result["peers"] = {"pink": run_pink(robot, targets)}
    result["arms"] = list(ARMS)
    result["criterion"] = "within 1 mm and 0.01 rad in at most 5 ms, from a fixed seed"
    for name, row in (("dooropen", result), ("pink", result["peers"]["pink"])):
        if "error" in row:
            print(f"{name:9s} {row['error']}")
        else:
            print(
                f"{name:9s} n={row['n']} success={row['success_rate']:.4f} "
                f"median={row['median_ms']:.3f} ms p95={row['p95_ms']:.3f} ms"
            )
    if args.write_docs:
        write_docs(result)
    if args.json:
        print(json.dumps(result))
    return 0


def write_docs(r: dict[str, Any]) -> None:
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _docs import machine, replace_section

    pk = r["peers"]["pink"]
    pink_row = (
        f"| pink ({pk.get('solver', '?')}) | {pk['n']} | {pk['success_rate']:.2%} | "
        f"{pk['median_ms']:.3f} | {pk['p95_ms']:.3f} |"
        if "error" not in pk
        else f"| pink | {pk['error']} | | | |"
    )
    replace_section(
        "ik",
        f"""
## Inverse kinematics (benchmarks/ik.py)

Machine: {machine()}; {time.strftime("%Y-%m-%d")}. Targets: tool-frame poses of random
configurations within the limits, both arms, from a fixed seed configuration; success = within
1 mm and 0.01 rad in at most 5 ms. pink measured in the same run (`pip install -e ".[bench]"`).

| solver | n | success | median [ms] | p95 [ms] |
|---|---|---|---|---|
| dooropen.ik | {r["n"]} | {r["success_rate"]:.2%} | {r["median_ms"]:.3f} | {r["p95_ms"]:.3f} |
{pink_row}

Targets: ≥ 99.9 % within 5 ms, median ≤ 0.4 ms, p95 ≤ 1.5 ms, ahead of pink.
""",
    )


if __name__ == "__main__":
    sys.exit(main())
