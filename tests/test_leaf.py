"""The arm's move onto an ajar door's leaf (`dooropen.opener.leaf`): slow only where it meets it."""

from __future__ import annotations

import numpy as np

from dooropen import DoorSpec, FrameTree, RobotModel
from dooropen.backend import MuJoCoBackend
from dooropen.detector import DoorDetector
from dooropen.opener import OpenerConfig
from dooropen.opener.context import OpenerContext
from dooropen.opener.leaf import CONTACT_SPEED, LEAF_READY, onto_leaf, toward_leaf_capped
from dooropen.opener.through import front_goal
from dooropen.planning import JointPath, time_parameterize


def _context_at_optimal(door: DoorSpec) -> OpenerContext:
    """The `fast` context at the optimal pose before `door`'s closed leaf (hinge right: the
    left arm works), its world built from the detector's frames."""
    cfg = OpenerConfig.for_profile("fast")
    # The base at the optimal pose: the grip `reach` ahead, on the doorway's centre line.
    sim = MuJoCoBackend(door, start=(-0.1 - cfg.reach, 0.0, 0.0))
    tree = FrameTree()
    desc = DoorDetector(sim, door).detect(tree)
    ctx = OpenerContext(sim, tree, cfg, RobotModel())
    ctx.desc, ctx.side = desc, "left"
    ctx.refresh_world()
    return ctx


def _at_optimal_pose() -> tuple[OpenerContext, tuple[str, ...], np.ndarray]:
    """The context at the optimal pose before the closed leaf, the working arm's names, and
    a straight joint path from `LEAF_READY` to the front goal (through the leaf)."""
    ctx = _context_at_optimal(DoorSpec(latch="unlatched"))
    names = tuple(ctx.robot.groups[ctx.group])
    rows = np.linspace(LEAF_READY, front_goal("left", 0.0), 30)
    return ctx, names, rows


def _tool_x(ctx: OpenerContext, positions: np.ndarray) -> np.ndarray:
    """The tool frame's distance along the door normal [m, in doors] at each row."""
    q = ctx.q_full()
    T_bd = ctx.T_base("doors")
    return np.array(
        [
            T_bd.actInv(
                ctx.configuration(ctx.robot.with_group(q, ctx.group, r))
                .T_base_frame(ctx.tool)
                .translation
            )[0]
            for r in positions
        ]
    )


def test_the_hand_meets_the_leaf_slowly_and_moves_fast_elsewhere() -> None:
    ctx, names, rows = _at_optimal_pose()
    traj, earliest = onto_leaf(ctx, JointPath(names, rows))

    x = _tool_x(ctx, traj.positions)
    speed = np.diff(x) / np.diff(traj.times)
    face = -0.04  # the leaf's robot face (4 cm thick, behind the hinge plane)
    assert x[0] < face - 0.05 < face + 0.05 < x[-1]  # from short of the leaf to beyond it
    at_leaf = (x[:-1] > face - 0.03) & (x[1:] < face + 0.02)
    assert at_leaf.sum() >= 5
    assert speed[at_leaf].max() <= CONTACT_SPEED * 1.05
    # Elsewhere at the arm's speed: faster than the whole move slowed, and faster than the
    # contact speed somewhere.
    slowest = time_parameterize(JointPath(names, rows), ctx.robot, vel_scale=0.1, acc_limit=6.0)
    assert traj.duration < slowest.duration
    assert speed.max() > 2 * CONTACT_SPEED
    assert 0.0 <= earliest < traj.duration
    # The move is the path: same ends.
    np.testing.assert_allclose(traj.positions[[0, -1]], rows[[0, -1]], atol=1e-9)


def test_the_capped_timing_meets_the_leaf_slowly_without_stopping_and_sooner() -> None:
    """`toward_leaf_capped` (the arm forward after letting go of the handle): toward the leaf
    at `CONTACT_SPEED` at most where it meets it, at the arm's speed elsewhere, never at rest
    on the way, and sooner than `onto_leaf`'s slowed stretch with its stops."""
    ctx, names, rows = _at_optimal_pose()
    traj, earliest = toward_leaf_capped(ctx, JointPath(names, rows))
    x = _tool_x(ctx, traj.positions)
    speed = np.diff(x) / np.diff(traj.times)
    face = -0.04
    at_leaf = (x[:-1] > face - 0.03) & (x[1:] < face + 0.02)
    assert at_leaf.sum() >= 5
    assert speed[at_leaf].max() <= CONTACT_SPEED * 1.05
    assert speed.max() > 2 * CONTACT_SPEED
    assert np.linalg.norm(traj.velocities[1:-1], axis=1).min() > 0.0
    slowed, _ = onto_leaf(ctx, JointPath(names, rows))
    assert traj.duration < slowed.duration
    assert 0.0 <= earliest < traj.duration
    np.testing.assert_allclose(traj.positions[[0, -1]], rows[[0, -1]], atol=1e-9)


