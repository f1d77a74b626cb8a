"""Estimators: the circle/axis fit (Jain & Kemp 2010) and the upright projection of frames."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest

from dooropen.estimation import (
    EstimationError,
    ImpossibleFrameError,
    estimate_hinge,
    fit_circle,
    project_upright,
)
from dooropen.estimation.hinge import GRIP_SLIP, PRIOR_SIGMA, circle_weight


def _arc(centre, axis, radius, start_angle, swept, n, sigma, seed):  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(seed)
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    u = np.cross(k, [0.3, 0.5, 0.8])
    u /= np.linalg.norm(u)
    v = np.cross(k, u)
    th = start_angle + np.linspace(0.0, swept, n)
    p = centre + radius * (np.cos(th)[:, None] * u + np.sin(th)[:, None] * v)
    return p + rng.normal(0.0, sigma, p.shape), k


@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize(
    ("radius", "swept", "rel", "deg"),
    # A door's hinge; a lever's axis (a 6 cm arc: σ of the radius about 6 %, 3 σ allowed).
    [(0.8, 0.5, 0.05, 5.0), (0.07, 0.9, 0.18, 12.0)],
)
def test_circle_fit_recovers_centre_axis_and_radius_from_noisy_points(
    seed: int, radius: float, swept: float, rel: float, deg: float
) -> None:
    centre = np.array([0.4, -0.3, 1.0])
    axis = np.array([0.1, -0.2, 1.0])
    sigma = 0.001
    p, k = _arc(centre, axis, radius, 0.3, swept, 60, sigma, seed)
    fit = fit_circle(p)
    assert fit.radius == pytest.approx(radius, rel=rel)
    # The centre may slide along the axis: compare the axis line, and the axis direction.
    off = (fit.centre - centre) - ((fit.centre - centre) @ k) * k
    assert np.linalg.norm(off) < rel * radius
    assert math.degrees(math.acos(min(1.0, fit.axis @ k))) < deg  # the sign follows the motion
    assert fit.rms == pytest.approx(sigma * math.sqrt(3), rel=0.5)
    assert fit.swept == pytest.approx(swept, rel=rel)
    # Reversed order: the axis flips.
    assert fit_circle(p[::-1]).axis @ k < -0.99


def test_a_known_axis_makes_a_short_arc_observable() -> None:
    centre = np.array([0.0, 0.9, 0.0])
    p, k = _arc(centre, [0.0, 0.0, 1.0], 0.85, 1.0, 0.08, 30, 0.002, 5)
    with_prior = fit_circle(p, axis=[0.0, 0.0, -1.0])
    assert with_prior.axis @ k > 0.999
    off = (with_prior.centre - centre)[:2]
    assert np.linalg.norm(off) < 0.15  # 8 cm of arc with 2 mm noise: the centre to ~10 cm
    assert with_prior.radius == pytest.approx(0.85, rel=0.15)


def test_fit_maps_angles_and_points() -> None:
    p, _ = _arc(np.zeros(3), [0.0, 0.0, 1.0], 0.5, 0.0, 1.0, 20, 0.0, 0)
    fit = fit_circle(p)
    assert fit.angle_of(p[-1]) == pytest.approx(1.0, abs=1e-6)
    np.testing.assert_allclose(fit.point_at(p[0], 1.0), p[-1], atol=1e-9)


@pytest.mark.parametrize(
    ("points", "match"),
    [
        (np.zeros((2, 3)), "at least"),
        (np.array([[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0.0]]), "collinear"),
        (np.full((5, 3), np.nan), "finite"),
        (np.ones((5, 3)), "coincide"),
    ],
)
def test_degenerate_points_raise_specific_errors(points: np.ndarray, match: str) -> None:
    with pytest.raises(EstimationError, match=match):
        fit_circle(points)


def test_an_arc_too_short_is_refused() -> None:
    p, _ = _arc(np.zeros(3), [0.0, 0.0, 1.0], 0.8, 0.0, 0.005, 10, 0.0, 0)
    with pytest.raises(EstimationError, match="sweep"):
        fit_circle(p, axis=[0, 0, 1])


@pytest.mark.parametrize("tilt_deg", [0.0, 5.0, 15.0, 40.0])
def test_upright_projection_keeps_origin_and_heading_and_removes_tilt(tilt_deg: float) -> None:
    yaw = 0.7
    R_yaw = pin.AngleAxis(yaw, np.array([0.0, 0.0, 1.0])).matrix()
    tilt_axis = np.array([0.3, 1.0, 0.0]) / np.linalg.norm([0.3, 1.0, 0.0])
    R = pin.AngleAxis(math.radians(tilt_deg), tilt_axis).matrix() @ R_yaw
    T = pin.SE3(R, np.array([1.0, 2.0, 0.3]))
    up = project_upright(T)
    assert up.tilt == pytest.approx(math.radians(tilt_deg), abs=1e-9)
    np.testing.assert_allclose(up.T.rotation[:, 2], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(up.T.translation, T.translation)
    x = T.rotation[:, 0]
    assert math.atan2(up.T.rotation[1, 0], up.T.rotation[0, 0]) == pytest.approx(
        math.atan2(x[1], x[0]), abs=1e-9
    )
    assert np.allclose(up.T.rotation.T @ up.T.rotation, np.eye(3))
    if tilt_deg == 0.0:
        np.testing.assert_allclose(up.T.rotation, R_yaw, atol=1e-12)


def test_impossible_frames_raise() -> None:
    lying = pin.SE3(pin.AngleAxis(math.radians(80), np.array([1.0, 0, 0])).matrix(), np.zeros(3))
    with pytest.raises(ImpossibleFrameError, match="80°"):
        project_upright(lying)
    nan = pin.SE3(np.eye(3), np.array([np.nan, 0.0, 0.0]))
    with pytest.raises(ImpossibleFrameError, match="finite"):
        project_upright(nan)


def _door_path(swept: float, sigma: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A hand 0.8 m from a vertical hinge at (0.3, -0.5), pushing it open from 1 rad."""
    c = np.array([0.3, -0.5, 0.0])
    th = 1.0 + np.linspace(0.0, swept, 25)
    p = np.column_stack([c[0] + 0.8 * np.cos(th), c[1] + 0.8 * np.sin(th), np.full(25, 1.0)])
    return p + np.random.default_rng(seed).normal(0.0, sigma, p.shape), c


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_short_push_corrects_the_hinges_direction_not_its_distance(seed: int) -> None:
    p, c = _door_path(0.08, 2e-4, seed)
    u = np.array([math.cos(1.0), math.sin(1.0), 0.0])  # from the hinge to the hand
    t = np.array([-u[1], u[0], 0.0])
    prior = c + 0.08 * t  # the frames put the hinge 8 cm to the side
    est = estimate_hinge(p, [0.0, 0.0, 1.0], prior)
    assert est.method == "tangent"
    # The hinge is put back on the line through the hand perpendicular to its path ...
    assert abs(float((est.centre - c) @ t)) < 0.01
    # ... at the prior's distance (the path is too short to tell the radius).
    assert est.radius == pytest.approx(float(np.linalg.norm((prior - p[0])[:2])), abs=1e-3)
    assert est.weight < 0.01
    assert est.moved > 0.07
    assert est.axis @ [0.0, 0.0, 1.0] > 0.99  # the path turns positively about +z


