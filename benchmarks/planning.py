#!/usr/bin/env python3
"""Benchmark of dooropen's arm planning (collision checks, OMPL planning, simplification).

The scene is the thesis' door (0.9 m, hinge right, push: the left arm works), built for the
planner from its description and frames (``door_obstacles``), with the PR2 standing where the
opener puts it (the handle's grip `OpenerConfig().reach`, 0.68 m, ahead). Queries of the left arm, all from seeded RNGs,
start and goal collision-free:

* ``open`` (3/4): between two uniform random arm configurations whose hand is in front of the
  robot (in a box 0.35-0.6 m ahead, -0.1-0.5 m left, 0.75-1.3 m high), the other arm tucked;
* ``tuck`` (1/8): from both arms tucked (the robot's start posture) to a pre-grasp pose
  2-20 cm before the handle: the left arm must leave its place under the right one;
* ``leaf`` (1/8): the door half open (0.8 rad), the base 0.55 m before the wall: from a
  random configuration with the hand 8-25 cm in front of the wall to one with the hand
  10-30 cm past the wall plane, beside the open leaf; only queries whose straight joint-space
  segment collides are kept (true detours).

Every query is a ``plan_to_joints`` with a 1 s budget; ``median_ms``/``p95_ms`` are the wall
time of the whole call (direct segment or OMPL's RRTConnect, then our simplification, capped
at 20 ms), ``plan_*`` the same without the simplification, i.e. the time until OMPL's path.
OMPL checks its edges lazily (coarsely); the simplification's first pass checks in full the
edges it keeps and plans around those that collide (``repairs``), so that part of the work
counts as simplification. "Direct" queries are those the straight segment solved; the
``ompl_*`` figures are the others alone (``ompl_length_*``: their paths' lengths, the sum of
the segments' max-norm [rad]). ``checks_*`` count collision checks per query. The collision
check time is the mean of ``GroupChecker.is_valid`` (left arm, the planner's clearance
included) over uniform random arm configurations.

The comparisons with maintained libraries (time parameterisation: toppra, ruckig; path
simplification: OMPL's ``PathSimplifier``) run on the same paths and queries; see
``_planning_compare.py``. ``--write-docs`` writes them into ``docs/planning.md``.

``--stress N`` runs N more queries (the benchmark's, cycled; every 10th has its goal in the
wall, every 50th 0.1 ms of time) and counts exceptions other than the expected PlanningError
(a crash of the process would end the run).

Usage:
    python benchmarks/planning.py [--n 64] [--seed 7] [--stress N] [--json] [--write-docs]
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

try:
    import dooropen  # noqa: F401
except ImportError:  # run from a source checkout without installing
    sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from ompl import util as ou

from dooropen.collision import CollisionWorld, door_obstacles
from dooropen.door import DoorSpec
from dooropen.kinematics import TOOL_FRAMES, TUCK_LEFT, TUCK_RIGHT, RobotModel, solve_ik
from dooropen.opener import OpenerConfig
from dooropen.planning import ArmPlanner, PlanningError

GROUP = "left_arm"
REACH = OpenerConfig().reach  # the opener's stand-off of the base from the grip point [m]
LEAF_BASE = 0.6  # base before the hinge in the half-open-door queries [m] (0.55 m before the wall)


@dataclass
class Scene:
    """A planning world in base_footprint and the robot's posture with the right arm tucked."""

    world: CollisionWorld
    q_ref: np.ndarray
    T_base_doors: pin.SE3


@dataclass
class Query:
    """One benchmark query."""

    kind: str
    scene: Scene
    q_full: np.ndarray
    goal: np.ndarray


def make_scene(robot: RobotModel, door_angle: float, base_x: float | None) -> Scene:
    """The door scene with the base at the opener's pose (or ``base_x`` before the hinge)."""
    spec = DoorSpec()
    g = spec.geometry
    grip = g.T_hinge_handle_axis * g.T_handle_axis_grip
    # base_footprint at (x, doorway centre, yaw 0) in the doors frame.
    x = float(grip.translation[0]) - REACH if base_x is None else -base_x
    T_doors_base = pin.SE3(np.eye(3), np.array([x, g.sy * spec.width / 2, 0.0]))
    T_base_doors = T_doors_base.inverse()
    world = CollisionWorld(robot)
    world.set_obstacles(
        door_obstacles(
            T_base_doors, spec.description(), g.T_hinge_handle_axis, g.grip_offset, door_angle
        )
    )
    q_ref = robot.joint_vector({**TUCK_LEFT, **TUCK_RIGHT})
    return Scene(world, q_ref, T_base_doors)


