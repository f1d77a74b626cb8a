"""dooropen.collision.self_pairs: SRDF pruning and the tuck allowances."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from dooropen.collision import TUCK_DISABLE_DEPTH, TUCK_SLACK, prune_self_pairs, robot_geometries
from dooropen.collision.self_pairs import (
    penetration_depth,
    tuck_configuration,
    tuck_placements,
)
from dooropen.kinematics import TUCK_LEFT, TUCK_RIGHT, RobotModel, srdf_disabled_pairs


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel()


@pytest.fixture(scope="module")
def geoms(robot: RobotModel) -> list:
    return robot_geometries(robot)


@pytest.fixture(scope="module")
def pruned(robot: RobotModel, geoms: list):
    return prune_self_pairs(robot, geoms)


def test_without_pruning_every_pair_of_links_is_checked(robot: RobotModel, geoms: list) -> None:
    every = prune_self_pairs(robot, geoms, srdf_pruning=False)
    n = len(geoms)
    assert every.pairs == tuple(itertools.combinations(range(n), 2))
    assert len(every.geoms) == n and every.n_tuck_allowances == every.n_tuck_disabled == 0


def test_the_srdf_pairs_are_never_checked(pruned, geoms: list) -> None:
    disabled = srdf_disabled_pairs()
    links = pruned.geom_links
    checked = {(min(links[i], links[j]), max(links[i], links[j])) for i, j in pruned.pairs}
    assert not checked & disabled
    kept = {
        (min(a.name, b.name), max(a.name, b.name)) for a, b in itertools.combinations(geoms, 2)
    } - disabled
    # Every pair the SRDF keeps is checked (plain or shrunk) or counted as a tuck artefact.
    assert len(kept) == len(checked) + pruned.n_tuck_disabled
    assert len({frozenset(p) for p in pruned.pairs}) == len(pruned.pairs)


def test_shrunk_copies_are_smaller_but_keep_their_minimum(pruned, geoms: list) -> None:
    n = len(geoms)
    assert len(pruned.geoms) > n and pruned.n_tuck_allowances > 0
    by_link = {g.name: g for g in geoms}
    for g, link in zip(pruned.geoms[n:], pruned.geom_links[n:], strict=True):
        full = np.asarray(by_link[link].geometry.halfSide)
        half = np.asarray(g.geometry.halfSide)
        assert g.name == f"{link}~tuck" and g.placement.isApprox(by_link[link].placement)
        assert np.all(half <= full + 1e-12)
        s = full - half
        assert np.allclose(s, s[0])  # shrunk by the same amount on every side
        assert half.min() >= min(0.5 * full.min(), 0.01) - 1e-12
    # A pair with an allowance joins two copies; a plain pair joins two full boxes.
    for i, j in pruned.pairs:
        assert (i < n) == (j < n)
    assert sum(i >= n for i, _ in pruned.pairs) == pruned.n_tuck_allowances


def test_every_checked_pair_is_clear_in_the_tuck_pose(
    robot: RobotModel, geoms: list, pruned
) -> None:
    """So a planner can leave the tuck pose: plain pairs TUCK_SLACK apart, copies half of it."""
    n = len(geoms)
    for poses in tuck_placements(robot, pruned.geoms):
        for i, j in pruned.pairs:
            depth = penetration_depth((i, j), poses, pruned.geoms)
            assert depth < (-TUCK_SLACK if i < n else -TUCK_SLACK / 2) + 1e-9


def test_the_tuck_pose_is_the_srdfs_with_the_torso_down(robot: RobotModel) -> None:
    q = tuck_configuration(robot)
    for joint, value in {**TUCK_LEFT, **TUCK_RIGHT}.items():
        assert q[robot.joint_index(joint)] == pytest.approx(value)
    i = robot.joint_index("torso_lift_joint")
    assert q[i] == robot.limits()[0][i]
    assert TUCK_SLACK < TUCK_DISABLE_DEPTH
