"""The arm's way to the front foreseen over a hold (`hold.drive_holding`), before the base moves.

After a hold the hand lets go while the base rolls on, and the arm comes straight to the front
(`through.arm_forward`) if that move is clear of the frame. The deeper into the doorway the
hold carries the base, the nearer the latch-side jamb is to the shoulder: from a lever 0.90 m
up in a 0.81 m doorway (the elbow out to the low handle), held to 0.21 rad with the base 9 cm
on, the straight move swung the upper arm and elbow into the jamb and wall (even with no
clearance), and the planner's way round took 6.5-9.3 s (7-9 waypoints; rounded corners
5.6-6.6 s). The base braked for it, the closer swung the leaf back (0.27 -> 0.10 rad in
0.9 s) and the lever pressed the open fingers with about 100 N: `the arm is blocked coming
forward` (soak 11 episode 25, `thesis`). The base braked and backed 14 cm instead (1.7 s
at the `thesis` caps), the straight move was clear, but the leaf had swung shut meanwhile
(0.00 rad, the lever at rest): the fingers met it with 345 N.

So the hold ends where the arm would still come straight to the front: from the posture the
hold predicts (`hold_posture`) let go of as `letting_go.let_go` does (drawn back and along the
handle, held in the room while the base rolls on at its speed then, at most `ROLL_SPEED`), the
straight joint-space move keeps `front_path.FRAME_CLEARANCES[0]` from the perceived frame,
from where the base then stands and would stand braked. A hold that would end short of
`hold.MIN_HOLD_ANGLE` is not driven: the base stands, the hand pushes the leaf ajar, and the
arm in front pushes it on (as for the frame guard's foresight; the `fast` profile's hold of
the same door is stopped so, and opens it). The let-go posture matters: the posture still
holding a knob was not clear even at the hold's start on a door whose let-go arm came straight
(`tests/test_hold_rolling.py`'s knob, held as before).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from dooropen.kinematics import Configuration
from dooropen.opener.context import OpenerContext
from dooropen.opener.front_height import below_lever
from dooropen.opener.front_path import FRAME_CLEARANCES, _grown, line_clear
from dooropen.opener.handle import KNOB_CLEAR, is_knob
from dooropen.opener.hold_posture import HeldPosture, follow
from dooropen.opener.letting_go import DRAW_BACK, OPEN_ALONG, ROLL_SPEED, SLIDE_OFF

__all__ = ["straight_until"]

log = logging.getLogger(__name__)


def straight_until(
    ctx: OpenerContext, postures: Sequence[HeldPosture], stops: Sequence[np.ndarray]
) -> float | None:
    """The last door angle up to which the arm's straight joint-space move to the front
    (`through.front_goal`, below a lever: `front_height.below_lever`) from each predicted
    posture keeps `FRAME_CLEARANCES[0]` from the perceived wall and frame, the base where it
    then stands and where it would stand braked (`stops[i]`: that offset [m], base_footprint,
    for `postures[i]`); 0 if it does not even from where it stands now (a hold would only
    bring the frame nearer); None if it does from every posture (the leaf and lever may be
    touched).

    The frame is where the detector saw it (not moved with the hinge the hand felt)."""
    from dooropen.opener.through import WRIST_ROLL, front_goal  # (through imports front_path)

    idx = ctx.robot.group_indices(ctx.group)
    felt, ctx.hinge_estimate = ctx.hinge_estimate, None
    # The lever as the arm comes forward: let go of, turned back by its spring.
    turned, ctx.handle_angle = ctx.handle_angle, 0.0
    last: float | None = None
    try:
        for p, stop in zip(postures, stops, strict=True):
            roll = let_go_roll(ctx, p)
            q = let_go_posture(ctx, p, roll)
            for ahead in (p.ahead + roll, p.ahead + roll + stop):
                ctx.refresh_world(ahead)
                goal = below_lever(ctx, front_goal(ctx.side, float(q[idx][WRIST_ROLL])), quiet=True)
                if not _line_clear(ctx, q, goal):
                    log.debug(
                        "hold: the arm's straight move to the front meets the frame from %.3f rad",
                        p.theta,
                    )
                    return 0.0 if last is None else last
            last = p.theta
    finally:
        ctx.handle_angle = turned
        ctx.hinge_estimate = felt
        ctx.refresh_world()
    return None


def let_go_roll(ctx: OpenerContext, p: HeldPosture) -> np.ndarray:
    """How far the base rolls on while the hand lets go after posture `p` (`let_go`: at its
    speed then, at most `ROLL_SPEED`, while the fingers open and the hand draws back) [m, x y
    in base_footprint]."""
    v = np.asarray(p.speed, dtype=float)
    speed = float(np.linalg.norm(v))
    if speed < 1e-9:
        return np.zeros(2)
    t = OPEN_ALONG + 0.5 * ctx.config.contact_time
    return min(speed, ROLL_SPEED) * t * v / speed


def let_go_posture(ctx: OpenerContext, p: HeldPosture, roll: np.ndarray) -> np.ndarray:
    """The full joint vector once the hand has let go at posture `p` (`letting_go.let_go`):
    drawn `DRAW_BACK` back along the fingers and `SLIDE_OFF` (a knob: `KNOB_CLEAR`) along the
    handle's axis as the door turned it, held in the room while the base rolled on `roll`
    [m, base_footprint] from where it stands at `p`."""
    conf = Configuration(ctx.robot, p.q)
    T = conf.T_base_frame(ctx.tool)
    _, axis = ctx.hinge_axis()
    along = pin.AngleAxis(p.theta, axis).matrix() @ ctx.T_base("handle_axis").rotation[:, 1]
    along -= (along @ T.rotation[:, 0]) * T.rotation[:, 0]
    along /= np.linalg.norm(along)
    slide = KNOB_CLEAR if is_knob(ctx) else SLIDE_OFF
    back = DRAW_BACK * T.rotation[:, 0] + np.array([roll[0], roll[1], 0.0])
    out = pin.SE3(T.rotation, T.translation - back + slide * along)
    return follow(ctx.robot, ctx.group, p.q, out)


def _line_clear(ctx: OpenerContext, q: np.ndarray, goal: np.ndarray) -> bool:
    """Whether the working arm's straight joint-space move from the full joint vector `q` to
    `goal` keeps `FRAME_CLEARANCES[0]` from the world's wall and frame
    (`front_path.line_clear` with the wall and frame grown by it)."""
    world = ctx.world
    nominal = world.obstacles
    try:
        world.set_obstacles([_grown(o, FRAME_CLEARANCES[0]) for o in nominal])
        return line_clear(ctx, goal, q=q)
    finally:
        world.set_obstacles(nominal)
