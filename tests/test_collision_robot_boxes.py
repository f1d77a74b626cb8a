"""dooropen.collision.robot_boxes: the robot's boxes read from an MJCF, hung on the model."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from dooropen.collision import CollisionError, robot_collision_boxes, robot_geometries
from dooropen.kinematics import TUCK_LEFT, Configuration, RobotModel

GOOD = '<geom name="{link}_collision" type="box" group="3" size="0.1 0.2 0.3" {extra}/>'


def _mjcf(tmp_path: Path, geom: str, link: str = "l_forearm_link") -> Path:
    path = tmp_path / "robot.xml"
    path.write_text(f'<mujoco><worldbody><body name="{link}">{geom}</body></worldbody></mujoco>')
    return path


def test_a_box_is_read_with_its_pose_and_half_extents(tmp_path: Path) -> None:
    geom = GOOD.format(link="l_forearm_link", extra='pos="0.1 0 0.2" quat="0 0 0 1"')
    (box,) = robot_collision_boxes(_mjcf(tmp_path, geom))
    assert box.link == "l_forearm_link"
    assert box.half_extents == (0.1, 0.2, 0.3)
    assert box.T_link_box.translation == pytest.approx([0.1, 0.0, 0.2])
    # MJCF quat is w x y z: (0, 0, 0, 1) is half a turn about z.
    assert box.T_link_box.rotation == pytest.approx(np.diag([-1.0, -1.0, 1.0]), abs=1e-12)


def test_geoms_not_named_after_their_body_are_not_collision_boxes(tmp_path: Path) -> None:
    geoms = GOOD.format(link="l_forearm_link", extra="") + '<geom name="pad" type="sphere"/>'
    assert len(robot_collision_boxes(_mjcf(tmp_path, geoms))) == 1


@pytest.mark.parametrize(
    ("geom", "message"),
    [
        ('<geom name="l_forearm_link_collision" type="sphere" group="3" size="0.1"/>', "box"),
        ('<geom name="l_forearm_link_collision" type="box" group="2" size="1 1 1"/>', "group 3"),
        (GOOD.format(link="l_forearm_link", extra='euler="0 0 1"'), "pos/quat"),
        ('<geom name="l_forearm_link_collision" type="box" group="3" size="1 0 1"/>', "> 0"),
        ('<geom name="l_forearm_link_collision" type="box" group="3" size="1 1"/>', "3 finite"),
        (GOOD.format(link="l_forearm_link", extra='pos="0 nan 0"'), "3 finite"),
        ('<geom name="other" type="box"/>', "no <link>_collision"),
    ],
)
def test_unusable_geoms_are_refused_by_name(tmp_path: Path, geom: str, message: str) -> None:
    with pytest.raises(CollisionError, match=message):
        robot_collision_boxes(_mjcf(tmp_path, geom))


def test_the_geometries_sit_where_the_links_carry_the_boxes() -> None:
    """Each geometry's world pose is the link's pose times the box's pose in the link."""
    robot = RobotModel()
    q = robot.joint_vector({**TUCK_LEFT, "torso_lift_joint": 0.2})
    boxes = {b.link: b for b in robot_collision_boxes()}
    geoms = robot_geometries(robot)
    assert [g.name for g in geoms] == list(boxes)
    data = robot.model.createData()
    pin.forwardKinematics(robot.model, data, robot.to_pin(q))
    conf = Configuration(robot, q)
    for g in geoms:
        expected = conf.T_base_frame(g.name) * boxes[g.name].T_link_box
        actual = data.oMi[g.parentJoint] * g.placement
        assert actual.isApprox(expected, 1e-9), g.name
        assert np.asarray(g.geometry.halfSide) == pytest.approx(boxes[g.name].half_extents)


def test_a_box_has_its_eight_corners_about_its_centre() -> None:
    from dooropen.collision.robot_boxes import robot_collision_boxes

    b = robot_collision_boxes()[0]
    c = b.corners()
    h = np.asarray(b.half_extents)
    assert c.shape == (8, 3)
    assert len({tuple(r) for r in np.sign(c)}) == 8  # every sign combination once
    np.testing.assert_allclose(np.abs(c), np.broadcast_to(h, (8, 3)))
