"""Whether the hand kept on the handle clears the latch-side jamb, from the geometry alone.

Held (`push_hold`), the hand turns with the leaf about the hinge while the base drives in.
A point of the hand at depth `d` in front of the hinge's plane and `r` along the leaf from it
swings out to `sqrt(r² + d²)` from the hinge as the door opens: a hand holding a handle near
the latch edge (a knob with a small backset) reaches past the jamb's edge, and the frame
guard (`opener/frame_guard.py`) then stops it, a named FAILURE, where releasing first opens
the door. The handle's frames (`doors` → `handle_axis` → `handle_grip`, as the detector
published them) and the description (width, jambs) say where the handle and the jamb are
before anything moves, and the PR2's own collision boxes of its palm and fingers
(`collision.robot_boxes`, the fingers opened to the widest the grasp accepts) say how far the
hand reaches past the grip. `jamb_clearance` sweeps those boxes' corners over every door
angle up to the hold's, the hand rolled by every handle angle up to the unlatch angle and
headed as `hold.drive_holding` commands it (a lever's heading kept in the room, a knob's by
`hold.knob_heading`), and returns how near the hand comes to the perceived latch-side jamb;
`select_strategy` holds only where that leaves the frame guard's clearance.

Checked against held episodes (no noise, `fast` and `thesis`): the 6.5 cm knob (−0.6 cm
here) was stopped by the guard, a 9 cm knob (1.9 cm) opens; levers turned 0.95-1.25 rad
(3.1 to 0.5 cm here; below 1 cm, 1.25 rad, is released first all the same) opened at 0 N
held, one turned 1.35 rad (−0.2 cm) put a finger on the jamb
at 351 N as the hand let go. Only the hand is swept here: the arm behind it takes the posture
the ready pose's IK gives (`approach.prepare`), whose branch changes with millimetres of the
target, so it is known only once the arm holds the handle. `hold.drive_holding` predicts the
arm over the hold from its measured joints then, before the base moves (`hold_posture`), and
checks it as the frame guard will (`FrameGuard.foresee`): a 0.81 m lever door held with the
forearm 2.7 cm beside the jamb's edge (fresh soak episode 394, 219 N) is pushed ajar with the
base standing and released first.
"""

from __future__ import annotations

import itertools
import logging
from dataclasses import dataclass
from functools import cache

import numpy as np
import pinocchio as pin

from dooropen.collision.door_scene import door_obstacles
from dooropen.collision.robot_boxes import robot_collision_boxes
from dooropen.kinematics import TOOL_FRAMES, Configuration, RobotModel
from dooropen.messages import DoorDescription, RotDir
from dooropen.opener.fingers import finger_joints
from dooropen.opener.frame_guard import CLEARANCES
from dooropen.opener.handle import KNOB_GRIP
from dooropen.opener.hold import knob_heading

__all__ = [
    "HAND_LINKS",
    "WIDEST_HELD",
    "HandleSeen",
    "hand_points",
    "hold_problem",
    "jamb_clearance",
]

log = logging.getLogger(__name__)

#: The working hand's links whose collision boxes sweep with the handle (the wrist behind
#: them is carried by the arm, not turned with the leaf).
HAND_LINKS = (
    "gripper_palm_link",
    "gripper_l_finger_link",
    "gripper_r_finger_link",
    "gripper_l_finger_tip_link",
    "gripper_r_finger_tip_link",
)
#: The widest the fingers hold a handle [m]: `handle.grasp` accepts a gap under 45 mm.
WIDEST_HELD = 0.045
#: Door angles and handle angles sampled [count].
DOOR_SAMPLES = 41
ROLL_SAMPLES = 9


@dataclass(frozen=True)
class HandleSeen:
    """The handle as the detector published it, before anything moves.

    Attributes:
        T_doors_handle_axis: `handle_axis` in `doors`.
        grip_offset: `handle_grip` along `handle_axis` y [m] (0 for a knob).
    """

    T_doors_handle_axis: pin.SE3
    grip_offset: float


@cache
def _hand_points(side: str) -> np.ndarray:
    robot = RobotModel()
    q = finger_joints(robot, side, WIDEST_HELD)
    c = Configuration(robot, q)
    T_tb = c.T_base_frame(TOOL_FRAMES[f"{side}_arm"]).inverse()
    pts = []
    for b in robot_collision_boxes():
        if b.link not in {f"{side[0]}_{name}" for name in HAND_LINKS}:
            continue
        T = T_tb * c.T_base_frame(b.link) * b.T_link_box
        h = np.asarray(b.half_extents)
        for s in itertools.product((-1.0, 0.0, 1.0), repeat=3):
            pts.append(T.act(np.asarray(s) * h))
    out = np.array(pts)
    out.setflags(write=False)
    return out


