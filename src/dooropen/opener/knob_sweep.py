"""A knob's centre along the pads and its front face from one slide each, without letting go.

The pads are flat and `knob.TIP_HALF_Z` long either side of their middle along the tool's z
(the PR2's fingertip boxes); the knob is round, its radius `r` unknown. Squeezed lightly on
it, the pads rest on its top and bottom (the gap is `2 r`) while its centre lies between
their ends; sliding the hand along the pads, once the trailing ends have passed the centre
by `u` the pads' edges rest on the knob's flanks and the gap is

    g = 2 sqrt(r² - u²),

so every gap read on the way down places the centre at `u = sqrt(r² - (g/2)²)` behind the
trailing edge: one slide gives the centre, with `r` from the widest gap before the fall (the
knob's top). `knob._centre_along_pads` slid past one side, let go, went back, closed and slid
past the other to take the middle (1.2-1.3 s of a knob grasp's 2.5-2.9 s).

The fall only says so much when the slide began on the knob's top: a slide whose gap falls
from its start began with the pads' edges already on a flank behind them (the knob's top is
not known: the formula would put the centre too near); then the slide goes the other way,
across the whole knob (`sweep_centre`).

The pads' edges still pressing on the knob's flank, the hand slides back along the fingers
until they close past the knob's front face (`knob._find_depth` from there, without the
fingers opening and closing again between the two slides: the face is where the pads' far
ends leave the knob whichever part of them touches it).

Each slide moves away from the latch-side jamb where it can choose (the first one along the
pads), and never within `knob.JAMB_CLEAR` of it (`knob.room_to_jamb`).
"""

from __future__ import annotations

import itertools
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from dooropen.control import CartesianServo
from dooropen.opener.context import OpenerContext

__all__ = [
    "FALL_FROM",
    "ONSET_MIN",
    "Sweep",
    "centre_of",
    "slide_feel",
    "sweep_centre",
    "top_of",
]

log = logging.getLogger(__name__)

#: The gap this much below its widest: the pads' trailing edges have left the knob's top [m]
#: (above the gap's ripple while the pads slide on the top, ~0.1 mm).
FALL_FROM = 0.0003
#: The gap must stay at its widest (within `FALL_FROM`) for this much travel before it falls
#: [m] to be the knob's top: a gap falling from the slide's start means the pads' trailing
#: edges were on the knob's flank then, and the widest gap is less than the knob (on its top,
#: the pads slide on for `sqrt(r · FALL_FROM)` ≥ 2.4 mm past the centre before the gap falls
#: by `FALL_FROM`, for a 20 mm knob).
ONSET_MIN = 0.0015


@dataclass(frozen=True)
class Sweep:
    """What one slide along a direction felt.

    Attributes:
        travel: The hand's measured travel along the direction at each reading [m].
        gaps: The fingers' gap at each reading [m].
        felt: Travel [m] where the fingers had closed past the knob, or None (not felt).
        felt_at: The tool's measured position then [m, base_footprint], or None.
    """

    travel: tuple[float, ...]
    gaps: tuple[float, ...]
    felt: float | None
    felt_at: np.ndarray | None


def slide_feel(
    ctx: OpenerContext,
    servo: CartesianServo,
    direction: np.ndarray,
    deadline: float,
    *,
    speed: float,
    longest: float,
    past: float,
    readings: int = 2,
    room: float = math.inf,
) -> Sweep:
    """Slide the lightly closed fingers from the servo's commanded pose along the unit
    `direction` at `speed` [m/s] until they have closed `past` [m] below the widest gap of
    the slide `readings` times in a row (the hand then stopped where it is: the servo's
    command runs ~1 cm ahead of the arm at 0.12 m/s), at most `longest` [m] or `room` [m]
    (the jamb), reading the gap and the hand's measured travel every 10 ms."""
    b = ctx.backend
    T0 = servo.commanded_pose()
    p0 = servo.measured_pose().translation.copy()
    every = 5
    n = max(1, int(longest / (speed * every * b.timestep)))
    travel: list[float] = [0.0]
    gaps: list[float] = [b.gripper_state(ctx.side).gap]
    widest, lost = gaps[0], 0
    for k in range(1, n + 1):
        s = longest * k / n
        if s > room or b.time >= deadline:
            break
        servo.command(pin.SE3(T0.rotation, T0.translation + s * direction))
        b.step(every)
        gap = b.gripper_state(ctx.side).gap
        p = servo.measured_pose().translation.copy()
        travel.append(float((p - p0) @ direction))
        gaps.append(gap)
        widest = max(widest, gap)
        lost = lost + 1 if gap < widest - past else 0
        if lost >= readings:
            servo.command(pin.SE3(T0.rotation, p))
            return Sweep(tuple(travel), tuple(gaps), travel[-1], p)
    return Sweep(tuple(travel), tuple(gaps), None, None)


