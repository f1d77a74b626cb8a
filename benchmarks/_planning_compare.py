"""The planning benchmark's comparisons with maintained libraries (see benchmarks/planning.py).

* Time parameterisation of the benchmark's paths: ours (`time_parameterize`, synchronised
  trapezoids that stop at corners) against toppra 0.6 (TOPP-RA on a cubic spline through the
  waypoints, the usual use; and on each straight segment alone, which stays on the path) and
  ruckig 0.19 community (each segment rest to rest, phase-synchronised so it stays on the
  straight line, jerk-limited), all under the opener's limits (0.8 x the URDF velocity limits,
  5 rad/s^2). Limits are checked on each result's own velocities and accelerations, sampled
  every 1 ms (ours: its samples, as the arm executes them); "off path" is the largest
  distance [mm, max-norm in rad x 1000] of a sample from the checked piecewise-linear path,
  and "colliding" counts timed paths with a sample in collision (planning world, 1 ms).
* Path simplification of the OMPL queries: ours (greedy pass + random shortcuts) against OMPL's
  `PathSimplifier.simplify` with the same budget of collision checks, the same lazy OMPL
  paths and the same full checks of what is returned.
"""

from __future__ import annotations

import itertools
import time
from typing import Any

import numpy as np
import ruckig
import toppra as ta

from dooropen.kinematics import RobotModel
from dooropen.planning import ArmPlanner, JointPath, PlanningError, time_parameterize

VEL_SCALE, ACC = 0.8, 5.0  # the opener's arm_speed and arm_acc
JERK = 100.0  # [rad/s^3] ruckig's jerk limit (20 x the acceleration limit)
DT = 0.001  # [s] limit check sampling

ta.setup_logging("WARNING")


def _limits(robot: RobotModel, path: JointPath) -> tuple[np.ndarray, np.ndarray]:
    idx = [robot.joint_index(n) for n in path.names]
    v = np.asarray(robot.velocity_limits(), dtype=float)[idx]
    return np.where(np.isfinite(v) & (v > 0), v, 1.0) * VEL_SCALE, np.full(len(idx), ACC)


def _off_path(P: np.ndarray, Q: np.ndarray) -> float:
    """Largest max-norm distance [rad] of the rows of Q from the polyline P."""
    worst = 0.0
    for q in Q:
        best = np.inf
        for a, b in itertools.pairwise(P):
            d = b - a
            t = float(np.clip((q - a) @ d / max(d @ d, 1e-18), 0.0, 1.0))
            best = min(best, float(np.abs(a + t * d - q).max()))
        worst = max(worst, best)
    return worst


def _ours(robot: RobotModel, path: JointPath) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    traj = time_parameterize(path, robot, vel_scale=VEL_SCALE, acc_limit=ACC)
    acc = np.diff(traj.velocities, axis=0) / np.diff(traj.times)[:, None]
    return traj.duration, traj.positions, traj.velocities, acc


def _toppra(robot: RobotModel, P: np.ndarray, vlim: np.ndarray, alim: np.ndarray) -> Any:
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(P, axis=0), axis=1))])
    path = ta.SplineInterpolator(s / s[-1], P)
    cons = [
        ta.constraint.JointVelocityConstraint(np.column_stack([-vlim, vlim])),
        ta.constraint.JointAccelerationConstraint(np.column_stack([-alim, alim])),
    ]
    algo = ta.algorithm.TOPPRA(cons, path, parametrizer="ParametrizeConstAccel")
    return algo.compute_trajectory(0.0, 0.0)


def _sample_toppra(trajs: list[Any]) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    qs, vs, as_, total = [], [], [], 0.0
    for tr in trajs:
        ts = np.arange(0.0, tr.duration, DT)
        qs.append(tr(ts))
        vs.append(tr(ts, 1))
        as_.append(tr(ts, 2))
        total += float(tr.duration)
    return total, np.vstack(qs), np.vstack(vs), np.vstack(as_)


def _ruckig(P: np.ndarray, vlim: np.ndarray, alim: np.ndarray) -> Any:
    dof = P.shape[1]
    otg = ruckig.Ruckig(dof)
    out = []
    for a, b in itertools.pairwise(P):
        inp = ruckig.InputParameter(dof)
        inp.current_position, inp.target_position = a.tolist(), b.tolist()
        inp.current_velocity = inp.current_acceleration = [0.0] * dof
        inp.target_velocity = inp.target_acceleration = [0.0] * dof
        inp.max_velocity, inp.max_acceleration = vlim.tolist(), alim.tolist()
        inp.max_jerk = [JERK] * dof
        inp.synchronization = ruckig.Synchronization.Phase
        traj = ruckig.Trajectory(dof)
        result = otg.calculate(inp, traj)
        if result not in (ruckig.Result.Working, ruckig.Result.Finished):
            raise RuntimeError(f"ruckig: {result}")
        out.append(traj)
    return out


def _sample_ruckig(trajs: list[Any]) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    qs, vs, as_, total = [], [], [], 0.0
    for tr in trajs:
        for t in np.arange(0.0, tr.duration, DT):
            q, v, a = tr.at_time(float(t))
            qs.append(q)
            vs.append(v)
            as_.append(a)
        total += tr.duration
    return total, np.array(qs), np.array(vs), np.array(as_)