def hand_points(side: str = "left") -> np.ndarray:
    """Corners, edge and face midpoints of the hand's collision boxes (`HAND_LINKS`) in its
    tool frame, the fingers opened to `WIDEST_HELD` [m], shape (n, 3)."""
    return _hand_points(side)


def _box_distance(p: np.ndarray, T: pin.SE3, half: np.ndarray) -> np.ndarray:
    """Signed distance of points `p` (n, 3) from a box (centre pose `T`, half extents)."""
    local = (p - T.translation) @ T.rotation
    q = np.abs(local) - half
    outside = np.linalg.norm(np.maximum(q, 0.0), axis=1)
    return outside + np.minimum(q.max(axis=1), 0.0)


def jamb_clearance(
    d: DoorDescription,
    T_doors_handle_axis: pin.SE3,
    grip_offset: float,
    hold_angle: float,
    side: str = "left",
) -> float:
    """How near the hand holding the handle comes to the latch-side jamb [m, negative: into
    it] as the door opens from closed to `hold_angle`, as perceived (the frames, the
    description's width and jambs).

    Args:
        d: The door's description (valid).
        T_doors_handle_axis: `handle_axis` in `doors`, as detected.
        grip_offset: `handle_grip` along `handle_axis` y [m] (0 for a knob).
        hold_angle: Door angle the hand holds the door to [rad].
        side: The working arm's side (`left` or `right`; the hands are mirror images, and
            give the same clearance).
    """
    obstacles = {
        o.name: o
        for o in door_obstacles(pin.SE3.Identity(), d, T_doors_handle_axis, max(grip_offset, 0.01))
    }
    # The latch-side jamb: the one farther from the hinge (the origin of `doors`).
    jamb = max(
        (obstacles["frame_jamb_left"], obstacles["frame_jamb_right"]),
        key=lambda o: abs(float(o.T_base.translation[1])),
    )
    half = np.asarray(jamb.size)
    k = np.array([0.0, 0.0, -1.0 if d.rot_dir is RotDir.CLOCKWISE else 1.0])  # the hinge
    x, up = np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0])
    R_grasp = np.column_stack([x, up, np.cross(x, up)])  # as `handle.grasp_pose`
    axis = T_doors_handle_axis.rotation[:, 0]  # the handle turns about its x
    pts = hand_points(side)
    knob = abs(grip_offset) < KNOB_GRIP
    grip_local = np.array([0.0, grip_offset, 0.0])
    nearest = np.inf

    def near(grip: np.ndarray, R: np.ndarray) -> float:
        return float(_box_distance(grip + pts @ R.T, jamb.T_base, half).min())

    for sign in (1.0, -1.0):
        for phi in sign * np.linspace(0.0, d.handle_rot_angle, ROLL_SAMPLES):
            # Turning the handle, the door closed.
            R_turn = pin.AngleAxis(float(phi), axis).matrix()
            grip0 = T_doors_handle_axis.translation + R_turn @ (
                T_doors_handle_axis.rotation @ grip_local
            )
            R0 = R_turn @ R_grasp
            nearest = min(nearest, near(grip0, R0))
        # Holding it turned while the door opens, the hand's heading as `drive_holding`
        # commands it (a lever's kept in the room; a knob's by `hold.knob_heading`).
        heading = knob_heading(R0, k) if knob else (lambda th, R=R0: R)
        for th in np.linspace(0.0, hold_angle, DOOR_SAMPLES):
            grip = pin.AngleAxis(float(th), k).matrix() @ grip0  # about the hinge at the origin
            nearest = min(nearest, near(grip, heading(float(th))))
    log.debug("held hand: %.3f m from the latch-side jamb at the nearest", nearest)
    return nearest


def hold_problem(
    d: DoorDescription, handle: HandleSeen, hold_angle: float, side: str = "left"
) -> str | None:
    """Why the hand cannot be kept on this handle (None: it can): it would come nearer the
    perceived latch-side jamb than the frame guard's clearance (`frame_guard.CLEARANCES`,
    whose guard would stop it there, a FAILURE where releasing first opens the door)."""
    gap = jamb_clearance(d, handle.T_doors_handle_axis, handle.grip_offset, hold_angle, side)
    if gap >= CLEARANCES[0]:
        return None
    return (
        f"held, the hand would come within {gap * 100:.1f} cm of the latch-side jamb"
        f" (the frame guard keeps {CLEARANCES[0] * 100:.0f} cm)"
    )
