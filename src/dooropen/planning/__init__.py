"""Arm motion planning on OMPL 2: joint and pose goals, Cartesian lines and arcs, timing.

The rooms, in pipeline order (MoveIt's names where they fit):

* :mod:`~dooropen.planning.paths`: the values (:class:`JointPath`, :class:`Trajectory`,
  :class:`CartesianResult`, :class:`PlanStats`) and :class:`PlanningError`;
* :mod:`~dooropen.planning.validity`: state and motion checks at a resolution, the clearance
  and its fallback mode, lazy edge checks and the per-query cache;
* :mod:`~dooropen.planning.ompl_planner`: one OMPL query in lever-scaled coordinates
  (:data:`PLANNERS`);
* :mod:`~dooropen.planning.simplify`: the greedy pass and random shortcuts;
* :mod:`~dooropen.planning.cartesian`: Cartesian lines and arcs by dense IK;
* :mod:`~dooropen.planning.arm_planner`: :class:`ArmPlanner`, which ties them together
  (direct segment, OMPL, lazy edge repair, simplification);
* :mod:`~dooropen.planning.trajectory_processing`: :func:`time_parameterize`;
* :mod:`~dooropen.planning.corners`: :func:`round_corners`, a path's corners rounded where the
  check allows, so that its timing need not stop at each.

Poses are ``pin.SE3`` in ``base_footprint``. No MuJoCo here. See ``docs/planning.md``.
"""

from __future__ import annotations

from dooropen.planning.arm_planner import ArmPlanner
from dooropen.planning.corners import round_corners
from dooropen.planning.ompl_planner import PLANNERS
from dooropen.planning.paths import CartesianResult, JointPath, PlanningError, PlanStats, Trajectory
from dooropen.planning.trajectory_processing import time_parameterize

__all__ = [
    "PLANNERS",
    "ArmPlanner",
    "CartesianResult",
    "JointPath",
    "PlanStats",
    "PlanningError",
    "Trajectory",
    "round_corners",
    "time_parameterize",
]
