"""Where a pull door's swing may stop (`gap.swing_end`): the leaf's back face at the latch
edge clear of the base's path on the doorway's centre line, by the same geometry `gap.land_leaf`
checks before the base drives past the edge (pure geometry: nothing moves)."""

from __future__ import annotations

import math

import pytest

from dooropen.opener import gap, pull
from dooropen.opener.swing import SWING_ANGLE

T = 0.04  # the leaf's thickness [m]


def _edge_off_path(width: float, angle: float) -> float:
    """How far [m] the back face at the latch edge is off the base's flank on the centre
    line, the leaf at `angle` (as `land_leaf` computes it)."""
    s = width - pull.GAP
    flank = width / 2 - gap.HALF_BASE
    return flank - (s * math.cos(angle) + T * math.sin(angle))


@pytest.mark.parametrize("width", [0.85, 0.9, 1.0, 1.1, 1.2])
def test_the_swing_ends_where_land_leaf_accepts_the_leaf_with_a_margin(width: float) -> None:
    a = gap.swing_end(width, T)
    assert gap.MIN_SWING_END <= a <= SWING_ANGLE
    off = _edge_off_path(width, a)
    if gap.MIN_SWING_END < a < SWING_ANGLE:  # not clamped: exactly the margin
        assert off == pytest.approx(gap.CORNER_CLEAR + gap.SWING_MARGIN, abs=1e-9)
    else:
        assert off >= gap.CORNER_CLEAR + gap.SWING_MARGIN - 1e-9 or a == SWING_ANGLE


def test_a_wider_leaf_swings_less_and_a_narrow_one_all_the_way() -> None:
    angles = [gap.swing_end(w, T) for w in (0.8, 0.9, 1.0, 1.1, 1.2)]
    assert angles == sorted(angles, reverse=True)
    assert angles[0] == SWING_ANGLE  # 0.8 m: the full swing is needed
    assert angles[-1] < SWING_ANGLE - 0.15  # 1.2 m: ~0.2 rad less swing and let-down