def test_a_long_arc_trusts_the_circle() -> None:
    p, c = _door_path(1.5, 3e-4)
    prior = c + np.array([0.04, 0.03, 0.0])  # the frames 5 cm off
    est = estimate_hinge(p, [0.0, 0.0, -1.0], prior)
    assert est.method == "circle" and est.weight > 0.7
    assert np.linalg.norm((est.centre - c)[:2]) < 0.02
    assert est.radius == pytest.approx(0.8, abs=0.015)
    assert est.axis @ [0.0, 0.0, 1.0] > 0.99


def test_the_circles_weight_grows_with_the_arc() -> None:
    ws = [circle_weight(0.8, sw, 3e-4, PRIOR_SIGMA, GRIP_SLIP) for sw in (0.05, 0.3, 0.6, 1.2, 2.0)]
    assert ws == sorted(ws)
    assert ws[1] < 0.01  # a hold's arc: the frames' radius
    assert ws[-1] > 0.9  # most of a quarter turn and more: the circle's
    assert circle_weight(0.8, 0.0, 3e-4, PRIOR_SIGMA, GRIP_SLIP) == 0.0
    # Without the path's smooth error the residual alone would trust a hold's arc.
    assert circle_weight(0.8, 0.3, 3e-4, PRIOR_SIGMA, 0.0) > 0.3


