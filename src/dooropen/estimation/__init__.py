"""Estimators of the robot-knowledge layer: pure functions of what the robot measured.

* `circle`: the centre, radius and axis of a mechanism from the hand's path (Jain & Kemp 2010).
* `hinge`: a door's hinge from the short path of the hand pushing it (direction + prior).
* `upright`: a detected door frame projected onto gravity's upright.
"""

from __future__ import annotations

from dooropen.estimation.circle import CircleFit, EstimationError, fit_circle
from dooropen.estimation.hinge import HingeEstimate, estimate_hinge
from dooropen.estimation.upright import ImpossibleFrameError, UprightFrame, project_upright

__all__ = [
    "CircleFit",
    "EstimationError",
    "HingeEstimate",
    "ImpossibleFrameError",
    "UprightFrame",
    "estimate_hinge",
    "fit_circle",
    "project_upright",
]
