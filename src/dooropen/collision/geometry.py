"""The compiled geometry of a collision world: one Pinocchio model with every candidate pair.

:func:`compile_geometry` puts the robot's boxes (and their shrunk copies), then the
obstacles, into one ``pin.GeometryModel`` with the robot's own pairs and every (box, obstacle)
pair, each with its security margin. The world compiles it again when the shapes change;
checkers read it (:class:`CompiledGeometry`) and never the world's internals.

**A coal workaround.** With a zero security margin, coal 3.0.3's collision-only GJK misses some
deep overlaps of axis-aligned primitives at "round" coordinates (e.g. two boxes aligned with the
world at offsets of 0.1 m multiples: 1 % of such cases). Every pair therefore has a margin of at
least :data:`MIN_MARGIN` (1 µm), which removes the misses in our tests.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np
import pinocchio as pin

from dooropen.collision.obstacles import Obstacle

__all__ = ["MIN_MARGIN", "CompiledGeometry", "compile_geometry"]

#: Smallest security margin [m] of any pair (works around a coal GJK degeneracy).
MIN_MARGIN: Final = 1e-6


@dataclass(frozen=True)
class CompiledGeometry:
    """A world's geometry model and its pairs (replaced whole when shapes change).

    Attributes:
        model: The robot's geometries first (one box per link, then the shrunk copies), then
            one per obstacle; its collision pairs are the robot's own pairs, then every
            (box, obstacle) pair. Only obstacle placements change in place.
        n_boxes: Robot boxes (one per link) at the front of ``model``.
        n_robot: Robot geometries (boxes and shrunk copies) at the front of ``model``.
        pair_names: (robot link, robot link or obstacle name) of each pair.
        pair_margins: Security margin of each pair [m].
        pair_geoms: Geometry indices of each pair, shape (n_pairs, 2).
    """

    model: pin.GeometryModel
    n_boxes: int
    n_robot: int
    pair_names: tuple[tuple[str, str], ...]
    pair_margins: np.ndarray
    pair_geoms: np.ndarray

    @property
    def n_obstacles(self) -> int:
        """Obstacles at the end of ``model``."""
        return len(self.model.geometryObjects) - self.n_robot

    def robot_geometries(self) -> list[pin.GeometryObject]:
        """The robot's geometries (boxes, then shrunk copies), in model order."""
        return [self.model.geometryObjects[i] for i in range(self.n_robot)]


def compile_geometry(
    robot_geoms: Sequence[pin.GeometryObject],
    geom_links: Sequence[str],
    n_boxes: int,
    self_pairs: Sequence[tuple[int, int]],
    obstacles: Sequence[Obstacle],
    padding: float,
) -> CompiledGeometry:
    """Build the geometry model: robot geometries, obstacles and every candidate pair.

    Args:
        robot_geoms: One box per link (the first ``n_boxes``), then the shrunk copies.
        geom_links: The link of each robot geometry.
        n_boxes: How many of ``robot_geoms`` are the links' boxes (checked against obstacles).
        self_pairs: The robot's own pairs to check, as indices into ``robot_geoms``.
        obstacles: The environment.
        padding: Security margin [m] of the (box, obstacle) pairs (at least
            :data:`MIN_MARGIN`); the robot's own pairs get :data:`MIN_MARGIN`.
    """
    gm = pin.GeometryModel()
    for g in robot_geoms:
        gm.addGeometryObject(g.copy())
    n_robot = len(robot_geoms)
    for obs in obstacles:
        gm.addGeometryObject(pin.GeometryObject(obs.name, 0, 0, obs.T_base, obs.geometry()))
    names: list[tuple[str, str]] = []
    margins: list[float] = []
    for i, j in self_pairs:
        gm.addCollisionPair(pin.CollisionPair(i, j))
        names.append((geom_links[i], geom_links[j]))
        margins.append(MIN_MARGIN)
    env_margin = max(padding, MIN_MARGIN)
    for k, obs in enumerate(obstacles):
        for i in range(n_boxes):
            gm.addCollisionPair(pin.CollisionPair(i, n_robot + k))
            names.append((geom_links[i], obs.name))
            margins.append(env_margin)
    pair_geoms = np.array([(p.first, p.second) for p in gm.collisionPairs], int).reshape(-1, 2)
    return CompiledGeometry(gm, n_boxes, n_robot, tuple(names), np.array(margins), pair_geoms)
