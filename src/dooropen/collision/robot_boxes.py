"""The robot's collision model: one box per PR2 link, read from the MJCF.

Every robot link with a collision geom in the MuJoCo model (``assets/pr2/pr2.xml``) gets
exactly that box: the geom ``<link>_collision`` (group 3), with its ``pos``, ``quat``
(**w x y z**, MuJoCo order) and ``size`` (half extents) in the link's body frame, read with
:mod:`xml.etree` (no MuJoCo import), so planning and simulation share one shape. The boxes
hang from the upstream URDF's link frames of :class:`~dooropen.kinematics.RobotModel`.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from functools import cache
from pathlib import Path

import coal
import numpy as np
import pinocchio as pin

from dooropen.collision.errors import CollisionError
from dooropen.kinematics import RobotModel
from dooropen.resources import pr2_xml_path

__all__ = ["RobotBox", "robot_collision_boxes", "robot_geometries"]

_ORIENTATION_ATTRS = ("euler", "axisangle", "xyaxes", "zaxis")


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

    def corners(self) -> np.ndarray:
        """The box's 8 corners in its own frame (about its centre) [m], shape (8, 3); in the
        link frame: `T_link_box.act` each."""
        return _CORNER_SIGNS * np.asarray(self.half_extents)


#: The signs of the 8 corners of a box about its centre.
_CORNER_SIGNS = np.array([(x, y, z) for x in (-1.0, 1.0) for y in (-1.0, 1.0) for z in (-1.0, 1.0)])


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


def robot_geometries(robot: RobotModel, xml_path: Path | None = None) -> list[pin.GeometryObject]:
    """Return the robot boxes as Pinocchio geometry objects hung from the model's link frames.

    Each object is named after its link and placed at the box centre in its parent joint's
    frame; the list is in :func:`robot_collision_boxes` order.

    Args:
        robot: The kinematic model whose frames carry the boxes.
        xml_path: MJCF of the robot (default: ``assets/pr2/pr2.xml``).

    Raises:
        CollisionError: As :func:`robot_collision_boxes`.
    """
    model = robot.model
    out = []
    for box in robot_collision_boxes(xml_path):
        fid = robot.frame_id(box.link)
        frame = model.frames[fid]
        out.append(
            pin.GeometryObject(
                box.link,
                frame.parentJoint,
                fid,
                frame.placement * box.T_link_box,
                coal.Box(*(2.0 * np.array(box.half_extents))),
            )
        )
    return out
