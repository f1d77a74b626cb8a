"""The working arm's posture over a hold (`hold.drive_holding`), predicted before the base moves.

Holding a lever near the latch edge of a 0.81 m door (fresh soak episode 394, `fast`), the
shoulder had turned the upper arm out beside the base (pan -0.79 rad) and the wrist was bent
0.9 rad: the forearm ran from the elbow, outside the doorway's width, in to the hand, its
outer side 2.7 cm beside the latch-side jamb's edge. As the base drove in with the hand on the
arc the forearm came at the jamb's face; the frame guard stopped the base with it 0.2 cm from
the perceived jamb, it touched the real one at 44 N, and at 219 N as the hand let go.

Which posture the arm holds the handle in is known only once it does: the ready pose is an IK
solution for the pre-grasp as the frames place it from the start pose (`approach.prepare`, the
elbow-in seed), and that IK's branch changes with millimetres of the target (the pre-grasp of
episode 394 moved 6 mm gave the shoulder pan -0.78, +0.09 and +0.31 rad). So the hold is
predicted from the measured joints once the handle is turned, with the base standing:

* the hand's target at each door angle is the grip on the hinge arc with the heading
  `drive_holding` commands, seen from where the base's reference puts the base then
  (`base_at`: `drive_holding`'s own reference and its rate);
* the joints follow it by the damped least-squares steps of `control.CartesianServo` (the
  same redundancy resolution: the least joint motion, each step bounded), to convergence.

On episode 394 the joints so predicted 0.5 s into the hold are within 0.02 rad of the
measured ones (`tests/test_hold_posture.py`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from dooropen.control.cartesian import dls_toward
from dooropen.kinematics import TOOL_FRAMES, Configuration, RobotModel

if TYPE_CHECKING:
    from dooropen.opener.context import OpenerContext

__all__ = [
    "DAMPING",
    "HOLD_STEP",
    "MAX_JOINT_STEP",
    "HeldPosture",
    "follow",
    "held_postures",
    "predict_hold",
]

#: The arm's posture over a hold is predicted every this much door angle [rad] (7 mm of the
#: grip's travel on a 0.7 m leaf).
HOLD_STEP = 0.01
#: Damped least-squares steps per sample, at most [count] (to 1e-5 m and 1e-4 rad).
FOLLOW_STEPS = 30
#: As `control.CartesianServo`: the damping and the largest joint step per iteration [rad].
DAMPING = 1e-3
MAX_JOINT_STEP = 0.05


@dataclass(frozen=True)
class HeldPosture:
    """The robot at one door angle of the predicted hold.

    Attributes:
        theta: Door angle [rad].
        ahead: Where the base stands then, from where it stands now, in base_footprint now
            [m] (x, y).
        speed: The base's velocity then (its reference's), in base_footprint [m/s] (x, y).
        q: The full joint vector (the base's joints at zero).
    """

    theta: float
    ahead: np.ndarray
    speed: np.ndarray
    q: np.ndarray


def follow(
    robot: RobotModel, group: str, q: np.ndarray, T: pin.SE3, steps: int = FOLLOW_STEPS
) -> np.ndarray:
    """`q` (full joint vector) moved toward the tool pose `T` [base_footprint] by damped
    least squares, as `CartesianServo.command` moves its equilibrium point, within the
    group's joint limits."""
    q = np.array(q, dtype=float)
    conf = Configuration(robot, q)
    idx = robot.group_indices(group)
    damped = DAMPING * np.eye(6)
    dls_toward(
        conf, TOOL_FRAMES[group], idx, q, T, steps, damped, MAX_JOINT_STEP, robot.limits(group)
    )
    return q


def held_postures(
    robot: RobotModel,
    side: str,
    q0: np.ndarray,
    T_doors_base0: pin.SE3,
    thetas: Sequence[float] | np.ndarray,
    hand_at: Callable[[float], pin.SE3],
    base_at: Callable[[float], tuple[float, float]],
) -> list[HeldPosture]:
    """The robot over the hold, from its measured joints with the handle turned.

    Args:
        robot: The kinematic model.
        side: The arm holding the handle.
        q0: The full joint vector now (the base's joints at zero).
        T_doors_base0: base_footprint in `doors` now.
        thetas: Door angles to predict the posture at [rad], increasing from 0.
        hand_at: The tool pose `drive_holding` commands at a door angle, in `doors`.
        base_at: How far the base's reference has advanced along its way (`doors` x as seen
            from the base now) at a door angle [m], and its speed then [m/s].

    Returns:
        One posture per door angle.
    """
    group = f"{side}_arm"
    way = T_doors_base0.rotation.T @ np.array([1.0, 0.0, 0.0])  # doors x in base_footprint
    way[2] = 0.0
    way /= np.linalg.norm(way)
    q = np.array(q0, dtype=float)
    out = []
    for th in thetas:
        ahead, speed = base_at(float(th))
        T_db = T_doors_base0 * pin.SE3(np.eye(3), ahead * way)
        q = follow(robot, group, q, T_db.inverse() * hand_at(float(th)))
        out.append(HeldPosture(float(th), ahead * way[:2], speed * way[:2], q.copy()))
    return out


def predict_hold(
    ctx: OpenerContext,
    T_ob0: pin.SE3,
    T_bd: pin.SE3,
    arc: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    heading: Callable[[float], np.ndarray] | None,
    theta_end: float,
    base_at: Callable[[float], tuple[float, float]],
    aside: np.ndarray | None = None,
) -> list[HeldPosture]:
    """The arm over `hold.drive_holding`'s hold (`held_postures` every `HOLD_STEP`), from its
    measured joints now.

    Args:
        ctx: The opener's context (the robot, the arm, its joints).
        T_ob0: base_footprint in odom_combined now.
        T_bd: `doors` in base_footprint now.
        arc: The hinge's point and axis, the grip and the hand's heading at the start, in
            odom_combined (as `drive_holding` commands the hand on the arc).
        heading: The hand's heading at a door angle (a knob's, `hold.knob_heading`); None:
            the start's, kept in the room (a lever's).
        theta_end: The hold's last door angle [rad].
        base_at: The base's reference along the door's normal at a door angle [m] and its
            speed then [m/s].
        aside: The tool frame's offset from the grip (a knob's axis), in the hand's frame
            [m]; None: the tool frame is the grip.
    """
    c, k, p0, R0 = arc
    off = np.zeros(3) if aside is None else aside
    T_do = (T_ob0 * T_bd).inverse()

    def hand_at(th: float) -> pin.SE3:
        R = R0 if heading is None else heading(th)
        return T_do * pin.SE3(R, c + pin.AngleAxis(th, k).matrix() @ (p0 - c) + R @ off)

    n = max(2, math.ceil(theta_end / HOLD_STEP) + 1)
    return held_postures(
        ctx.robot,
        ctx.side,
        ctx.q_full(),
        T_bd.inverse(),
        np.linspace(0.0, theta_end, n),
        hand_at,
        base_at,
    )
