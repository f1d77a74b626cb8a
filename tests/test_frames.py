"""Tests of dooropen.frames: tf2-like lookups, interpolation, history, errors and helpers."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pinocchio as pin
import pytest
from scipy.spatial.transform import Rotation, Slerp

from dooropen.exceptions import DoorOpenError, InvalidSpecError
from dooropen.frames import (
    ConnectivityError,
    ExtrapolationError,
    FrameTree,
    InvalidTransformError,
    ReparentError,
    TransformError,
    UnknownFrameError,
    planar_se3,
    se3_from_xyz_quat_xyzw,
    se3_from_xyz_rpy,
    se3_to_xyz_quat_xyzw,
    yaw_of,
)

ATOL = 1e-9


def random_se3(rng: np.random.Generator) -> pin.SE3:
    rotation = Rotation.random(random_state=rng).as_matrix()
    return pin.SE3(rotation, rng.uniform(-2.0, 2.0, 3))


def assert_se3_close(A: pin.SE3, B: pin.SE3, atol: float = ATOL) -> None:
    np.testing.assert_allclose(A.rotation, B.rotation, atol=atol)
    np.testing.assert_allclose(A.translation, B.translation, atol=atol)


def random_tree(seed: int, n_frames: int = 8) -> FrameTree:
    """A random tree: frame i's parent is a random earlier frame; edges static or stamped 0..5 s."""
    rng = np.random.default_rng(seed)
    tree = FrameTree()
    for i in range(1, n_frames):
        parent, child = f"f{rng.integers(0, i)}", f"f{i}"
        if rng.random() < 0.3:
            tree.set_transform(parent, child, random_se3(rng), 0.0, static=True)
        else:
            for stamp in np.linspace(0.0, 5.0, 6):
                tree.set_transform(parent, child, random_se3(rng), float(stamp))
    return tree


def chain_tree() -> FrameTree:
    """world -> a -> b and world -> c, dynamic edges stamped at 0 and 1 s."""
    tree = FrameTree()
    rng = np.random.default_rng(0)
    for parent, child in [("world", "a"), ("a", "b"), ("world", "c")]:
        for stamp in (0.0, 1.0):
            tree.set_transform(parent, child, random_se3(rng), stamp)
    return tree


@pytest.mark.parametrize("seed", range(5))
def test_lookup_and_reverse_lookup_compose_to_identity(seed: int) -> None:
    tree = random_tree(seed)
    for a, b in itertools.combinations(tree.frames(), 2):
        for t in (None, 0.0, 1.7, 5.0):
            assert_se3_close(
                tree.lookup_transform(a, b, t) * tree.lookup_transform(b, a, t), pin.SE3.Identity()
            )


@pytest.mark.parametrize("seed", range(5))
def test_chains_compose(seed: int) -> None:
    tree = random_tree(seed)
    for a, b, c in itertools.permutations(tree.frames()[:6], 3):
        for t in (None, 2.3):
            composed = tree.lookup_transform(a, b, t) * tree.lookup_transform(b, c, t)
            assert_se3_close(tree.lookup_transform(a, c, t), composed)


def test_lookup_of_frame_in_itself_is_identity() -> None:
    tree = chain_tree()
    assert_se3_close(tree.lookup_transform("b", "b", 0.5), pin.SE3.Identity())


def test_lookup_across_branches_goes_through_common_ancestor() -> None:
    tree = FrameTree()
    T_wa, T_ab, T_wc = (random_se3(np.random.default_rng(s)) for s in range(3))
    tree.set_transform("world", "a", T_wa, 0.0, static=True)
    tree.set_transform("a", "b", T_ab, 0.0, static=True)
    tree.set_transform("world", "c", T_wc, 0.0, static=True)
    T_bc = tree.lookup_transform("b", "c")
    assert_se3_close(T_bc, (T_wa * T_ab).inverse() * T_wc)
    p_c = np.array([0.1, -0.2, 0.3])
    np.testing.assert_allclose(tree.transform_point("b", "c", p_c), T_bc.act(p_c), atol=ATOL)


