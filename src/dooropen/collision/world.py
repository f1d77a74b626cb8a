r"""The collision world: the robot's boxes, the environment and the allowed-collision list.

**Robot.** The boxes of :mod:`~dooropen.collision.robot_boxes`, checked against each other in
the pairs that :mod:`~dooropen.collision.self_pairs` keeps.

**Environment.** Obstacles (e.g. :func:`~dooropen.collision.door_scene.door_obstacles`: the
wall, door frame, leaf and lever from the door description and the detected frames). Every
robot box is checked against every obstacle, except the allowed pairs (MoveIt's touch links,
:meth:`CollisionWorld.allow`), with the optional ``padding`` as security margin.

Every pair has a security margin of at least
:data:`~dooropen.collision.geometry.MIN_MARGIN` (a coal workaround, see
:mod:`~dooropen.collision.geometry`).

Poses are ``pin.SE3`` in ``base_footprint`` (``T_base_x``); with a planar-base
:class:`~dooropen.kinematics.RobotModel` the base joints are ignored, so that the world stays
expressed in ``base_footprint``. The checks themselves run in
:class:`~dooropen.collision.checker.GroupChecker`, which reads only the world's public
``robot``, ``compiled`` and ``allowed_collisions``.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any, ClassVar

import numpy as np

from dooropen.collision.allowed import GRIPPER_LINKS, AllowedCollisions
from dooropen.collision.checker import GroupChecker
from dooropen.collision.door_scene import DOOR_OBSTACLE_NAMES
from dooropen.collision.errors import UnknownCollisionNameError
from dooropen.collision.geometry import MIN_MARGIN, CompiledGeometry, compile_geometry
from dooropen.collision.obstacles import Obstacle
from dooropen.collision.robot_boxes import robot_geometries
from dooropen.collision.self_pairs import SelfCollisionPairs, prune_self_pairs
from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import RobotModel

__all__ = ["MIN_MARGIN", "CollisionWorld"]


#: `prune_self_pairs` of the worlds built in this process, by robot, boxes and pruning (its
#: geometries are only ever copied, never changed).
_PAIRS: dict[tuple[Any, ...], SelfCollisionPairs] = {}
#: A world keeps this many compiled geometries (obstacle sets) for when it returns to one (a
#: sweep of the frame toward the robot switches between three or four sets, each many times).
_KEPT_GEOMETRIES = 4


class CollisionWorld:
    """The robot's collision boxes and the environment, with an allowed-collision list.

    Args:
        robot: The kinematic model (fixed or planar base; the base joints are ignored).
        srdf_pruning: Prune the self-collision pairs with the SRDF (see
            :mod:`~dooropen.collision.self_pairs`); without it every pair of distinct links is
            checked (adjacent boxes overlap, so nearly every posture is then in
            self-collision: for debugging only).
        padding: Security margin [m] between robot boxes and obstacles (not between robot
            boxes).
        xml_path: MJCF of the robot whose collision boxes are used (default: the project's).

    Raises:
        InvalidSpecError: If ``padding`` is negative or not finite.
    """

    GRIPPER_LINKS: ClassVar[Mapping[str, tuple[str, ...]]] = GRIPPER_LINKS

    def __init__(
        self,
        robot: RobotModel,
        *,
        srdf_pruning: bool = True,
        padding: float = 0.0,
        xml_path: Path | None = None,
    ) -> None:
        if not (math.isfinite(padding) and padding >= 0.0):
            raise InvalidSpecError([f"padding must be finite and >= 0 m, got {padding!r}"])
        self.robot = robot
        self.srdf_pruning = srdf_pruning
        self.padding = float(padding)
        self._model_frames = {f.name for f in robot.model.frames}
        self._robot_geoms = robot_geometries(robot, xml_path)
        #: Robot links that have a collision box, in geometry order.
        self.links: tuple[str, ...] = tuple(g.name for g in self._robot_geoms)
        self._link_index = {n: i for i, n in enumerate(self.links)}
        # Models built alike prune alike (a sweep builds a world per episode): once a process.
        key = (str(robot.urdf_path), robot.base, robot.model.nq, str(xml_path), srdf_pruning)
        pairs = _PAIRS.get((*key, self.links))
        if pairs is None:
            pairs = prune_self_pairs(robot, self._robot_geoms, srdf_pruning=srdf_pruning)
            _PAIRS[(*key, self.links)] = pairs
        #: Pairs the SRDF keeps that are not checked (box artefacts of the tuck pose).
        self.n_tuck_disabled = pairs.n_tuck_disabled
        #: Pairs checked between shrunk copies (tuck allowances).
        self.n_tuck_allowances = pairs.n_tuck_allowances
        self._geoms = list(pairs.geoms)  # the robot boxes, then the shrunk copies
        self._geom_link = list(pairs.geom_links)
        self._self_pairs = list(pairs.pairs)
        self._obstacles: tuple[Obstacle, ...] = ()
        # compiled geometries by their obstacles' names, shapes and sizes (the newest last)
        self._compiled_shapes: dict[tuple[Any, ...], CompiledGeometry] = {}
        #: The allowed-collision list (names checked by :meth:`allow`; checkers follow it).
        self.allowed_collisions = AllowedCollisions()
        self._build_geometry()
        self._checkers: dict[tuple[str | None, float], GroupChecker] = {}

    # -- construction ---------------------------------------------------------------------
    def _build_geometry(self) -> None:
        """Compile the geometry of the obstacles' shapes (a new :attr:`compiled`: checkers
        make its data), or take it back from the last few compiled (poses set in place)."""
        key = tuple((o.name, o.shape, o.size) for o in self._obstacles)
        compiled = self._compiled_shapes.pop(key, None)
        if compiled is None:
            compiled = compile_geometry(
                self._geoms,
                self._geom_link,
                len(self.links),
                self._self_pairs,
                self._obstacles,
                self.padding,
            )
        else:
            self._place(compiled)
        self._compiled_shapes[key] = compiled  # (the newest last)
        while len(self._compiled_shapes) > _KEPT_GEOMETRIES:
            del self._compiled_shapes[next(iter(self._compiled_shapes))]
        #: The compiled geometry model the checkers read (replaced when shapes change).
        self.compiled: CompiledGeometry = compiled

    def _place(self, compiled: CompiledGeometry) -> None:
        """Set the obstacles' poses in `compiled` (of their shapes)."""
        gm, n = compiled.model, compiled.n_robot
        for k, obs in enumerate(self._obstacles):
            gm.geometryObjects[n + k].placement = obs.T_base

    # -- obstacles and allowances ----------------------------------------------------------
    @property
    def obstacles(self) -> tuple[Obstacle, ...]:
        """The current obstacles."""
        return self._obstacles

    def set_obstacles(self, obstacles: Sequence[Obstacle]) -> None:
        """Replace the environment.

        If names, shapes and sizes are unchanged, only the poses are updated (fast).

        Raises:
            InvalidSpecError: If an entry is not an :class:`Obstacle`, a name repeats or
                clashes with a robot link.
        """
        obstacles = tuple(obstacles)
        problems = [f"not an Obstacle: {o!r}" for o in obstacles if not isinstance(o, Obstacle)]
        names = [o.name for o in obstacles if isinstance(o, Obstacle)]
        problems += [
            f"obstacle name {n!r} repeats" for n in sorted(set(names)) if names.count(n) > 1
        ]
        problems += [
            f"obstacle name {n!r} is a robot link" for n in names if n in self._model_frames
        ]
        if problems:
            raise InvalidSpecError(problems)
        same = len(obstacles) == len(self._obstacles) and all(
            (a.name, a.shape, a.size) == (b.name, b.shape, b.size)
            for a, b in zip(obstacles, self._obstacles, strict=True)
        )
        self._obstacles = obstacles
        if same:
            self._place(self.compiled)
            return
        self._build_geometry()

    def _check_links(self, robot_links: Iterable[str]) -> list[str]:
        links = [robot_links] if isinstance(robot_links, str) else list(robot_links)
        for link in links:
            if link not in self._model_frames:
                raise UnknownCollisionNameError("robot link", link, self.links)
        return links

    def _check_obstacle_names(self, obstacle_names: Iterable[str]) -> list[str]:
        names = [obstacle_names] if isinstance(obstacle_names, str) else list(obstacle_names)
        known = set(DOOR_OBSTACLE_NAMES) | {o.name for o in self._obstacles}
        for name in names:
            if name not in known:
                raise UnknownCollisionNameError("obstacle", name, known)
        return names

    def allow(self, robot_links: Iterable[str], obstacle_names: Iterable[str]) -> None:
        """Allow contact between some robot links and some obstacles (MoveIt's touch links).

        Links without a collision box (e.g. ``l_wrist_roll_link``) are accepted and ignored;
        obstacle names may be door obstacles not set yet.

        Raises:
            UnknownCollisionNameError: If a link is not in the model, or an obstacle name is
                neither a current obstacle nor one of :data:`DOOR_OBSTACLE_NAMES`.
        """
        links = self._check_links(robot_links)
        names = self._check_obstacle_names(obstacle_names)
        self.allowed_collisions.allow(links, names)

    def disallow_all(self) -> None:
        """Clear the allowed-collision list."""
        self.allowed_collisions.clear()

    @property
    def allowed_pairs(self) -> frozenset[tuple[str, str]]:
        """The allowed (robot link, obstacle) pairs."""
        return self.allowed_collisions.pairs

    @contextmanager
    def allowed(
        self, robot_links: Iterable[str], obstacle_names: Iterable[str]
    ) -> Iterator[CollisionWorld]:
        """Allow contacts for the duration of a ``with`` block (the previous list is restored)."""
        links = self._check_links(robot_links)
        names = self._check_obstacle_names(obstacle_names)
        with self.allowed_collisions.scoped(links, names):
            yield self

    # -- checks -----------------------------------------------------------------------------
    def group_checker(self, group: str | None, clearance: float = 0.0) -> GroupChecker:
        """Return the (cached) checker of a joint group's pairs; ``None`` checks every pair.

        Args:
            group: Joint group, or None for the whole robot.
            clearance: Extra security margin [m] of every checked pair (the planner's, see
                :mod:`dooropen.planning`).
        """
        key = (group, float(clearance))
        if key not in self._checkers:
            if group is not None:
                self.robot.group_indices(group)  # validates the name
            if not (math.isfinite(clearance) and clearance >= 0):
                raise InvalidSpecError([f"clearance must be finite and >= 0 m, got {clearance!r}"])
            self._checkers[key] = GroupChecker(self, group, clearance)
        return self._checkers[key]

    def is_valid(self, q_joint: np.ndarray) -> bool:
        """Return whether a full joint-space configuration is collision-free."""
        return self.group_checker(None).is_valid(q_joint)

    def collisions(self, q_joint: np.ndarray) -> list[tuple[str, str]]:
        """Return the colliding (robot link, link or obstacle) pairs of a full configuration."""
        return self.group_checker(None).collisions(q_joint)

    def self_collision_pairs(self) -> list[tuple[str, str, bool]]:
        """Return the checked robot pairs as (link, link, with a tuck allowance)."""
        n = len(self.links)
        return [(self._geom_link[i], self._geom_link[j], i >= n) for i, j in self._self_pairs]
