"""Holding a round knob by touch: centred across the fingers, along the pads and in depth.

A lever's bar lies along the pads: an error of the frames along it costs nothing, and only
the height matters (`touch`). A knob is held by two flat fingertip pads (22 mm tall along the
tool's z, 36 mm long along the fingers) on a round cylinder whose axis runs along the fingers:
the contact lines sit wherever the knob's centre is along the pads, so the knob is held only
if its centre is within ±11 mm of the pads' middle, and an error of the frames of σ 1 cm
misses that a quarter of the time: the pads' corners then close on the knob's side, which
holds (and even reads as both pads pressed) until the turn or the pull slips off it. What the
fingers feel tells where the knob is:

1. close gently; nothing between the fingers: the knob is beside the pads, shift along the
   pads by `SEARCH_Z` (one side, then the other) and close again;
2. centre across the fingers (`touch.centre_on_bar`: the force across the fingers); found
   by the search along the pads but on neither pad, the knob is on the links' edges beside
   the pads: a step further that way onto them (`knob_pads`);
3. centre along the pads: squeezing lightly, slide along them away from the latch-side jamb
   until the fingers close past the knob's side; the gap's fall as the pads' trailing edges
   leave the knob's top places its centre (`knob_sweep`: the pads' length is the PR2's, the
   knob's size the gap on its top). Only if that slide began with the pads' edges on the
   knob's flank (the gap falling from the start) does a second slide go the other way,
   across the whole knob; if neither tells the centre but both felt a side, it is midway
   between them (the way it was always found before: slide past one side, back past the
   other; `_centre_along_pads` still does it if the first slides found nothing, and on pull
   doors: an unlatched one's leaf swings with the pads, one slide's travel is not the knob's;
   a latched one's pull loads the grip along the knob). Between the touches the fingers
   open only `REOPEN` wider than the knob and close again quickly to `KNOB_NEAR` short of
   it (its size known);
4. the depth: on the centre, slide back along the fingers until they close past the knob's
   front face, then in by `DEPTH_IN` (the pads over the knob's first 2.5 cm, clear of the
   fingers' inner links); a fall of the gap with the fingers still on a knob's size is the
   face coming off the inner links (`knob_depth`: the knob was deeper), slid on past if the
   knob is centred along the pads, else the depth kept there; not on an unlatched pull
   door, which the slide would pull open;
   the centre found, the hand goes `ASIDE` along the pads towards the hinge (off the jamb);
5. squeeze, verify (both pads, a gap of a knob's size), and tell the turn the knob's axis: the
   tool's x through the centre felt (`ctx.handle_axis_point`; the hold turns about it too).

Two slides and two regrips instead of three and three: on the coverage matrix' 20 latched
push knob doors a knob grasp by touch took 1.6-2.1 s instead of 2.5-3.0 s (1 s less from the
optimal pose to 0.5 m past), every knob held at the first attempt, centred along the pads
within 1.5 mm of its axis (the ground truth; 2.5 mm before).

What was learnt goes into `ctx.grip_shift` for the next attempt.
"""

from __future__ import annotations

import logging

import numpy as np
import pinocchio as pin

from dooropen.control import CartesianServo, GuardLimits
from dooropen.messages import LatchState, PushPull
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.knob_depth import find_depth
from dooropen.opener.knob_pads import PAD_STEP, onto_pads
from dooropen.opener.knob_slide import Slid, slide
from dooropen.opener.knob_sweep import sweep_centre
from dooropen.opener.touch import (
    GENTLE,
    OPEN_GAP,
    PAD_TOUCH,
    _servo_line,
    centre_on_bar,
    close_fingers,
    hold_arm,
    wait_open,
)

__all__ = [
    "ASIDE",
    "DEEP",
    "DEEP_BACK",
    "DEPTH_IN",
    "KNOB_SHORT",
    "SEARCH_X",
    "SEARCH_Z",
    "hold_knob",
    "room_to_jamb",
]

