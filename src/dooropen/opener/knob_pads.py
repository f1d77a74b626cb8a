"""A knob between the fingers but on neither pad: beside the pads, on the fingers' links.

The PR2's fingertip pads are 22 mm tall along the tool's z (`knob.TIP_HALF_Z` either side of
their middle); the finger links they sit on are about 5 cm wide. A knob whose centre is some
3-4.5 cm off the pads' middle along them is closed on by the links' edges: the gap reads
something a knob's size (25-45 mm) and neither pad feels it. Until the twentieth session the
detector never saw a pull door's marker after the first look (its visibility test took the
marker frame's z, which points away on a pull door, for its face), so by the grasp the frames
had drifted with odometry by 2-8 cm along the leaf (as they do when the marker is occluded,
`faults.MarkerOccluded`): one-process soak episode 102 (a knob 63 mm off along the pads; the
search 2.5 cm along them closed the links' edges on it, 31 mm, pads 0 / 0 N) then slid along
the links, took a fall of the gap for the knob's face, went 2 cm deeper and closed on
nothing, three times over.

So when the search along the pads finds something between the fingers and neither pad
feels it, the hand opens, goes `PAD_STEP` further the way the search went (the knob came
between the links from that side: it lies further that way) and closes gently again. It
keeps that place if both pads press on something a knob's size; if not it goes back to where
it was, and the grasp goes on as before. Found where the frames put it, a knob on neither
pad may be beside the pads or deeper, on the links behind them, and no step is taken
(`knob._pad_steps`): steps of 2 cm along the pads either way found no pad on coverage matrix
seeds 20003 and 28003 (14 mm off along the pads and 18-21 mm too deep: 1.0-1.3 s lost), and
a step of 2 cm back along the fingers closed the pads' corners on the flank of fresh soak
episode 28's knob (22 mm off along the pads: the gap 34 mm for 40), which then slipped in the
turn three times (it succeeds without the step).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence

import numpy as np
import pinocchio as pin

from dooropen.control import CartesianServo
from dooropen.opener.context import OpenerContext
from dooropen.opener.touch import GENTLE, PAD_TOUCH, close_fingers

__all__ = ["PAD_STEP", "on_pads", "onto_pads"]

log = logging.getLogger(__name__)

#: The step along the pads from the links' edge onto the pads [m]: a knob's centre held by
#: the links' edges lies 3.1-4.5 cm off the pads' middle (a 40 mm knob: its flank reaches
#: the pads' end at 3.1 cm, the links' edge at 4.5 cm); 2 cm puts it 1.1-2.5 cm off, its
#: round side on the pads, which the slides along them then centre.
PAD_STEP = 0.02


def on_pads(l_pad: float, r_pad: float, gap: float, min_gap: float) -> bool:
    """Whether both pads press [N] on something at least `min_gap` [m] across (`gap`)."""
    return l_pad > PAD_TOUCH and r_pad > PAD_TOUCH and gap >= min_gap


def onto_pads(
    ctx: OpenerContext,
    servo: CartesianServo,
    shifts: Sequence[np.ndarray],
    let_go: Callable[[], None],
    move: Callable[[pin.SE3], None],
    min_gap: float,
    deadline: float,
) -> np.ndarray | None:
    """From the hand's commanded pose, try each of `shifts` [m, base_footprint]: open
    (`let_go`), move there (`move`), close gently; keep the first where both pads press on
    something at least `min_gap` [m] across.

    Returns:
        The shift kept [m, base_footprint], the fingers closed gently on the knob; or None
        (the hand back where it was, closed gently again).
    """
    T0 = servo.commanded_pose()
    for d in shifts:
        let_go()
        move(pin.SE3(T0.rotation, T0.translation + d))
        gap, l_pad, r_pad = close_fingers(ctx, GENTLE, deadline)
        if on_pads(l_pad, r_pad, gap, min_gap):
            log.info(
                "knob by touch: on the links, not the pads; %s mm (tool x, z): on the pads "
                "(gap %.0f mm, pads %.0f/%.0f N)",
                _tool_xz(T0, d),
                gap * 1000,
                l_pad,
                r_pad,
            )
            return np.asarray(d, dtype=float)
    if shifts:
        let_go()
        move(T0)
        close_fingers(ctx, GENTLE, deadline)
        log.info(
            "knob by touch: on the links, not the pads; not on them %s mm (tool x, z) either",
            " / ".join(_tool_xz(T0, d) for d in shifts),
        )
    return None


def _tool_xz(T: pin.SE3, d: np.ndarray) -> str:
    """`d` [m] along the tool's x and z, in mm, for the log."""
    return f"{1000 * float(d @ T.rotation[:, 0]):.0f}, {1000 * float(d @ T.rotation[:, 2]):.0f}"