def top_of(sweep: Sweep) -> float | None:
    """The knob's top: the widest gap two readings in a row agreed on within `FALL_FROM` [m]
    (a finger flung open for a reading as the hand broke free is not the top, nor is a gap
    falling from the slide's start); None if no two did."""
    g = sweep.gaps
    flat = [min(a, b) for a, b in itertools.pairwise(g) if abs(a - b) < FALL_FROM]
    return max(flat) if flat else None


def centre_of(sweep: Sweep, half: float) -> float | None:
    """The knob's centre along a slide [m of travel from its start], from the gap's fall
    behind pads `half` [m] long either side of their middle, the knob's top `top_of`; None if
    the fall was not felt, or if the gap stayed on the top (within `FALL_FROM`) for less than
    `ONSET_MIN` of travel before it (not seen to be the top: the pads' edges were on the
    knob's flank when the slide began)."""
    if sweep.felt is None:
        return None
    t, g = np.asarray(sweep.travel), np.asarray(sweep.gaps)
    top = top_of(sweep)
    if top is None:
        return None
    r = top / 2.0
    level = [i for i in range(len(g)) if g[i] >= top - FALL_FROM]  # on the knob's top
    fall = list(range(level[-1] + 1, len(g)))
    if not fall or t[level[-1]] - t[level[0]] < ONSET_MIN:
        return None
    est = [t[i] - half - math.sqrt(max(r * r - (g[i] / 2.0) ** 2, 0.0)) for i in fall]
    return float(np.median(est))


def sweep_centre(
    ctx: OpenerContext,
    servo: CartesianServo,
    direction: np.ndarray,
    rooms: tuple[float, float],
    deadline: float,
    *,
    speed: float,
    longest: float,
    past: float,
    half: float,
    regrip: Callable[[pin.SE3], None],
) -> tuple[float, float] | None:
    """Find the knob's centre along the pads by one slide along the unit `direction`
    (`centre_of`; the side away from the jamb), else by one the other way from where the
    first began (`regrip(T)`: let go, move to `T`, close lightly); if neither tells it but
    both felt the fingers close past the knob, the centre is midway between where they did
    (the lag of the felt points the same either way). `rooms`: how far each slide may go [m].

    Returns:
        (the centre along `direction` from where the hand began [m], the knob's size across
        the fingers `top_of` [m]; the fingers still closed lightly where the last slide
        ended), or None (the hand back where it began, holding lightly).
    """
    T0 = servo.commanded_pose()
    felt: list[float | None] = []
    tops: list[float] = []
    for k, (sign, room) in enumerate(zip((1.0, -1.0), rooms, strict=True)):
        if k > 0:
            regrip(T0)
        sw = slide_feel(
            ctx,
            servo,
            sign * direction,
            deadline,
            speed=speed,
            longest=longest,
            past=past,
            room=room,
        )
        c = centre_of(sw, half)
        felt.append(sw.felt)
        tops.append(top_of(sw) or max(sw.gaps))
        log.info(
            "knob by touch: slide %d along the pads: %s",
            k + 1,
            "not felt"
            if sw.felt is None
            else f"fell {sw.felt * 100:.1f} cm on"
            if c is None
            else f"centre {c * 1000:.1f} mm on (the knob {tops[-1] * 1000:.1f} mm across)",
        )
        if c is not None:
            return sign * c, tops[-1]
    one, other = felt
    if one is not None and other is not None:
        mid = (one - other) / 2.0
        log.info("knob by touch: its sides felt %.1f mm apart", (one + other) * 1000)
        return mid, max(tops)
    regrip(T0)
    return None
