r"""The planning world: the PR2's collision boxes and the door's obstacles, on Pinocchio and coal.

**Robot geometry.** Every robot link with a collision geom in the MuJoCo model
(``assets/pr2/pr2.xml``) gets exactly that box: the geom ``<link>_collision`` (group 3), with its
``pos``, ``quat`` (**w x y z**, MuJoCo order) and ``size`` (half extents) in the link's body frame,
read with :mod:`xml.etree` (no MuJoCo import), so planning and simulation share one shape. The
boxes hang from the upstream URDF's link frames of :class:`~dooropen.kinematics.RobotModel`.

**Self-collision pairs.** Every pair of robot boxes, minus (with ``srdf_pruning``)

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

**Environment.** :func:`door_obstacles` builds the wall, door frame, leaf and lever from the door
description and the detected frames (never from a ``DoorSpec``). Every robot box is checked
against every obstacle, except the allowed pairs (MoveIt's touch links, :meth:`allow`), with
the optional ``padding`` as security margin.

**Speed.** The pairs are checked by ``pin.computeCollisions`` through a naive broadphase
(axis-aligned boxes first, coal's GJK only on overlapping candidates), on pre-pruned pair lists.
A :class:`GroupChecker` checks only the pairs that a joint group moves (its links and the links
they carry, against the environment and the rest of the robot): about 20 µs per check for an
arm in the door scene (``benchmarks/planning.py``), the naive broadphase's 1800 box tests of
61 objects (28 robot boxes, 25 shrunk copies, 8 obstacles) being most of it.

**A coal workaround.** With a zero security margin, coal 3.0.3's collision-only GJK misses some
deep overlaps of axis-aligned primitives at "round" coordinates (e.g. two boxes aligned with the
world at offsets of 0.1 m multiples: 1 % of such cases). Every pair therefore has a margin of at
least :data:`MIN_MARGIN` (1 µm), which removes the misses in our tests.

Poses are ``pin.SE3`` in ``base_footprint`` (``T_base_x``); with a planar-base
:class:`~dooropen.kinematics.RobotModel` the base joints are ignored, so that the world stays
expressed in ``base_footprint``.
"""

from __future__ import annotations

import itertools
import logging
import math
import weakref
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from types import MappingProxyType
from typing import Any, ClassVar, Final, Literal

import coal
import numpy as np
import pinocchio as pin

from dooropen.exceptions import DoorOpenError, InvalidSpecError
from dooropen.kinematics import (
    BASE_JOINTS,
    TUCK_LEFT,
    TUCK_RIGHT,
    RobotModel,
    srdf_disabled_pairs,
)
from dooropen.messages import DoorDescription, PushPull, RotDir
from dooropen.resources import pr2_xml_path

__all__ = [
    "DOOR_OBSTACLE_NAMES",
    "GRIPPER_LINKS",
    "MIN_MARGIN",
    "TUCK_DISABLE_DEPTH",
    "TUCK_SLACK",
    "CollisionError",
    "CollisionWorld",
    "GroupChecker",
    "Obstacle",
    "RobotBox",
    "UnknownCollisionNameError",
    "door_obstacles",
    "robot_collision_boxes",
]

_LOG = logging.getLogger(__name__)
_LOG.addHandler(logging.NullHandler())

#: The links of each gripper that may touch what they grasp: palm, fingers, fingertips.
GRIPPER_LINKS: Final[Mapping[str, tuple[str, ...]]] = MappingProxyType(
    {
        side: tuple(
            f"{s}_gripper_{part}_link"
            for part in ("palm", "l_finger", "l_finger_tip", "r_finger", "r_finger_tip")
        )
        for side, s in (("left", "l"), ("right", "r"))
    }
)
#: Names of the obstacles :func:`door_obstacles` returns.
DOOR_OBSTACLE_NAMES: Final = (
    "wall_left",
    "wall_right",
    "wall_top",
    "frame_jamb_left",
    "frame_jamb_right",
    "frame_header",
    "door_leaf",
    "door_lever",
)
#: Extra overlap [m] a tuck allowance grants a robot pair beyond its overlap in the tuck pose.
TUCK_SLACK: Final = 0.05
#: Pairs overlapping deeper than this in the tuck pose [m] are not checked at all.
TUCK_DISABLE_DEPTH: Final = 0.1
_LEVER_CACHE: weakref.WeakKeyDictionary[RobotModel, dict[Any, np.ndarray]] = (
    weakref.WeakKeyDictionary()
)
_LEVER_SAFETY = 1.05  # margin on the sampled lever arms
_SHRINK_KEEP = 0.5  # a shrunk box keeps at least this share of its smallest half extent
_SHRINK_MIN_HALF = 0.01  # ... and at least this half extent [m] (thin copies slip between checks)
_SHRUNK = "~tuck"  # suffix of the shrunk copies' names
#: Smallest security margin [m] of any pair (works around a coal GJK degeneracy).
MIN_MARGIN: Final = 1e-6
_FRAME_PROUD = 0.005  # the door frame stands out of each wall face [m] (as in the scene)
_ORIENTATION_ATTRS = ("euler", "axisangle", "xyaxes", "zaxis")


