"""dooropen.collision.door_scene: the door's obstacles sized from the description."""

from __future__ import annotations

import dataclasses

import numpy as np
import pinocchio as pin
import pytest

from dooropen.backend import MuJoCoBackend
from dooropen.collision import Obstacle, door_obstacles
from dooropen.detector import BASE, ODOM, DoorDetector
from dooropen.door import DoorGeometry, DoorSpec
from dooropen.exceptions import InvalidSpecError
from dooropen.frames import FrameTree
from dooropen.messages import DoorDescription

WALLS = ("wall_left", "wall_right", "wall_top")
FRAME = ("frame_jamb_left", "frame_jamb_right", "frame_header")


def _in_doorway(obs: Obstacle, T_base_doorway: pin.SE3) -> tuple[np.ndarray, np.ndarray]:
    """Centre [m] and half extents [m] of a box in the doorway frame (axes aligned with it)."""
    T = T_base_doorway.actInv(obs.T_base)
    assert np.allclose(np.abs(T.rotation), np.eye(3), atol=1e-9)  # aligned with the doorway
    return T.translation, np.abs(T.rotation) @ np.array(obs.size)


def _detected_world(door: DoorSpec) -> tuple[dict[str, Obstacle], pin.SE3, DoorDescription]:
    """The obstacles as the opener builds them: description and frames from the detector."""
    sim = MuJoCoBackend(door, start=(-1.8, 0.3, 0.0))
    tree = FrameTree()
    desc = DoorDetector(sim, door).detect(tree)
    odom = sim.odometry()
    tree.set_transform(ODOM, BASE, odom.T_odom_base, odom.stamp)
    T_base_doors = tree.lookup_transform(BASE, "doors")
    T_doors_axis = tree.lookup_transform("doors", "handle_axis")
    grip = float(tree.lookup_transform("handle_axis", "handle_grip").translation[1])
    sim.close()
    obs = {o.name: o for o in door_obstacles(T_base_doors, desc, T_doors_axis, grip)}
    return obs, T_base_doors * door.geometry.T_doorway_hinge.inverse(), desc


@pytest.mark.parametrize("hinge", ["left", "right"])
def test_a_thick_wall_gives_a_thick_planning_wall(hinge: str) -> None:
    door = DoorSpec(wall_thickness=0.2, thickness=0.06, hinge=hinge)  # type: ignore[arg-type]
    obs, T_base_doorway, desc = _detected_world(door)
    assert (desc.wall_thickness, desc.leaf_thickness) == (0.2, 0.06)
    for name in WALLS:
        centre, half = _in_doorway(obs[name], T_base_doorway)
        assert half[0] == pytest.approx(0.1)  # 0.2 m thick, on the wall's mid-plane
        assert centre[0] == pytest.approx(0.0, abs=1e-6)
    for name in FRAME:  # the frame stands 5 mm out of each face, as in the scene
        assert _in_doorway(obs[name], T_base_doorway)[1][0] == pytest.approx(0.105)
    assert obs["door_leaf"].size[0] == pytest.approx(0.03)
    jamb, half = _in_doorway(obs["frame_jamb_left"], T_base_doorway)
    assert half[1] == pytest.approx(DoorGeometry.FRAME_WIDTH / 2)
    assert jamb[1] == pytest.approx(door.width / 2 + DoorGeometry.FRAME_WIDTH / 2)


def test_a_description_without_the_sizes_gets_the_defaults() -> None:
    """The thesis' six fields: the planning world of before (0.04 / 0.1 / 0.06 m)."""
    door = DoorSpec()
    d = door.description()
    thesis = DoorDescription(
        d.width, d.height, d.latch_state, d.handle_rot_angle, d.rot_dir, d.push_pull
    )
    g = door.geometry
    T_base_doors = pin.SE3(np.eye(3), np.array([0.6, 0.0, 0.0]))
    obs = {
        o.name: o
        for o in door_obstacles(T_base_doors, thesis, g.T_hinge_handle_axis, g.grip_offset)
    }
    T_base_doorway = T_base_doors * g.T_doorway_hinge.inverse()
    assert _in_doorway(obs["wall_left"], T_base_doorway)[1][0] == pytest.approx(0.05)
    assert obs["door_leaf"].size[0] == pytest.approx(0.02)
    assert _in_doorway(obs["frame_header"], T_base_doorway)[1][2] == pytest.approx(0.03)


