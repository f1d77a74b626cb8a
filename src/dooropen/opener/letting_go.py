"""Letting go of the handle while the base rolls on (after `hold.drive_holding`).

The hand held the turned handle while the base drove forward; the door and the base are
still moving. `let_go` opens the fingers and draws the hand out of the handle while the base
rolls on along a straight line (`Rolling`: a reference at constant speed tracked by the
driver's path follower), and `through.arm_forward` keeps it rolling while the arm comes
forward if that move is clear of the frame (else it brakes, in 1-5 cm).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from dooropen.control import CartesianServo
from dooropen.driving import PathFollower
from dooropen.opener.config import CheckError
from dooropen.opener.context import OpenerContext
from dooropen.opener.fingers import open_to_release, reopen
from dooropen.opener.front_path import clear_of_frame
from dooropen.opener.handle import KNOB_CLEAR, is_knob

__all__ = ["DRAW_BACK", "OPEN_ALONG", "ROLL_SPEED", "SLIDE_OFF", "Rolling", "let_go"]

log = logging.getLogger(__name__)

_EVERY = 10  # physics steps per command (20 ms)
#: The base rolls on at most this fast while the hand lets go [m/s] (it brakes in 1-5 cm
#: if the arm's way to the front is not clear of the frame).
ROLL_SPEED = 0.3
#: While the fingers open, the hand goes on along the door's arc this long [s] (the door is
#: not braked by the fingers, nor the bar twisted in them).
OPEN_ALONG = 0.2
#: Letting go of a lever, the hand slides this far along the bar toward its free end [m]: past
#: it from the grip (3.5 cm from the end), with the fingers' half width and a margin.
SLIDE_OFF = 0.08
#: Letting go, the hand draws back this far along its fingers [m].
DRAW_BACK = 0.12
#: Letting go, the fingers open in full [m], if that keeps them clear of the perceived frame
#: (`fingers.release_gap`: else narrower). (Opened only 2 cm wider than a held knob, the
#: fingers caught the knob as the arm came forward after a hold cut short: 710 N on the wrist,
#: coverage matrix seed 12001; the graze that narrower opening was for, soak episode 132, is
#: gone since the hold is foreseen, c867c87.)
FULL_OPEN = 0.08


@dataclass
class Rolling:
    """The base rolling on along a straight line while the hand lets go and the arm comes
    forward (`let_go`, `through.arm_forward`): a reference moving along `direction` in
    `odom_combined`, tracked by a `PathFollower` at every call, or braked to standstill.

    Attributes:
        position: The reference's position [m, odom] (x, y) at `t`.
        speed: Its speed along `direction` [m/s].
        direction: The unit direction it moves in [odom] (x, y).
        yaw: The heading held [rad, odom].
        t: Simulation time of `position` [s].
        follower: The base's path follower (the driver's last command carries on).
        arc: The hold's arc as it ended: hinge point and axis [m, odom], the hand's anchor
            point and heading, the anchor's angle and the door rate [rad/s], the angle
            reached [rad].
    """

    position: np.ndarray
    speed: float
    direction: np.ndarray
    yaw: float
    t: float
    follower: PathFollower
    arc: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float, float, float]

    def step(self, t: float, speed_up: tuple[float, float] | None = None) -> None:
        """Send the command toward the reference at simulation time `t` [s].

        Args:
            t: Now [s].
            speed_up: (speed [m/s], acceleration [m/s²]) the reference speeds up to; None:
                its speed stays.
        """
        dt = max(t - self.t, 0.0)
        if speed_up is not None:
            self.speed = min(speed_up[0], self.speed + speed_up[1] * dt)
        self.position = self.position + self.speed * dt * self.direction
        self.t = t
        v = self.speed * self.direction
        x, y = self.position
        self.follower.step_toward(float(x), float(y), self.yaw, float(v[0]), float(v[1]))

    def brake(self) -> bool:
        """One rate-limited step toward standstill; True once the command is zero."""
        return not any(self.follower.stop())


def let_go(ctx: OpenerContext, deadline: float) -> str:
    """Open the fingers (the lever's spring turns it back) and draw the hand out of the handle,
    toward the hinge along the leaf as the door turned it: off a lever's free end while
    drawing back (`SLIDE_OFF`); back off a knob, then `handle.KNOB_CLEAR` beside it.

    Drawn straight back, the hand leaves a lever's bar (or a knob) in front of it, between it
    and the doorway's centre: coming forward, the fingers pushed the bar along its length (no
    torque about the hinge) and the shoulder stalled (`the arm is blocked coming forward`).

    After `drive_holding` the base rolls on (`ctx.rolling`): while the fingers open the hand
    goes on along the door's arc, slowing to a stop over `OPEN_ALONG` (the fingers neither
    brake the door nor twist the bar), and the hand's way out is held in `odom_combined`, so
    the base's motion does not carry the hand into the handle.
    """
    b = ctx.backend
    servo = CartesianServo(b, ctx.robot, ctx.side)
    servo.sync()
    rolling = ctx.rolling if isinstance(ctx.rolling, Rolling) else None
    open_to_release(ctx, FULL_OPEN)  # in full, unless that meets the perceived frame
    if rolling is None:
        ctx.wait(0.2, deadline)
    else:
        c, k, anchor, R0, th_anchor, rate, th_end = rolling.arc
        t_open = b.time
        th = th_end
        while b.time < min(t_open + OPEN_ALONG, deadline):
            tau = b.time - t_open
            th = th_end + rate * tau * (1.0 - 0.5 * tau / OPEN_ALONG)
            p_odom = c + pin.AngleAxis(th - th_anchor, k).matrix() @ (anchor - c)
            rolling.step(b.time)
            servo.command(b.odometry().T_odom_base.inverse() * pin.SE3(R0, p_odom))
            b.step(_EVERY)
        ctx.door_angle = th
    ctx.handle_angle = 0.0
    T = servo.measured_pose()
    _, axis = ctx.hinge_axis()
    along = pin.AngleAxis(ctx.door_angle, axis).matrix() @ ctx.T_base("handle_axis").rotation[:, 1]
    along -= (along @ T.rotation[:, 0]) * T.rotation[:, 0]
    along /= np.linalg.norm(along)
    back = -DRAW_BACK * T.rotation[:, 0]
    moves = (back + (KNOB_CLEAR if is_knob(ctx) else SLIDE_OFF) * along,)
    steps = max(2, round(0.5 * ctx.config.contact_time / (_EVERY * b.timestep)))
    # The way out in odom_combined (the base may be rolling on under the arm).
    T_ob = b.odometry().T_odom_base
    R_o, p_o = T_ob.rotation @ T.rotation, T_ob.act(T.translation)
    for move in (T_ob.rotation @ m for m in moves):
        for a in np.linspace(0.0, 1.0, steps)[1:]:
            if rolling is not None:
                rolling.step(b.time)
            T_now = b.odometry().T_odom_base
            servo.command(T_now.inverse() * pin.SE3(R_o, p_o + a * move))
            b.step(_EVERY)
        p_o = p_o + move
    if b.gripper_state(ctx.side).in_contact:
        raise CheckError("could not let go of the handle")
    reopen(ctx, FULL_OPEN)
    ctx.refresh_world()
    clear_of_frame(ctx, None if rolling is None else lambda: rolling.step(ctx.backend.time))
    return "done"
