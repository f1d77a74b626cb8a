r"""The caps and rate limits every base command passes through, in this order.

Planar speed :math:`\|(v_x, v_y)\| \le v_{max}`, :math:`|\omega_z| \le \omega_{max}`, then the
rate limits :math:`\|\Delta(v_x, v_y)\| \le a_{max}\,\Delta t` and :math:`|\Delta\omega_z| \le
\alpha_{max}\,\Delta t` (a convex step between two commands inside the caps stays inside them).

Units: m, rad, s.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from dooropen.backend.base import Odometry
from dooropen.driving.profiles import DriveProfile
from dooropen.vec import norm

__all__ = ["CommandLimiter"]

Vec = npt.NDArray[np.float64]


class CommandLimiter:
    """Caps and rate limits of the commands, with the last command sent.

    Args:
        p: The profile whose caps apply.

    Attributes:
        last: The last command returned (vx [m/s], vy [m/s], wz [rad/s]), base frame.
        stamp: Its simulation time [s]; None before the first.
    """

    def __init__(self, p: DriveProfile) -> None:
        self.p = p
        self.last = np.zeros(3)
        self.stamp: float | None = None

    def _caps(self, cmd: Vec) -> Vec:
        out = np.array(cmd, dtype=float)
        n = math.hypot(out[0], out[1])
        if n > self.p.max_lin:
            out[:2] *= self.p.max_lin / n
        out[2] = min(max(out[2], -self.p.max_ang), self.p.max_ang)
        return out

    def start(self, o: Odometry) -> None:
        """Start from the last command if it is still fresh, else from the measured velocity.

        A command sent within the last two control periods is what the base is executing; an
        older one may have been replaced or timed out, and the base may be moving on someone
        else's command, so the measured velocity is the better starting point then.
        """
        if self.stamp is not None and o.stamp - self.stamp <= 2 * self.p.control_period:
            return
        self.last = self._caps(np.array([o.vx, o.vy, o.wz]))
        self.stamp = o.stamp

    def __call__(self, cmd: Vec, stamp: float) -> Vec:
        """The command `cmd` limited against the last one, sent at `stamp` [s]."""
        p = self.p
        out = self._caps(cmd)
        dt = 0.0 if self.stamp is None else max(stamp - self.stamp, 0.0)
        dv = out[:2] - self.last[:2]
        n, lim = norm(dv), p.max_lin_acc * dt
        if n > lim:
            out[:2] = self.last[:2] + dv * (lim / n)
        dw, lim_w = out[2] - self.last[2], p.max_ang_acc * dt
        out[2] = self.last[2] + min(max(dw, -lim_w), lim_w)
        out = self._caps(out)  # guards against rounding only
        self.last, self.stamp = out, stamp
        return out
