"""Closing the door behind: the route round the leaf, and two matrix doors it once failed on."""

from __future__ import annotations

import math

import numpy as np
import pytest
from tests._matrix import matrix_door

from dooropen import DoorSpec, open_door
from dooropen.opener.closing_route import AROUND, route_round


def _to_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    t = float(np.clip(np.dot(p - a, b - a) / np.dot(b - a, b - a), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * (b - a))))


@pytest.mark.parametrize("sigma", [1.0, -1.0])
@pytest.mark.parametrize("width", [0.8, 1.2])
def test_route_round_keeps_off_the_leaf_and_has_no_corners(sigma: float, width: float) -> None:
    theta = 1.9  # the leaf at its widest, toward the hinge-side wall
    here = np.array([0.62, sigma * width / 2])  # through the doorway, on its centre line
    leave = np.array([width + AROUND, sigma * (width / 2 + 0.1)])
    # A sweep start beyond the leaf's far face (the hinge-side wall's side of it).
    u = np.array([math.sin(theta), sigma * math.cos(theta)])
    n = np.array([-u[1], u[0]]) * (-sigma)
    start = 0.75 * u + 0.9 * n
    pts, turn_from, turn_to = route_round(here, leave, start, theta, sigma, width + AROUND)
    assert np.allclose(pts[0], here) and np.allclose(pts[-1], start)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    assert 0.0 < turn_from < turn_to < seg.sum()
    d = np.diff(pts, axis=0) / seg[:, None]
    bends = np.arccos(np.clip(np.einsum("ij,ij->i", d[:-1], d[1:]), -1.0, 1.0))
    assert bends.max() < 0.3  # rounded: the base can follow it without stopping
    edge = width * u
    # Beyond the first stretch (leaving from beside the leaf), the base's centre stays more
    # than its half-diagonal (0.47 m) off the leaf at its widest.
    s = np.concatenate([[0.0], np.cumsum(seg)])
    far = [
        _to_segment(p, np.zeros(2), edge) for p, si in zip(pts, s, strict=True) if si > turn_from
    ]
    assert min(far) > 0.5
    assert float(np.dot(start - pts[-2], u)) < 0  # in along the leaf, toward the hinge


def _closes_behind(door: DoorSpec, start: tuple[float, float, float], seed: int) -> None:
    """A matrix push episode (`fast`, σ 1 cm / 0.02 rad) closed behind: strict success, shut
    and latched within 20 s of passing, nothing on the frame above 50 N."""
    res = open_door(
        door, start=start, profile="fast", noise=(0.01, 0.02), seed=seed, close_behind=True
    )
    assert res.status == "SUCCESS", res.reason
    assert res.closed_behind is True and res.max_frame_contact_N <= 50.0
    assert res.closing_behind_s is not None and res.closing_behind_s < 20.0


def test_knob_door_closed_behind_without_touching_the_frame() -> None:
    # benchmarks/matrix.py push/left/knob/unlatched/noclose seed 6003: the hand at full reach
    # caught the open leaf's edge on the way round, was dragged to it, and ended with a finger
    # over the latch-side jamb as the leaf shut (172 N on the frame).
    _closes_behind(
        matrix_door(0.879, 1.018, "left", "push", "knob", "unlatched", 0.0),
        (-1.8, -1.0, math.pi),
        6003,
    )


def test_closer_knob_door_closed_behind() -> None:
    # matrix push/right/knob/latched/closer5 seed 13001: the closer swung the leaf back onto the
    # base with the knob ahead of the torso; leaving straight ahead (or turning away from the
    # leaf) the torso ran into the knob and the base stalled.
    _closes_behind(
        matrix_door(0.843, 1.086, "right", "push", "knob", "latched", 5.0),
        (-2.4, 0.35, math.pi),
        13001,
    )


def test_leaf_wider_than_the_sweeps_start_is_met_gently_reaching_out() -> None:
    # matrix push/left/knob/unlatched/noclose seed 6007: the wall cut the sweep's start to
    # 1.88 rad, the 1.16 m leaf stood on its 1.90 rad stop; reaching out at the arm's speed the
    # fingertips struck its far face 2.2 cm before the reach's end at 0.23 m/s and the wrist
    # read 759 N (safety stop). The reach's last stretch is now slowed (`closing.REACH_SPEED`).
    _closes_behind(
        matrix_door(1.156, 0.975, "left", "push", "knob", "unlatched", 0.0), (-2.4, 1.0, -2.4), 6007
    )