def test_interpolation_exact_at_stamps_and_slerp_between() -> None:
    rng = np.random.default_rng(1)
    T0, T1 = random_se3(rng), random_se3(rng)
    tree = FrameTree()
    tree.set_transform("p", "c", T0, 2.0)
    tree.set_transform("p", "c", T1, 4.0)
    assert_se3_close(tree.lookup_transform("p", "c", 2.0), T0, atol=0.0)
    assert_se3_close(tree.lookup_transform("p", "c", 4.0), T1, atol=0.0)
    slerp = Slerp([2.0, 4.0], Rotation.from_matrix([T0.rotation, T1.rotation]))
    for t in (2.5, 3.0, 3.9):
        alpha = (t - 2.0) / 2.0
        T = tree.lookup_transform("p", "c", t)
        expected_t = (1 - alpha) * T0.translation + alpha * T1.translation
        np.testing.assert_allclose(T.translation, expected_t, atol=ATOL)
        np.testing.assert_allclose(T.rotation, slerp([t]).as_matrix()[0], atol=1e-9)
    mid = tree.lookup_transform("p", "c", 3.0)
    np.testing.assert_allclose(mid.translation, (T0.translation + T1.translation) / 2, atol=ATOL)


def test_out_of_order_stamps_are_inserted_sorted_and_duplicates_replace() -> None:
    tree = FrameTree()
    tree.set_transform("p", "c", planar_se3(2.0, 0.0, 0.0), 2.0)
    tree.set_transform("p", "c", planar_se3(0.0, 0.0, 0.0), 0.0)
    tree.set_transform("p", "c", planar_se3(9.0, 0.0, 0.0), 1.0)
    tree.set_transform("p", "c", planar_se3(1.0, 0.0, 0.0), 1.0)  # replaces the 9.0 sample
    for t in (0.0, 0.5, 1.0, 1.5, 2.0):
        np.testing.assert_allclose(tree.lookup_transform("p", "c", t).translation, [t, 0, 0])


@pytest.mark.parametrize("t", [-1e6, 0.0, 3.3, 1e6])
def test_static_transforms_hold_at_any_time(t: float) -> None:
    T = random_se3(np.random.default_rng(2))
    tree = FrameTree()
    tree.set_transform("p", "c", T, 123.0, static=True)
    assert_se3_close(tree.lookup_transform("p", "c", t), T, atol=0.0)
    assert tree.latest_common_time("p", "c") is None


def test_latest_common_time_is_the_earliest_latest_stamp_of_the_chain() -> None:
    tree = FrameTree()
    for stamp in (0.0, 1.0, 2.0, 3.0):
        tree.set_transform("world", "a", planar_se3(stamp, 0.0, 0.0), stamp)
    for stamp in (1.0, 5.0):
        tree.set_transform("a", "b", planar_se3(0.0, stamp, 0.1 * stamp), stamp)
    tree.set_transform("b", "s", planar_se3(0.0, 0.0, 1.0), 99.0, static=True)
    tree.set_transform("world", "other", planar_se3(1.0, 1.0, 0.0), 10.0)
    assert tree.latest_common_time("world", "s") == 3.0
    assert tree.latest_common_time("a", "s") == 5.0
    assert tree.latest_common_time("s", "other") == 3.0
    assert_se3_close(tree.lookup_transform("world", "s"), tree.lookup_transform("world", "s", 3.0))
    assert_se3_close(tree.lookup_transform("a", "s"), tree.lookup_transform("a", "s", 5.0))
    with pytest.raises(ExtrapolationError):
        tree.lookup_transform("world", "s", 4.0)


def test_no_common_time_raises_extrapolation() -> None:
    tree = FrameTree()
    tree.set_transform("world", "a", pin.SE3.Identity(), 0.0)
    tree.set_transform("world", "a", pin.SE3.Identity(), 1.0)
    tree.set_transform("a", "b", pin.SE3.Identity(), 2.0)
    tree.set_transform("a", "b", pin.SE3.Identity(), 3.0)
    assert not tree.can_transform("world", "b")
    with pytest.raises(ExtrapolationError, match="'a' -> 'b'"):
        tree.lookup_transform("world", "b")


def test_history_bound_drops_old_stamps() -> None:
    tree = FrameTree(history_s=1.0)
    for stamp in np.arange(0.0, 3.01, 0.5):
        tree.set_transform("p", "c", planar_se3(float(stamp), 0.0, 0.0), float(stamp))
    assert tree.can_transform("p", "c", 2.0)
    assert not tree.can_transform("p", "c", 1.9)
    with pytest.raises(ExtrapolationError, match=r"\[2, 3\]"):
        tree.lookup_transform("p", "c", 1.5)
    tree.set_transform("p", "c", planar_se3(0.5, 0.0, 0.0), 0.5)  # older than the window: dropped
    assert not tree.can_transform("p", "c", 0.5)


