"""The gripper's finger joints for a fingertip gap, and how wide to open them letting go.

The PR2's fingers turn about the palm (four coupled joints, equal in the MJCF): opened in
full (`letting_go.FULL_OPEN`, 8 cm between the pads) the proximal finger links swing out
about 2 cm beyond the fingertips. Holding a lever turned about 1 rad, the fingers lie almost
across the leaf, one of them toward the latch edge; letting go of a leaf opened barely
0.11 rad (a hold cut short by the closer, 0.6 s), that finger link swung into the latch-side
jamb beside it (fresh sample `soak_jobs(120, 23)` episodes 58 and 80: 14.4 and 19.9 N for
0.2 s). The planning world saw it coming: the arm's collision boxes with the fingers at the
full opening met the perceived jamb there, where 5 cm between the pads stayed 5 mm clear.

`release_gap` opens as wide as stays clear of the perceived frame (`RELEASE_CLEARANCE`), no
narrower than `BESIDE_HELD` beside each pad around what they held (a lever's 22 mm bar: 4 cm,
`NARROWEST_RELEASE`; a 40 mm knob: 5 cm); `reopen` opens them wider, as far as is clear,
once the hand is out. Where the full opening is clear, it is the full opening, as before.
Letting go of a knob turned back short of its rest (the forearm would meet a 0.24 m wall's
deep jamb; released first), the fingers opened in full put the latch-side finger link 6 N
into the jamb, and every move after it was planned from a start in collision (a FAILURE,
`INVALID_START`); they now keep off it, and the open hand steps out of the perceived frame
toward the doorway's centre before it clears the knob (`front_path.clear_of_frame`).
"""

from __future__ import annotations

import logging
from functools import cache

import numpy as np

from dooropen.collision.robot_boxes import robot_collision_boxes
from dooropen.kinematics import TOOL_FRAMES, Configuration, RobotModel
from dooropen.opener.context import OpenerContext
from dooropen.opener.front_path import LEAF_OBSTACLES

__all__ = [
    "BESIDE_HELD",
    "NARROWEST_RELEASE",
    "RELEASE_CLEARANCE",
    "RELEASE_GAPS",
    "finger_angle",
    "finger_joints",
    "open_to_release",
    "release_gap",
    "reopen",
]

log = logging.getLogger(__name__)

#: Letting go, the openings tried, widest first [m] (the first is `letting_go.FULL_OPEN`).
RELEASE_GAPS = (0.08, 0.07, 0.06, 0.05)
#: ... never narrower than this [m] ...
NARROWEST_RELEASE = 0.04
#: ... nor than what the fingers hold with this much beside each pad [m]. Narrower than in
#: full only where wider meets the frame, and opened in full again once the hand is out
#: (`reopen`): a knob let go of 1 cm clear of each pad, the fingers left so, caught it as the
#: arm came forward after a hold cut short (710 N, coverage matrix seed 12001).
BESIDE_HELD = 0.005
#: The open fingers keep at least this far from the perceived frame and walls [m].
RELEASE_CLEARANCE = 0.005
_FINGERS = ("l_finger", "r_finger", "l_finger_tip", "r_finger_tip")


def _finger_indices(robot: RobotModel, side: str) -> list[int]:
    return [robot.joint_index(f"{side[0]}_gripper_{j}_joint") for j in _FINGERS]