class CollisionError(DoorOpenError):
    """The collision world was given something it cannot use."""


class UnknownCollisionNameError(CollisionError, KeyError):
    """A robot link or obstacle name is not known; the message lists the known ones."""

    def __init__(self, kind: str, name: str, known: Iterable[str]) -> None:
        self.kind, self.name, self.known = kind, name, tuple(sorted(known))
        super().__init__(f"unknown {kind} {name!r}; available: {list(self.known)}")

    def __str__(self) -> str:  # KeyError would quote the whole message otherwise
        return str(self.args[0])


# -- robot geometry ----------------------------------------------------------------------------
@dataclass(frozen=True)
class RobotBox:
    """The collision box of one robot link (from the MJCF).

    Attributes:
        link: Link (MJCF body, URDF link) name.
        T_link_box: Pose of the box centre in the link frame.
        half_extents: Half side lengths along the box axes [m].
    """

    link: str
    T_link_box: pin.SE3
    half_extents: tuple[float, float, float]


def _floats(text: str | None, default: str, n: int, what: str) -> np.ndarray:
    values = np.array([float(v) for v in (text or default).split()], dtype=float)
    if values.shape != (n,) or not np.all(np.isfinite(values)):
        raise CollisionError(f"{what}: expected {n} finite numbers, got {text!r}")
    return values


@cache
def _robot_boxes(path: str) -> tuple[RobotBox, ...]:
    root = ET.parse(path).getroot()
    boxes = []
    for body in root.iter("body"):
        link = body.get("name", "")
        for geom in body.findall("geom"):
            if geom.get("name") != f"{link}_collision":
                continue
            what = f"{path}: geom {link}_collision"
            if geom.get("type") != "box" or geom.get("group") != "3":
                raise CollisionError(f"{what} must be a box in group 3")
            if any(geom.get(a) is not None for a in _ORIENTATION_ATTRS):
                raise CollisionError(f"{what}: only pos/quat orientations are supported")
            pos = _floats(geom.get("pos"), "0 0 0", 3, what)
            w, x, y, z = _floats(geom.get("quat"), "1 0 0 0", 4, what)  # MJCF order: w x y z
            half = _floats(geom.get("size"), "", 3, what)
            if np.any(half <= 0):
                raise CollisionError(f"{what}: half extents must be > 0, got {half}")
            R = pin.Quaternion(w, x, y, z).normalized().matrix()
            boxes.append(RobotBox(link, pin.SE3(R, pos), (half[0], half[1], half[2])))
    if not boxes:
        raise CollisionError(f"{path} has no <link>_collision geoms")
    return tuple(boxes)


def robot_collision_boxes(xml_path: Path | None = None) -> tuple[RobotBox, ...]:
    """Return the collision boxes of the PR2's links, read from its MJCF (cached).

    Args:
        xml_path: MJCF of the robot (default: ``assets/pr2/pr2.xml``).

    Raises:
        CollisionError: If a collision geom is not a group-3 box or the file has none.
    """
    return _robot_boxes(str(xml_path or pr2_xml_path()))


