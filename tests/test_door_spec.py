"""DoorSpec validation and the door geometry's invariants."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from dooropen import DoorSpec, InvalidSpecError, RotDir


def test_default_is_the_thesis_door() -> None:
    d = DoorSpec()
    assert (d.hinge, d.opening, d.latch, d.width) == ("right", "push", "latched", 0.9)
    assert d.description().is_valid


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("width", float("nan"), "width is NaN"),
        ("width", -0.9, "width must be > 0 m, got -0.9"),
        ("width", 0.0, "width must be > 0 m, got 0.0"),
        ("height", 9.0, "height 9.0 m is outside the plausible range"),
        ("thickness", float("inf"), "thickness must be finite"),
        ("unlatch_angle", "a lot", "unlatch_angle must be a number"),
        ("hinge", "top", "hinge must be one of left, right, got 'top'"),
        ("opening", "slide", "opening must be one of push, pull, got 'slide'"),
        ("latch", "open", "latch must be one of latched, unlatched, locked, got 'open'"),
        ("handle_type", "crank", "handle_type must be one of lever, knob, got 'crank'"),
        ("closing_spring", -5.0, "closing_spring must be >= 0 N·m/rad, got -5.0"),
        ("leaf_mass", 0.0, "leaf_mass must be > 0 kg, got 0.0"),
    ],
)
def test_each_bad_field_has_its_own_message(field: str, value: object, message: str) -> None:
    with pytest.raises(InvalidSpecError) as err:
        DoorSpec(**{field: value})  # type: ignore[arg-type]
    assert any(message in p for p in err.value.problems), err.value.problems


def test_all_problems_are_reported_together() -> None:
    with pytest.raises(InvalidSpecError) as err:
        DoorSpec(width=-1.0, height=float("nan"), hinge="up")  # type: ignore[arg-type]
    assert len(err.value.problems) == 3


@pytest.mark.parametrize(
    ("hinge", "opening"), list(itertools.product(("left", "right"), ("push", "pull")))
)
def test_geometry_invariants(hinge: str, opening: str) -> None:
    d = DoorSpec(hinge=hinge, opening=opening)  # type: ignore[arg-type]
    g = d.geometry
    # The handle is on the side opposite the hinge and faces the robot (x < leaf face).
    T_grip = g.T_doorway_grip()
    assert np.sign(T_grip.translation[1]) == -np.sign(g.hinge_pos[1])
    assert T_grip.translation[0] < g.hinge_pos[0] + g.robot_face_x
    # Pressing the handle (positive angle) lowers the grip point.
    assert g.T_doorway_grip(handle_angle=0.5).translation[2] < T_grip.translation[2] - 0.02
    # Opening the door moves the grip toward +x for push and -x for pull.
    moved = g.T_doorway_grip(door_angle=0.3).translation[0] - T_grip.translation[0]
    assert np.sign(moved) == (1 if opening == "push" else -1)
    # handle_grip is offset from handle_axis along y only.
    t = g.T_handle_axis_grip.translation
    assert t[0] == 0 and t[2] == 0 and t[1] > 0
    # Rotation direction seen from above.
    expected = (
        RotDir.CLOCKWISE if (hinge == "right") == (opening == "push") else RotDir.COUNTERCLOCKWISE
    )
    assert d.rot_dir is expected
    assert math.isclose(np.linalg.det(g.R_leaf_handle), 1.0)


def test_a_handle_that_does_not_fit_names_what_would() -> None:
    with pytest.raises(InvalidSpecError) as err:
        DoorSpec(width=0.6, lever_length=0.2, handle_backset=0.12)
    (why,) = err.value.problems
    assert why == (
        "lever_length 0.2 m + handle_backset 0.12 m reach past the middle of the 0.6 m leaf, "
        "5 cm to spare (lever_length at most 0.130 m, or a width of at least 0.740 m)"
    )
    DoorSpec(width=0.6, lever_length=0.13, handle_backset=0.12)  # each alternative fits
    DoorSpec(width=0.74, lever_length=0.2, handle_backset=0.12)
