"""Running the controllers on the robot: a guarded approach of one hand.

The guard checks the felt force after every physics step (as a real-time controller does at
1 kHz); the hand's target is re-commanded every `command_every` steps, and at once when the
move ends. The impact when the hand meets something rigid grows with the approach speed
(about 3.3 N per mm/s for the PR2's fingertip pads on a rigid box, measured in
tests/test_control.py), so contact moves are slow: 1 cm/s by default.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from dooropen.control.cartesian import CartesianServo, HandForce
from dooropen.control.guarded import GuardedMove, GuardStep

__all__ = ["guarded_approach"]


def guarded_approach(
    servo: CartesianServo,
    hand: HandForce,
    move: GuardedMove,
    rotation: np.ndarray,
    deadline: float,
    *,
    command_every: int = 5,
    settle: float = 0.1,
) -> GuardStep:
    """Advance the hand with `move` (orientation `rotation` in `base_footprint`) until it ends.

    Args:
        servo: The hand's Cartesian servo.
        hand: Its felt force (zeroed before the call, with the hand touching nothing).
        move: The guarded move (its positions in `base_footprint`).
        rotation: The tool's orientation to hold.
        deadline: Simulation time at which to give up [s] (the move's last step is returned).
        command_every: Physics steps between target updates.
        settle: Time given to the servos after the move ends [s].

    Returns:
        The move's last step (`contact`, `overload`, `exhausted`, or `moving` at the deadline).
    """
    b = servo.backend
    i = 0
    step = move.update(b.time, servo.measured_pose().translation, hand.force())
    servo.command(pin.SE3(rotation, step.target))
    while not step.done and b.time < deadline:
        b.step()
        i += 1
        step = move.update(b.time, servo.measured_pose().translation, hand.force())
        if step.done or i % command_every == 0:
            servo.command(pin.SE3(rotation, step.target))
    t_end = min(deadline, b.time + settle)
    while b.time < t_end:
        b.step()
    return step
