"""The planning world: the PR2's collision boxes and the door's obstacles, on Pinocchio and coal.

The rooms follow MoveIt's ``collision_detection`` / ``planning_scene``:

* :mod:`~dooropen.collision.robot_boxes`: the robot's collision model, one box per link read
  from the MJCF (planning and simulation share one shape);
* :mod:`~dooropen.collision.self_pairs`: which robot pairs are checked (SRDF pruning and the
  tuck allowances);
* :mod:`~dooropen.collision.allowed`: the allowed-collision list (touch links);
* :mod:`~dooropen.collision.obstacles`: primitive obstacles;
* :mod:`~dooropen.collision.door_scene`: the door's obstacles from the description + frames;
* :mod:`~dooropen.collision.geometry`: the compiled Pinocchio geometry model and its pairs;
* :mod:`~dooropen.collision.world`: :class:`CollisionWorld`, which owns all of the above;
* :mod:`~dooropen.collision.checker`: :class:`GroupChecker`, the fast checks of one joint
  group (what the planner calls); it reads the world's public ``compiled`` geometry and
  ``allowed_collisions`` only.

Poses are ``pin.SE3`` in ``base_footprint`` (``T_base_x``).
"""

from __future__ import annotations

from dooropen.collision.allowed import GRIPPER_LINKS, AllowedCollisions
from dooropen.collision.checker import CheckedWorld, GroupChecker
from dooropen.collision.door_scene import DOOR_OBSTACLE_NAMES, door_obstacles
from dooropen.collision.errors import CollisionError, UnknownCollisionNameError
from dooropen.collision.geometry import MIN_MARGIN, CompiledGeometry, compile_geometry
from dooropen.collision.obstacles import Obstacle
from dooropen.collision.robot_boxes import RobotBox, robot_collision_boxes, robot_geometries
from dooropen.collision.self_pairs import (
    TUCK_DISABLE_DEPTH,
    TUCK_SLACK,
    SelfCollisionPairs,
    prune_self_pairs,
)
from dooropen.collision.world import CollisionWorld

__all__ = [
    "DOOR_OBSTACLE_NAMES",
    "GRIPPER_LINKS",
    "MIN_MARGIN",
    "TUCK_DISABLE_DEPTH",
    "TUCK_SLACK",
    "AllowedCollisions",
    "CheckedWorld",
    "CollisionError",
    "CollisionWorld",
    "CompiledGeometry",
    "GroupChecker",
    "Obstacle",
    "RobotBox",
    "SelfCollisionPairs",
    "UnknownCollisionNameError",
    "compile_geometry",
    "door_obstacles",
    "prune_self_pairs",
    "robot_collision_boxes",
    "robot_geometries",
]