def tool_pose(p: np.ndarray) -> pin.SE3:
    """The tool at p [m] in base_footprint, fingers forward, closing vertically."""
    x, y = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    return pin.SE3(np.column_stack([x, y, np.cross(x, y)]), np.asarray(p, float))


def ik_config(
    robot: RobotModel, scene: Scene, T: pin.SE3, seed: np.ndarray, rng: np.random.Generator
) -> np.ndarray | None:
    """A collision-free IK solution of the left arm for T (deterministic), or None."""
    checker = scene.world.group_checker(GROUP)
    checker.set_fixed(scene.q_ref)
    for attempt in range(4):
        s = seed if attempt == 0 else robot.random_configuration(GROUP, rng)
        res = solve_ik(
            robot, GROUP, None, T, robot.with_group(scene.q_ref, GROUP, s),
            rng=rng, time_limit_s=None, restarts=20, raise_on_failure=False,
        )  # fmt: skip
        lo, hi = robot.limits(GROUP)
        if res.success and np.all(res.q >= lo) and np.all(res.q <= hi) and checker.is_valid(res.q):
            return np.array(res.q)
    return None


def sample_configs(
    robot: RobotModel, scene: Scene, n: int, rng: np.random.Generator, region: Any
) -> list[np.ndarray]:
    """Return n collision-free uniform random left-arm configurations whose hand is in region.

    ``region(p)`` tells whether a tool position p [m] in base_footprint is wanted.
    """
    checker = scene.world.group_checker(GROUP)
    checker.set_fixed(scene.q_ref)
    out: list[np.ndarray] = []
    while len(out) < n:
        v = robot.random_configuration(GROUP, rng)
        p = robot.fk(TOOL_FRAMES[GROUP], v, group=GROUP, reference=scene.q_ref).translation
        if region(p) and checker.is_valid(v):
            out.append(v)
    return out