# -- obstacles ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class Obstacle:
    """A primitive obstacle of the environment.

    Attributes:
        name: Unique name (the allowed-collision list refers to it).
        shape: ``"box"`` or ``"capsule"``.
        T_base: Pose of the shape's centre in ``base_footprint``.
        size: Box half extents ``(hx, hy, hz)`` [m], or capsule ``(radius, half_length)`` [m]
            with the segment along the local z axis.

    Raises:
        InvalidSpecError: If the shape, size or pose is invalid.
    """

    name: str
    shape: Literal["box", "capsule"]
    T_base: pin.SE3
    size: tuple[float, ...]

    def __post_init__(self) -> None:
        problems = []
        if not isinstance(self.name, str) or not self.name:
            problems.append(f"obstacle name must be a non-empty str, got {self.name!r}")
        n = {"box": 3, "capsule": 2}.get(self.shape)
        if n is None:
            problems.append(f"obstacle shape must be 'box' or 'capsule', got {self.shape!r}")
        size = tuple(float(s) for s in np.ravel(np.asarray(self.size, dtype=float)))
        if n is not None and (len(size) != n or not all(math.isfinite(s) for s in size)):
            problems.append(f"{self.shape} {self.name!r} needs {n} finite sizes, got {self.size!r}")
        elif any(s < 0 for s in size) or (self.shape == "box" and any(s == 0 for s in size)):
            problems.append(f"sizes of {self.name!r} must be > 0 m, got {size}")
        elif self.shape == "capsule" and size[0] <= 0:
            problems.append(f"capsule {self.name!r} needs a radius > 0 m, got {size[0]}")
        if not isinstance(self.T_base, pin.SE3):
            problems.append(f"T_base of {self.name!r} must be a pin.SE3")
        elif not (np.all(np.isfinite(self.T_base.homogeneous))):
            problems.append(f"T_base of {self.name!r} is not finite")
        if problems:
            raise InvalidSpecError(problems)
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "T_base", pin.SE3(self.T_base))

    def geometry(self) -> coal.ShapeBase:
        """Return the coal shape (full lengths, as coal takes them)."""
        if self.shape == "box":
            return coal.Box(*(2.0 * np.array(self.size)))
        return coal.Capsule(self.size[0], 2.0 * self.size[1])


def _box(name: str, T_base_frame: pin.SE3, lo: Sequence[float], hi: Sequence[float]) -> Obstacle:
    """A box spanning [lo, hi] (corners in a frame whose pose in base_footprint is given)."""
    lo_, hi_ = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    centre = T_base_frame * pin.SE3(np.eye(3), (lo_ + hi_) / 2)
    return Obstacle(name, "box", centre, tuple((hi_ - lo_) / 2))


