r"""A door's hinge from the short path of a hand that pushes it (and a prior from the frames).

While the hand pushes a door open by a tenth of a radian, its path at 0.8 m from the hinge
bends by about a millimetre: the circle's radius is barely observable, but the path's
direction is, and a door turns about a vertical axis, so the hinge lies on the horizontal
line through the path perpendicular to it. `estimate_hinge` puts the hinge on that line at
the prior's distance (the described door's radius at the hand), and moves it toward the
circle fitted to the path (`fit_circle` with the known axis, Jain & Kemp 2010) by how much
better the circle knows the radius than the frames do.

The circle's radius comes from the path's sagitta, and the path's errors are not only white:
a hand on a lever's bar slides along it (the bar runs along the leaf, so a slide is radial)
and odometry drifts with the base, by millimetres over an arc and smoothly, so a smooth
millimetre of the path's bend is indistinguishable from curvature (soak episode 186: a
0.85 m leaf read as 1.17 m from a 0.13 rad arc with 0.2 mm of residual, the planning world's
wall on the arm). The sagitta is therefore known to `GRIP_SLIP` at best, however many points
the path has, and the frames' hinge to `PRIOR_SIGMA`: the two radii are weighed by their
variances. Over a hold's arc (a few tenths of a radian) the frames' radius wins; past about a
radian the circle does. A prior that points the wrong way (the door turned about another
hinge) is corrected in direction by the path.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dooropen.estimation.circle import EstimationError, fit_circle

__all__ = ["GRIP_SLIP", "PRIOR_SIGMA", "HingeEstimate", "circle_weight", "estimate_hinge"]

#: 1 σ of the frames' hinge in the horizontal plane [m]: the detector's noise (about 1 cm at
#: 2 m) and the odometry's drift since the marker was seen.
PRIOR_SIGMA = 0.02
#: 1 σ of the smooth error of the path's bend [m]: the grip sliding along a lever's bar (up to
#: 2.5 mm over a hold in the soak) and the odometry's drift while the base moves; it does not
#: average out over the path's points.
GRIP_SLIP = 0.003


@dataclass(frozen=True)
class HingeEstimate:
    """A hinge axis estimated from a hand's path.

    Attributes:
        centre: A point of the hinge axis, at the height of the path's start [m], shape (3,).
        axis: Unit axis (the given one, oriented so that the path turns positively).
        radius: Distance of the path's start from the axis [m].
        method: `circle` (the path's curvature weighs more than the prior's radius) or
            `tangent` (the path's direction and mostly the prior's radius).
        travel: Length of the path's chord [m].
        moved: Distance of `centre` from the prior's centre (in the horizontal plane) [m].
        weight: The circle's share of the estimate, 0 (the prior's radius) to 1 (the
            circle's centre).
    """

    centre: np.ndarray
    axis: np.ndarray
    radius: float
    method: str
    travel: float
    moved: float
    weight: float = 0.0


def _flat(v: np.ndarray, k: np.ndarray) -> np.ndarray:
    return v - (v @ k) * k


def estimate_hinge(
    points: ArrayLike,
    axis: ArrayLike,
    prior_centre: ArrayLike,
    *,
    min_travel: float = 0.01,
    radius_range: tuple[float, float] = (0.3, 2.0),
    prior_sigma: float = PRIOR_SIGMA,
    slip: float = GRIP_SLIP,
) -> HingeEstimate:
    """Estimate the hinge from the hand's path while it pushes the door.

    Args:
        points: (n, 3) hand positions in order [m], n >= 3.
        axis: The hinge's direction (vertical; the sign is ignored).
        prior_centre: A point of the hinge axis as described (the frames) [m].
        min_travel: Shortest chord that gives a direction [m].
        radius_range: Plausible distances of the hand from a hinge [m]; a circle outside
            them is not used.
        prior_sigma: 1 σ of the prior's hinge in the horizontal plane [m].
        slip: 1 σ of the smooth error of the path's bend (sagitta) [m].

    Returns:
        The estimate.

    Raises:
        EstimationError: Too few or non-finite points, a path shorter than `min_travel`, or
            a prior on the path's line (no side to put the hinge on).
    """
    p = np.asarray(points, float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 3 or not np.all(np.isfinite(p)):
        raise EstimationError(f"need at least 3 finite points of shape (n, 3), got {p.shape}")
    k = np.asarray(axis, float).reshape(3)
    if not (np.all(np.isfinite(k)) and np.linalg.norm(k) > 1e-9):
        raise EstimationError(f"axis must be a non-zero finite vector, got {axis!r}")
    k = k / np.linalg.norm(k)
    c0 = np.asarray(prior_centre, float).reshape(3)
    start = p[0]
    flat = np.array([_flat(q - start, k) for q in p])
    chord = flat[-1]
    travel = float(np.linalg.norm(chord))
    if travel < min_travel:
        raise EstimationError(
            f"the hand moved {travel * 1000:.1f} mm (need {min_travel * 1000:.0f})"
        )
    # The path's direction: the principal direction of the horizontal points, along the chord.
    _, _, vt = np.linalg.svd(flat - flat.mean(axis=0), full_matrices=False)
    t = vt[0] if vt[0] @ chord > 0 else -vt[0]
    normal = np.cross(k, t)  # horizontal, perpendicular to the path
    to_prior = _flat(c0 - start, k)
    side = float(to_prior @ normal)
    if abs(side) < 1e-6:
        raise EstimationError("the prior hinge lies on the path's line")
    radius = float(np.linalg.norm(to_prior))
    # The centre lies on the chord's perpendicular bisector (the principal direction of a short
    # arc is its chord's), `radius` from the start.
    mid = start + chord / 2
    depth = math.sqrt(max(radius**2 - (travel / 2) ** 2, 0.0))
    centre = mid + math.copysign(depth, side) * normal
    weight = 0.0
    try:
        fit = fit_circle(p, axis=k, min_swept=0.0)
        lo, hi = radius_range
        on_axis = fit.centre + ((start - fit.centre) @ k) * k
        # (a path bent away from the prior's side is bent by its errors, not by this hinge)
        if lo <= fit.radius <= hi and float(_flat(on_axis - start, k) @ normal) * side > 0:
            weight = circle_weight(fit.radius, fit.swept, fit.rms, prior_sigma, slip)
            centre = centre + weight * _flat(on_axis - centre, k)
            radius = float(np.linalg.norm(_flat(start - centre, k)))
    except EstimationError:
        pass
    method = "circle" if weight > 0.5 else "tangent"
    sign = 1.0 if float(np.cross(_flat(start - centre, k), chord) @ k) > 0 else -1.0
    moved = float(np.linalg.norm(_flat(centre - c0, k)))
    return HingeEstimate(centre, sign * k, radius, method, travel, moved, weight)


def circle_weight(
    radius: float, swept: float, rms: float, prior_sigma: float, slip: float
) -> float:
    """The circle's share against the prior: the inverse-variance weight of its radius.

    The radius follows from the sagitta `s = radius (1 - cos(swept / 2))`, so an error `ds`
    of the sagitta is an error `radius ds / s` of the radius; the sagitta is known to
    `hypot(rms, slip)` (the residual and the path's smooth error).

    Args:
        radius: The circle's radius [m].
        swept: The angle the path sweeps about its centre [rad].
        rms: The fit's residual [m].
        prior_sigma: 1 σ of the prior's radius [m].
        slip: 1 σ of the smooth error of the path's bend [m].

    Returns:
        The weight in [0, 1]: 0 for a straight path, toward 1 as the arc bends far beyond
        its errors.
    """
    sagitta = radius * (1.0 - math.cos(swept / 2.0))
    if sagitta <= 0.0:
        return 0.0
    sigma = radius * math.hypot(rms, slip) / sagitta
    return prior_sigma**2 / (prior_sigma**2 + sigma**2)