log = logging.getLogger(__name__)

#: The fingers first close this far short of the believed grip [m]: the pads over the knob's
#: front 2 cm, the fingers' inner links (from 8 mm behind the tool frame) clear of its face
#: even if the frames put it a centimetre too near; the depth is then found by touch.
KNOB_SHORT = 0.012
#: Step of the search along the pads when nothing is between the fingers [m]: the pads' corners
#: catch a 40 mm knob up to 31 mm off their middle.
SEARCH_Z = 0.025
#: ... and then this much deeper at the next attempt [m] (a knob not between the pads nor
#: beside them is further in: a knob too deep holds the fingers apart on their inner links).
SEARCH_X = 0.02
#: That deeper part is blind (the frames put nothing there), so the open fingers feel their
#: way through it: a guarded move along the fingers that stops when the wrist feels this
#: much against them. A knob straddled by the open fingers pushes nothing along them until
#: its face meets the fingers' inner links; the fingertips meeting the leaf or the door frame
#: do. Fresh soak episode 405 (an ajar pull door, its frames 9 cm off along the leaf from
#: odometry drift, the marker unseen since the start): the third attempt went 4 cm deeper
#: at the approach's pace and pressed the fingertips on the latch-side jamb's face (73 N on
#: the impact), then squeezed, centred and slid on it for 3000 steps (144 N at most).
DEEP = GuardLimits(speed=0.02, contact_force=5.0, max_force=30.0, max_travel=0.1)
#: After such a contact the hand draws back this far along the fingers [m] (off the face).
DEEP_BACK = 0.02
#: Sliding on the knob: squeeze [N], speed [m/s], longest slide [m]; the fingers closed this
#: much more than the widest they were on this slide: they are past the knob [m].
SLIDE_EFFORT = 8.0
SLIDE_SPEED = 0.12
SLIDE_MAX = 0.07
PAST_CLOSE = 0.003
#: Speed of the hand's short moves between the slides [m/s]: the fingers open (8 cm) about
#: the knob (40-65 mm) along the pads, or back to a depth found by touch. At 0.15 m/s the
#: moves (2-4 cm each, four a grasp) took 0.24-0.29 s; at 0.3 m/s 0.35 s less a knob grasp
#: (the 20 latched push knob episodes of the coverage matrix, 20/20 held, 0 N on the frame).
MOVE_SPEED = 0.3
MOVE_SETTLE = 0.04
#: Between two touches of a knob whose size the fingers have felt, they open this much wider
#: than it [m] (not to `OPEN_GAP`): 6 mm clear of it each side once centred across them, and
#: closed on it again in 0.1 s rather than 0.19 s.
REOPEN = 0.012
#: ... and close on it again quickly to this much wider than it [m], then at the gentle
#: `touch.CLOSE_SPEED` (from `touch.SLOW_FROM`, 50 mm, while its size is not known), for
#: the next slide (not for the grip: see `hold_knob`).
KNOB_NEAR = 0.003
#: From where the fingers closed past the knob's front face, in by this [m]: the pads' far
#: ends are 16 mm in front of the tool frame, and the fingers are felt closing 1-1.5 cm
#: after they pass the face (at `SLIDE_SPEED`); so the face ends about 1 cm behind the tool
#: frame, the pads over the knob's first 2.5 cm and the fingers' inner links (from 8 mm
#: behind it) clear of the face.
DEPTH_IN = 0.029
#: A knob between the pads closes them to this gap or wider [m] (the neck is under 20 mm).
MIN_KNOB = 0.025
#: Both pads on something thinner than a knob: the neck; back out this far along the fingers.
NECK_BACK = 0.025
MAX_KNOB = 0.07
#: The fingertip links reach this far off the tool frame along the pads (tool z, PR2 model:
#: ±11.2 mm) [m]; a slide or search move along the pads stops this much clear of the
#: latch-side jamb's inner face where the frames and the description put it [m] (the
#: frames' error). Soak episode 217 (pull, knob at backset 0.09 m): a 7 cm slide along the
#: pads with nothing felt swept the fingertip into that jamb with 89 N.
TIP_HALF_Z = 0.0112
JAMB_CLEAR = 0.015
#: Centred by touch, the hand then holds the knob this far off the pads' middle towards the
#: hinge [m]: the latch-side jamb is where the hand's contact with the frame comes from, and
#: the pads hold the knob anywhere its centre is between their ends (±11.2 mm). The knob's
#: top then runs 5.0-6.4 mm off their middle (the ground truth on the coverage matrix' 20
#: latched push knob doors: the slide's lag adds 1-2 mm), and swings ±3.4 mm across them at
#: its 1.3 cm ends as the door turns 0.27 rad about them while the hand holds it: inside the
#: pads. Rolled with the knob's turn (0.7-1.0 rad) the hand stands 3 mm farther from the
#: jamb: soak episode 132 (a 0.87 m door, the knob 9 cm from its edge, the hold foreseen to
#: meet the frame guard's 1 cm, the base standing) had a fingertip link 9.7 mm from the
#: perceived jamb as the hand pushed the leaf ajar, and the guard stopped it (12.4 mm now);
#: 4 of the 8 `fast` held knobs of the coverage matrix were foreseen within 1 cm and stood.
ASIDE = 0.004