def door_obstacles(
    T_base_doors: pin.SE3,
    description: DoorDescription,
    T_doors_handle_axis: pin.SE3,
    grip_offset: float,
    door_angle: float = 0.0,
    *,
    leaf_thickness: float = 0.04,
    wall_thickness: float = 0.1,
    frame_width: float = 0.06,
    wall_half_length: float = 2.5,
    lever_radius: float = 0.011,
    wall_height: float = 2.6,
) -> list[Obstacle]:
    """Return the door's obstacles in ``base_footprint``, from the description and the frames.

    The ``doors`` frame is the bottom of the hinge axis with doorway-aligned axes (x through
    the doorway away from the robot, y left, z up). The hinge is on the right (at -y of the
    doorway, the leaf extending toward +y) for CLOCKWISE + PUSH and COUNTERCLOCKWISE + PULL, on
    the left otherwise. The closed leaf is flush with the wall face on its opening side and
    hinges on its outer corner there, so the wall's mid-plane lies ``wall_thickness / 2`` behind
    the hinge (toward the robot for a push door) and the doorway's centre ``width / 2`` from it
    along the leaf. The leaf spans the whole clear width (the 3 mm gaps of the real door are
    left out: conservative).

    Args:
        T_base_doors: Pose of ``doors`` in ``base_footprint``.
        description: The door description (width, height, rotation direction, push/pull).
        T_doors_handle_axis: ``handle_axis`` in ``doors`` with the door closed (as detected);
            turn it about its x first to model a turned handle.
        grip_offset: Distance from ``handle_axis`` to ``handle_grip`` along its y [m]; the
            lever is a capsule from ``handle_axis`` along its +y, ``grip_offset + 0.035`` long.
        door_angle: Opening angle of the leaf [rad], positive opening; it moves the leaf and
            the lever about the hinge axis.
        leaf_thickness: Thickness of the leaf [m].
        wall_thickness: Thickness of the wall and door frame [m].
        frame_width: Width of the jambs and header [m].
        wall_half_length: Half length of the wall along the doorway's y [m].
        lever_radius: Radius of the lever capsule [m].
        wall_height: Height of the wall [m] (raised to clear the header if needed).

    Returns:
        The obstacles named as in :data:`DOOR_OBSTACLE_NAMES`, in that order.

    Raises:
        InvalidSpecError: If the description is invalid or a size is not positive.
    """
    description.require_valid()
    sizes = {
        "grip_offset": grip_offset,
        "leaf_thickness": leaf_thickness,
        "wall_thickness": wall_thickness,
        "frame_width": frame_width,
        "wall_half_length": wall_half_length,
        "lever_radius": lever_radius,
        "wall_height": wall_height,
    }
    bad = [f"{k} must be finite and > 0 m, got {v!r}" for k, v in sizes.items() if not v > 0]
    if not math.isfinite(door_angle):
        bad.append(f"door_angle must be finite, got {door_angle!r}")
    if bad:
        raise InvalidSpecError(bad)
    push = description.push_pull is PushPull.PUSH
    clockwise = description.rot_dir is RotDir.CLOCKWISE
    sx = 1.0 if push else -1.0
    sy = 1.0 if clockwise == push else -1.0  # +1: hinge on the right, leaf toward +y
    hw, h, f = description.width / 2, description.height, frame_width
    t, L = wall_thickness / 2, wall_half_length
    top = max(wall_height, h + f + 0.1)
    # The doorway frame (wall mid-plane, doorway centre, on the floor) in doors.
    T_base_doorway = T_base_doors * pin.SE3(np.eye(3), np.array([-sx * t, sy * hw, 0.0]))
    tf = t + _FRAME_PROUD
    obstacles = [
        _box("wall_left", T_base_doorway, [-t, hw + f, 0.0], [t, L, top]),
        _box("wall_right", T_base_doorway, [-t, -L, 0.0], [t, -hw - f, top]),
        _box("wall_top", T_base_doorway, [-t, -hw - f, h + f], [t, hw + f, top]),
        _box("frame_jamb_left", T_base_doorway, [-tf, hw, 0.0], [tf, hw + f, h + f]),
        _box("frame_jamb_right", T_base_doorway, [-tf, -hw - f, 0.0], [tf, -hw, h + f]),
        _box("frame_header", T_base_doorway, [-tf, -hw, h], [tf, hw, h + f]),
    ]
    # The leaf frame: at the hinge, doorway-aligned when closed, turned by door_angle.
    axis = np.array([0.0, 0.0, -1.0 if clockwise else 1.0])
    T_doors_leaf = pin.SE3(pin.AngleAxis(door_angle, axis).matrix(), np.zeros(3))
    T_base_leaf = T_base_doors * T_doors_leaf
    x0, x1 = (-leaf_thickness, 0.0) if push else (0.0, leaf_thickness)
    y0, y1 = sorted((0.0, sy * description.width))
    obstacles.append(_box("door_leaf", T_base_leaf, [x0, y0, 0.0], [x1, y1, h]))
    length = grip_offset + 0.035
    # Capsule z along handle_axis +y: a rotation of -90 deg about x.
    T_axis_capsule = pin.SE3(
        pin.AngleAxis(-math.pi / 2, np.array([1.0, 0.0, 0.0])).matrix(),
        np.array([0.0, length / 2, 0.0]),
    )
    T_base_lever = T_base_leaf * T_doors_handle_axis * T_axis_capsule
    obstacles.append(Obstacle("door_lever", "capsule", T_base_lever, (lever_radius, length / 2)))
    return obstacles