def compare_timing(robot: RobotModel, paths: list[tuple[Any, JointPath]]) -> dict[str, Any]:
    """Time every path with each method; return per-method medians and violation counts.

    ``paths`` holds (scene, path) pairs; the scene's world and posture check collisions.
    """
    rows: dict[str, list[dict[str, float]]] = {}
    for scene, path in paths:
        P = np.asarray(path.positions, dtype=float)
        keep = [0] + [k for k in range(1, len(P)) if np.abs(P[k] - P[k - 1]).max() > 1e-9]
        P = P[keep]
        if len(P) < 2:
            continue
        vlim, alim = _limits(robot, path)
        checker = scene.world.group_checker("left_arm")
        checker.set_fixed(scene.q_ref)
        methods = {
            "ours": lambda p=path: _ours(robot, p),
            "toppra_spline": lambda P=P, v=vlim, a=alim: _sample_toppra([_toppra(robot, P, v, a)]),
            "toppra_segments": lambda P=P, v=vlim, a=alim: _sample_toppra(
                [_toppra(robot, P[k : k + 2], v, a) for k in range(len(P) - 1)]
            ),
            "ruckig_segments": lambda P=P, v=vlim, a=alim: _sample_ruckig(_ruckig(P, v, a)),
        }
        for name, fn in methods.items():
            times = []
            for _ in range(3):
                t0 = time.perf_counter()
                duration, Q, V, A = fn()
                times.append(time.perf_counter() - t0)
            coll = any(not checker.is_valid(q) for q in Q[:: max(1, len(Q) // 2000)])
            rows.setdefault(name, []).append(
                {
                    "duration_s": duration,
                    "compute_ms": float(np.median(times)) * 1e3,
                    "v_ratio": float(np.max(np.abs(V) / vlim)),
                    "a_ratio": float(np.max(np.abs(A) / alim)) if len(A) else 0.0,
                    "off_path_mrad": _off_path(P, Q[:: max(1, len(Q) // 400)]) * 1e3,
                    "colliding": float(coll),
                }
            )
    out: dict[str, Any] = {}
    base = np.array([r["duration_s"] for r in rows["ours"]])
    for name, rs in rows.items():
        dur = np.array([r["duration_s"] for r in rs])
        out[name] = {
            "n": len(rs),
            "duration_median_s": round(float(np.median(dur)), 3),
            "duration_ratio_median": round(float(np.median(dur / base)), 3),
            "compute_median_ms": round(float(np.median([r["compute_ms"] for r in rs])), 3),
            "v_violations": int(sum(r["v_ratio"] > 1 + 1e-3 for r in rs)),
            "a_violations": int(sum(r["a_ratio"] > 1 + 1e-3 for r in rs)),
            "v_ratio_max": round(max(r["v_ratio"] for r in rs), 3),
            "a_ratio_max": round(max(r["a_ratio"] for r in rs), 3),
            "off_path_max_mrad": round(max(r["off_path_mrad"] for r in rs), 2),
            "colliding": int(sum(r["colliding"] for r in rs)),
        }
    return out


class OmplSimplified(ArmPlanner):
    """The planner with OMPL's PathSimplifier in place of ours (same budget and checks)."""

    def _ompl(self, start: np.ndarray, goals: list[np.ndarray], ik_s: float) -> JointPath:
        q, motion = self._q, self._motion
        limit = q.n_checks + self.max_checks
        t0 = time.perf_counter()
        path, name, text = None, "", ""
        for lazy in (True, False):
            name, text, rows = self._solve(
                start, goals, limit, lazy, simplify_checks=self.simplify_checks
            )
            if rows is None:
                break
            if all(motion.motion_ok(a, b) for a, b in itertools.pairwise(rows)):
                path = rows
                break
            q.n_replans += 1
        if path is None:
            raise PlanningError(name, f"no path ({text})")
        self._stats(self.planner, name, len(path), ik_s=ik_s, solve_s=time.perf_counter() - t0)
        return self._path(path)


def compare_simplifiers(robot: RobotModel, queries: list[Any]) -> dict[str, Any]:
    """Plan the OMPL queries (those the straight segment does not solve) with both."""
    rows: dict[str, list[tuple[float, float, int]]] = {"ours": [], "ompl_pathsimplifier": []}
    for qu in queries:
        if ArmPlanner(robot, qu.scene.world, "left_arm").segment_valid(
            qu.q_full, qu.q_full[robot.group_indices("left_arm")], qu.goal
        ):
            continue
        for name, cls in (("ours", ArmPlanner), ("ompl_pathsimplifier", OmplSimplified)):
            planner = cls(robot, qu.scene.world, "left_arm")
            t0 = time.perf_counter()
            try:
                path = planner.plan_to_joints(qu.q_full, qu.goal)
            except PlanningError:
                continue
            dt = time.perf_counter() - t0
            assert planner.last_stats is not None
            lever = np.asarray(planner._lever)
            m = float(np.abs(np.diff(path.positions, axis=0) * lever).max(axis=1).sum())
            rows[name].append((dt * 1e3, m, planner.last_stats.n_checks))
    out = {}
    for name, rs in rows.items():
        a = np.array(rs)
        out[name] = {
            "n": len(rs),
            "median_ms": round(float(np.median(a[:, 0])), 3),
            "p95_ms": round(float(np.percentile(a[:, 0], 95)), 3),
            "length_median_m": round(float(np.median(a[:, 1])), 3),
            "checks_median": float(np.median(a[:, 2])),
        }
    return out