def room_to_jamb(ctx: OpenerContext, p: np.ndarray, direction: np.ndarray, half: float) -> float:
    """How far a hand part `half` wide about `p` [m, base_footprint] may move along the unit
    `direction` before it comes within `JAMB_CLEAR` of the latch-side jamb's inner face [m]
    (inf moving away from it; 0.0 already too near). The face is the doorway's described
    clear width from the hinge in `doors`, as the frames put it."""
    T_bd = ctx.T_base("doors")
    side = 1.0 if ctx.hinge_right() else -1.0  # the latch side's y in `doors`
    toward = side * T_bd.rotation[:, 1]  # base_footprint: from the doorway into that jamb
    rate = float(direction @ toward)
    if rate <= 1e-6:
        return float("inf")
    left = ctx.description.width - side * float(T_bd.actInv(p)[1]) - half - JAMB_CLEAR
    return max(0.0, left / rate)


def aside(ctx: OpenerContext, z: np.ndarray) -> float:
    """The hand's offset [m] along the unit `z` (the pads' length, base_footprint) from the
    knob's centre where it holds it: on a push door `ASIDE` towards the hinge (away from the
    latch-side jamb), signed along `z`; on a pull door none (its leaf swings towards the
    robot, the hand away from the jamb's face, and the pull loads the grip along the knob's
    axis: held aside, soak-fresh episode 162, a closer, lost the leaf, and 161, ajar, struck
    it with the wrist at 655 N)."""
    if ctx.description.push_pull is PushPull.PULL:
        return 0.0
    T_bd = ctx.T_base("doors")
    side = 1.0 if ctx.hinge_right() else -1.0  # the latch side's y in `doors`
    toward = side * T_bd.rotation[:, 1]  # base_footprint: from the doorway into that jamb
    return -ASIDE if float(z @ toward) > 0.0 else ASIDE


def _let_go(ctx: OpenerContext, deadline: float) -> None:
    """Open the fingers and wait until they have (`touch.wait_open`: the fingers' own sense,
    about 0.05 s) before the hand moves on; it waited a fixed 0.12-0.2 s."""
    ctx.backend.set_gripper(ctx.side, OPEN_GAP, ctx.config.gripper_effort)
    wait_open(ctx, deadline)