# -- the world --------------------------------------------------------------------------------
class CollisionWorld:
    """The robot's collision boxes and the environment, with an allowed-collision list.

    Args:
        robot: The kinematic model (fixed or planar base; the base joints are ignored).
        srdf_pruning: Prune the self-collision pairs with the SRDF (see the module docstring);
            without it every pair of distinct links is checked (adjacent boxes overlap, so
            nearly every posture is then in self-collision: for debugging only).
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
        model = robot.model
        self._model_frames = {f.name for f in model.frames}
        self._robot_geoms: list[pin.GeometryObject] = []
        for box in robot_collision_boxes(xml_path):
            fid = robot.frame_id(box.link)
            frame = model.frames[fid]
            self._robot_geoms.append(
                pin.GeometryObject(
                    box.link,
                    frame.parentJoint,
                    fid,
                    frame.placement * box.T_link_box,
                    coal.Box(*(2.0 * np.array(box.half_extents))),
                )
            )
        #: Robot links that have a collision box, in geometry order.
        self.links: tuple[str, ...] = tuple(g.name for g in self._robot_geoms)
        self._link_index = {n: i for i, n in enumerate(self.links)}
        self._base_idx = np.array(
            [robot.joint_index(j) for j in BASE_JOINTS] if robot.base == "planar" else [], int
        )
        self._prune_self_pairs()
        self._obstacles: tuple[Obstacle, ...] = ()
        self._allowed: set[tuple[str, str]] = set()
        self._geom_version = 0  # bumped when the geometry model is rebuilt
        self._allow_version = 0  # bumped when the allowed-collision list changes
        self._build_geometry()
        self._checkers: dict[tuple[str | None, float], GroupChecker] = {}

    # -- construction ---------------------------------------------------------------------
    def _q_tuck(self) -> np.ndarray:
        """Both arms in the SRDF's tuck states, torso down (other joints at the reference)."""
        robot = self.robot
        q = robot.joint_vector({**TUCK_LEFT, **TUCK_RIGHT})
        if "torso_lift_joint" in robot.joint_names:
            i = robot.joint_index("torso_lift_joint")
            q[i] = robot.limits()[0][i]
        return q

    def _prune_self_pairs(self) -> None:
        """Choose the robot pairs to check, and the shrunk boxes of the tuck allowances.

        Sets ``_self_pairs`` (geometry index pairs, margin :data:`MIN_MARGIN`) and
        ``_geoms`` (the robot boxes, then the shrunk copies); a pair with a tuck allowance is
        checked between the shrunk copies of its two links.
        """
        n = len(self.links)
        candidates = list(itertools.combinations(range(n), 2))
        self.n_tuck_disabled = self.n_tuck_allowances = 0
        self._geoms = list(self._robot_geoms)
        self._geom_link = list(self.links)
        if not self.srdf_pruning:
            self._self_pairs = candidates
            return
        disabled = srdf_disabled_pairs()
        links = self.links
        kept = [
            (i, j)
            for i, j in candidates
            if (min(links[i], links[j]), max(links[i], links[j])) not in disabled
        ]
        tuck_poses = self._tuck_poses(self._robot_geoms)
        depth = {
            p: max(self._depth(p, poses, self._robot_geoms) for poses in tuck_poses) for p in kept
        }
        plain = [p for p in kept if depth[p] <= -TUCK_SLACK]
        allowed = {p: max(depth[p], 0.0) + TUCK_SLACK for p in kept if depth[p] > -TUCK_SLACK}
        allowed = {p: a for p, a in allowed.items() if depth[p] <= TUCK_DISABLE_DEPTH}
        # One shrunk copy per link: by half of its largest allowance, within _SHRINK_KEEP and
        # _SHRINK_MIN_HALF; a pair still overlapping at the tuck pose with the copies is dropped.
        shrink: dict[int, float] = {}
        for (i, j), a in allowed.items():
            shrink[i] = max(shrink.get(i, 0.0), a / 2)
            shrink[j] = max(shrink.get(j, 0.0), a / 2)
        copy_of: dict[int, int] = {}
        for i in sorted(shrink):
            g = self._robot_geoms[i]
            half = np.asarray(g.geometry.halfSide, dtype=float)
            keep = max(_SHRINK_KEEP * float(half.min()), min(_SHRINK_MIN_HALF, float(half.min())))
            s = max(0.0, min(shrink[i], float(half.min()) - keep))
            copy = pin.GeometryObject(
                f"{links[i]}{_SHRUNK}",
                g.parentJoint,
                g.parentFrame,
                g.placement,
                coal.Box(*(2.0 * (half - s))),
            )
            copy_of[i] = len(self._geoms)
            self._geoms.append(copy)
            self._geom_link.append(links[i])
        shrunk_pairs = [(copy_of[i], copy_of[j]) for i, j in allowed]
        poses_all = self._tuck_poses(self._geoms)
        free = [
            p
            for p in shrunk_pairs
            if all(self._depth(p, ps, self._geoms) < -TUCK_SLACK / 2 for ps in poses_all)
        ]
        self.n_tuck_disabled = len(kept) - len(plain) - len(free)
        self.n_tuck_allowances = len(free)
        self._self_pairs = plain + free
        _LOG.debug(
            "self-collision pairs: %d candidates, %d after the SRDF, %d checked with a tuck "
            "allowance, %d not checked (box artefacts of the tuck pose)",
            len(candidates),
            len(kept),
            self.n_tuck_allowances,
            self.n_tuck_disabled,
        )

    def _tuck_poses(self, geoms: list[pin.GeometryObject]) -> list[list[pin.SE3]]:
        """Return the world poses of ``geoms`` in the tuck posture, grippers closed to open."""
        robot, model = self.robot, self.robot.model
        data = model.createData()
        fingers = [i for i, j in enumerate(robot.joint_names) if "gripper" in j]
        lo, hi = robot.limits()
        out = []
        for share in (0.0, 0.5, 1.0):
            q = self._q_tuck()
            q[fingers] = lo[fingers] + share * (hi[fingers] - lo[fingers])
            pin.forwardKinematics(model, data, robot.to_pin(q))
            out.append([data.oMi[g.parentJoint] * g.placement for g in geoms])
        return out

    @staticmethod
    def _depth(
        pair: tuple[int, int], poses: list[pin.SE3], geoms: list[pin.GeometryObject]
    ) -> float:
        """Return the penetration depth [m] of a pair at some poses (negative: the distance)."""
        i, j = pair
        request, result = coal.DistanceRequest(), coal.DistanceResult()
        return -coal.distance(
            geoms[i].geometry, poses[i], geoms[j].geometry, poses[j], request, result
        )

    def _build_geometry(self) -> None:
        """Rebuild the geometry model: robot boxes, obstacles and every candidate pair."""
        gm = pin.GeometryModel()
        for g in self._geoms:
            gm.addGeometryObject(g.copy())
        n_geoms = len(self._geoms)
        for obs in self._obstacles:
            gm.addGeometryObject(pin.GeometryObject(obs.name, 0, 0, obs.T_base, obs.geometry()))
        names: list[tuple[str, str]] = []
        margins: list[float] = []
        for i, j in self._self_pairs:
            gm.addCollisionPair(pin.CollisionPair(i, j))
            names.append((self._geom_link[i], self._geom_link[j]))
            margins.append(MIN_MARGIN)
        env_margin = max(self.padding, MIN_MARGIN)
        for k, obs in enumerate(self._obstacles):
            for i in range(len(self.links)):
                gm.addCollisionPair(pin.CollisionPair(i, n_geoms + k))
                names.append((self.links[i], obs.name))
                margins.append(env_margin)
        self._gm = gm
        self._n_geoms = n_geoms
        self._pair_names = names
        self._pair_margins = np.array(margins)
        self._pair_geoms = np.array([(p.first, p.second) for p in gm.collisionPairs], int).reshape(
            -1, 2
        )
        self._geom_version += 1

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
            for k, obs in enumerate(obstacles):
                self._gm.geometryObjects[self._n_geoms + k].placement = obs.T_base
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
        new = {(a, b) for a in links for b in names} - self._allowed
        if new:
            self._allowed |= new
            self._allow_version += 1

    def disallow_all(self) -> None:
        """Clear the allowed-collision list."""
        if self._allowed:
            self._allowed.clear()
            self._allow_version += 1

    @property
    def allowed_pairs(self) -> frozenset[tuple[str, str]]:
        """The allowed (robot link, obstacle) pairs."""
        return frozenset(self._allowed)

    @contextmanager
    def allowed(
        self, robot_links: Iterable[str], obstacle_names: Iterable[str]
    ) -> Iterator[CollisionWorld]:
        """Allow contacts for the duration of a ``with`` block (the previous list is restored)."""
        before = set(self._allowed)
        self.allow(robot_links, obstacle_names)
        try:
            yield self
        finally:
            if self._allowed != before:
                self._allowed = before
                self._allow_version += 1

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


