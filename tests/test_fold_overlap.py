"""When the base (or the swing) may start while an arm still moves: the pull door's overlaps.

`pull_through.clear_to_pass`: the base drives on along its x while the arm folds, so the leaf
beside it slides back relative to the base; `swing.clear_of_swing`: the swing starts while the
other arm still rises, the leaf turning towards it. Checked on the kinematic model and a
planning world with one box for the leaf (nothing moves).
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pinocchio as pin

from dooropen.collision import CollisionWorld
from dooropen.collision.obstacles import Obstacle
from dooropen.driving import FAST, THESIS
from dooropen.kinematics import Configuration, RobotModel
from dooropen.opener.approach import idle_tuck
from dooropen.opener.pull_through import LEAF_SWEEP, clear_to_pass
from dooropen.opener.swing import clear_of_swing
from dooropen.opener.through import ARM_LAG_S, base_reach
from dooropen.planning import Trajectory

ROBOT = RobotModel()
GROUP = "right_arm"
NAMES = tuple(ROBOT.groups[GROUP])
FOLDED = idle_tuck(ROBOT, "right", folded=True)


def _ctx(centre: tuple[float, float], half_length: float = 0.45) -> SimpleNamespace:
    """Both arms folded (the right one lies at y = -0.21 m, from x = 0.05 to 0.45 m, up to
    1.3 m high); a leaf (4 cm thick, 2 m high, along the base's x) centred at `centre` [m]."""
    world = CollisionWorld(ROBOT)
    T = pin.SE3(np.eye(3), np.array([centre[0], centre[1], 1.0]))
    world.set_obstacles([Obstacle("door_leaf", "box", T, (half_length, 0.02, 1.0))])
    q = ROBOT.with_group(ROBOT.reference_joints(), GROUP, FOLDED)
    q = ROBOT.with_group(q, "left_arm", idle_tuck(ROBOT, "left", folded=True))
    return SimpleNamespace(
        robot=ROBOT,
        world=world,
        group=GROUP,
        q_full=lambda: q.copy(),
        config=SimpleNamespace(drive=FAST),
    )


def _still(duration: float) -> Trajectory:
    z = np.zeros((2, len(NAMES)))
    return Trajectory(NAMES, np.array([0.0, duration]), np.array([FOLDED, FOLDED]), z)


def test_the_base_may_drive_at_once_unless_the_leaf_slides_back_onto_the_arm() -> None:
    traj = _still(2.0)
    # A leaf in line with the arm, its near end 0.15 m ahead of the elbow: standing it is
    # clear, but the base driving on slides it back onto the arm.
    ahead = _ctx((0.6 + 0.45, -0.21))
    assert ahead.world.is_valid(ahead.q_full())
    assert clear_to_pass(ahead, traj) == 2.0  # type: ignore[arg-type]
    assert [o.name for o in ahead.world.obstacles] == ["door_leaf"]  # the copies are gone
    # Beyond the sweep, or behind the arm, or beside the base: the base may go at once.
    assert clear_to_pass(_ctx((0.6 + LEAF_SWEEP + 0.5, -0.21)), traj) == 0.0  # type: ignore[arg-type]
    assert clear_to_pass(_ctx((-1.2, -0.21)), traj) == 0.0  # type: ignore[arg-type]
    assert clear_to_pass(_ctx((0.6, -0.4)), traj) == 0.0  # type: ignore[arg-type]


#: The right arm stretched out to its side (the hand 0.7 m out at shoulder height).
OUT = np.array([-1.5, 0.0, 0.0, -0.15, 0.0, -0.1, 0.0])


def _folding(t_out: float, t_in: float, duration: float) -> Trajectory:
    """The arm out to its side until `t_out` [s], folding until `t_in`, folded until
    `duration` (20 ms samples)."""
    times = np.arange(0.0, duration + 1e-9, 0.02)
    u = np.clip((times - t_out) / (t_in - t_out), 0.0, 1.0)[:, None]
    pos = (1 - u) * OUT + u * FOLDED
    return Trajectory(NAMES, times, pos, np.zeros_like(pos))


def test_the_base_drives_on_once_the_leaf_cannot_reach_the_folding_arm_in_time() -> None:
    q = ROBOT.with_group(_ctx((5.0, 0.0)).q_full(), GROUP, OUT)  # the left arm folded
    tool = Configuration(ROBOT, q).T_base_frame("r_gripper_tool_frame").translation
    traj = _folding(0.6, 1.4, 2.5)

    def leaf_ahead(gap: float, drive: object = FAST) -> SimpleNamespace:
        # A leaf along the base's x in line with the outstretched hand, `gap` ahead of it.
        ctx = _ctx((float(tool[0]) + gap + 0.45, float(tool[1])))
        ctx.q_full = lambda: q.copy()
        ctx.config = SimpleNamespace(drive=drive)
        return ctx

    near, far = leaf_ahead(0.08), leaf_ahead(0.3)
    assert near.world.is_valid(q) and far.world.is_valid(q)
    t_near, t_far = clear_to_pass(near, traj), clear_to_pass(far, traj)  # type: ignore[arg-type]
    # The base may start while the hand is still out, the later the nearer the leaf (a sweep
    # of the whole way for every sample waits until the hand is out of the leaf's line,
    # 0.8 s, wherever the leaf is).
    assert 0.0 <= t_far < 0.5 and t_far < t_near < 1.4
    # Not so early that the leaf reaches the hand: by 0.6 s (the hand still out) the base
    # has driven less than the gap.
    reach = float(base_reach(0.6 + ARM_LAG_S - t_near, FAST.max_lin, FAST.max_lin_acc))
    assert reach <= 0.08
    # The thesis' slower base may start no later.
    assert clear_to_pass(leaf_ahead(0.08, THESIS), traj) <= t_near  # type: ignore[arg-type]


def test_a_route_that_cannot_beat_the_best_is_given_up_and_no_other() -> None:
    # `clear_to_pass(..., beat)`, as `fold_on_the_way` chooses among its routes: the same
    # start wherever one up to `beat` exists; `math.inf` only where none can.
    q = ROBOT.with_group(_ctx((5.0, 0.0)).q_full(), GROUP, OUT)
    tool = Configuration(ROBOT, q).T_base_frame("r_gripper_tool_frame").translation
    for gap in (0.05, 0.08, 0.15, 0.3):
        ctx = _ctx((float(tool[0]) + gap + 0.45, float(tool[1])))
        ctx.q_full = lambda: q.copy()
        for traj in (_folding(0.6, 1.4, 2.5), _folding(0.2, 0.9, 2.0), _still(1.0)):
            t0 = clear_to_pass(ctx, traj)  # type: ignore[arg-type]
            for beat in (t0, t0 + 0.02, t0 + 1.0, math.inf):
                assert clear_to_pass(ctx, traj, beat=beat) == t0  # type: ignore[arg-type]
            for beat in (t0 - 0.3, t0 - 0.1, t0 - 0.02, 0.0):
                if beat >= 0.0:
                    assert clear_to_pass(ctx, traj, beat=beat) in (t0, math.inf)  # type: ignore[arg-type]
    # And it does give up: the arm out in the leaf's line until 0.6 s cannot let a base
    # that starts at once pass a leaf 5 cm ahead of the hand.
    ctx = _ctx((float(tool[0]) + 0.05 + 0.45, float(tool[1])))
    ctx.q_full = lambda: q.copy()
    traj = _folding(0.6, 1.4, 2.5)
    assert clear_to_pass(ctx, traj) > 0.1  # type: ignore[arg-type]
    assert clear_to_pass(ctx, traj, beat=0.0) == math.inf  # type: ignore[arg-type]
    assert [o.name for o in ctx.world.obstacles] == ["door_leaf"]  # the copies are gone


def test_samples_swept_first_change_no_answer() -> None:
    # `clear_to_pass(..., hint=...)`, as `fold_refine` asks: the samples where earlier routes
    # waited are swept first, alone; the answer (and where the base waited) stays the same
    # wherever they are: before, at or after the start, or past the trajectory's end.
    q = ROBOT.with_group(_ctx((5.0, 0.0)).q_full(), GROUP, OUT)
    tool = Configuration(ROBOT, q).T_base_frame("r_gripper_tool_frame").translation
    gave_up = 0
    for gap in (0.05, 0.15):
        ctx = _ctx((float(tool[0]) + gap + 0.45, float(tool[1])))
        ctx.q_full = lambda: q.copy()
        for traj in (_folding(0.6, 1.4, 2.5), _folding(0.2, 0.9, 2.0)):
            t0 = clear_to_pass(ctx, traj)  # type: ignore[arg-type]
            for beat in (t0 - 0.3, t0 - 0.02, t0 + 0.5):
                if beat < 0.0:
                    continue
                plain: list[float] = []
                want = clear_to_pass(ctx, traj, beat=beat, binding=plain)  # type: ignore[arg-type]
                gave_up += want == math.inf
                for hint in ((0.0,), (t0,), (0.3, 0.9, 1.7), (traj.duration, 9.0)):
                    why: list[float] = []
                    got = clear_to_pass(ctx, traj, beat=beat, binding=why, hint=hint)  # type: ignore[arg-type]
                    assert got == want
                    assert why == plain or want == math.inf  # (where it found one short)
    assert gave_up  # some of these routes cannot beat the beat: the hints were tried
    assert [o.name for o in ctx.world.obstacles] == ["door_leaf"]  # the copies are gone


def test_the_swing_waits_for_an_arm_the_leaf_would_turn_into() -> None:
    traj = _still(1.0)
    plan = np.zeros((60, 2))  # the base stays where it is (odom = base_footprint)
    odometry = SimpleNamespace(T_odom_base=pin.SE3.Identity())
    # A 1.4 m leaf 0.4 m to the right of the arm, hinged at its far end.
    ctx = _ctx((0.8, -0.6), half_length=0.7)
    ctx.backend = SimpleNamespace(time=0.0, odometry=lambda: odometry)
    hinge = (np.array([1.5, -0.6, 0.0]), np.array([0.0, 0.0, 1.0]))
    # Turned away from the arm (+z swings its near end to -y): the swing starts at once.
    assert clear_of_swing(ctx, traj, 0.0, plan, hinge, 0.3, 2.0) == 0.0  # type: ignore[arg-type]
    # Turned towards it, fast: it waits, until the leaf cannot reach the arm before the arm's
    # move is over (a start 0.1 s earlier would).
    wait = clear_of_swing(ctx, traj, 0.0, plan, hinge, -1.2, 1.5)  # type: ignore[arg-type]
    assert 0.0 < wait < 1.0
    # So slowly that the leaf is still far off when the arm's move ends: at once.
    assert clear_of_swing(ctx, traj, 0.0, plan, hinge, -1.2, 60.0) == 0.0  # type: ignore[arg-type]
    assert [o.name for o in ctx.world.obstacles] == ["door_leaf"]