def _move(servo: CartesianServo, T: pin.SE3, deadline: float) -> None:
    """Straight to `T` at `MOVE_SPEED` (the fingers open or sliding: nothing to strike), and
    `MOVE_SETTLE` for the servo to catch up."""
    b = servo.backend
    T0 = servo.commanded_pose()
    duration = max(0.08, float(np.linalg.norm(T.translation - T0.translation)) / MOVE_SPEED)
    t0 = b.time
    while b.time < min(t0 + duration, deadline):
        a = min(1.0, (b.time - t0) / duration)
        servo.command(pin.SE3(T.rotation, (1 - a) * T0.translation + a * T.translation))
        b.step(5)
    servo.command(T)
    t_end = min(deadline, b.time + MOVE_SETTLE)
    while b.time < t_end:
        b.step(5)


def _slide(
    ctx: OpenerContext, servo: CartesianServo, direction: np.ndarray, deadline: float
) -> Slid:
    """Squeezing lightly, slide the hand from its commanded pose along `direction` until the
    fingers close `PAST_CLOSE` past the widest gap of the slide (`Slid.felt`: where the tool
    was then [m, base_footprint]; None if they kept the knob for `SLIDE_MAX`, less along the
    pads toward the latch-side jamb (`room_to_jamb`), or if nothing was between them: the
    fingers closing further then says nothing about the knob). Wedged on the knob's flank,
    it steps over it (`knob_slide`)."""
    T0 = servo.commanded_pose()
    along = abs(float(direction @ T0.rotation[:, 2]))  # the tips' width counts along the pads
    room = room_to_jamb(ctx, T0.translation, direction, along * TIP_HALF_Z)
    if room < SLIDE_MAX:
        log.info("knob by touch: slide toward the jamb limited to %.1f cm", room * 100)
    return slide(
        ctx,
        servo,
        direction,
        room,
        deadline,
        effort=SLIDE_EFFORT,
        speed=SLIDE_SPEED,
        longest=SLIDE_MAX,
        past=PAST_CLOSE,
        min_knob=MIN_KNOB,
        let_go=lambda: _let_go(ctx, deadline),
        move=lambda T: _move(servo, T, deadline),
    )


def _centre_along_pads(ctx: OpenerContext, servo: CartesianServo, deadline: float) -> float | None:
    """Slide along the pads past one side of the knob and back past the other; move the hand
    to the middle. Returns the shift [m] along the tool's z, or None if a side was not felt."""
    T0 = servo.commanded_pose()
    z = T0.rotation[:, 2]
    close_fingers(ctx, SLIDE_EFFORT, deadline)
    first = _slide(ctx, servo, z, deadline)
    one, other = first.felt, None
    if one is not None:  # open, back to the start, close and slide the other way (from past
        # the knob's flank if the slide stepped over it: the pads back on its flank, the
        # fingers held 19 mm apart by its edge, read nothing between them: seed 23013)
        _let_go(ctx, deadline)
        _move(servo, first.start, deadline)
        close_fingers(ctx, SLIDE_EFFORT, deadline)
        other = _slide(ctx, servo, -z, deadline).felt
    if one is None or other is None:
        _move(servo, T0, deadline)
        return None
    mid = float(((one + other) / 2 - T0.translation) @ z)  # the knob's centre between them
    _let_go(ctx, deadline)
    _move(servo, pin.SE3(T0.rotation, T0.translation + (mid + aside(ctx, z)) * z), deadline)
    log.info(
        "knob by touch: its sides felt %.1f mm apart; centred %.1f mm along the pads",
        float((one - other) @ z) * 1000,
        mid * 1000,
    )
    return mid


def _find_depth(
    ctx: OpenerContext, servo: CartesianServo, deadline: float, centred: bool
) -> float | None:
    """The knob's depth by a slide back along the fingers (`knob_depth.find_depth`): the hand
    then `DEPTH_IN` behind its face. Returns the change of depth [m] along the tool's x, or
    None if nothing was felt."""
    return find_depth(
        ctx,
        servo,
        deadline,
        centred,
        close=lambda: close_fingers(ctx, SLIDE_EFFORT, deadline),
        slide_back=lambda x: _slide(ctx, servo, -x, deadline).felt,
        let_go=lambda: _let_go(ctx, deadline),
        move=lambda T: _move(servo, T, deadline),
        depth_in=DEPTH_IN,
        min_knob=MIN_KNOB,
        longest=SLIDE_MAX,
    )


