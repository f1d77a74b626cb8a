"""A knob on the fingers' links, on neither pad: where the hand steps along the pads for it."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from dooropen.opener.knob import _pad_steps
from dooropen.opener.knob_pads import PAD_STEP, on_pads
from dooropen.opener.touch import PAD_TOUCH


def _setup(along_jamb: float) -> tuple[SimpleNamespace, SimpleNamespace]:
    """A hinge-right doorway 0.8 m wide, `doors` 1 m ahead; the hand `along_jamb` [m] from
    the latch-side jamb's face, its z (the pads' length) towards the jamb."""
    T_bd = pin.SE3(np.eye(3), np.array([1.0, 0.3, 0.0]))
    ctx = SimpleNamespace(
        T_base=lambda frame: T_bd, hinge_right=lambda: True, description=SimpleNamespace(width=0.8)
    )
    z = T_bd.rotation[:, 1]  # towards the latch side (+y in `doors` for a hinge on the right)
    x = T_bd.rotation[:, 0]
    R = np.column_stack([x, np.cross(z, x), z])
    p = T_bd.act(np.array([-0.05, 0.8 - along_jamb, 0.95]))
    servo = SimpleNamespace(commanded_pose=lambda: pin.SE3(R, p))
    return ctx, servo


def test_the_way_the_search_along_the_pads_went() -> None:
    ctx, servo = _setup(0.2)
    z = servo.commanded_pose().rotation[:, 2]
    for searched in (0.025, -0.025):
        (d,) = _pad_steps(ctx, servo, searched)  # type: ignore[arg-type]
        assert np.allclose(d, np.sign(searched) * PAD_STEP * z)


def test_found_where_the_frames_put_it_no_step() -> None:
    ctx, servo = _setup(0.2)
    assert _pad_steps(ctx, servo, 0.0) == []  # type: ignore[arg-type]


def test_never_a_step_that_takes_the_fingertips_to_the_jamb() -> None:
    ctx, servo = _setup(0.04)  # 4 cm: less than 2 cm + the tips' 11 mm + the 15 mm clearance
    assert _pad_steps(ctx, servo, 0.025) == []  # type: ignore[arg-type]
    assert len(_pad_steps(ctx, servo, -0.025)) == 1  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("l_pad", "r_pad", "gap", "held"),
    [
        (20.0, 21.0, 0.040, True),
        (0.0, 0.0, 0.031, False),
        (20.0, 0.0, 0.040, False),
        (20.0, 20.0, 0.015, False),
        (PAD_TOUCH, 20.0, 0.040, False),
    ],
)
def test_on_the_pads_is_both_pads_on_a_knobs_size(
    l_pad: float, r_pad: float, gap: float, held: bool
) -> None:
    assert on_pads(l_pad, r_pad, gap, 0.025) is held


def test_a_pulled_knob_is_held_while_the_fingers_stand_at_its_size_and_a_pad_presses() -> None:
    from dooropen.opener.pull import KNOB_GAP_TOL, knob_held

    held = knob_held(0.0399)

    def gs(l_pad: float, r_pad: float, gap: float) -> SimpleNamespace:
        return SimpleNamespace(
            gap=gap, finger_forces=(l_pad, r_pad), in_contact=l_pad > 0.0 and r_pad > 0.0
        )

    assert held(gs(66.0, 58.0, 0.0400))  # type: ignore[arg-type]
    assert held(gs(71.0, 0.0, 0.0395))  # type: ignore[arg-type]  # fresh soak 86's reading
    assert not held(gs(71.0, 0.0, 0.0399 - KNOB_GAP_TOL - 0.001))  # type: ignore[arg-type]
    assert not held(gs(0.0, 0.0, 0.0399))  # type: ignore[arg-type]
