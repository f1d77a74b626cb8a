"""A watch on the working arm near the door frame during a move no planner checked.

`hold.drive_holding` moves the hand along the door's arc by a Cartesian servo: no path is
planned, so nothing keeps the gripper off the wall and frame. Holding a knob near the
latch-side jamb, the hand turning with the door swung a finger into the jamb's edge at
231 N (knob, thesis, odometry noise, seed 3; the wrist's force/torque sensor read 26 N,
the rest went through the knob into the leaf, so no force stop sees it in time).
`FrameGuard` checks the measured arm against the planning world's wall and frame (grown by
a clearance; the leaf and handle allowed) every control period, with the world rebuilt where
odometry puts the base now, and again from where the base will stand once braked from its
speed (`stopping_offset`: a 0.81 m lever door held at about 0.35 m/s, `fast`, had the guard
stop the base with the forearm 1 cm from the jamb, and the braking base carried it on into
the jamb at 541 N); the arm entering it is why the move stops. Where the base would stand is
where a stop sent only at the next look ends (a look that passes lets the base on for one more
period): checked from where a stop sent now ends, the point jumped 1.2 cm between looks at
0.34 m/s, and a forearm was stopped 0.2 cm from the perceived jamb, touching the real one
(fresh soak episode 394). `foresee` checks a predicted move the same way before it starts
(`hold.drive_holding`: a hold the guard would stop is not driven).
"""

from __future__ import annotations

import logging
from collections.abc import Sequence

import numpy as np

from dooropen.collision.door_scene import FRAME_OBSTACLE_NAMES
from dooropen.opener.context import OpenerContext
from dooropen.opener.hold_posture import HeldPosture

__all__ = ["CLEARANCES", "FrameGuard", "stopping_offset"]

log = logging.getLogger(__name__)

#: Clearances [m] from the perceived wall and frame the arm keeps, the first its start is
#: clear of: the detector places the frame to about a centimetre, and a hand moving at
#: 0.15 m/s covers 3 mm a control period. (A knob held with a 9 cm backset comes within
#: 1.5 cm of the perceived latch-side jamb as the hand turns with the door, and clears it.)
CLEARANCES = (0.01, 0.0)


class FrameGuard:
    """The working arm's clearance from the perceived wall and frame, watched.

    Args:
        ctx: The opener's context (its planning world is rebuilt at each look).
    """

    def __init__(self, ctx: OpenerContext) -> None:
        self.ctx = ctx
        self.clearance: float | None = None
        self._refresh()
        for c in CLEARANCES:
            if self._clear(c):
                self.clearance = c
                break
        log.debug("frame guard: %.2f m from the perceived frame", self.clearance)

    def _refresh(self, ahead: np.ndarray | None = None) -> None:
        """The planning world where odometry puts the base now (or `ahead` of it [m], in
        base_footprint), the frame where the detector saw it (not moved with the hinge the
        hand felt: that is the leaf's axis)."""
        ctx = self.ctx
        felt, ctx.hinge_estimate = ctx.hinge_estimate, None
        try:
            ctx.refresh_world(ahead)
        finally:
            ctx.hinge_estimate = felt

    def _clear(self, clearance: float, q: np.ndarray | None = None) -> bool:
        """Whether the arm (measured, or at the full joint vector `q`) keeps `clearance`."""
        ctx = self.ctx
        world = ctx.world
        others = [o.name for o in world.obstacles if o.name not in FRAME_OBSTACLE_NAMES]
        with world.allowed(ctx.arm_links(), others):
            checker = world.group_checker(ctx.group, clearance)
            q = ctx.q_full() if q is None else q
            checker.set_fixed(q)
            return bool(checker.is_valid(q[ctx.robot.group_indices(ctx.group)]))

    def look(self, ahead: np.ndarray | None = None) -> str | None:
        """Why the arm must stop (it came within the clearance of the frame), or None.

        Args:
            ahead: Where the base stands once told to stop now, from where odometry puts it,
                in base_footprint [m] (x, y; `stopping_offset`): the arm is checked from
                there too, so that it stops short of the frame, not in it.
        """
        if self.clearance is None:  # the start is in the perceived frame: nothing to keep
            return None
        self._refresh()
        if not self._clear(self.clearance):
            return f"the hand came within {self.clearance * 100:.0f} cm of the door frame"
        if ahead is None or not np.any(ahead):
            return None
        self._refresh(ahead)
        try:
            if self._clear(self.clearance):
                return None
        finally:
            self._refresh()
        return (
            f"the hand would come within {self.clearance * 100:.0f} cm of the door frame "
            f"as the base stops ({np.linalg.norm(ahead) * 100:.0f} cm on)"
        )

    def foresee(
        self, postures: Sequence[HeldPosture], period: float, brake: float
    ) -> tuple[float, str] | None:
        """Where along a predicted move the guard would stop the arm, before it starts: the
        first posture (`hold_posture.held_postures`) whose arm comes within the clearance of
        the perceived frame from where the base then stands or would stand braked
        (`stopping_offset` at its speed then, one control `period` [s], braking at `brake`
        [m/s²]), as `look` will check it; None if it would not.

        Returns:
            (The door angle of that posture [rad], why), or None.
        """
        if self.clearance is None:
            return None
        try:
            for p in postures:
                stop = stopping_offset(float(p.speed[0]), float(p.speed[1]), period, brake)
                braked = f" as the base stops ({np.linalg.norm(stop) * 100:.0f} cm on)"
                for ahead, how in ((p.ahead, ""), (p.ahead + stop, braked)):
                    self._refresh(ahead)
                    if not self._clear(self.clearance, p.q):
                        return p.theta, (
                            f"the arm would come within {self.clearance * 100:.0f} cm of the "
                            f"door frame at {p.theta:.2f} rad{how}"
                        )
        finally:
            self._refresh()
        return None


def stopping_offset(vx: float, vy: float, period: float, acc: float) -> np.ndarray:
    """Where a base moving at (`vx`, `vy`) [m/s] in its own frame would stand if told to stop
    only at the next look, one control `period` [s] from now: it may go on that period and the
    next (the command already sent) gaining up to `acc` [m/s²] of speed, then it brakes at
    `acc`; in base_footprint [m] (x, y).

    A look that sees the arm clear from there lets the base go on for one more period: the
    look after it stops it in time, so the arm stands at least the clearance from the frame
    when the base stops. Checked only from where a stop sent now ends (one period, then
    braking), the point jumps by the period's travel and the braking distance's growth
    between looks, 1.2 cm at 0.34 m/s (`fast`), more than the guard's 1 cm: a 0.81 m lever
    door held (fresh soak episode 394) had the guard stop the base with the forearm 0.2 cm
    from the perceived jamb, and it touched the real one at 44 N (219 N as the hand let go).
    """
    v = np.array([vx, vy])
    speed = float(np.linalg.norm(v))
    if speed == 0.0:
        return np.zeros(2)
    faster = speed + acc * period  # at most this fast when the next look stops it
    return v / speed * (speed * period + faster * period + faster**2 / (2.0 * acc))
