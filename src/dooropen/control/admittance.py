r"""Admittance over position servos: the measured contact force shifts the commanded pose.

The offset :math:`x` of the commanded hand position from its nominal path obeys

.. math:: D \dot x + K x = F_{ext} - F_{des}

per axis (a spring-damper without mass: the arm's stiff position servos follow the command),
so a steady force :math:`F` leaves the hand :math:`F/K` off its path, an axis with
:math:`K = 0` is free (it follows the force at :math:`F/D` m/s), and the force the servos must
build to keep the hand on a wrong path stays near :math:`K \cdot` (the path's error). The
offset's speed and size are clipped (explicit limits), so a large force cannot throw the hand.
This is Jain & Kemp's equilibrium-point idea: the mechanism, not the plan, guides the hand.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from dooropen.exceptions import InvalidSpecError
from dooropen.vec import norm

__all__ = ["Admittance", "AdmittanceGains"]


@dataclass(frozen=True)
class AdmittanceGains:
    """Gains and limits of the admittance.

    Attributes:
        stiffness: K per axis [N/m] (0: free along that axis).
        damping: D per axis [N·s/m] (> 0).
        max_offset: Largest norm of the offset [m].
        max_speed: Largest speed of the offset [m/s].
        deadband: Force below which nothing moves [N] (sensor noise, friction).
    """

    stiffness: tuple[float, float, float] = (300.0, 300.0, 300.0)
    damping: tuple[float, float, float] = (150.0, 150.0, 150.0)
    max_offset: float = 0.05
    max_speed: float = 0.1
    deadband: float = 1.0

    def __post_init__(self) -> None:
        k, d = np.asarray(self.stiffness, float), np.asarray(self.damping, float)
        problems = []
        if k.shape != (3,) or not np.all(np.isfinite(k)) or np.any(k < 0):
            problems.append(f"stiffness must be 3 finite numbers >= 0 N/m, got {self.stiffness}")
        if d.shape != (3,) or not np.all(np.isfinite(d)) or np.any(d <= 0):
            problems.append(f"damping must be 3 finite numbers > 0 N·s/m, got {self.damping}")
        for name in ("max_offset", "max_speed"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v > 0):
                problems.append(f"{name} must be a finite number > 0, got {v!r}")
        if not (np.isfinite(self.deadband) and self.deadband >= 0):
            problems.append(f"deadband must be a finite number >= 0 N, got {self.deadband!r}")
        if problems:
            raise InvalidSpecError(problems)


class Admittance:
    """The offset state of an admittance (a pure controller object).

    Args:
        gains: Gains and limits.
        frame: Rotation whose columns are the axes the gains refer to, in the frame of the
            forces and offsets (default identity): e.g. (radial, tangential, axial) of an arc.
    """

    def __init__(self, gains: AdmittanceGains, frame: ArrayLike | None = None) -> None:
        self.gains = gains
        self.R = np.eye(3) if frame is None else np.asarray(frame, float).reshape(3, 3)
        self.offset = np.zeros(3)

    def set_frame(self, frame: ArrayLike) -> None:
        """Change the gains' axes (as the hand moves along an arc)."""
        self.R = np.asarray(frame, float).reshape(3, 3)

    def update(self, dt: float, force: ArrayLike, desired: ArrayLike | None = None) -> np.ndarray:
        """Advance the offset by `dt` [s] under the external force; return it [m].

        Args:
            dt: Time step [s].
            force: External force on the hand (world on hand) [N] (3,).
            desired: Force the hand should apply to the world [N] (3,), default none. (The
                world then pushes back with `-desired`, which the offset holds against.)
        """
        g = self.gains
        f = np.asarray(force, float).reshape(3)
        if desired is not None:
            f = f + np.asarray(desired, float).reshape(3)
        fl = self.R.T @ f  # in the gains' axes
        mag = np.abs(fl)
        fl = np.sign(fl) * np.maximum(mag - g.deadband, 0.0)
        xl = self.R.T @ self.offset
        v = (fl - np.asarray(g.stiffness) * xl) / np.asarray(g.damping)
        speed = norm(v)
        if speed > g.max_speed:
            v *= g.max_speed / speed
        xl = xl + dt * v
        n = norm(xl)
        if n > g.max_offset:
            xl *= g.max_offset / n
        self.offset = self.R @ xl
        return self.offset.copy()

    def reset(self) -> None:
        """Zero the offset."""
        self.offset = np.zeros(3)
