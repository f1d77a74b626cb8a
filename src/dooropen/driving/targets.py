"""Goals given in any frame of the `FrameTree`, checked and resolved into odometry.

Targets in other frames are resolved once, at the start of an operation, with
``tree.lookup_transform("odom_combined", frame)`` at the latest common time (the goal is then a
fixed point of ``odom_combined``), or at every tick when tracked. A target whose frame hangs
below ``base_footprint`` cannot be tracked (it would move with the robot). Points may be given
in any frame; poses, angles and paths need an upright frame (z axis within 8° of vertical).

Units: m, rad.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from dooropen.exceptions import InvalidSpecError
from dooropen.frames import FrameTree

__all__ = [
    "BASE_FRAME",
    "ODOM_FRAME",
    "check_finite",
    "check_trackable",
    "goal_in_odom",
    "point3",
    "pose_in_odom",
]

ODOM_FRAME = "odom_combined"
BASE_FRAME = "base_footprint"
_UPRIGHT_COS = math.cos(math.radians(8.0))
Vec = npt.NDArray[np.float64]


def check_finite(**values: float) -> None:
    """Raise `InvalidSpecError` naming every value that is not a finite number."""
    bad = [
        f"{k} must be a finite number, got {v!r}"
        for k, v in values.items()
        if not (isinstance(v, (int, float)) and math.isfinite(v))
    ]
    if bad:
        raise InvalidSpecError(bad)


def point3(point: Sequence[float]) -> Vec:
    """(x, y) or (x, y, z) [m] as a 3-vector (z = 0 if not given)."""
    pt = np.asarray(point, dtype=float)
    if pt.shape == (2,):
        pt = np.append(pt, 0.0)
    if pt.shape != (3,) or not np.all(np.isfinite(pt)):
        raise InvalidSpecError([f"point must be 2 or 3 finite numbers [m], got {point!r}"])
    return pt


def check_trackable(tree: FrameTree, frame: str) -> None:
    """Refuse to track a target in `frame` if it hangs below `base_footprint`."""
    f: str | None = frame
    while f is not None:
        if f == BASE_FRAME:
            raise InvalidSpecError(
                [
                    f"cannot track a target in {frame!r}: it moves with {BASE_FRAME!r}; "
                    "use track=False (resolved once at the start)"
                ]
            )
        f = tree.parent_of(f)


def goal_in_odom(
    tree: FrameTree, point: Sequence[float], frame: str, track: bool
) -> Callable[[], Vec]:
    """The goal (x, y) in odom: looked up now (fixed), or at every call if `track`."""

    p = point3(point)

    def get() -> Vec:
        return tree.transform_point(ODOM_FRAME, frame, p)[:2]

    if track:
        check_trackable(tree, frame)
        return get
    fixed = get()
    return lambda: fixed


def pose_in_odom(tree: FrameTree, x: float, y: float, yaw: float, frame: str) -> Vec:
    """The planar pose (x [m], y [m], yaw [rad]) in upright `frame`, in odom.

    Raises:
        InvalidSpecError: `frame` is not upright.
        TransformError: `frame` cannot be looked up.
    """
    T = tree.lookup_transform(ODOM_FRAME, frame)
    R = T.rotation
    if R[2, 2] < _UPRIGHT_COS:
        raise InvalidSpecError(
            [
                f"frame {frame!r} is not upright (its z axis is "
                f"{math.degrees(math.acos(min(1.0, max(-1.0, R[2, 2])))):.0f}° from vertical); "
                f"give poses, angles and paths in an upright frame such as 'doors' or "
                f"{ODOM_FRAME!r}"
            ]
        )
    pos = T.act(np.array([x, y, 0.0]))
    h = R @ np.array([math.cos(yaw), math.sin(yaw), 0.0])
    return np.array([pos[0], pos[1], math.atan2(h[1], h[0])])
