"""How far the arm holding the handle can pull the leaf: a dry run of the pull's own servo.

The hand pulling a leaf by its handle comes along the hinge arc towards the robot; on a
wide leaf the arc runs into the arm's own reach (the elbow folded to its limit, the hand
against the shoulder) before the pull's angle. Found where it ends during the pull (the
servo's residual past `pull.REACH_ENDS`), the hand was already falling behind the leaf it
drives: coverage matrix seed 24009 (a 1.19 m lever door, `fast`), the elbow flex at its
limit at 0.23 rad of a 0.26 rad pull, the residual 1, 8, 10, 12 mm 20-40 ms apart, and the
lever slipped out of one fingertip before the stop (pads 0/24 N). So the pull is shortened
beforehand to where a dry run of its servo (`PostureServo` on the kinematic model, the
goals `carry.carry_leaf` will send at each control tick, about the hinge as the hand felt
it) still follows with every joint clear of its limits: the pull's profile then slows the
leaf to rest within the arm's reach.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.opener.carry import PEAK, RAMP, hinge_odom, profile, rotation_about
from dooropen.opener.context import OpenerContext
from dooropen.opener.posture import PostureServo
from dooropen.opener.swing import DryArm

__all__ = ["LIMIT_MARGIN", "REACH_RESIDUAL", "TRIES", "pull_reach", "pull_time", "within_reach"]

log = logging.getLogger(__name__)

#: The dry run's arm has reached as far as it can once a joint comes this close to a limit
#: [rad] (`swing.swing_reach` uses the same) ...
LIMIT_MARGIN = 0.02
#: ... or its servo's residual passes this [m].
REACH_RESIDUAL = 0.01
#: Dry runs at most, each of the pull shortened to where the last one's reach ended.
TRIES = 3


def pull_reach(
    ctx: OpenerContext,
    sweep: float,
    duration: float,
    twist: Callable[[float], pin.SE3] | None = None,
    ramp: float = RAMP,
) -> float:
    """The angle [rad] of a pull by `sweep` [rad] in `duration` [s] (`carry.carry_leaf`'s
    profile of share `ramp`, the hand's goal moved by `twist` at share u) the working arm
    follows from where it is: the last control tick of the dry run before a joint comes within
    `LIMIT_MARGIN` of a limit or the residual passes `REACH_RESIDUAL`; `sweep` if it follows
    all of it (kinematics only: nothing moves)."""
    b = ctx.backend
    p, k = hinge_odom(ctx)
    T_ob = b.odometry().T_odom_base
    js = b.joint_state()
    dry = DryArm(js.names, js.position)
    idx = [js.names.index(n) for n in ctx.robot.groups[ctx.group]]
    servo = PostureServo(dry, ctx.robot, ctx.side)  # type: ignore[arg-type]
    T_oh0 = T_ob * servo.measured_pose()
    lo, hi = ctx.robot.limits(ctx.group)
    period = ctx.config.drive.control_period
    reached = 0.0
    for i in range(math.ceil(duration / period) + 1):
        u = profile(i * period / duration, ramp)
        T = T_ob.inverse() * rotation_about(p, k, u * sweep) * T_oh0
        if twist is not None:
            T = T * twist(u)
        res = servo.command(T)
        qa = dry.position[idx]
        if res > REACH_RESIDUAL or float(np.min(np.minimum(qa - lo, hi - qa))) < LIMIT_MARGIN:
            return reached
        reached = u * sweep
    return sweep


def pull_time(ctx: OpenerContext, angle: float, rate: float) -> float:
    """The duration [s] of a pull by `angle` [rad] on `carry.profile` peaking at `rate`
    [rad/s], at least the configuration's `contact_time`."""
    return max(ctx.config.contact_time, PEAK * angle / rate)


def within_reach(
    ctx: OpenerContext,
    angle: float,
    least: float,
    rate: float,
    twist_of: Callable[[float], Callable[[float], pin.SE3] | None],
) -> float:
    """The angle [rad] to pull the leaf by at `rate` (`pull_time`): `angle`, or less where the
    dry run of that pull (`pull_reach`, the hand's goal moved by `twist_of(angle)`) says the
    arm's reach ends, the shorter pull checked again (`TRIES` in all: its shorter profile
    takes the arm along another path); at least `least` [rad] (then the pull's own stop,
    `pull.REACH_ENDS`, ends a pull the arm cannot follow)."""
    for _ in range(TRIES):
        reach = pull_reach(ctx, angle, pull_time(ctx, angle, rate), twist_of(angle))
        if reach >= angle or angle <= least:
            break
        log.info("pulling the door: the arm reaches %.3f rad of %.3f", reach, angle)
        angle = max(reach, least)
    return angle