def _joint_axis(shortname: str) -> np.ndarray:
    """The local axis of a one-dof revolute or prismatic Pinocchio joint."""
    for letter, axis in (("X", (1.0, 0.0, 0.0)), ("Y", (0.0, 1.0, 0.0)), ("Z", (0.0, 0.0, 1.0))):
        if shortname.endswith(letter):
            return np.array(axis)
    raise CollisionError(f"joint type {shortname} has no single axis")


class GroupChecker:
    """Fast validity checks of one joint group, the rest of the robot held fixed.

    Made by :meth:`CollisionWorld.group_checker`. It checks the pairs with at least one box
    moved by the group's joints (its links and the links they carry), minus the allowed pairs;
    it follows the world's changes (obstacles, allowances) by itself.

    Args:
        world: The world.
        group: Joint group, or None for the whole robot (every pair; values are then full
            joint-space vectors).
        clearance: Extra security margin [m] of every checked pair.
    """

    def __init__(self, world: CollisionWorld, group: str | None, clearance: float = 0.0) -> None:
        self.world = world
        self.group = group
        self.clearance = float(clearance)
        robot = world.robot
        model = robot.model
        self._model = model
        self._data = model.createData()
        self.idx = robot.group_indices(group)
        self.joint_names = tuple(robot.joint_names[i] for i in self.idx)
        # Where each group value goes in Pinocchio's q (angles as cos, sin).
        direct_q, direct_v, angle_q, angle_v = [], [], [], []
        joint_ids = set()
        for k, name in enumerate(self.joint_names):
            if name in BASE_JOINTS:
                raise CollisionError("the base joints are not checked; plan for another group")
            jid = model.getJointId(name)
            joint_ids.add(jid)
            joint = model.joints[jid]
            if joint.nq == 2:
                angle_q.append(joint.idx_q)
                angle_v.append(k)
            else:
                direct_q.append(joint.idx_q)
                direct_v.append(k)
        self._direct = tuple(zip(direct_q, direct_v, strict=True))
        self._angles = tuple(zip(angle_q, angle_v, strict=True))
        self._moving = np.array([self._moves(g.parentJoint, joint_ids) for g in world._geoms], bool)
        self._q = pin.neutral(model)
        self._joint_ids = [model.getJointId(n) for n in self.joint_names]
        self._lever_arms: np.ndarray | None = None
        self._geom_version = self._allow_version = -1
        self._sync()

    def lever_arms(self, n_samples: int = 200) -> np.ndarray:
        """Return each group joint's lever arm [m] (cached; deterministic samples).

        The lever arm of a joint is the largest distance from its axis of a corner of the
        robot boxes it carries, over ``n_samples`` uniform random values of the group (the
        other joints at the reference): a joint step of s [rad] moves no box point more than
        about lever * s. The sampled maximum is raised by 5 %.
        """
        if self._lever_arms is not None:
            return self._lever_arms
        if self.group is None:
            raise CollisionError("lever arms are defined for a joint group only")
        robot, model = self.world.robot, self._model
        key = (self.group, tuple(g.name for g in self.world._robot_geoms))
        cache = _LEVER_CACHE.setdefault(robot, {})
        if key in cache:
            self._lever_arms = cache[key]
            return cache[key]
        data = model.createData()
        rng = np.random.default_rng(0)
        signs = np.array(list(itertools.product((-1.0, 1.0), repeat=3)))
        boxes = [g for k, g in enumerate(self.world._robot_geoms) if self._moving[k]]
        local = [signs * np.asarray(g.geometry.halfSide) for g in boxes]
        axes = [_joint_axis(model.joints[j].shortname()) for j in self._joint_ids]
        carried = [
            np.array([self._carries(jid, g.parentJoint) for g in boxes]).repeat(8)
            for jid in self._joint_ids
        ]
        lever = np.zeros(len(self._joint_ids))
        ref = robot.reference_joints()
        for _ in range(n_samples):
            values = robot.random_configuration(self.group, rng)
            pin.forwardKinematics(
                model, data, robot.to_pin(robot.with_group(ref, self.group, values))
            )
            corners = []
            for g, c in zip(boxes, local, strict=True):
                T = data.oMi[g.parentJoint] * g.placement
                corners.append(T.translation + c @ T.rotation.T)
            pts = np.vstack(corners)
            for k, jid in enumerate(self._joint_ids):
                oMj = data.oMi[jid]
                axis = oMj.rotation @ axes[k]
                d = pts[carried[k]] - oMj.translation
                perp = d - np.outer(d @ axis, axis)
                lever[k] = max(lever[k], float(np.sqrt((perp * perp).sum(axis=1).max())))
        lever *= _LEVER_SAFETY
        cache[key] = lever
        self._lever_arms = lever
        lever.setflags(write=False)
        return lever

    def _carries(self, joint_id: int, geom_joint: int) -> bool:
        while geom_joint > 0:
            if geom_joint == joint_id:
                return True
            geom_joint = self._model.parents[geom_joint]
        return False

    def _moves(self, joint_id: int, group_joints: set[int]) -> bool:
        if self.group is None:
            return True
        while joint_id > 0:
            if joint_id in group_joints:
                return True
            joint_id = self._model.parents[joint_id]
        return False

    def _sync(self) -> None:
        """Follow the world: rebuild data and broadphase after geometry or allowance changes."""
        w = self.world
        if self._geom_version != w._geom_version:
            self._gd = w._gm.createData()
            pg = w._pair_geoms
            moving = np.append(self._moving, np.zeros(len(w._obstacles), bool))
            self._relevant = moving[pg[:, 0]] | moving[pg[:, 1]] if len(pg) else np.zeros(0, bool)
            for k, margin in enumerate(w._pair_margins):
                self._gd.collisionRequests[k].security_margin = float(margin) + self.clearance
            self._geom_version = w._geom_version
            self._allow_version = -1
        if self._allow_version != w._allow_version:
            gd = self._gd
            active = self._relevant.copy()
            for k, pair in enumerate(w._pair_names):
                if active[k] and pair in w._allowed:
                    active[k] = False
            for k, a in enumerate(active):
                if a:
                    gd.activateCollisionPair(k)
                else:
                    gd.deactivateCollisionPair(k)
            self._active = active
            self._manager = pin.BroadPhaseManager_NaiveCollisionManager(self._model, w._gm, gd)
            self._allow_version = w._allow_version

    @property
    def n_pairs(self) -> int:
        """Number of pairs this checker tests."""
        self._sync()
        return int(self._active.sum())

    def _full(self, q_joint: np.ndarray) -> np.ndarray:
        x = np.array(q_joint, dtype=float)
        if x.shape != (self.world.robot.nv,):
            raise InvalidSpecError([f"joint-space vector must have shape ({self.world.robot.nv},)"])
        x[self.world._base_idx] = 0.0
        return self.world.robot.to_pin(x)

    def set_fixed(self, q_joint: np.ndarray) -> None:
        """Set the values of the joints outside the group from a full joint-space vector."""
        self._q = self._full(q_joint)

    def _fill(self, values: Sequence[float] | np.ndarray) -> np.ndarray:
        if self.group is None:
            return self._full(np.asarray(values, dtype=float))
        q = self._q
        for iq, iv in self._direct:
            q[iq] = values[iv]
        for iq, iv in self._angles:
            a = float(values[iv])
            q[iq] = math.cos(a)
            q[iq + 1] = math.sin(a)
        return q

    def is_valid(self, values: Sequence[float] | np.ndarray) -> bool:
        """Return whether the group's values (a full vector for the whole robot) are free.

        Args:
            values: The group's joint values [rad] / [m] in group order (a sequence or array).
        """
        if self._allow_version != self.world._allow_version or (
            self._geom_version != self.world._geom_version
        ):
            self._sync()
        q = self._fill(values)
        return not pin.computeCollisions(self._model, self._data, self._manager, q, True)

    def first_invalid(self, rows: np.ndarray, order: Sequence[int] | np.ndarray) -> int:
        """Return the first row (in ``order``) of a (k, n) array that collides, or -1."""
        for k in order:
            if not self.is_valid(rows[k]):
                return int(k)
        return -1

    def collisions(self, values: np.ndarray) -> list[tuple[str, str]]:
        """Return the colliding pairs at the group's values (every active pair is tested)."""
        self._sync()
        q = self._fill(values)
        pin.computeCollisions(self._model, self._data, self.world._gm, self._gd, q, False)
        names = self.world._pair_names
        return [
            names[k]
            for k, res in enumerate(self._gd.collisionResults)
            if self._active[k] and res.isCollision()
        ]