def finger_joints(robot: RobotModel, side: str, gap: float) -> np.ndarray:
    """The arm's reference joints with the gripper's finger joints (coupled equal in the
    MJCF) opened until the fingertip boxes' facing sides are `gap` [m] apart."""
    s = side[0]
    idx = _finger_indices(robot, side)
    boxes = {b.link: b for b in robot_collision_boxes()}
    tool = TOOL_FRAMES[f"{side}_arm"]

    def pad_gap(a: float) -> float:
        q = np.array(robot.reference_joints(), dtype=float)
        q[idx] = a
        c = Configuration(robot, q)
        T_tb = c.T_base_frame(tool).inverse()
        ys = []
        for f in ("l", "r"):
            b = boxes[f"{s}_gripper_{f}_finger_tip_link"]
            T = T_tb * c.T_base_frame(b.link) * b.T_link_box
            ys.append(float(T.translation[1]) - np.sign(T.translation[1]) * b.half_extents[1])
        return abs(ys[0] - ys[1])

    lo, hi = 0.0, 0.548  # the finger joint's range
    for _ in range(40):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if pad_gap(mid) < gap else (lo, mid)
    q = np.array(robot.reference_joints(), dtype=float)
    q[idx] = hi
    return q


@cache
def finger_angle(side: str, gap: float) -> float:
    """The finger joints' angle [rad] for a fingertip gap `gap` [m] (`finger_joints`)."""
    robot = RobotModel()
    return float(finger_joints(robot, side, gap)[_finger_indices(robot, side)[0]])


def release_gap(ctx: OpenerContext, widest: float) -> float:
    """The opening [m] to let go with, the arm where it is now: `widest` if its fingers keep
    `RELEASE_CLEARANCE` from the perceived frame and walls (the leaf and the handle allowed);
    else the widest of `RELEASE_GAPS` whose fingers, and those of every narrower one, keep it,
    never narrower than what the fingers hold now with `BESIDE_HELD` beside each pad
    (`NARROWEST_RELEASE` at least); that narrowest if none does. (The boxes are not the
    meshes: beside a jamb, 7 cm read clear where 6 cm did not, and opened to 7 cm the finger
    link touched it.)

    Args:
        ctx: The opener's context (the planning world as last refreshed, the encoders).
        widest: The opening wanted [m].
    """
    held = ctx.backend.gripper_state(ctx.side).gap
    narrowest = min(max(NARROWEST_RELEASE, held + 2 * BESIDE_HELD), widest)
    if _clear_at(ctx, widest):
        return widest
    out = narrowest
    for gap in sorted(g for g in RELEASE_GAPS if narrowest <= g < widest):
        if not _clear_at(ctx, gap):
            break
        out = gap
    return out


def open_to_release(ctx: OpenerContext, widest: float) -> float:
    """Command the working gripper open to `release_gap(ctx, widest)` with the profile's
    effort (not waiting for it); that opening [m]."""
    gap = release_gap(ctx, widest)
    if gap < widest:
        log.info("letting go: the fingers open to %.0f mm (wider meets the frame)", 1e3 * gap)
    ctx.backend.set_gripper(ctx.side, gap, ctx.config.gripper_effort)
    return gap


def _clear_at(ctx: OpenerContext, gap: float) -> bool:
    """Whether the arm where it is now, the fingers opened to `gap` [m], keeps
    `RELEASE_CLEARANCE` from the perceived frame and walls (the leaf and the handle allowed)."""
    q = ctx.q_full()
    q[_finger_indices(ctx.robot, ctx.side)] = finger_angle(ctx.side, gap)
    with ctx.world.allowed(ctx.arm_links(), list(LEAF_OBSTACLES)):
        checker = ctx.world.group_checker(ctx.group, RELEASE_CLEARANCE)
        checker.set_fixed(q)
        return bool(checker.is_valid(q[ctx.robot.group_indices(ctx.group)]))


def reopen(ctx: OpenerContext, widest: float) -> None:
    """Open a gripper let go of narrower than `widest` [m] (`release_gap`) as wide as is
    clear of the perceived frame once the hand is out of the handle (the fingers open in
    about 0.04 s: nothing waits for them); not while the hand, as open as it is, is still
    in the perceived frame."""
    gap = ctx.backend.gripper_state(ctx.side).gap
    if gap >= widest - 0.002 or not _clear_at(ctx, gap):  # still in the perceived frame
        return
    wider = release_gap(ctx, widest)
    if wider > gap + 0.002:
        ctx.backend.set_gripper(ctx.side, wider, ctx.config.gripper_effort)
