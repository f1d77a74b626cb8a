"""A detected frame projected onto gravity's upright.

Doors are vertical. A marker detection with a few degrees of rotation noise gives a `doors`
frame whose z axis leans; rejecting it would throw away a good position for a small, known
error. `project_upright` keeps the frame's origin and heading (its x axis projected onto the
horizontal plane) and makes its z axis the upright. Only a frame that cannot be a door seen
by a camera (its x axis within `max_tilt` of vertical, or non-finite) is impossible.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

from dooropen.exceptions import DoorOpenError

__all__ = ["MAX_TILT", "ImpossibleFrameError", "UprightFrame", "project_upright"]

#: A frame tilted more than this from upright cannot be a door's detection [rad] (60°).
MAX_TILT = math.radians(60.0)


class ImpossibleFrameError(DoorOpenError):
    """The frame cannot be a detected door (non-finite, or tilted beyond any noise)."""


@dataclass(frozen=True)
class UprightFrame:
    """A frame made upright.

    Attributes:
        T: The upright frame (same origin, heading kept, z along `up`).
        tilt: Angle between the original frame's z axis and the upright [rad].
    """

    T: pin.SE3
    tilt: float


def project_upright(
    T: pin.SE3, up: ArrayLike = (0.0, 0.0, 1.0), *, max_tilt: float = MAX_TILT
) -> UprightFrame:
    """Project a frame onto the upright: keep origin and heading, make z point along `up`.

    Args:
        T: The frame's pose in a gravity-aligned parent (e.g. `odom_combined`).
        up: The upright in that parent (default +z).
        max_tilt: Largest tilt of the frame's z axis from `up` that is still plausible [rad].

    Returns:
        The upright frame, with the tilt removed.

    Raises:
        ImpossibleFrameError: Non-finite pose, tilt beyond `max_tilt`, or the x axis vertical.
    """
    R, t = np.asarray(T.rotation), np.asarray(T.translation)
    if not (np.all(np.isfinite(R)) and np.all(np.isfinite(t))):
        raise ImpossibleFrameError("the frame's pose is not finite")
    z = np.asarray(up, float)
    z = z / np.linalg.norm(z)
    tilt = math.acos(max(-1.0, min(1.0, float(R[:, 2] @ z))))
    if tilt > max_tilt:
        raise ImpossibleFrameError(
            f"the frame's z axis is {math.degrees(tilt):.0f}° from the upright "
            f"(at most {math.degrees(max_tilt):.0f}° is plausible for a door)"
        )
    x = R[:, 0] - (R[:, 0] @ z) * z
    if np.linalg.norm(x) < 1e-6:
        raise ImpossibleFrameError("the frame's x axis is vertical: no heading")
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R_up = np.column_stack([x, y, z])
    return UprightFrame(pin.SE3(R_up, t.copy()), tilt)
