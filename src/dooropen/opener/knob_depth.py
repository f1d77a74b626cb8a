"""The knob's depth between the fingers by touch: a slide back along them to its front face.

Closed lightly on the knob, the hand slides back along the fingers until they close past the
knob's front face, then goes in again by `knob.DEPTH_IN` (`knob._find_depth`). A fall of the
gap is not always that face: the fingers' inner links (from 8 mm behind the tool frame, 55 mm
tall along the pads; the pads are 22 mm) hold a knob lying too deep between them wider than
the pads would, and as its face comes off them the fingers close a little onto the pads.
Past the face the fingers close on nothing; off the links they still hold a knob's size
(`off_links`). Coverage matrix seeds 21006 and 29006 (latched pull doors, the frames
drifted: the knob 11 and 22 mm deeper than a grasp holds it, the ground truth): the inner
links held the fingers 39-45 mm apart, pads 0 / 0 N; the slide back felt the gap fall 3 mm as
the face came off them 9-12 mm back (the gap then stayed 34-42 mm), took it for the face and
went 17-20 mm deeper, onto the links for good, at every attempt (21006 failed, 29006 held at
the fourth grasp; both at the first now).
"""

from __future__ import annotations

import logging
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.control import CartesianServo
from dooropen.opener.context import OpenerContext

__all__ = ["LINKS_MAX", "LINKS_WAIT", "find_depth", "off_links"]

log = logging.getLogger(__name__)

#: A slide back along the fingers ended by a fall of the gap, the gap still a knob's size for
#: this long [s] with the hand stopped: the knob's face came off the inner links. Past the
#: face the gap already read 20-22 mm at the fall (less than a knob's 25 mm: no wait) and
#: 0 mm 0.02 s later (coverage matrix latched pull knob episodes 0-9, soak episodes' too).
LINKS_WAIT = 0.04
#: Falls of the gap off the inner links a slide back along the fingers slides on past, to
#: the face (the links' inner faces slant: the fingers may close on the knob in steps).
LINKS_MAX = 2


def off_links(ctx: OpenerContext, servo: CartesianServo, deadline: float, min_knob: float) -> bool:
    """Whether the fall of the gap that ended a slide back along the fingers was the knob's
    front face coming off the fingers' inner links onto the pads (the knob was too deep),
    not the fingertips passing that face: the gap stays `min_knob` [m] or wider for
    `LINKS_WAIT` with the hand stopped where it is. Already narrower (past the face), no
    time is spent and the hand is left as it was."""
    b = ctx.backend
    if b.gripper_state(ctx.side).gap < min_knob:
        return False
    T = servo.commanded_pose()
    servo.command(pin.SE3(T.rotation, servo.measured_pose().translation))  # stop here
    t_end = min(deadline, b.time + LINKS_WAIT)
    while b.time < t_end:
        b.step(5)
        if b.gripper_state(ctx.side).gap < min_knob:
            return False
    return True


def find_depth(
    ctx: OpenerContext,
    servo: CartesianServo,
    deadline: float,
    centred: bool,
    *,
    close: Callable[[], object],
    slide_back: Callable[[np.ndarray], np.ndarray | None],
    let_go: Callable[[], None],
    move: Callable[[pin.SE3], None],
    depth_in: float,
    min_knob: float,
    longest: float,
) -> float | None:
    """Slide back along the fingers until they close past the knob's front face, then in by
    `depth_in` [m]. A fall of the gap that was the knob's face coming off the fingers' inner
    links (`off_links`: the knob was deeper) slides on from there to the face if the knob
    was `centred` along the pads (at most `LINKS_MAX` times); if not, or if no face is felt
    after one, the hand stays where the knob came off the links: a knob beyond the pads' end
    is not held across them, the pads' corners on its flank slip off its side as they slide
    (seed 21006: 2.5 cm back, the knob 24-28 mm off their middle, the ground truth), and the
    fingers closing past its side read as its face.

    Args:
        ctx: The opener's context. servo: The working arm's servo. deadline: [s, sim].
        centred: The knob was centred along the pads (both its sides felt).
        close: Closes the fingers lightly. slide_back: One slide along minus the given
            direction (the tool's x), squeezing: where the fingers closed past something
            [m, base_footprint], or None. let_go: Opens the fingers. move: Moves the hand
            straight to a pose (the fingers open).
        depth_in: From the face, in by this [m]. min_knob: Narrowest gap a knob holds the
            fingers at [m]. longest: Longest slide [m] (the log).

    Returns:
        The change of depth [m] along the tool's x, or None if nothing was felt.
    """
    T0 = servo.commanded_pose()
    x = T0.rotation[:, 0]
    close()
    face, off = slide_back(x), None
    for n in range(LINKS_MAX + 1):
        if face is None or not off_links(ctx, servo, deadline, min_knob):
            break
        off, face = face, None  # where the knob last came off the inner links
        log.info(
            "knob by touch: its face came off the fingers' inner links %.1f cm back (the "
            "fingers still on it): the knob was deeper",
            float((T0.translation - off) @ x) * 100,
        )
        if not centred:
            break
        if n < LINKS_MAX:
            face = slide_back(x)
    felt = face if face is not None else off
    out = None if felt is None else float((T0.translation - felt) @ x)
    let_go()
    shift = 0.0 if out is None else depth_in - out if face is not None else -out
    move(pin.SE3(T0.rotation, T0.translation + shift * x))
    if out is None:
        log.info(
            "knob by touch: its face was not felt (nothing between the fingers, or the knob "
            "kept for %.0f cm)",
            longest * 100,
        )
        return None
    if face is None:
        log.info("knob by touch: %.1f mm back, where it came off the links", out * 1000)
        return shift
    log.info("knob by touch: its face %.1f cm back; %.1f mm deeper", out * 100, shift * 1000)
    return shift
