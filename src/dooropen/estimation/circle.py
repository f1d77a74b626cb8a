r"""A circle in 3-D fitted to noisy points: a mechanism's axis from the hand's measured path.

Jain & Kemp (2010) opened doors and drawers they had never seen by fitting the mechanism's
radius and centre to the path of a compliant hand as it moved, and moving the next equilibrium
point along the estimated arc. `fit_circle` is that fit for a revolute mechanism (a door's
hinge, a lever's axis):

1. the plane: the points' centroid and, as its normal, the direction of least spread (SVD), or
   a known axis direction (`axis=`) when the arc is too short for the plane to be observable
   (a door's hinge is vertical; a lever's axis is the door's normal);
2. the circle in that plane: the algebraic (Kåsa) fit, refined by Gauss-Newton on the
   geometric residuals :math:`r_i = \lVert p_i - c \rVert - \rho`.

The axis' sign follows the motion: the points, in order, turn positively about it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dooropen.exceptions import DoorOpenError

__all__ = ["CircleFit", "EstimationError", "fit_circle"]


class EstimationError(DoorOpenError):
    """The data do not determine the estimate (too few points, collinear, no arc)."""


@dataclass(frozen=True)
class CircleFit:
    """A circle fitted to points.

    Attributes:
        centre: Centre of the circle (a point on the axis) [m], shape (3,).
        axis: Unit axis; the points turn positively about it in their order.
        radius: Radius [m].
        rms: Root-mean-square distance of the points from the circle [m] (in-plane and out).
        swept: Angle swept from the first to the last point about the axis [rad].
        n: Number of points used.
        u: Unit direction from the centre to the first point, perpendicular to the axis.
    """

    centre: np.ndarray
    axis: np.ndarray
    radius: float
    rms: float
    swept: float
    n: int
    u: np.ndarray

    def angle_of(self, point: ArrayLike) -> float:
        """Angle of a point about the axis, from the first fitted point's direction [rad]."""
        return float(_angle(self, np.asarray(point, float)))

    def point_at(self, start: ArrayLike, angle: float) -> np.ndarray:
        """`start` rotated by `angle` [rad] about the fitted axis."""
        p = np.asarray(start, float) - self.centre
        k = self.axis
        c, s = math.cos(angle), math.sin(angle)
        return self.centre + p * c + np.cross(k, p) * s + k * np.dot(k, p) * (1 - c)


def _angle(fit: CircleFit, p: np.ndarray) -> float:
    u = fit.u
    v = np.cross(fit.axis, u)
    d = p - fit.centre
    return math.atan2(float(d @ v), float(d @ u))


def fit_circle(
    points: ArrayLike, axis: ArrayLike | None = None, *, min_swept: float = 0.02
) -> CircleFit:
    """Fit a circle (centre, axis, radius) to 3-D points.

    Args:
        points: (n, 3) points in order along the path [m], n >= 3 (>= 4 without `axis`).
        axis: A known axis direction (its sign is ignored); None to estimate it from the
            points' plane.
        min_swept: Smallest angle the points must sweep about the fitted centre [rad].

    Returns:
        The fit; `axis` is oriented so that the points turn positively about it.

    Raises:
        EstimationError: Too few points, non-finite values, collinear points, a degenerate
            axis, or an arc shorter than `min_swept`.
    """
    p = np.asarray(points, float)
    need = 3 if axis is not None else 4
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < need:
        raise EstimationError(f"need at least {need} points of shape (n, 3), got {p.shape}")
    if not np.all(np.isfinite(p)):
        raise EstimationError("points must be finite")
    mean = p.mean(axis=0)
    q = p - mean
    _, sv, vt = np.linalg.svd(q, full_matrices=False)
    if sv[0] < 1e-9:
        raise EstimationError("the points coincide")
    if axis is None:
        if sv[1] < 1e-3 * sv[0]:
            raise EstimationError("the points are collinear: no circle")
        n = vt[2]
    else:
        n = np.asarray(axis, float).reshape(3)
        norm = float(np.linalg.norm(n))
        if not math.isfinite(norm) or norm < 1e-9:
            raise EstimationError(f"axis must be a non-zero finite vector, got {axis!r}")
        n = n / norm
    # An in-plane basis (u, v); the first point's direction is u after the fit.
    u0 = q[np.argmax(np.linalg.norm(q - (q @ n)[:, None] * n, axis=1))]
    u0 = u0 - (u0 @ n) * n
    if np.linalg.norm(u0) < 1e-12:
        raise EstimationError("the points lie along the axis")
    u0 /= np.linalg.norm(u0)
    v0 = np.cross(n, u0)
    xy = np.column_stack([q @ u0, q @ v0])
    # Kåsa: x² + y² = 2 a x + 2 b y + c, linear least squares.
    A = np.column_stack([2 * xy, np.ones(len(xy))])
    rhs = (xy**2).sum(axis=1)
    sol, *_ = np.linalg.lstsq(A, rhs, rcond=None)
    c2 = sol[:2]
    rho = math.sqrt(max(float(sol[2] + c2 @ c2), 0.0))
    if not math.isfinite(rho) or rho <= 0:
        raise EstimationError("no circle fits the points")
    for _ in range(20):  # Gauss-Newton on the geometric distance
        d = xy - c2
        dist = np.linalg.norm(d, axis=1)
        if np.any(dist < 1e-12):
            break
        J = np.column_stack([-d / dist[:, None], -np.ones(len(xy))])
        r = dist - rho
        step, *_ = np.linalg.lstsq(J, -r, rcond=None)
        c2, rho = c2 + step[:2], rho + float(step[2])
        if np.linalg.norm(step) < 1e-12:
            break
    centre = mean + c2[0] * u0 + c2[1] * v0
    d3 = p - centre
    ang = np.unwrap(np.arctan2(d3 @ v0, d3 @ u0))
    swept = float(ang[-1] - ang[0])
    if swept < 0:  # orient the axis so that the path turns positively
        n, v0, ang, swept = -n, -v0, -ang, -swept
    if swept < min_swept:
        raise EstimationError(
            f"the points sweep only {swept:.3f} rad about the fitted centre (need {min_swept})"
        )
    inplane = np.linalg.norm(d3 - (d3 @ n)[:, None] * n, axis=1) - rho
    off = d3 @ n
    rms = float(np.sqrt(np.mean(inplane**2 + off**2)))
    u = d3[0] - (d3[0] @ n) * n
    return CircleFit(centre, n, float(abs(rho)), rms, swept, len(p), u / np.linalg.norm(u))