def test_frames_and_parent_of() -> None:
    tree = chain_tree()
    assert tree.frames() == ["a", "b", "c", "world"]
    assert tree.parent_of("b") == "a"
    assert tree.parent_of("world") is None
    with pytest.raises(UnknownFrameError):
        tree.parent_of("nope")


@pytest.mark.parametrize(("target", "source"), [("nope", "a"), ("a", "nope")])
def test_unknown_frame_lists_known_frames(target: str, source: str) -> None:
    tree = chain_tree()
    with pytest.raises(UnknownFrameError) as info:
        tree.lookup_transform(target, source)
    assert "'nope'" in str(info.value)
    assert "['a', 'b', 'c', 'world']" in str(info.value)
    assert isinstance(info.value, TransformError)
    assert isinstance(info.value, LookupError) and isinstance(info.value, DoorOpenError)
    assert not tree.can_transform(target, source)


def test_disconnected_frames_raise_connectivity_error_naming_roots() -> None:
    tree = chain_tree()
    tree.set_transform("map", "x", pin.SE3.Identity(), 0.0, static=True)
    with pytest.raises(ConnectivityError) as info:
        tree.lookup_transform("b", "x")
    message = str(info.value)
    assert "'world'" in message and "'map'" in message
    assert (info.value.target_root, info.value.source_root) == ("world", "map")
    assert not tree.can_transform("b", "x")


@pytest.mark.parametrize(("t", "side"), [(-0.5, "before"), (1.5, "after")])
def test_extrapolation_in_past_and_future(t: float, side: str) -> None:
    tree = chain_tree()
    with pytest.raises(ExtrapolationError) as info:
        tree.lookup_transform("b", "c", t)
    err = info.value
    assert side in str(err)
    assert f"{t:.9g} s" in str(err)
    assert "[0, 1] s" in str(err)
    assert f"{err.parent!r} -> {err.child!r}" in str(err)
    assert err.interval == (0.0, 1.0)
    assert not tree.can_transform("b", "c", t)
    assert tree.can_transform("b", "c", 0.5)


@pytest.mark.parametrize("stamp", [math.nan, math.inf, -math.inf])
def test_non_finite_stamp_is_rejected(stamp: float) -> None:
    with pytest.raises(InvalidTransformError, match="finite"):
        FrameTree().set_transform("p", "c", pin.SE3.Identity(), stamp)


@pytest.mark.parametrize(
    "T",
    [
        pin.SE3(2.0 * np.eye(3), np.zeros(3)),  # scaled
        pin.SE3(np.diag([1.0, 1.0, -1.0]), np.zeros(3)),  # reflection
        pin.SE3(np.eye(3), np.array([0.0, math.nan, 0.0])),
        np.eye(4),
    ],
    ids=["scaled", "reflection", "nan-translation", "not-se3"],
)
def test_invalid_se3_is_rejected(T: pin.SE3) -> None:
    with pytest.raises(InvalidTransformError):
        FrameTree().set_transform("p", "c", T, 0.0)


def test_structural_errors() -> None:
    tree = chain_tree()
    with pytest.raises(ReparentError, match="already has parent 'a'"):
        tree.set_transform("c", "b", pin.SE3.Identity(), 0.0)
    with pytest.raises(InvalidTransformError, match="cycle"):
        tree.set_transform("b", "world", pin.SE3.Identity(), 0.0)
    with pytest.raises(InvalidTransformError, match="own parent"):
        tree.set_transform("b", "b", pin.SE3.Identity(), 0.0)
    with pytest.raises(InvalidTransformError, match="dynamic"):
        tree.set_transform("a", "b", pin.SE3.Identity(), 0.0, static=True)
    with pytest.raises(InvalidTransformError, match="finite"):
        tree.lookup_transform("a", "b", math.nan)
    with pytest.raises(InvalidTransformError, match="3-vector"):
        tree.transform_point("a", "b", [1.0, 2.0])
    with pytest.raises(InvalidSpecError):
        FrameTree(history_s=0.0)


