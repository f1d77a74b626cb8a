"""The knob search along the pads keeps the fingertips clear of the latch-side jamb."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from dooropen.opener.knob import JAMB_CLEAR, TIP_HALF_Z, room_to_jamb


def _ctx(hinge_right: bool, yaw: float = 0.0) -> SimpleNamespace:
    # `doors` 1 m ahead of the base, turned by `yaw`; a 0.8 m doorway from its hinge.
    T_bd = pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw), np.array([1.0, 0.3, 0.0]))
    return SimpleNamespace(
        T_base=lambda frame: T_bd,
        hinge_right=lambda: hinge_right,
        description=SimpleNamespace(width=0.8),
        _T_bd=T_bd,
    )


@pytest.mark.parametrize("hinge_right", [False, True])
@pytest.mark.parametrize("yaw", [0.0, 0.4])
def test_room_to_the_latch_side_jamb(hinge_right: bool, yaw: float) -> None:
    ctx = _ctx(hinge_right, yaw)
    s = 1.0 if hinge_right else -1.0  # the latch side's y in `doors`
    T_bd = ctx._T_bd
    p = T_bd.act(np.array([-0.05, s * 0.70, 0.95]))  # a hand 10 cm from the jamb's face
    toward = s * T_bd.rotation[:, 1]
    free = 0.10 - TIP_HALF_Z - JAMB_CLEAR
    assert room_to_jamb(ctx, p, toward, TIP_HALF_Z) == pytest.approx(free)
    # Obliquely: farther along the move for the same distance to the face.
    oblique = math.cos(0.5) * toward + math.sin(0.5) * T_bd.rotation[:, 2]
    assert room_to_jamb(ctx, p, oblique, TIP_HALF_Z) == pytest.approx(free / math.cos(0.5))
    # Away from it, or along the face: unbounded; already nearer than the clearance: none.
    assert room_to_jamb(ctx, p, -toward, TIP_HALF_Z) == math.inf
    assert room_to_jamb(ctx, p, T_bd.rotation[:, 0], TIP_HALF_Z) == math.inf
    near = T_bd.act(np.array([-0.05, s * 0.79, 0.95]))
    assert room_to_jamb(ctx, near, toward, TIP_HALF_Z) == 0.0
