r"""Which pairs of robot boxes are checked: SRDF pruning and tuck allowances.

Every pair of robot boxes, minus (with ``srdf_pruning``)

* the SRDF's ``disable_collisions`` pairs (adjacent links, and pairs MoveIt's setup assistant
  found never in collision), and
* box artefacts of the tuck pose: the boxes are bounding boxes of the meshes, so in the SRDF's
  ``tuck_left_arm`` + ``tuck_right_arm`` posture (torso down) many of them overlap (the base
  box is 0.66 m tall: a tucked forearm sits 0.30 m deep in it; the tucked arms interleave)
  although the robot does not collide there. A pair overlapping deeper than
  :data:`TUCK_DISABLE_DEPTH` there is not checked: such a box says nothing about that pair.
  Any other pair closer than
  :data:`TUCK_SLACK` there gets a *tuck allowance*: it is checked between shrunk copies of its
  two boxes, each link's copy shrunk on every side by half of the largest allowance of its
  pairs (the pair's overlap in the tuck pose plus :data:`TUCK_SLACK`), so that the pair may
  overlap about as deep as in the tuck pose plus the slack, and no deeper. A copy keeps at
  least half of its smallest half extent and 1 cm of it (a thinner plate could slip between
  two checked states); a pair whose copies are not at least ``TUCK_SLACK / 2`` apart in the
  tuck pose is not checked (so the tuck pose keeps a planner's 1 cm clearance). This is MoveIt's
  "Default" reason, computed for our primitives, with a depth instead of an on/off flag;
  shrunk copies instead of negative security margins because coal needs EPA for a negative
  margin (50 µs near the tuck pose instead of 15).

Of the 378 pairs, the SRDF leaves 195; 166 are checked (55 with a tuck allowance) and 29 are
not: the base box against the distal links of both arms (18), the right shoulder against the
left forearm, wrist and gripper (7), the two forearms (1), the torso against the right
fingers (3). With the SRDF's "Never" pairs the arms are thus never checked against the base
box: the robot's own geometry is checked coarsely; the environment exactly with the boxes.
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

import coal
import numpy as np
import pinocchio as pin

from dooropen.kinematics import TUCK_LEFT, TUCK_RIGHT, RobotModel, srdf_disabled_pairs

__all__ = [
    "TUCK_DISABLE_DEPTH",
    "TUCK_SLACK",
    "SelfCollisionPairs",
    "penetration_depth",
    "prune_self_pairs",
    "tuck_configuration",
    "tuck_placements",
]

_LOG = logging.getLogger(__name__)
_LOG.addHandler(logging.NullHandler())

#: Extra overlap [m] a tuck allowance grants a robot pair beyond its overlap in the tuck pose.
TUCK_SLACK: Final = 0.05
#: Pairs overlapping deeper than this in the tuck pose [m] are not checked at all.
TUCK_DISABLE_DEPTH: Final = 0.1
_SHRINK_KEEP = 0.5  # a shrunk box keeps at least this share of its smallest half extent
_SHRINK_MIN_HALF = 0.01  # ... and at least this half extent [m] (thin copies slip between checks)
_SHRUNK = "~tuck"  # suffix of the shrunk copies' names


@dataclass(frozen=True)
class SelfCollisionPairs:
    """The robot pairs a collision world checks.

    Attributes:
        geoms: The robot boxes (one per link, as given), then the shrunk copies.
        geom_links: The link of each entry of ``geoms``.
        pairs: The checked pairs, as indices into ``geoms``; a pair with a tuck allowance
            joins two shrunk copies.
        n_tuck_disabled: Pairs the SRDF keeps but that are not checked (tuck-pose artefacts).
        n_tuck_allowances: Pairs checked between shrunk copies.
    """

    geoms: tuple[pin.GeometryObject, ...]
    geom_links: tuple[str, ...]
    pairs: tuple[tuple[int, int], ...]
    n_tuck_disabled: int = 0
    n_tuck_allowances: int = 0


def tuck_configuration(robot: RobotModel) -> np.ndarray:
    """Both arms in the SRDF's tuck states, torso down (other joints at the reference)."""
    q = robot.joint_vector({**TUCK_LEFT, **TUCK_RIGHT})
    if "torso_lift_joint" in robot.joint_names:
        i = robot.joint_index("torso_lift_joint")
        q[i] = robot.limits()[0][i]
    return q


