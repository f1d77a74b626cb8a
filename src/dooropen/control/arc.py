"""One step of a compliant arc: the hand follows a nominal arc, the mechanism moves it across.

The lever's turn and the door's push are the same motion in different places: the hand moves
along a circle about an axis (the handle's, the hinge's) and only the part of the contact
force *across* the circle is allowed to move it off the nominal arc (the admittance). The
part *along* the arc is what the robot feels of the mechanism (resistance, the door giving
way), and the callers read it themselves.

State in, command out: this module reads nothing but its arguments and writes only the
servo's target.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from dooropen.control.admittance import Admittance
from dooropen.control.cartesian import CartesianServo


def cross3(a: npt.ArrayLike, b: npt.ArrayLike) -> np.ndarray:
    """`np.cross` of two 3-vectors, the same numbers without its generic machinery (about 1 µs
    instead of 15-30: the feel loops take a few every control period)."""
    a0, a1, a2 = np.asarray(a, dtype=float).tolist()
    b0, b1, b2 = np.asarray(b, dtype=float).tolist()
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def rotate_about(p: np.ndarray, c: np.ndarray, k: np.ndarray, angle: float) -> np.ndarray:
    """Rotate point `p` by `angle` [rad] about the axis through `c` along unit `k`."""
    return c + pin.AngleAxis(angle, k).matrix() @ (p - c)


def arc_step(
    adm: Admittance,
    servo: CartesianServo,
    *,
    radial: np.ndarray,
    tangent: np.ndarray,
    force: np.ndarray,
    dt: float,
    p0: np.ndarray,
    R0: np.ndarray,
    centre: np.ndarray,
    axis: np.ndarray,
    angle: float,
) -> np.ndarray:
    """Command the hand to the arc's point at `angle` plus the admittance's offset.

    Args:
        adm: The admittance; its frame is set to (radial, tangent, radial × tangent).
        servo: The hand's Cartesian servo, commanded in `base_footprint`.
        radial: Unit vector from the axis to the hand [-].
        tangent: Unit vector along the arc [-].
        force: Contact force at the hand [N]; only its part across the arc is used.
        dt: Time since the last step [s].
        p0: The hand's position where the arc starts [m].
        R0: The hand's orientation where the arc starts.
        centre: A point on the rotation axis [m].
        axis: The rotation axis, unit [-].
        angle: How far along the arc the nominal hand is [rad].

    Returns:
        The commanded hand position [m] (the nominal point plus the offset).
    """
    adm.set_frame(np.column_stack([radial, tangent, cross3(radial, tangent)]))
    f_across = force - (force @ tangent) * tangent
    off = adm.update(dt, f_across)
    nominal = rotate_about(p0, centre, axis, angle)
    R = pin.AngleAxis(angle, axis).matrix() @ R0
    servo.command(pin.SE3(R, nominal + off))
    return nominal + off