def test_stored_transform_is_a_copy() -> None:
    T = pin.SE3.Identity()
    tree = FrameTree()
    tree.set_transform("p", "c", T, 0.0, static=True)
    T.translation = np.array([1.0, 2.0, 3.0])
    assert_se3_close(tree.lookup_transform("p", "c"), pin.SE3.Identity(), atol=0.0)


def test_xyz_quat_xyzw_round_trip_and_order() -> None:
    s = math.sqrt(0.5)
    T = se3_from_xyz_quat_xyzw([1.0, 2.0, 3.0], [0.0, 0.0, s, s])  # +90 deg about z
    expected = Rotation.from_euler("z", 90, degrees=True).as_matrix()
    np.testing.assert_allclose(T.rotation, expected, atol=ATOL)
    xyz, quat = se3_to_xyz_quat_xyzw(T)
    np.testing.assert_allclose(xyz, [1.0, 2.0, 3.0])
    np.testing.assert_allclose(quat, [0.0, 0.0, s, s], atol=ATOL)
    rng = np.random.default_rng(3)
    for _ in range(10):
        T = random_se3(rng)
        assert_se3_close(se3_from_xyz_quat_xyzw(*se3_to_xyz_quat_xyzw(T)), T)
    with pytest.raises(InvalidTransformError):
        se3_from_xyz_quat_xyzw([0, 0, 0], [0, 0, 0, 0])


def test_xyz_rpy_matches_fixed_axis_euler() -> None:
    rpy = [0.1, -0.4, 2.0]
    T = se3_from_xyz_rpy([1.0, 0.0, 0.5], rpy)
    np.testing.assert_allclose(T.rotation, Rotation.from_euler("xyz", rpy).as_matrix(), atol=ATOL)
    np.testing.assert_allclose(T.translation, [1.0, 0.0, 0.5])
    assert yaw_of(T) == pytest.approx(2.0)


@pytest.mark.parametrize("yaw", [0.0, 0.7, -2.5, math.pi - 1e-9])
def test_planar_se3_and_yaw_of(yaw: float) -> None:
    T = planar_se3(1.5, -0.5, yaw)
    np.testing.assert_allclose(T.translation, [1.5, -0.5, 0.0])
    np.testing.assert_allclose(T.rotation, Rotation.from_euler("z", yaw).as_matrix(), atol=ATOL)
    assert yaw_of(T) == pytest.approx(yaw)


def test_repeated_lookups_follow_every_change_of_the_chain() -> None:
    """A lookup of an unchanged chain is answered from the last one (issue 12: the driver
    looks its goals up every tick): it must follow each new sample, static value, new edge
    and time, and hand out copies."""
    rng = np.random.default_rng(3)
    tree = FrameTree()
    A, B, C = (random_se3(rng) for _ in range(3))
    tree.set_transform("odom", "marker", A, 0.0, static=True)
    tree.set_transform("marker", "doors", B, 0.0, static=True)
    tree.set_transform("odom", "base", C, 1.0)
    first = tree.lookup_transform("odom", "doors")
    assert_se3_close(first, A * B)
    first.translation = np.array([9.0, 9.0, 9.0])  # a caller changing its copy changes nothing
    assert_se3_close(tree.lookup_transform("odom", "doors"), A * B)
    tree.set_transform("odom", "base", random_se3(rng), 2.0)  # another chain moves: same
    assert_se3_close(tree.lookup_transform("odom", "doors"), A * B)
    A2 = random_se3(rng)
    tree.set_transform("odom", "marker", A2, 0.0, static=True)  # a new static value
    assert_se3_close(tree.lookup_transform("odom", "doors"), A2 * B)
    C2 = random_se3(rng)
    tree.set_transform("odom", "base", C2, 3.0)  # a new sample of a dynamic edge in the chain
    assert_se3_close(tree.lookup_transform("base", "doors"), C2.inverse() * A2 * B)
    assert_se3_close(tree.lookup_transform("base", "doors", 3.0), C2.inverse() * A2 * B)
    with pytest.raises(ExtrapolationError):
        tree.lookup_transform("base", "doors", 3.5)
    D = random_se3(rng)
    tree.set_transform("doors", "handle", D, 0.0, static=True)  # a new edge
    assert_se3_close(tree.lookup_transform("odom", "handle"), A2 * B * D)