def tuck_placements(robot: RobotModel, geoms: Sequence[pin.GeometryObject]) -> list[list[pin.SE3]]:
    """Return the world poses of ``geoms`` in the tuck posture, grippers closed, half, open."""
    model = robot.model
    data = model.createData()
    fingers = [i for i, j in enumerate(robot.joint_names) if "gripper" in j]
    lo, hi = robot.limits()
    out = []
    for share in (0.0, 0.5, 1.0):
        q = tuck_configuration(robot)
        q[fingers] = lo[fingers] + share * (hi[fingers] - lo[fingers])
        pin.forwardKinematics(model, data, robot.to_pin(q))
        out.append([data.oMi[g.parentJoint] * g.placement for g in geoms])
    return out


def penetration_depth(
    pair: tuple[int, int], poses: Sequence[pin.SE3], geoms: Sequence[pin.GeometryObject]
) -> float:
    """Return the penetration depth [m] of a pair at some poses (negative: the distance)."""
    i, j = pair
    request, result = coal.DistanceRequest(), coal.DistanceResult()
    return -coal.distance(geoms[i].geometry, poses[i], geoms[j].geometry, poses[j], request, result)


def _shrunk_copy(g: pin.GeometryObject, shrink: float) -> pin.GeometryObject:
    """A copy of a box shrunk by ``shrink`` on every side, within the minimum sizes."""
    half = np.asarray(g.geometry.halfSide, dtype=float)
    keep = max(_SHRINK_KEEP * float(half.min()), min(_SHRINK_MIN_HALF, float(half.min())))
    s = max(0.0, min(shrink, float(half.min()) - keep))
    return pin.GeometryObject(
        f"{g.name}{_SHRUNK}",
        g.parentJoint,
        g.parentFrame,
        g.placement,
        coal.Box(*(2.0 * (half - s))),
    )


def prune_self_pairs(
    robot: RobotModel, robot_geoms: Sequence[pin.GeometryObject], *, srdf_pruning: bool = True
) -> SelfCollisionPairs:
    """Choose the robot pairs to check, and the shrunk boxes of the tuck allowances.

    Args:
        robot: The kinematic model (for the tuck pose).
        robot_geoms: One box per link, named after the link (:func:`robot_geometries`).
        srdf_pruning: Prune as the module docstring says; without it every pair of distinct
            links is checked.
    """
    links = tuple(g.name for g in robot_geoms)
    n = len(links)
    candidates = list(itertools.combinations(range(n), 2))
    if not srdf_pruning:
        return SelfCollisionPairs(tuple(robot_geoms), links, tuple(candidates))
    disabled = srdf_disabled_pairs()
    kept = [
        (i, j)
        for i, j in candidates
        if (min(links[i], links[j]), max(links[i], links[j])) not in disabled
    ]
    tuck_poses = tuck_placements(robot, robot_geoms)
    depth = {p: max(penetration_depth(p, poses, robot_geoms) for poses in tuck_poses) for p in kept}
    plain = [p for p in kept if depth[p] <= -TUCK_SLACK]
    allowed = {p: max(depth[p], 0.0) + TUCK_SLACK for p in kept if depth[p] > -TUCK_SLACK}
    allowed = {p: a for p, a in allowed.items() if depth[p] <= TUCK_DISABLE_DEPTH}
    # One shrunk copy per link: by half of its largest allowance, within _SHRINK_KEEP and
    # _SHRINK_MIN_HALF; a pair still overlapping at the tuck pose with the copies is dropped.
    shrink: dict[int, float] = {}
    for (i, j), a in allowed.items():
        shrink[i] = max(shrink.get(i, 0.0), a / 2)
        shrink[j] = max(shrink.get(j, 0.0), a / 2)
    geoms = list(robot_geoms)
    geom_links = list(links)
    copy_of: dict[int, int] = {}
    for i in sorted(shrink):
        copy_of[i] = len(geoms)
        geoms.append(_shrunk_copy(robot_geoms[i], shrink[i]))
        geom_links.append(links[i])
    shrunk_pairs = [(copy_of[i], copy_of[j]) for i, j in allowed]
    poses_all = tuck_placements(robot, geoms)
    free = [
        p
        for p in shrunk_pairs
        if all(penetration_depth(p, ps, geoms) < -TUCK_SLACK / 2 for ps in poses_all)
    ]
    n_disabled = len(kept) - len(plain) - len(free)
    _LOG.debug(
        "self-collision pairs: %d candidates, %d after the SRDF, %d checked with a tuck "
        "allowance, %d not checked (box artefacts of the tuck pose)",
        len(candidates),
        len(kept),
        len(free),
        n_disabled,
    )
    return SelfCollisionPairs(
        tuple(geoms), tuple(geom_links), tuple(plain + free), n_disabled, len(free)
    )