def _held_path(
    radius: float, swept: float, slip: float, odom_bias: float, seed: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A hand holding a handle `radius` from a hinge at the origin while the base drives.

    The door turns by `swept` from closed (the hand starts on +y, the doorway normal is +x);
    the grip slides along the leaf toward the hinge by `slip` per metre of the arc (smoothly
    and faster as it goes, as a hand slides along a lever's bar: soak episode 186 slid
    2.4 mm over 0.155 m), and the base, driving along +x behind the leaf by the hand's
    advance, is measured by odometry with a scale bias `odom_bias` (the hand's measured
    position is the base's measured position plus the arm's). White noise 0.2 mm.
    """
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 1.0, 20)
    th = swept * s
    r = radius - slip * radius * swept * s**2 * rng.uniform(0.5, 1.0)
    hand = np.column_stack([r * np.sin(th), r * np.cos(th), np.full(len(s), 1.0)])
    base_x = 0.8 * hand[:, 0]  # the base follows the leaf
    hand[:, 0] += odom_bias * base_x
    hand += rng.normal(0.0, 2e-4, hand.shape)
    centre = np.zeros(3)
    prior = centre + rng.normal(0.0, 0.01, 3) * [1, 1, 0]  # the frames, 1 cm σ
    return hand, centre, prior


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("radius", [0.7, 0.85, 1.1])
@pytest.mark.parametrize("swept", [0.05, 0.13, 0.3])
@pytest.mark.parametrize(("slip", "odom_bias"), [(0.02, 0.0), (0.005, 0.03), (0.02, -0.03)])
def test_a_held_handle_on_a_short_arc_keeps_the_radius_under_slip_and_odometry_bias(
    seed: int, radius: float, swept: float, slip: float, odom_bias: float
) -> None:
    p, c, prior = _held_path(radius, swept, slip, odom_bias, seed)
    est = estimate_hinge(p, [0.0, 0.0, 1.0], prior)
    prior_err = float(np.linalg.norm((prior - c)[:2]))
    assert abs(est.radius - radius) < 0.02 + prior_err
    assert float(np.linalg.norm((est.centre - c)[:2])) < 0.02 + prior_err
    assert est.axis @ [0.0, 0.0, -1.0] > 0.99  # from +y toward +x: clockwise seen from above


def test_the_circle_alone_is_bent_by_a_grip_sliding_along_the_bar() -> None:
    """Soak episode 186's path in miniature: a 0.13 rad arc, the grip sliding 2.5 mm."""
    p, _, prior = _held_path(0.85, 0.13, 0.02, 0.0, 1)
    fit = fit_circle(p, axis=[0.0, 0.0, 1.0], min_swept=0.0)
    assert abs(fit.radius - 0.85) > 0.1  # what the fit alone reads (186: 1.17 m)
    est = estimate_hinge(p, [0.0, 0.0, 1.0], prior)
    assert est.method == "tangent" and est.weight < 0.01
    assert abs(est.radius - 0.85) < 0.02


def test_a_hinge_needs_a_path() -> None:
    p, c = _door_path(0.005, 0.0)  # 4 mm of travel
    with pytest.raises(EstimationError, match="moved"):
        estimate_hinge(p, [0, 0, 1], c)
    with pytest.raises(EstimationError, match="points"):
        estimate_hinge(p[:2], [0, 0, 1], c)
