"""Primitive obstacles of the environment (boxes and capsules) in ``base_footprint``."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import coal
import numpy as np
import pinocchio as pin

from dooropen.exceptions import InvalidSpecError

__all__ = ["Obstacle"]

_N_SIZES = {"box": 3, "capsule": 2}  # sizes of each shape


@dataclass(frozen=True)
class Obstacle:
    """A primitive obstacle of the environment.

    Attributes:
        name: Unique name (the allowed-collision list refers to it).
        shape: ``"box"`` or ``"capsule"``.
        T_base: Pose of the shape's centre in ``base_footprint``.
        size: Box half extents ``(hx, hy, hz)`` [m], or capsule ``(radius, half_length)`` [m]
            with the segment along the local z axis.

    Raises:
        InvalidSpecError: If the shape, size or pose is invalid.
    """

    name: str
    shape: Literal["box", "capsule"]
    T_base: pin.SE3
    size: tuple[float, ...]

    def __post_init__(self) -> None:
        flat: tuple[float, ...] | None
        try:  # (a flat tuple: the common case, without numpy's dispatch)
            flat = tuple(map(float, self.size)) if type(self.size) is tuple else None
        except TypeError:
            flat = None
        size = flat or tuple(float(s) for s in np.ravel(np.asarray(self.size, dtype=float)))
        T = self.T_base
        n = _N_SIZES.get(self.shape)
        if not (
            isinstance(self.name, str)
            and self.name
            and n == len(size)
            and all(math.isfinite(s) and s >= 0 for s in size)
            and (size[0] > 0 if n == 2 else all(s > 0 for s in size))
            and isinstance(T, pin.SE3)
            and np.isfinite(T.homogeneous).all()
        ):
            self._raise(size)
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "T_base", pin.SE3(T))

    def _raise(self, size: tuple[float, ...]) -> None:
        """Raise what is wrong with the fields (`size` as floats).

        Raises:
            InvalidSpecError: Always (each problem named).
        """
        problems = []
        if not isinstance(self.name, str) or not self.name:
            problems.append(f"obstacle name must be a non-empty str, got {self.name!r}")
        n = _N_SIZES.get(self.shape)
        if n is None:
            problems.append(f"obstacle shape must be 'box' or 'capsule', got {self.shape!r}")
        if n is not None and (len(size) != n or not all(math.isfinite(s) for s in size)):
            problems.append(f"{self.shape} {self.name!r} needs {n} finite sizes, got {self.size!r}")
        elif any(s < 0 for s in size) or (self.shape == "box" and any(s == 0 for s in size)):
            problems.append(f"sizes of {self.name!r} must be > 0 m, got {size}")
        elif self.shape == "capsule" and size[0] <= 0:
            problems.append(f"capsule {self.name!r} needs a radius > 0 m, got {size[0]}")
        if not isinstance(self.T_base, pin.SE3):
            problems.append(f"T_base of {self.name!r} must be a pin.SE3")
        elif not (np.all(np.isfinite(self.T_base.homogeneous))):
            problems.append(f"T_base of {self.name!r} is not finite")
        raise InvalidSpecError(problems)

    def geometry(self) -> coal.ShapeBase:
        """Return the coal shape (full lengths, as coal takes them)."""
        if self.shape == "box":
            return coal.Box(*(2.0 * np.array(self.size)))
        return coal.Capsule(self.size[0], 2.0 * self.size[1])
