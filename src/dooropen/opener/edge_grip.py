"""Even out the squeeze on a leaf's edge: compliant re-centering of the closed hand.

The PR2's two fingers are coupled by one tendon: closed on a free leaf they press its faces
equally. An uneven squeeze (10 N on one pad, 30 N on the other) therefore means the arm pushes
the leaf across its faces, with the difference of the pad forces: its servo's equilibrium lies
beyond where the leaf lets the hand be (the frames' error of the edge's place, the leaf held
by the other hand or by its closer). Once whatever holds the leaf lets go, that push swings
the leaf away from the hand and it slips out of the weaker pad.

`recenter` moves the closed hand's goal across the leaf the way the leaf pushes the hand (the
left finger on the tool's +y: a stronger left pad means the leaf pushes the hand towards +y),
by a compliance times the difference, until the pads even out: bounded steps, a bounded
total move, the simulation's deadline.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from dooropen.backend.base import GripperState
from dooropen.control import CartesianServo
from dooropen.opener.context import OpenerContext
from dooropen.opener.touch import PAD_TOUCH
from dooropen.planning import JointPath

__all__ = [
    "EDGE_LOW",
    "HOOK_OPEN",
    "ON_FACE_BACK",
    "ON_FACE_OPEN",
    "EvenPads",
    "edge_height",
    "face_across",
    "move_by",
    "on_edge_face",
    "on_links",
    "onto_edge",
    "pads_even",
    "recenter",
]

log = logging.getLogger(__name__)

#: The edge hand takes the leaf no lower than this above the floor [m] (`pull.edge_grasp_pose`;
#: the lowest the doors of the coverage matrix and the soaks, handles from 0.9 m up, take it
#: at, `pull.BELOW_HANDLE` below them): the arm cannot follow the swing from an edge held
#: lower. Pull doors with handles 0.80-0.84 m up, 0.86-1.27 m wide, the edge taken 0.60 m
#: up, ended `the arm follows only 56-61% of the swing from its grasp` (14 of 20); taken
#: 0.68 m up, 0.12 m below the handle (the bolt is 0.06 m below it), 20 of 20 SUCCESS.
EDGE_LOW = 0.69

#: Pads count as even when their forces differ by at most this [N] ...
EVEN_N = 6.0
#: ... or by at most this share of their sum, whichever is larger.
EVEN_SHARE = 0.3
#: The goal moves this far across per newton of the difference [m/N] (the arm and the leaf
#: held by the other hand take a few millimetres per ten newtons) ...
COMPLIANCE = 0.0002
#: ... at most this far per step [m] ...
STEP_MAX = 0.004
#: ... and at most this far in all [m] (the leaf's faces are within 2.5 cm of the fingers'
#: centre when both pads touch).
TOTAL_MAX = 0.02
#: Re-centering steps at most.
TRIES = 6
#: Each step: the goal moved over this many control ticks of 10 physics steps, then this many
#: ticks' wait for the pads to settle.
MOVE_TICKS = 4
SETTLE_TICKS = 3

#: The fingers open to this gap to come onto the leaf's edge [m].
HOOK_OPEN = 0.09
#: A fingertip on the leaf's edge face: the gentle close (`pull._close_gently`) left the fingers
#: within this of `HOOK_OPEN` [m] (they did not close at all) with one pad pressing. The
#: frames' across error (odometry drift since the look, the felt hinge's shift keeping the
#: frames' heading: 33 mm at the edge in soak episodes 63 and 161, more than the 25 mm a 9 cm
#: opening leaves each side of a 4 cm leaf) put one finger's tip onto the 4 cm edge face, the
#: line onto the edge pressing it there (pads 119-141 N, the gap 92 mm, the hand stopped
#: 55 mm short). Squeezed, that fingertip slid off the face's corner: outside the leaf (both
#: fingers closed beside it, 40 mm in front of its face: deeper never met it), or both tips on
#: the edge face, or (by luck) round the corner. Not squeezed, the hand first moves across
#: (`pull.close_on_edge`).
ON_FACE_OPEN = 0.005
#: The edge is held on the proximal links, not the pads, when both pads press with less than
#: this share of the squeeze commanded, the fingers standing the leaf's thickness apart
#: (`on_links`). The fingers' proximal links are closer together than a leaf is thick: taken
#: deeper than the pads' length (the frames' error along the leaf: the pads' centre 23 mm in
#: from the edge against `pull.EDGE_IN`'s 16 mm, matrix episode 24002, and the take-over of
#: fresh soak episode 82), the edge's corners wedge between the links, which then take most
#: of the squeeze (the ground truth: links 33-58 N a side, the tips 6-15 N), and the pads read
#: 30/28 N and 18/12 N of 60 N where a grip on the pads reads 55-68 N each (the pads' centre
#: 8-15 mm in). Swung or held so, the pads chattered to 3/0 N and 4/0 N within a second and
#: the grip checks let the leaf go.
LINK_SHARE = 0.6
#: ... the hand then backs off the face this far along the fingers [m] before it moves
#: across (the arm pressed the fingertip onto the face: dragged across it at 120 N, the
#: friction would hold the finger), then comes in again `2 * pull.EDGE_STEP` deeper.
ON_FACE_BACK = 0.01


@dataclass(frozen=True)
class EvenPads:
    """What `recenter` did.

    Attributes:
        steps: Steps taken.
        moved: The goal's total move along the tool's y [m].
        before: The pad forces (left, right) before [N].
        after: The pad forces (left, right) after [N].
    """

    steps: int
    moved: float
    before: tuple[float, float]
    after: tuple[float, float]


def pads_even(forces: tuple[float, float]) -> bool:
    """Whether the pad forces (left, right) [N] differ by at most `EVEN_N` or `EVEN_SHARE` of
    their sum."""
    left, right = forces
    return abs(left - right) <= max(EVEN_N, EVEN_SHARE * (left + right))


def recenter(
    ctx: OpenerContext, deadline: float, one_pad: bool = False
) -> tuple[EvenPads, GripperState]:
    """Move the closed working hand across the leaf (along the tool's y) by `COMPLIANCE` times
    the pads' difference, the way the leaf pushes it, until the pads are even (`pads_even`),
    both no longer touch (`one_pad`: neither presses above `PAD_TOUCH`; the leaf between
    the fingers on one pad alone is recentred too), `TRIES` steps, `TOTAL_MAX` or the
    deadline [s, simulation time].

    Returns:
        What it did, and the gripper's state at the end.
    """
    b = ctx.backend
    gs = b.gripper_state(ctx.side)
    before = gs.finger_forces
    servo = CartesianServo(b, ctx.robot, ctx.side)
    moved = 0.0
    steps = 0
    while steps < TRIES and b.time < deadline:
        touching = max(gs.finger_forces) > PAD_TOUCH if one_pad else gs.in_contact
        if not touching or pads_even(gs.finger_forces):
            break
        left, right = gs.finger_forces
        dy = float(np.clip(COMPLIANCE * (left - right), -STEP_MAX, STEP_MAX))
        dy = float(np.clip(moved + dy, -TOTAL_MAX, TOTAL_MAX)) - moved
        if abs(dy) < 1e-4:
            break
        servo.sync()
        T = servo.measured_pose()
        y = T.rotation[:, 1]
        for a in np.linspace(0.0, 1.0, MOVE_TICKS + 1)[1:]:
            servo.command(pin.SE3(T.rotation, T.translation + a * dy * y))
            b.step(10)
        b.step(10 * SETTLE_TICKS)
        moved += dy
        steps += 1
        gs = b.gripper_state(ctx.side)
    out = EvenPads(steps, moved, before, gs.finger_forces)
    if steps:
        log.info(
            "edge grasp re-centred: pads %.0f/%.0f N -> %.0f/%.0f N, %d steps, %.1f mm across",
            *before,
            *gs.finger_forces,
            steps,
            1000 * moved,
        )
    return out, gs


def on_edge_face(gs: GripperState) -> bool:
    """Whether the fingers stand open (`ON_FACE_OPEN`) with one pad alone pressing: one
    fingertip on the leaf's edge face, the leaf off across the fingers towards it."""
    felt = [f > PAD_TOUCH for f in gs.finger_forces]
    return gs.gap > HOOK_OPEN - ON_FACE_OPEN and felt[0] != felt[1]


def on_links(gs: GripperState, thick: float, effort: float) -> bool:
    """Whether the closed fingers hold a leaf `thick` [m] thick on their proximal links: they
    stand its thickness apart or wider (the fingertips closing round the edge's corner stand
    closer, `pull.EDGE_GAP_TOL`) and both pads press with less than `LINK_SHARE` of the
    squeeze `effort` [N per finger]."""
    return gs.gap > thick - ON_FACE_OPEN / 2 and max(gs.finger_forces) < LINK_SHARE * effort


def face_across(gs: GripperState, thick: float) -> float:
    """The move across the fingers [m] (+: towards the left finger) from a fingertip on the
    edge face (`on_edge_face`) of a leaf `thick` [m] thick: the leaf is towards that finger
    by at least half the opening less half its thickness (the finger's inner face over the
    edge face); that much puts the nearest such leaf mid-way between the pads."""
    side = (gs.gap - thick) / 2
    return side if gs.finger_forces[0] > PAD_TOUCH else -side


def move_by(
    ctx: OpenerContext, servo: CartesianServo, step: float, across: float, back: float
) -> None:
    """Move the (synced) hand `step` [m] along its fingers and `across` [m] across them
    (`pull.close_on_edge`'s corrections), in 0.3 s; with `back` [m], first that far back off
    the face, then across, then in (`ON_FACE_BACK`)."""
    T = servo.measured_pose()
    x, y = T.rotation[:, 0], T.rotation[:, 1]
    legs = [step * x + across * y] if not back else [-back * x, across * y, (step + back) * x]
    p = T.translation.copy()
    for move in legs:
        for a in np.linspace(0.0, 1.0, 16)[1:]:
            servo.command(pin.SE3(T.rotation, p + a * move))
            ctx.backend.step(10)
        p = p + move


def onto_edge(ctx: OpenerContext, path: JointPath, deadline: float) -> None:
    """Run the straight line `path` (`cartesian_line`, the working arm) onto the leaf's edge
    at the arm's own speed: the hand comes to rest at the grasp on the arm's acceleration
    limit, so it is slowest where the fingertips, open across the leaf, pass its edge.

    The line was stretched to `pull.HOOK_OUT` in `contact_time` (0.7 s `fast`, 1.0 s `thesis`
    for 12 cm) with the base standing; the line is acceleration-bound, so at the arm's speed
    it takes 0.57 / 0.62 s (`fast` / `thesis`, a 12 cm line from the optimal pose,
    `tests/test_edge_line.py`), the tool at 0.30 / 0.28 m/s where the fingertips pass the
    edge (0.25 / 0.17 stretched; 2.7 cm before the grasp: the pads' centre `pull.EDGE_IN`
    in from it, their half-length 1.1 cm beyond).
    """
    ctx.run_path(path, deadline, tolerance=math.inf)


def edge_height(grip_z: float, below: float) -> float:
    """Height of the edge grasp above the floor [m]: `below` [m] under the handle's grip
    height `grip_z` [m] (negative: above it), no lower than `EDGE_LOW`."""
    return max(grip_z - below, EDGE_LOW)