def _loosen(ctx: OpenerContext, knob: float, deadline: float) -> None:
    """Open the fingers `REOPEN` wider than a knob `knob` [m] across (at most `OPEN_GAP`)
    and wait until they have: free of it, and soon closed on it again."""
    gap = min(OPEN_GAP, knob + REOPEN)
    ctx.backend.set_gripper(ctx.side, gap, ctx.config.gripper_effort)
    wait_open(ctx, deadline, gap)


def _feel_in_one_sweep(
    ctx: OpenerContext, servo: CartesianServo, deadline: float
) -> tuple[float, float | None] | None:
    """The knob's centre along the pads from one slide (`knob_sweep`: a knob that stays put,
    the door latched), away from the jamb first; then, closed lightly on the centre, its face
    by a slide back along the fingers; the hand then on the knob's centre at `DEPTH_IN`
    behind its face, the fingers open `REOPEN` wider than the knob.

    Returns:
        (the shift along the tool's z [m], along its x [m] or None: the face not felt), or
        None if the centre was not found either way (the hand where it began, holding
        lightly: `_centre_along_pads` and `_find_depth` take over).
    """
    T0 = servo.commanded_pose()
    x, z = T0.rotation[:, 0], T0.rotation[:, 2]
    close_fingers(ctx, SLIDE_EFFORT, deadline)
    room_plus, room_minus = (room_to_jamb(ctx, T0.translation, s * z, TIP_HALF_Z) for s in (1, -1))
    away = 1.0 if room_plus >= room_minus else -1.0  # the first slide away from the jamb
    rooms = (room_plus, room_minus) if away > 0 else (room_minus, room_plus)

    def regrip(T: pin.SE3) -> None:
        _loosen(ctx, gap_top, deadline)
        _move(servo, T, deadline)
        close_fingers(ctx, SLIDE_EFFORT, deadline, slow_from=gap_top + KNOB_NEAR)

    gap_top = ctx.backend.gripper_state(ctx.side).gap
    found = sweep_centre(
        ctx,
        servo,
        away * z,
        (min(rooms[0], SLIDE_MAX), min(rooms[1], SLIDE_MAX)),
        deadline,
        speed=SLIDE_SPEED,
        longest=SLIDE_MAX,
        past=PAST_CLOSE,
        half=TIP_HALF_Z,
        regrip=regrip,
    )
    if found is None:
        return None
    c, knob = found
    mid = c * away
    Tc = pin.SE3(T0.rotation, T0.translation + mid * z)
    depth = None
    regrip(Tc)  # on the knob's centre, holding lightly: back along the fingers
    left = _slide(ctx, servo, -x, deadline).felt
    if left is not None:
        out = float((Tc.translation - left) @ x)
        depth = DEPTH_IN - out
        log.info("knob by touch: its face %.1f cm back; %.1f mm deeper", out * 100, depth * 1000)
    else:
        log.info("knob by touch: its face was not felt sliding back along the fingers")
    _loosen(ctx, knob, deadline)
    off = aside(ctx, z) * z
    _move(servo, pin.SE3(T0.rotation, Tc.translation + (depth or 0.0) * x + off), deadline)
    log.info(
        "knob by touch: %.0f mm across; centred %.1f mm along the pads", knob * 1000, mid * 1000
    )
    return mid, depth


