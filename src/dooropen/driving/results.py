"""What the base driver sends and returns: `BaseCommand`, `DriveResult`, `DriveError`.

Units: m, rad, s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, NamedTuple

from dooropen.exceptions import DoorOpenError

__all__ = ["REASONS", "BaseCommand", "DriveError", "DriveResult", "Reason"]

Reason = Literal["reached", "deadline", "stalled", "diverged"]
REASONS: tuple[Reason, ...] = ("reached", "deadline", "stalled", "diverged")


class BaseCommand(NamedTuple):
    """A base velocity command in `base_footprint` [m/s, m/s, rad/s]."""

    vx: float
    vy: float
    wz: float


@dataclass(frozen=True)
class DriveResult:
    """How a driving operation ended.

    Attributes:
        operation: Name of the operation (`turn`, `drive`, ...).
        reached: Whether it reached its goal within the tolerances.
        reason: Why it stopped: `reached`, `deadline`, `stalled` or `diverged`.
        position_error: Final distance from the position goal [m], in odometry (for turns:
            the drift from the start position; for paths: from the path's last pose).
        yaw_error: Final absolute heading error [rad], in odometry.
        duration: Simulation time the operation took, braking included [s].
        max_speed: Largest commanded planar speed [m/s].
        max_yaw_rate: Largest commanded absolute yaw rate [rad/s].
        path_error: Largest tracking error along a path [m] (None for point-to-point motions).
    """

    operation: str
    reached: bool
    reason: Reason
    position_error: float
    yaw_error: float
    duration: float
    max_speed: float
    max_yaw_rate: float
    path_error: float | None = None

    def check(self) -> DriveResult:
        """Return self if the goal was reached.

        Raises:
            DriveError: It was not.
        """
        if not self.reached:
            raise DriveError(self)
        return self


class DriveError(DoorOpenError):
    """A driving operation stopped short of its goal; `result` says how and why."""

    def __init__(self, result: DriveResult) -> None:
        self.result = result
        r = result
        super().__init__(
            f"{r.operation} stopped ({r.reason}) after {r.duration:.2f} s with position error "
            f"{r.position_error:.4f} m and yaw error {r.yaw_error:.4f} rad"
        )