def test_after_letting_go_the_fingertip_meets_a_narrowly_opened_leaf_softly() -> None:
    """The release-first push through a 0.78 m doorway from (-2, -0.5, 1.0), `fast` (the
    reliability benchmark's safety door): the leaf opened 0.12 rad, the arm comes forward
    from the released lever. At the arm's full speed the left fingertip struck the leaf with
    1050 N (the wrist 797 N, the safety monitor's stop); met at `CONTACT_SPEED` it reads
    55 N. The wrist limit is set to 300 N here: any such strike ends the episode."""
    from dooropen import DoorSpec, SafetyLimits, open_door

    door = DoorSpec(width=0.78, hinge="right", opening="push", handle_type="lever")
    r = open_door(
        door,
        start=(-2.0, -0.5, 1.0),
        profile="fast",
        hold_handle=False,
        safety=SafetyLimits(wrist_force=300.0),
    )
    assert r.status == "SUCCESS", r.reason
    assert r.strategy == "push_lever"
    assert r.max_frame_contact_N < 50.0


def test_the_hand_in_front_pushes_the_leaf_below_a_lever_at_its_height() -> None:
    """`through.below_lever`: at the front goal the hand (fingertips at about 0.88 m) would
    push the leaf at a 0.9 m lever's height, so the shoulder lifts it down until every corner
    of the hand's collision boxes is `LEVER_CLEARANCE` below the bar; a lever at 1.0 m leaves
    the goal as it is."""
    from dooropen.collision.robot_boxes import robot_collision_boxes
    from dooropen.opener.front_height import LEVER_CLEARANCE, below_lever

    boxes = [b for b in robot_collision_boxes() if b.link.startswith("l_gripper")]
    for height, lowered in ((0.9, True), (1.0, False)):
        ctx = _context_at_optimal(DoorSpec(latch="unlatched", handle_height=height))
        goal = front_goal("left", 0.0)
        out = below_lever(ctx, goal)
        assert bool(out[1] > goal[1]) is lowered
        np.testing.assert_array_equal(np.delete(out, 1), np.delete(goal, 1))
        lever = next(o for o in ctx.world.obstacles if o.name == "door_lever")
        bottom = lever.T_base.translation[2] - lever.size[0]  # a level bar
        conf = ctx.configuration(ctx.robot.with_group(ctx.q_full(), ctx.group, goal))
        corners_z = [
            float((conf.T_base_frame(b.link) * b.T_link_box).act(c)[2])
            for b in boxes
            for c in b.corners()
        ]
        # At the goal as it was the hand reaches the bar's height band only for the 0.9 m bar.
        assert bool(max(corners_z) > bottom - LEVER_CLEARANCE) is lowered
        if lowered:
            conf = ctx.configuration(ctx.robot.with_group(ctx.q_full(), ctx.group, out))
            top = max(
                float((conf.T_base_frame(b.link) * b.T_link_box).act(c)[2])
                for b in boxes
                for c in b.corners()
            )
            assert top <= bottom - LEVER_CLEARANCE + 1e-9


def test_the_benchmark_door_with_its_lever_at_the_hands_height_is_driven_through() -> None:
    """`benchmarks/episode.py`'s variant door (hinge right, handle at 0.9 m, unlatched at
    1.2 rad) from (-1.8, 0.3, 0), `fast`, releasing first: pushing the leaf at the lever's
    height, the hand slid along it into the bar as the leaf swung open and the bar held the
    fingertips (`driving_through: the arm is blocked`); the hand now pushes below it."""
    from dooropen import open_door

    door = DoorSpec(hinge="right", handle_height=0.9, unlatch_angle=1.2)
    r = open_door(door, start=(-1.8, 0.3, 0.0), profile="fast", hold_handle=False)
    assert r.status == "SUCCESS", r.reason
    assert r.strategy == "push_lever"
    assert r.max_frame_contact_N < 50.0