def make_queries(robot: RobotModel, n: int, seed: int) -> list[Query]:
    """Return n queries: 3/4 open, 1/8 tuck, 1/8 leaf (see the module docstring)."""
    rng = np.random.default_rng(seed)
    closed = make_scene(robot, 0.0, None)
    half_open = make_scene(robot, 0.8, LEAF_BASE)
    idx = robot.group_indices(GROUP)
    tuck = closed.q_ref[idx]
    n_tuck = n_leaf = max(1, n // 8)
    n_open = n - n_tuck - n_leaf
    queries: list[Query] = []
    lo, hi = np.array([0.35, -0.1, 0.75]), np.array([0.6, 0.5, 1.3])

    def in_front(p: np.ndarray) -> bool:
        return bool(np.all(p >= lo) and np.all(p <= hi))

    configs = sample_configs(robot, closed, 2 * n_open, rng, in_front)
    for a, b in zip(configs[::2], configs[1::2], strict=True):
        queries.append(Query("open", closed, robot.with_group(closed.q_ref, GROUP, a), b))
    g = DoorSpec().geometry
    T_doors_grip = g.T_hinge_handle_axis * g.T_handle_axis_grip
    grip = (closed.T_base_doors * T_doors_grip).translation
    while sum(q.kind == "tuck" for q in queries) < n_tuck:
        p = grip + np.array([-rng.uniform(0.02, 0.2), *rng.uniform(-0.01, 0.01, 2)])
        b = ik_config(robot, closed, tool_pose(p), tuck, rng)
        if b is not None:
            queries.append(Query("tuck", closed, closed.q_ref.copy(), b))
    # Beside the open leaf: the hand from in front of the wall to past its plane (doorway axes).
    T_doorway_base = (
        half_open.T_base_doors * pin.SE3(np.eye(3), np.array([-0.05, 0.45, 0.0]))
    ).inverse()

    def before_wall(p: np.ndarray) -> bool:
        d = T_doorway_base.act(p)
        return bool(-0.25 < d[0] < -0.08 and 0.85 < d[2] < 1.25)

    def past_wall(p: np.ndarray) -> bool:
        d = T_doorway_base.act(p)
        return bool(0.1 < d[0] < 0.3 and -0.3 < d[1] < 0.3 and 0.85 < d[2] < 1.25)

    planner = ArmPlanner(robot, half_open.world, GROUP)
    while sum(q.kind == "leaf" for q in queries) < n_leaf:
        a = sample_configs(robot, half_open, 1, rng, before_wall)[0]
        b = sample_configs(robot, half_open, 1, rng, past_wall)[0]
        if planner.segment_valid(half_open.q_ref, a, b):  # keep true detours only
            continue
        queries.append(Query("leaf", half_open, robot.with_group(half_open.q_ref, GROUP, a), b))
    order = rng.permutation(len(queries))
    return [queries[i] for i in order]


def run_query(robot: RobotModel, q: Query) -> tuple[bool, float, Any, str, float, Any]:
    """Plan one query; return (success, seconds, stats, error, path length [rad], path)."""
    planner = ArmPlanner(robot, q.scene.world, GROUP)
    t0 = time.perf_counter()
    try:
        path = planner.plan_to_joints(q.q_full, q.goal, time_limit=1.0)
    except PlanningError as exc:
        return False, time.perf_counter() - t0, planner.last_stats, exc.status, float("nan"), None
    dt = time.perf_counter() - t0
    ok = np.allclose(path.positions[0], q.q_full[planner.idx]) and np.allclose(
        path.positions[-1], q.goal
    )
    return bool(ok), dt, planner.last_stats, "", path.length, path


def collision_check_us(robot: RobotModel, scene: Scene, n: int, seed: int) -> dict[str, float]:
    """Mean time of one left-arm check and one whole-robot check [us], random arm values."""
    rng = np.random.default_rng(seed)
    checker = ArmPlanner(robot, scene.world, GROUP).checker
    checker.set_fixed(scene.q_ref)
    values = [list(robot.random_configuration(GROUP, rng)) for _ in range(n)]
    for v in values[:50]:
        checker.is_valid(v)
    t0 = time.perf_counter()
    valid = [checker.is_valid(v) for v in values]
    arm = (time.perf_counter() - t0) / n * 1e6
    full = [robot.with_group(scene.q_ref, GROUP, v) for v in values[:1000]]
    t0 = time.perf_counter()
    for q in full:
        scene.world.is_valid(q)
    whole = (time.perf_counter() - t0) / len(full) * 1e6
    return {
        "arm_us": round(arm, 2),
        "whole_robot_us": round(whole, 2),
        "valid_share": round(float(np.mean(valid)), 3),
        "arm_pairs": checker.n_pairs,
    }


def stress(robot: RobotModel, queries: list[Query], n: int) -> dict[str, Any]:
    """Run n queries (cycled; every 10th impossible, every 50th without time); count errors."""
    closed = queries[0].scene
    wall_goal = None
    checker = closed.world.group_checker(GROUP)
    checker.set_fixed(closed.q_ref)
    rng = np.random.default_rng(99)
    while wall_goal is None:  # an arm configuration in the wall or the door
        v = robot.random_configuration(GROUP, rng)
        pairs = checker.collisions(v)
        if pairs and all(b in {o.name for o in closed.world.obstacles} for _, b in pairs):
            wall_goal = v
    crashes, expected, solved, t0 = 0, 0, 0, time.perf_counter()
    errors: dict[str, int] = {}
    for k in range(n):
        q = queries[k % len(queries)]
        goal = wall_goal if k % 10 == 9 else q.goal
        limit = 1e-4 if k % 50 == 25 else 1.0  # no time: OMPL's TIMEOUT when not direct
        planner = ArmPlanner(robot, q.scene.world, GROUP)
        try:
            planner.plan_to_joints(q.q_full, goal, time_limit=limit)
            solved += 1
        except PlanningError as exc:
            expected += 1
            errors[exc.status] = errors.get(exc.status, 0) + 1
        except Exception as exc:
            crashes += 1
            logging.exception("unexpected %s", type(exc).__name__)
    return {
        "queries": n,
        "crashes": crashes,
        "solved": solved,
        "planning_errors": errors,
        "wall_s": round(time.perf_counter() - t0, 1),
    }


def summarize(rows: list[tuple[str, bool, float, Any, str, float]]) -> dict[str, Any]:
    """Aggregate the per-query rows (kind, success, seconds, stats, error, path length)."""
    times = np.array([r[2] for r in rows]) * 1e3
    ok = np.array([r[1] for r in rows])
    methods = [r[3].method if r[3] is not None else "" for r in rows]
    ompl = np.array([m not in ("direct", "trivial") for m in methods])
    simp = np.array([r[3].simplify_s * 1e3 for r in rows if r[3] is not None and r[3].simplify_s])

    def pct(a: np.ndarray, q: float) -> float:
        return round(float(np.percentile(a, q)), 3) if len(a) else float("nan")

    plan = times - np.array([(r[3].simplify_s if r[3] is not None else 0.0) * 1e3 for r in rows])
    checks = np.array([r[3].n_checks for r in rows if r[3] is not None])
    out: dict[str, Any] = {
        "n": len(rows),
        "success_rate": round(float(ok.mean()), 4),
        "solved_within_1s": round(float(np.mean(ok & (times <= 1000.0))), 4),
        "median_ms": pct(times, 50),
        "p95_ms": pct(times, 95),
        "max_ms": round(float(times.max()), 3),
        "plan_median_ms": pct(plan, 50),
        "plan_p95_ms": pct(plan, 95),
        "simplify_median_ms": pct(simp, 50) if len(simp) else 0.0,
        "simplify_max_ms": round(float(simp.max()), 3) if len(simp) else 0.0,
        "direct_share": round(float(1.0 - ompl.mean()), 4),
        "ompl_n": int(ompl.sum()),
        "ompl_median_ms": pct(times[ompl], 50),
        "ompl_p95_ms": pct(times[ompl], 95),
        "ompl_plan_median_ms": pct(plan[ompl], 50),
        "ompl_plan_p95_ms": pct(plan[ompl], 95),
        "clearance_share": round(
            float(np.mean([r[3].clearance for r in rows if r[3] is not None])), 4
        ),
        "ompl_solve_median_ms": pct(
            np.array([r[3].solve_s * 1e3 for r, o in zip(rows, ompl, strict=True) if o]), 50
        ),
        "ompl_length_median": pct(
            np.array([r[5] for r, o in zip(rows, ompl, strict=True) if o]), 50
        ),
        "checks_median": pct(checks, 50),
        "checks_p95": pct(checks, 95),
        "repairs": int(sum(r[3].n_repairs for r in rows if r[3] is not None)),
        "replanned": int(sum(r[3].replanned for r in rows if r[3] is not None)),
    }
    kinds = sorted({r[0] for r in rows})
    out["by_kind"] = {
        k: {
            "n": sum(r[0] == k for r in rows),
            "success_rate": round(float(np.mean([r[1] for r in rows if r[0] == k])), 4),
            "median_ms": pct(np.array([r[2] * 1e3 for r in rows if r[0] == k]), 50),
            "p95_ms": pct(np.array([r[2] * 1e3 for r in rows if r[0] == k]), 95),
            "direct_share": round(
                float(
                    np.mean(
                        [
                            m in ("direct", "trivial")
                            for r, m in zip(rows, methods, strict=True)
                            if r[0] == k
                        ]
                    )
                ),
                4,
            ),
        }
        for k in kinds
    }
    return out


def write_docs(result: dict[str, Any]) -> None:
    """Write the Planning section of docs/benchmarks.md (between its markers only)."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _docs import machine, replace_section

    r, cc, st = result, result["collision_check"], result.get("stress", {})
    kinds = "\n".join(
        f"| {k} | {row['n']} | {row['success_rate']:.0%} | {row['direct_share']:.0%} | "
        f"{row['median_ms']} | {row['p95_ms']} |"
        for k, row in r["by_kind"].items()
    )
    replace_section(
        "planning",
        f"""
## Planning (benchmarks/planning.py)

Machine: {machine()}; {time.strftime("%Y-%m-%d")}. The left arm in the thesis' door scene
(built for the planner from the description and frames): {r["n"]} `plan_to_joints` queries, 3/4
between random configurations in front of the robot, 1/8 from both arms tucked to the
pre-grasp, 1/8 around the half-open leaf (true detours only); see the script's docstring.
Times are wall times of the whole call (straight segment or RRTConnect, then our simplification
capped at 20 ms); "until OMPL's path" leaves the simplification out. OMPL checks its edges
lazily; the simplification checks in full those it keeps (and plans around one that
collides: "repairs"), so every returned segment is checked every 2 cm of box-point travel
per joint with a 1 cm clearance. Details in [planning.md](planning.md).

| metric | value | target |
|---|---|---|
| collision check, left arm ({cc["arm_pairs"]} pairs, clearance included) | {cc["arm_us"]} µs | ≤ 25 µs |
| collision check, whole robot | {cc["whole_robot_us"]} µs | |
| solved within 1 s | {r["solved_within_1s"]:.1%} | 100 % |
| median / p95 / max, whole call [ms] | {r["median_ms"]} / {r["p95_ms"]} / {r["max_ms"]} | ≤ 5 / ≤ 15 |
| median / p95 until OMPL's path [ms] | {r["plan_median_ms"]} / {r["plan_p95_ms"]} | |
| simplification (with the full checks) median / max [ms] | {r["simplify_median_ms"]} / {r["simplify_max_ms"]} | ≤ 20 |
| collision checks per query, median / p95 | {r["checks_median"]:.0f} / {r["checks_p95"]:.0f} | |
| direct hits (straight segment valid) | {r["direct_share"]:.1%} | |
| OMPL only: n, median / p95 [ms] | {r["ompl_n"]}, {r["ompl_median_ms"]} / {r["ompl_p95_ms"]} | |
| OMPL only, until OMPL's path [ms] | {r["ompl_plan_median_ms"]} / {r["ompl_plan_p95_ms"]} | |
| OMPL only: median path length [rad, sum of max-norms] | {r["ompl_length_median"]} | |
| lazy edges repaired / queries planned again | {r["repairs"]} / {r["replanned"]} | |
| stress: queries, crashes (`--stress`) | {st.get("queries", 0)}, {r["crashes"]} | 10 000, 0 |

| kind | n | success | direct | median [ms] | p95 [ms] |
|---|---|---|---|---|---|
{kinds}
""",
    )


def write_comparison(result: dict[str, Any]) -> None:
    """Write the library comparison into docs/planning.md (between its markers only)."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from _docs import machine

    tm, sp = result["timing"], result["simplifiers"]
    timing = "\n".join(
        f"| {k} | {r['n']} | {r['duration_median_s']} | {r['duration_ratio_median']} | "
        f"{r['compute_median_ms']} | {r['v_violations']} / {r['a_violations']} "
        f"({r['v_ratio_max']} / {r['a_ratio_max']}) | {r['off_path_max_mrad']} | "
        f"{r['colliding']} |"
        for k, r in tm.items()
    )
    simp = "\n".join(
        f"| {k} | {r['n']} | {r['median_ms']} / {r['p95_ms']} | {r['length_median_m']} | "
        f"{r['checks_median']:.0f} |"
        for k, r in sp.items()
    )
    budget = ArmPlanner.__init__.__kwdefaults__["simplify_checks"]
    text = f"""
Measured by `python benchmarks/planning.py --write-docs` on {machine()}, {time.strftime("%Y-%m-%d")}
(one run; the machine was shared, a collision check took {result["collision_check"]["arm_us"]} µs, so compare
within the table). The benchmark's
{tm["ours"]["n"]} planned paths (direct segments included), timed under the opener's limits
(0.8 x the URDF velocity limits, 5 rad/s²; ruckig also 100 rad/s³ of jerk). Durations are
medians, "ratio" the median of each path's duration over ours; violations count paths whose
velocity / acceleration passes a limit by more than 0.1 % (in brackets the largest ratio to
the limit), sampled every 1 ms on each method's own derivatives (ours: its 20 ms samples as
the arm executes them); "off path" is the largest distance of a sample from the checked
piecewise-linear path [mrad, max-norm]; "colliding" counts timed paths with a sample in
collision in the planning world.

| method | paths | duration [s] | ratio | compute [ms] | v / a violations | off path [mrad] | colliding |
|---|---|---|---|---|---|---|---|
{timing}

Simplification, on the {sp["ours"]["n"]} queries the straight segment does not solve (same
seeded lazy OMPL path, same budget of {budget} checks, every returned segment checked in
full); length in the planner's metric (sum over the segments of the largest lever arm x
joint change, [m]):

| simplifier | queries | whole call median / p95 [ms] | length [m] | checks |
|---|---|---|---|---|
{simp}
"""
    path = Path(__file__).resolve().parents[1] / "docs" / "planning.md"
    old = path.read_text()
    start, end = "<!-- comparison:start -->", "<!-- comparison:end -->"
    block = f"{start}\n{text.strip()}\n{end}"
    if start in old and end in old:
        new = old[: old.index(start)] + block + old[old.index(end) + len(end) :]
    else:
        new = old.rstrip() + "\n\n" + block + "\n"
    path.write_text(new)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=64, help="queries (default 64)")
    parser.add_argument("--seed", type=int, default=7, help="RNG seed of the queries")
    parser.add_argument("--stress", type=int, default=0, help="extra queries to count crashes")
    parser.add_argument("--json", action="store_true", help="print one JSON object last")
    parser.add_argument("--write-docs", action="store_true", help="update docs/*.md")
    parser.add_argument(
        "--no-compare", action="store_true", help="skip the toppra/ruckig/OMPL comparisons"
    )
    args = parser.parse_args(argv)
    ou.RNG.setSeed(args.seed)  # OMPL's sampling too (before any planner exists)
    robot = RobotModel()
    t0 = time.perf_counter()
    queries = make_queries(robot, args.n, args.seed)
    print(f"made {len(queries)} queries in {time.perf_counter() - t0:.1f} s")
    for q in queries[:3]:  # warm-up (imports, caches); not timed
        run_query(robot, q)
    rows, paths = [], []
    for q in queries:
        ok, dt, stats, err, length, path = run_query(robot, q)
        rows.append((q.kind, ok, dt, stats, err, length))
        if path is not None:
            paths.append((q.scene, path))
    result = summarize(rows)
    result["reach_m"] = REACH
    if not args.no_compare:
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from _planning_compare import compare_simplifiers, compare_timing

        result["timing"] = compare_timing(robot, paths)
        result["simplifiers"] = compare_simplifiers(robot, queries)
        for name, row in result["timing"].items():
            print(f"timing {name:16s} {row}")
        for name, row in result["simplifiers"].items():
            print(f"simplifier {name:20s} {row}")
    result["collision_check"] = collision_check_us(robot, queries[0].scene, 5000, args.seed)
    result["collision_check_us"] = result["collision_check"]["arm_us"]
    result["crashes"] = 0
    if args.stress:
        result["stress"] = stress(robot, queries, args.stress)
        result["crashes"] = result["stress"]["crashes"]
    print(
        f"n={result['n']} success={result['success_rate']:.3f} median={result['median_ms']} ms "
        f"p95={result['p95_ms']} ms max={result['max_ms']} ms "
        f"simplify median={result['simplify_median_ms']} ms"
    )
    print(
        f"until OMPL's path: median={result['plan_median_ms']} ms "
        f"p95={result['plan_p95_ms']} ms; checks median={result['checks_median']} "
        f"p95={result['checks_p95']}; repairs={result['repairs']} "
        f"replanned={result['replanned']}"
    )
    print(
        f"direct hits {result['direct_share']:.1%}; OMPL n={result['ompl_n']} "
        f"median={result['ompl_median_ms']} ms p95={result['ompl_p95_ms']} ms "
        f"(until OMPL's path {result['ompl_plan_median_ms']} / "
        f"{result['ompl_plan_p95_ms']} ms; median length {result['ompl_length_median']} rad)"
    )
    for k, row in result["by_kind"].items():
        print(f"  {k:5s} {row}")
    print(f"collision check: {result['collision_check']}")
    if args.stress:
        print(f"stress: {result['stress']}")
    if args.write_docs:
        write_docs(result)
        if "timing" in result:
            write_comparison(result)
    if args.json:
        print(json.dumps(result))
    return 0


if __name__ == "__main__":
    sys.exit(main())
