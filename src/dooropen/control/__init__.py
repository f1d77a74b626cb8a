"""Controllers of the robot-knowledge layer: small objects, state in, command out.

* `guarded`: an approach that stops on contact within a force bound.
* `admittance`: measured contact force → offset of the commanded hand position.
* `moves`: running them on the robot (a guarded approach of a hand).
* `cartesian`: a Cartesian servo of a hand over the arm's joint position servos, and the
  wrist force in `base_footprint` with the hand's weight compensated.
* `arc`: one step of a compliant arc (a lever's turn, a door's push): the hand on the
  nominal circle plus the admittance's offset from the force across it.

They read the robot's senses through the `Backend` interface; none reads the ground truth.
"""

from __future__ import annotations

from dooropen.control.admittance import Admittance, AdmittanceGains
from dooropen.control.cartesian import CartesianServo, HandForce
from dooropen.control.guarded import GuardedMove, GuardLimits, GuardStep
from dooropen.control.moves import guarded_approach

__all__ = [
    "Admittance",
    "AdmittanceGains",
    "CartesianServo",
    "GuardLimits",
    "GuardStep",
    "GuardedMove",
    "HandForce",
    "guarded_approach",
]
