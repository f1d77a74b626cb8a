r"""A door's hinge from the short path of a hand that pushes it (and a prior from the frames).

While the hand pushes a door open by a tenth of a radian, its path at 0.8 m from the hinge
bends by about a millimetre: the circle's radius is barely observable, but the path's
direction is, and a door turns about a vertical axis, so the hinge lies on the horizontal
line through the path perpendicular to it. `estimate_hinge` puts the hinge on that line at
the prior's distance (the described door's radius at the hand), and when the arc is long and
clean enough for a circle (`fit_circle` with the known axis, Jain & Kemp 2010) trusts the
circle instead. A prior that points the wrong way (the door turned about another hinge) is
corrected in direction; its distance stays the prior's until the arc says otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dooropen.estimation.circle import EstimationError, fit_circle

__all__ = ["HingeEstimate", "estimate_hinge"]

#: The circle is trusted when its sagitta is this many times the fit's residual.
SAGITTA_RATIO = 8.0


@dataclass(frozen=True)
class HingeEstimate:
    """A hinge axis estimated from a hand's path.

    Attributes:
        centre: A point of the hinge axis, at the height of the path's start [m], shape (3,).
        axis: Unit axis (the given one, oriented so that the path turns positively).
        radius: Distance of the path's start from the axis [m].
        method: `circle` (fitted to the path's curvature) or `tangent` (the path's direction
            and the prior's radius).
        travel: Length of the path's chord [m].
        moved: Distance of `centre` from the prior's centre (in the horizontal plane) [m].
    """

    centre: np.ndarray
    axis: np.ndarray
    radius: float
    method: str
    travel: float
    moved: float


def _flat(v: np.ndarray, k: np.ndarray) -> np.ndarray:
    return v - (v @ k) * k


def estimate_hinge(
    points: ArrayLike,
    axis: ArrayLike,
    prior_centre: ArrayLike,
    *,
    min_travel: float = 0.01,
    radius_range: tuple[float, float] = (0.3, 2.0),
) -> HingeEstimate:
    """Estimate the hinge from the hand's path while it pushes the door.

    Args:
        points: (n, 3) hand positions in order [m], n >= 3.
        axis: The hinge's direction (vertical; the sign is ignored).
        prior_centre: A point of the hinge axis as described (the frames) [m].
        min_travel: Shortest chord that gives a direction [m].
        radius_range: Plausible distances of the hand from a hinge [m]; a circle outside
            them is not trusted.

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
    method = "tangent"
    try:
        fit = fit_circle(p, axis=k, min_swept=0.0)
        sagitta = fit.radius * (1 - math.cos(fit.swept / 2))
        lo, hi = radius_range
        if lo <= fit.radius <= hi and sagitta > SAGITTA_RATIO * max(fit.rms, 1e-4):
            centre = fit.centre + ((start - fit.centre) @ k) * k
            radius = float(np.linalg.norm(_flat(start - centre, k)))
            method = "circle"
    except EstimationError:
        pass
    sign = 1.0 if float(np.cross(_flat(start - centre, k), chord) @ k) > 0 else -1.0
    moved = float(np.linalg.norm(_flat(centre - c0, k)))
    return HingeEstimate(centre, sign * k, radius, method, travel, moved)
