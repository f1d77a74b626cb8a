"""Drive profiles: the limits, gains and tolerances of the base driver, and the named ones.

Units: m, rad, s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from dooropen.exceptions import InvalidSpecError

__all__ = ["FAST", "PROFILES", "THESIS", "DriveProfile", "as_profile", "profile"]


@dataclass(frozen=True)
class DriveProfile:
    """Limits, gains and tolerances of the base driver (make variants with `dataclasses.replace`).

    Attributes:
        name: Name of the profile.
        max_lin: Cap of the planar speed [m/s].
        max_ang: Cap of the yaw rate [rad/s].
        max_lin_acc: Cap of the change of the planar velocity command [m/s²].
        max_ang_acc: Cap of the change of the yaw-rate command [rad/s²].
        k_lin: Slow-down gain near a position goal, v <= k_lin * distance [1/s].
        k_ang: Slow-down gain near a heading goal, and heading-hold gain [1/s].
        min_lin: Floor speed while farther than `pos_tol` from the goal [m/s].
        min_ang: Floor yaw rate while farther than `yaw_tol` from the heading goal [rad/s].
        pos_tol: A position goal is reached within this distance [m].
        yaw_tol: A heading goal is reached within this angle [rad].
        control_period: Time between commands [s] (rounded to whole physics steps).
        near_radius: `drive_to_target` drives omnidirectionally without turning to targets
            closer than this, else it faces them and drives forward [m] (thesis: 0.5).
        stall_time: Stop with `stalled` when the remaining error (distance plus
            `STALL_RADIUS` times the remaining yaw) has not shrunk by `stall_progress` for
            this long [s]; `math.inf` turns stall detection off. With the braking after it
            (0.6 s from `FAST`'s 0.5 m/s) shorter than the safety monitor's stall stop
            (`SafetyLimits.stall_time`, 2 s of the base below a tenth of its command), so
            that a base blocked (e.g. against a fully open leaf) ends with the driver's
            named `stalled`, not the monitor's stop of everything (both were 2 s and raced).
        stall_progress: See `stall_time` [m].
        k_path: Position feedback gain of path following [1/s].
        k_path_yaw: Heading feedback gain of path following [1/s].
        max_path_error: Path following stops with `diverged` beyond this tracking error [m].
        path_speed_fraction: Share of the caps that generated paths (`arc_path`) use, leaving
            the rest to the feedback [fraction in (0, 1]].
    """

    name: str
    max_lin: float
    max_ang: float
    max_lin_acc: float
    max_ang_acc: float
    k_lin: float = 3.0
    k_ang: float = 3.0
    min_lin: float = 0.01
    min_ang: float = 0.02
    pos_tol: float = 0.002
    yaw_tol: float = 0.002
    control_period: float = 0.02
    near_radius: float = 0.5
    stall_time: float = 1.2
    stall_progress: float = 0.005
    k_path: float = 3.0
    k_path_yaw: float = 3.0
    max_path_error: float = 0.1
    path_speed_fraction: float = 0.8

    def __post_init__(self) -> None:
        problems = [] if isinstance(self.name, str) and self.name else ["name must be a word"]
        for f in fields(self)[1:]:
            v = getattr(self, f.name)
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and v > 0
            if not ok or not (math.isfinite(v) or (f.name == "stall_time" and v == math.inf)):
                problems.append(f"{f.name} must be a finite number > 0, got {v!r}")
        if not problems:
            if self.min_lin > self.max_lin:
                problems.append(f"min_lin {self.min_lin} must not exceed max_lin {self.max_lin}")
            if self.min_ang > self.max_ang:
                problems.append(f"min_ang {self.min_ang} must not exceed max_ang {self.max_ang}")
            if self.path_speed_fraction > 1.0:
                problems.append(f"path_speed_fraction must be <= 1, got {self.path_speed_fraction}")
        if problems:
            raise InvalidSpecError(problems)


THESIS = DriveProfile("thesis", max_lin=0.15, max_ang=0.75, max_lin_acc=1.0, max_ang_acc=3.0)
FAST = DriveProfile("fast", max_lin=0.5, max_ang=1.0, max_lin_acc=0.8, max_ang_acc=1.5)
PROFILES: dict[str, DriveProfile] = {p.name: p for p in (THESIS, FAST)}


def profile(name: str) -> DriveProfile:
    """The named drive profile.

    Raises:
        InvalidSpecError: Unknown name (the message lists the valid ones).
    """
    if name not in PROFILES:
        raise InvalidSpecError([f"unknown drive profile {name!r}; available: {sorted(PROFILES)}"])
    return PROFILES[name]


def as_profile(p: DriveProfile | str) -> DriveProfile:
    """`p` itself, or the profile of that name (see `profile`)."""
    if isinstance(p, DriveProfile):
        return p
    return profile(p)