def test_explicit_sizes_override_the_description() -> None:
    door = DoorSpec()
    g = door.geometry
    desc = dataclasses.replace(door.description(), wall_thickness=0.3)
    obs = {
        o.name: o
        for o in door_obstacles(
            pin.SE3.Identity(), desc, g.T_hinge_handle_axis, g.grip_offset, wall_thickness=0.15
        )
    }
    T_doorway = g.T_doorway_hinge.inverse()
    assert _in_doorway(obs["wall_right"], T_doorway)[1][0] == pytest.approx(0.075)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"grip_offset": 0.0}, "grip_offset must be finite and > 0 m"),
        ({"door_angle": float("nan")}, "door_angle must be finite"),
        ({"leaf_thickness": -0.04}, "leaf_thickness must be finite and > 0 m"),
        ({"wall_height": float("nan")}, "wall_height must be finite and > 0 m"),
        (
            {"description": dataclasses.replace(DoorSpec().description(), frame_width=0.0)},
            "frame_width must be > 0 m",
        ),
    ],
)
def test_bad_sizes_are_refused_by_name(kwargs: dict, message: str) -> None:
    g = DoorSpec().geometry
    args = {
        "T_base_doors": pin.SE3.Identity(),
        "description": DoorSpec().description(),
        "T_doors_handle_axis": g.T_hinge_handle_axis,
        "grip_offset": g.grip_offset,
    } | kwargs
    with pytest.raises(InvalidSpecError, match=message):
        door_obstacles(**args)


def test_the_described_frame_width_sizes_the_jambs_and_header() -> None:
    door = DoorSpec()
    g = door.geometry
    desc = dataclasses.replace(door.description(), frame_width=0.12)
    obs = {
        o.name: o
        for o in door_obstacles(pin.SE3.Identity(), desc, g.T_hinge_handle_axis, g.grip_offset)
    }
    T_doorway = g.T_doorway_hinge.inverse()
    assert _in_doorway(obs["frame_jamb_right"], T_doorway)[1][1] == pytest.approx(0.06)
    assert _in_doorway(obs["frame_header"], T_doorway)[1][2] == pytest.approx(0.06)
    # The wall starts where the jamb ends.
    wall, half = _in_doorway(obs["wall_left"], T_doorway)
    assert wall[1] - half[1] == pytest.approx(door.width / 2 + 0.12)


def test_carried_moves_the_leaf_with_its_turn_and_the_rest_with_the_base() -> None:
    from dooropen.collision.door_scene import LEAF_OBSTACLE_NAMES, carried

    obstacles = [
        Obstacle(name, "box", pin.SE3(np.eye(3), np.array([1.0, float(i), 0.5])), (0.1, 0.1, 0.1))
        for i, name in enumerate(("wall_left", *LEAF_OBSTACLE_NAMES))
    ]
    T_rest = pin.SE3(np.eye(3), np.array([-0.2, 0.0, 0.0]))
    T_leaf = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, 0.3), np.array([0.0, 0.1, 0.0]))
    out = carried(obstacles, T_leaf, T_rest)
    assert [o.name for o in out] == [o.name for o in obstacles]
    assert np.allclose(out[0].T_base.translation, [0.8, 0.0, 0.5])
    for o, before in zip(out[1:], obstacles[1:], strict=True):
        assert np.allclose(o.T_base.homogeneous, (T_leaf * before.T_base).homogeneous)
        assert o.size == before.size and o.shape == before.shape
