"""When the base may set off into a pull door's gap while the edge arm still folds
(`gap_start`): the leaf and the hand-holding arm move relative to the base as it drives.

Kinematics only: a planning world with one box for the leaf, the hand-holding arm's dry run
on the kinematic model (nothing moves).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pinocchio as pin

from dooropen.backend.base import JointState
from dooropen.collision import CollisionWorld
from dooropen.collision.obstacles import Obstacle
from dooropen.driving import FAST
from dooropen.kinematics import RobotModel
from dooropen.opener.approach import idle_tuck
from dooropen.opener.gap_start import (
    CLEARANCE,
    PLAN_CLEARANCE,
    FoldUnderway,
    GapMove,
    clearance_at,
    earliest_start,
)
from dooropen.planning import Trajectory

ROBOT = RobotModel()
FOLD = "left"
NAMES = tuple(ROBOT.groups[f"{FOLD}_arm"])
FOLDED = idle_tuck(ROBOT, FOLD, folded=True)
HINGE = (np.array([2.0, -2.0, 0.0]), np.array([0.0, 0.0, 1.0]))


def _q() -> np.ndarray:
    q = ROBOT.with_group(ROBOT.reference_joints(), f"{FOLD}_arm", FOLDED)
    return ROBOT.with_group(q, "right_arm", idle_tuck(ROBOT, "right", folded=True))


def _ctx(leaf_x: float, time: float = 0.0) -> SimpleNamespace:
    """Both arms folded; a leaf (4 cm thick, 2 m high, 0.9 m along the base's x) in line
    with the folded left arm, its near end at `leaf_x` [m]."""
    world = CollisionWorld(ROBOT)
    T = pin.SE3(np.eye(3), np.array([leaf_x + 0.45, 0.21, 1.0]))
    leaf = Obstacle("door_leaf", "box", T, (0.45, 0.02, 1.0))
    world.set_obstacles([leaf])
    q = _q()
    names = ROBOT.joint_names
    js = JointState(time, names, q.copy(), np.zeros_like(q), np.zeros_like(q))
    return SimpleNamespace(
        robot=ROBOT,
        world=world,
        q_full=lambda: q.copy(),
        refresh_world=lambda: world.set_obstacles([leaf]),
        backend=SimpleNamespace(time=time, joint_state=lambda: js),
        config=SimpleNamespace(drive=FAST),
    )


def _still(duration: float) -> Trajectory:
    times = np.arange(0.0, duration + 1e-9, 0.02)
    pos = np.tile(FOLDED, (len(times), 1))
    return Trajectory(NAMES, times, pos, np.zeros_like(pos))


def _forward(dist: float, duration: float = 1.5) -> GapMove:
    """The base straight ahead by `dist` [m], the leaf not turned."""
    return GapMove(np.array([[0.0, 0.0], [dist, 0.0]]), HINGE, 0.0, duration, 0.25)


def test_the_move_carries_the_world_back_and_turns_the_leaf_about_the_hinge() -> None:
    move = GapMove(np.array([[0.0, 0.0], [0.3, 0.0], [0.3, 0.4]]), HINGE, 0.5, 2.0, 0.25)
    assert np.allclose(move.base_at(0.0), [0.0, 0.0])
    assert np.allclose(move.base_at(1.0), [0.3, 0.4])
    assert np.allclose(move.base_at(0.5), [0.3, 0.05])  # by path length (0.7 m)
    p = np.array([1.0, 0.0, 1.0])
    assert np.allclose(move.T_rel(1.0, False).act(p), [0.7, -0.4, 1.0])  # seen from the base
    # The leaf turns by the sweep about the hinge, then is seen from the base.
    turned = move.T_rel(1.0, True).act(HINGE[0] + np.array([1.0, 0.0, 0.0]))
    expect = HINGE[0] + np.array([math.cos(0.5), math.sin(0.5), 0.0]) - [0.3, 0.4, 0.0]
    assert np.allclose(turned, expect)


def test_the_base_sets_off_at_once_unless_the_move_carries_the_leaf_onto_the_fold() -> None:
    fold = FoldUnderway(_still(2.0), sent=0.0, latest=1.2)
    # A leaf 0.3 m ahead of the arm: standing, and with the base driving 0.1 m, clear.
    far = _ctx(0.75)
    assert far.world.group_checker(f"{FOLD}_arm", CLEARANCE).is_valid(FOLDED)
    assert earliest_start(far, fold, _forward(0.1), FOLD, "right") == 0.0  # type: ignore[arg-type]
    assert [o.name for o in far.world.obstacles] == ["door_leaf"]  # the world restored
    # Driving 0.6 m slides it back onto the arm: no start before the own-side bound.
    assert earliest_start(far, fold, _forward(0.6), FOLD, "right") == 1.2  # type: ignore[arg-type]
    # Backing away from it: at once.
    assert earliest_start(far, fold, _forward(-0.6), FOLD, "right") == 0.0  # type: ignore[arg-type]


def test_the_base_never_sets_off_before_now_nor_after_the_own_side_bound() -> None:
    fold = FoldUnderway(_still(2.0), sent=1.0, latest=0.8)
    # 0.5 s of the fold already gone: the earliest start is now.
    assert earliest_start(_ctx(0.75, time=1.5), fold, _forward(0.1), FOLD, "right") == 0.5  # type: ignore[arg-type]
    # Past the bound: the bound (the caller's wait is then none).
    assert earliest_start(_ctx(0.75, time=2.5), fold, _forward(0.6), FOLD, "right") == 0.8  # type: ignore[arg-type]


def test_the_clearance_asked_grows_with_how_far_the_move_has_carried_the_world() -> None:
    move = _forward(0.1)
    assert clearance_at(move, 0.0) == PLAN_CLEARANCE  # the fold runs as planned
    assert PLAN_CLEARANCE < clearance_at(move, 0.1) < CLEARANCE  # 1 cm carried: 2 cm asked
    assert clearance_at(move, 1.0) == CLEARANCE  # 0.1 m carried: all of it
    # The leaf's turn counts at the hinge's distance from the base (2.8 m here).
    turn = GapMove(np.array([[0.0, 0.0], [1e-6, 0.0]]), HINGE, 0.02, 1.5, 0.25)
    assert clearance_at(turn, 0.5) == CLEARANCE