def hold_knob(ctx: OpenerContext, deadline: float, felt: float | None = None) -> str:
    """Close on the knob the open fingers straddle, centre on it by touch, squeeze, verify.

    Args:
        ctx: The opener's context.
        deadline: Simulation time to give up [s].
        felt: How far into the blind search the open fingertips met something (`approach_knob`)
            [m], or None.

    Returns:
        `done` (the knob held, its axis in `ctx.handle_axis_point`) or `retry` (with
        `ctx.retry_reason`; the fingers open).
    """
    cfg = ctx.config
    servo, hand = hold_arm(ctx, deadline)
    T0 = servo.commanded_pose()
    z = T0.rotation[:, 2]
    gap, l_pad, r_pad = close_fingers(ctx, GENTLE, deadline)
    if l_pad > PAD_TOUCH and r_pad > PAD_TOUCH and gap < MIN_KNOB:  # on the neck: too deep
        _let_go(ctx, deadline)
        T0 = pin.SE3(T0.rotation, T0.translation - NECK_BACK * T0.rotation[:, 0])
        ctx.grip_shift = ctx.grip_shift - NECK_BACK * T0.rotation[:, 0]
        _move(servo, T0, deadline)
        gap, l_pad, r_pad = close_fingers(ctx, GENTLE, deadline)
    tried = [0.0]
    for dz in (SEARCH_Z, -SEARCH_Z):  # nothing between the fingers: the knob is beside them
        if gap >= MIN_KNOB:
            break
        if room_to_jamb(ctx, T0.translation, np.sign(dz) * z, TIP_HALF_Z) < abs(dz):
            continue  # the fingertips would reach the latch-side jamb
        _let_go(ctx, deadline)
        _move(servo, pin.SE3(T0.rotation, T0.translation + dz * z), deadline)
        tried.append(dz)
        gap, l_pad, r_pad = close_fingers(ctx, GENTLE, deadline)
    if gap < MIN_KNOB:  # not beside the pads either: in front of them (deeper inside, a
        # knob too deep for the pads held the fingers' links apart, or one pad pressed)
        nothing = (
            f"knob by touch: nothing between the fingers (gap {gap * 1000:.0f} mm) within "
            f"{SEARCH_Z * 100:.1f} cm along the pads"
        )
        if ctx.knob_blocked is not None:  # deeper is no search: the fingers are stopped
            _open(ctx, servo, deadline)
            raise CheckError(
                f"{nothing}, and no deeper search is free ({ctx.knob_blocked}): the knob is "
                "not where the frames put it"
            )
        ctx.grip_shift = ctx.grip_shift + SEARCH_X * T0.rotation[:, 0]
        ctx.knob_blind += SEARCH_X
        ctx.retry_reason = f"{nothing}; searching {SEARCH_X * 100:.0f} cm further in"
        if felt is not None:
            ctx.retry_reason += f" (the fingertips met something {felt * 100:.1f} cm in)"
        return _open(ctx, servo, deadline)
    ctx.grip_shift = ctx.grip_shift + tried[-1] * z
    ctx.grip_shift = ctx.grip_shift + centre_on_bar(ctx, servo, hand, deadline) * T0.rotation[:, 1]
    steps = _pad_steps(ctx, servo, tried[-1])
    if steps and max(ctx.backend.gripper_state(ctx.side).finger_forces) <= PAD_TOUCH:
        shift = onto_pads(
            ctx,
            servo,
            steps,
            lambda: _let_go(ctx, deadline),
            lambda T: _move(servo, T, deadline),
            MIN_KNOB,
            deadline,
        )
        if shift is not None:
            ctx.grip_shift = ctx.grip_shift + shift
            ctx.grip_shift = (
                ctx.grip_shift + centre_on_bar(ctx, servo, hand, deadline) * T0.rotation[:, 1]
            )
    # Sliding back along the fingers pulls on the knob: an unlatched pull door would swing
    # after them. There the depth stays where the frames put it; nor does one slide along
    # the pads place the knob's centre there (the leaf swung with the pads for 5 cm of the
    # slide: matrix seed 22001): the middle between its two sides does. Nor on a latched
    # pull door, whose pull loads the grip along the knob's axis: held after one slide,
    # soak-fresh episode 103's pull lost the leaf (pads 0 / 0 N; SUCCESS with both sides
    # felt). The one slide is for push doors, where its time counts.
    d = ctx.description
    free = d.push_pull is PushPull.PULL and d.latch_state is LatchState.UNLATCHED
    swept = None if d.push_pull is PushPull.PULL else _feel_in_one_sweep(ctx, servo, deadline)
    mid: float | None
    if swept is not None:
        mid, depth = swept
    else:
        # Along the pads first: on a pad's corner the squeeze pushes the hand sideways, and a
        # slide along the fingers would drift with it. Then the depth; then along the pads
        # again if the first try did not feel both sides (too deep: the inner links held it).
        mid = _centre_along_pads(ctx, servo, deadline)
        depth = None if free else _find_depth(ctx, servo, deadline, mid is not None)
        if mid is None and depth is not None:
            mid = _centre_along_pads(ctx, servo, deadline)
    if mid is not None:
        ctx.grip_shift = ctx.grip_shift + mid * z
    if depth is not None:
        ctx.grip_shift = ctx.grip_shift + depth * T0.rotation[:, 0]
    hand.zero()  # the fingers open: touching nothing
    # The grip closes at the gentle pace from `SLOW_FROM` whatever the knob's size: closed
    # fast to `KNOB_NEAR` short of it, the fingers left the hand 1-2 mm farther out along
    # them (the ground truth), and a pull door's pull drew the knob out of the pads (soak
    # episode 43, `lost the leaf`).
    close_fingers(ctx, GENTLE, deadline)
    ctx.grip_shift = ctx.grip_shift + centre_on_bar(ctx, servo, hand, deadline) * T0.rotation[:, 1]
    gap, l_pad, r_pad = close_fingers(ctx, cfg.gripper_effort, deadline, longest=0.25)
    if not (l_pad > PAD_TOUCH and r_pad > PAD_TOUCH and MIN_KNOB < gap < MAX_KNOB):
        ctx.retry_reason = (
            f"knob by touch: the grasp did not verify (gap {gap * 1000:.1f} mm, "
            f"pads {l_pad:.0f}/{r_pad:.0f} N)"
        )
        return _open(ctx, servo, deadline)
    # The knob's axis: through the tool frame, less the hand's offset from the centre felt.
    off = 0.0 if mid is None else aside(ctx, z)
    ctx.handle_axis_point = servo.measured_pose().translation - off * z
    ctx.knob_blind = 0.0  # held: this depth is known by touch now
    log.info("knob by touch: holding (gap %.1f mm, pads %.0f/%.0f N)", gap * 1000, l_pad, r_pad)
    return "done"


def _pad_steps(ctx: OpenerContext, servo: CartesianServo, searched: float) -> list[np.ndarray]:
    """Where a knob on the links may be on the pads (`knob_pads`), as shifts [m,
    base_footprint]: `PAD_STEP` on the way the search along the pads went (`searched` [m],
    signed) unless the fingertips would come within `JAMB_CLEAR` of the latch-side jamb;
    none if it was found where the frames put it (`searched` 0: see `knob_pads`)."""
    T = servo.commanded_pose()
    z = T.rotation[:, 2]
    if not searched:
        return []
    if room_to_jamb(ctx, T.translation, np.sign(searched) * z, TIP_HALF_Z) < PAD_STEP:
        return []
    return [float(np.sign(searched)) * PAD_STEP * z]


def _open(ctx: OpenerContext, servo: CartesianServo, deadline: float) -> str:
    """Open and draw the hand 8 cm back along the fingers (for the next attempt)."""
    _let_go(ctx, deadline)
    T = servo.measured_pose()
    _servo_line(servo, pin.SE3(T.rotation, T.translation - 0.08 * T.rotation[:, 0]), 0.6, deadline)
    return "retry"
