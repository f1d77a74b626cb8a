"""Time parameterisation of joint paths (MoveIt's ``trajectory_processing`` step).

:func:`time_parameterize` times a path under the URDF velocity limits and an acceleration
limit: the path is cut at its corners (where it must stop to be followed exactly), and each
piece gets a time-optimal trapezoidal speed profile along its arc length, all joints
synchronised, so the trajectory stays on the checked path.
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import RobotModel
from dooropen.planning.paths import JointPath, Trajectory

__all__ = ["time_parameterize"]

_CORNER = 0.1  # [rad] direction change above which a timed path stops at the waypoint
_DEFAULT_VMAX = 1.0  # [rad/s] for joints without a URDF velocity limit


def _segment_profile(
    length: float, v0: float, v1: float, vmax: float, amax: float
) -> tuple[float, float, float, float]:
    """Return (t_acc, t_cruise, t_dec, v_peak) of a trapezoid from v0 to v1 over ``length``."""
    vp = min(vmax, math.sqrt(max(amax * length + 0.5 * (v0 * v0 + v1 * v1), 0.0)))
    vp = max(vp, v0, v1)
    t_acc, t_dec = (vp - v0) / amax, (vp - v1) / amax
    d_cruise = length - (vp * vp - v0 * v0) / (2 * amax) - (vp * vp - v1 * v1) / (2 * amax)
    t_cruise = max(d_cruise, 0.0) / vp if vp > 0 else 0.0
    return t_acc, t_cruise, t_dec, vp


def _segment_state(
    t: float, v0: float, profile: tuple[float, float, float, float], amax: float
) -> tuple[float, float]:
    """Return (distance [m or rad], speed) along a segment at time t of its profile."""
    t_acc, t_cruise, t_dec, vp = profile
    if t <= t_acc:
        return v0 * t + 0.5 * amax * t * t, v0 + amax * t
    s_acc = v0 * t_acc + 0.5 * amax * t_acc * t_acc
    if t <= t_acc + t_cruise:
        return s_acc + vp * (t - t_acc), vp
    tau = min(t - t_acc - t_cruise, t_dec)
    return s_acc + vp * t_cruise + vp * tau - 0.5 * amax * tau * tau, vp - amax * tau


def time_parameterize(
    path: JointPath,
    robot: RobotModel,
    *,
    vel_scale: float = 1.0,
    acc_limit: float | np.ndarray = 2.0,
    min_duration: float = 0.0,
    sample_dt: float = 0.02,
    seg_speed: np.ndarray | None = None,
) -> Trajectory:
    r"""Time a joint path under velocity and acceleration limits (synchronised trapezoids).

    The path is cut where its direction (in joint space scaled by the velocity limits) turns
    by more than 0.1 rad; it comes to rest there. Along each piece the arc length :math:`s`
    follows the time-optimal profile with :math:`|\dot s\, u_i| \le v_i` and
    :math:`|\ddot s\, u_i| \le a_i` on every segment (direction :math:`u`), by a forward and a
    backward pass over the waypoint speeds. All joints move together, on the path.

    Args:
        path: The path (its joint names are looked up in ``robot``).
        robot: The model (URDF velocity limits).
        vel_scale: Factor on the velocity limits, in (0, 1].
        acc_limit: Acceleration limit [rad/s^2] (a scalar or one per joint).
        min_duration: Stretch the trajectory to last at least this long [s].
        sample_dt: Largest time between samples [s] (the backend interpolates linearly).
        seg_speed: Optional largest speed along the path on each of its segments (between
            consecutive waypoints) [rad/s of joint-space arc length; inf: no cap], e.g. from
            a Cartesian speed limit near a contact; the speed changes within the acceleration
            limit, without stopping.

    Returns:
        Samples at every waypoint and at most ``sample_dt`` apart.

    Raises:
        InvalidSpecError: If a limit is not positive or a joint is unknown.
    """
    problems = []
    if not (0 < vel_scale <= 1.0):
        problems.append(f"vel_scale must be in (0, 1], got {vel_scale!r}")
    acc = np.broadcast_to(np.asarray(acc_limit, dtype=float), (len(path.names),)).copy()
    if not np.all((acc > 0) & np.isfinite(acc)):
        problems.append(f"acc_limit must be finite and > 0, got {acc_limit!r}")
    if not (math.isfinite(min_duration) and min_duration >= 0):
        problems.append(f"min_duration must be finite and >= 0 s, got {min_duration!r}")
    if not (math.isfinite(sample_dt) and sample_dt > 0):
        problems.append(f"sample_dt must be finite and > 0 s, got {sample_dt!r}")
    if seg_speed is not None:
        seg_speed = np.asarray(seg_speed, dtype=float)
        if seg_speed.shape != (max(len(path.positions) - 1, 0),) or not np.all(seg_speed > 0):
            problems.append(
                f"seg_speed must hold one speed > 0 per segment ({len(path.positions) - 1}), "
                f"got shape {seg_speed.shape}"
            )
    if problems:
        raise InvalidSpecError(problems)
    idx = np.array([robot.joint_index(n) for n in path.names], dtype=int)
    vel = np.asarray(robot.velocity_limits(), dtype=float)[idx]
    vel = np.where(np.isfinite(vel) & (vel > 0), vel, _DEFAULT_VMAX) * vel_scale
    P = np.asarray(path.positions, dtype=float)
    keep = [0] + [k for k in range(1, len(P)) if np.abs(P[k] - P[k - 1]).max() > 1e-9]
    P = P[keep]
    k_dim = P.shape[1]
    if len(P) == 1:
        rest = np.array([0.0, min_duration]) if min_duration > 0 else np.zeros(1)
        return Trajectory(
            path.names, rest, np.repeat(P, len(rest), axis=0), np.zeros((len(rest), k_dim))
        )
    D = np.diff(P, axis=0)
    L = np.linalg.norm(D, axis=1)
    U = D / L[:, None]
    with np.errstate(divide="ignore"):
        V = np.min(vel / np.abs(U), axis=1)
        A = np.min(acc / np.abs(U), axis=1)
    if seg_speed is not None:  # each kept segment: the caps of the input segments it spans
        V = np.minimum(V, [seg_speed[a:b].min() for a, b in itertools.pairwise(keep)])
    # Waypoint speeds: 0 at the ends and at corners, else limited by both neighbours.
    n_seg = len(D)
    W = U / vel
    W /= np.linalg.norm(W, axis=1)[:, None]
    v = np.zeros(n_seg + 1)
    for j in range(1, n_seg):
        cos = float(np.clip(W[j - 1] @ W[j], -1.0, 1.0))
        v[j] = min(V[j - 1], V[j]) if math.acos(cos) <= _CORNER else 0.0
    for j in range(n_seg):  # forward pass
        v[j + 1] = min(v[j + 1], math.sqrt(v[j] ** 2 + 2 * A[j] * L[j]))
    for j in range(n_seg - 1, -1, -1):  # backward pass
        v[j] = min(v[j], math.sqrt(v[j + 1] ** 2 + 2 * A[j] * L[j]))
    times: list[float] = [0.0]
    pos: list[np.ndarray] = [P[0]]
    vels: list[np.ndarray] = [U[0] * v[0]]
    t0 = 0.0
    for j in range(n_seg):
        prof = _segment_profile(float(L[j]), v[j], v[j + 1], float(V[j]), float(A[j]))
        dur = prof[0] + prof[1] + prof[2]
        n_samples = max(1, math.ceil(dur / sample_dt - 1e-9))
        for m in range(1, n_samples + 1):
            t = dur * m / n_samples
            s, sd = _segment_state(t, v[j], prof, float(A[j]))
            s = min(s, float(L[j]))
            times.append(t0 + t)
            pos.append(P[j + 1] if m == n_samples else P[j] + U[j] * s)
            nxt = U[j + 1] if (m == n_samples and j + 1 < n_seg) else U[j]
            vels.append(nxt * (v[j + 1] if m == n_samples else sd))
        t0 += dur
    T = np.array(times)
    Vel = np.array(vels)
    if min_duration > T[-1] > 0:
        factor = min_duration / T[-1]
        T, Vel = T * factor, Vel / factor
    return Trajectory(path.names, T, np.array(pos), Vel)
