"""One slide of the lightly squeezing fingers on a knob, and the pads wedged on its flank.

`knob` centres the hand on a knob by sliding it along the pads (and back along the fingers)
until the fingers close past the knob's side (`slide`). A slide that begins with the pads'
edges on the knob's round flank (the knob's centre beyond the pads' end, the gap a chord
narrower than the knob) and goes towards the knob must push the pads up that flank: the
squeeze and the pads' friction hold them there (the flank's slope at the pads' edge and the
friction wedge them), and the hand stalls while its goal runs on. Coverage matrix seeds
23013 and 22005 (pull, the frames 22-23 mm off along the pads, the ground truth): the hand
went 1-5 mm of a 6.5 cm slide, twisted 0.1 rad, and, let go, came back off the knob; every
retry did the same. A slide whose hand lags its goal by most of the way (`wedged`) has the
knob ahead, beyond the pads' end: the hand eases its goal back to where it is, opens, moves
on by the pads' length (`STEP`: a knob centre within a 40 mm knob's radius of that end then
lies between the pads' ends), closes and slides on; once a slide (`STEPS_MAX`).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from dooropen.control import CartesianServo
from dooropen.opener.context import OpenerContext
from dooropen.opener.touch import close_fingers

__all__ = [
    "ALONG_PADS",
    "STALL_FROM",
    "STALL_SHARE",
    "STEP",
    "STEPS_MAX",
    "Slid",
    "slide",
    "wedged",
]

log = logging.getLogger(__name__)

#: A slide is wedged once its goal has run this far [m] ...
STALL_FROM = 0.04
#: ... and the hand has followed less than this share of it. Sliding freely the hand lags
#: its goal by 1.4-1.7 cm at `knob.SLIDE_SPEED` (the servo), and a slide that began on the
#: flank and rode up onto the knob's top (seed 23003) had followed 47 % of 4 cm; wedged,
#: 1-15 %.
STALL_SHARE = 0.25
#: The step over the flank: the pads' length along the tool's z [m] (2 × `knob.TIP_HALF_Z`).
STEP = 0.0224
#: Steps over the flank in one slide.
STEPS_MAX = 1
#: A slide along the fingers (the tool's x) does not meet the flank: only one along the pads
#: (the unit direction's share of the tool's z at least this) is checked for a wedge.
ALONG_PADS = 0.9


@dataclass(frozen=True)
class Slid:
    """What one slide felt.

    Attributes:
        felt: Where the tool was when the fingers closed past the knob's side [m,
            base_footprint], or None (the knob kept for the whole slide, or nothing between
            the fingers).
        start: The pose the slide last set off from: its start, or past the knob's flank
            where it stepped over it (the pads then on the knob's top, not its flank).
    """

    felt: np.ndarray | None
    start: pin.SE3


def wedged(goal: float, travel: float) -> bool:
    """Whether a slide whose goal has run `goal` [m] while the hand went `travel` [m] along it
    is stuck on the knob's flank (`STALL_FROM`, `STALL_SHARE`)."""
    return goal >= STALL_FROM and travel < STALL_SHARE * goal


def slide(
    ctx: OpenerContext,
    servo: CartesianServo,
    direction: np.ndarray,
    room: float,
    deadline: float,
    *,
    effort: float,
    speed: float,
    longest: float,
    past: float,
    min_knob: float,
    let_go: Callable[[], None],
    move: Callable[[pin.SE3], None],
) -> Slid:
    """Squeezing lightly (`effort` [N]), slide the hand from its commanded pose along the unit
    `direction` (base_footprint) at `speed` [m/s] until the fingers close `past` [m] past the
    widest gap of the slide; a slide along the pads wedged on the knob's flank steps over it
    (`wedged`, `STEP`) and slides on.

    Args:
        ctx: The opener's context. servo: The working arm's servo. deadline: [s, sim].
        direction: Unit direction of the slide (base_footprint).
        room: Farthest the slide may go from its start [m] (the latch-side jamb).
        longest: Longest slide [m] (with `room`).
        min_knob: Narrowest gap a knob holds the fingers at [m]: less, nothing is between
            them.
        let_go: Opens the fingers and waits until they have.
        move: Moves the hand straight to a pose (the fingers open).

    Returns:
        What it felt and where it set off from (`Slid`).
    """
    b = ctx.backend
    T0 = servo.commanded_pose()
    pads = abs(float(direction @ T0.rotation[:, 2])) >= ALONG_PADS
    widest = b.gripper_state(ctx.side).gap
    if widest < min_knob:
        log.debug("slide: nothing between the fingers (gap %.4f): nothing to feel", widest)
        return Slid(None, T0)
    start = T0
    n = int(longest / (speed * 10 * b.timestep))
    k, lost, steps = 0, 0, 0
    while k < n:
        k += 1
        s = longest * k / n
        if s > room:  # the fingertips would come within `knob.JAMB_CLEAR` of the jamb
            break
        servo.command(pin.SE3(T0.rotation, T0.translation + s * direction))
        b.step(10)
        gap = b.gripper_state(ctx.side).gap
        widest = max(widest, gap)
        lost = lost + 1 if gap < widest - past else 0
        log.debug("slide %.3f: gap %.4f (widest %.4f)", s, gap, widest)
        if lost >= 2:
            return Slid(servo.measured_pose().translation.copy(), start)
        if not pads or steps >= STEPS_MAX:
            continue
        here = servo.measured_pose()
        travel = float((here.translation - T0.translation) @ direction)
        if not wedged(s, travel):
            continue
        steps += 1
        log.info(
            "knob by touch: the slide wedged on the knob's flank (the hand %.1f cm of %.1f, "
            "gap %.1f mm): over it by %.1f cm",
            travel * 100,
            s * 100,
            gap * 1000,
            STEP * 100,
        )
        s = travel + STEP
        if s > min(longest, room):
            return Slid(None, start)
        servo.command(pin.SE3(T0.rotation, here.translation))  # ease off the wedge first
        b.step(10)
        let_go()
        start = pin.SE3(T0.rotation, T0.translation + s * direction)
        move(start)
        k = math.ceil(s * n / longest)
        widest, _, _ = close_fingers(ctx, effort, deadline)
        lost = 0
        if widest < min_knob:
            log.info("knob by touch: nothing between the fingers past the flank")
            return Slid(None, start)
    return Slid(None, start)
