"""Estimators of the robot-knowledge layer: pure functions of what the robot measured.

* `circle`: the centre, radius and axis of a mechanism from the hand's path (Jain & Kemp 2010).
* `upright`: a detected door frame projected onto gravity's upright.
"""

from __future__ import annotations

from dooropen.estimation.circle import CircleFit, EstimationError, fit_circle
from dooropen.estimation.upright import ImpossibleFrameError, UprightFrame, project_upright

__all__ = [
    "CircleFit",
    "EstimationError",
    "ImpossibleFrameError",
    "UprightFrame",
    "fit_circle",
    "project_upright",
]
