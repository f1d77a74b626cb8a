"""The arm's move onto an ajar door's leaf (`dooropen.opener.leaf`): slow only where it meets it."""

from __future__ import annotations

import numpy as np

from dooropen import DoorSpec, FrameTree, RobotModel
from dooropen.backend import MuJoCoBackend
from dooropen.detector import DoorDetector
from dooropen.opener import OpenerConfig
from dooropen.opener.context import OpenerContext
from dooropen.opener.leaf import CONTACT_SPEED, LEAF_READY, onto_leaf
from dooropen.opener.through import front_goal
from dooropen.planning import JointPath, time_parameterize


def test_the_hand_meets_the_leaf_slowly_and_moves_fast_elsewhere() -> None:
    door = DoorSpec(latch="unlatched")  # hinge right: the left arm works
    cfg = OpenerConfig.for_profile("fast")
    # The base at the optimal pose: the grip `reach` ahead, on the doorway's centre line.
    sim = MuJoCoBackend(door, start=(-0.1 - cfg.reach, 0.0, 0.0))
    tree = FrameTree()
    desc = DoorDetector(sim, door).detect(tree)
    ctx = OpenerContext(sim, tree, cfg, RobotModel())
    ctx.desc, ctx.side = desc, "left"
    ctx.refresh_world()
    names = tuple(ctx.robot.groups[ctx.group])
    rows = np.linspace(LEAF_READY, front_goal("left", 0.0), 30)
    traj, earliest = onto_leaf(ctx, JointPath(names, rows))

    # The tool frame's distance along the door normal [m, in doors] at every sample.
    q = ctx.q_full()
    T_bd = ctx.T_base("doors")
    x = np.array(
        [
            T_bd.actInv(
                ctx.configuration(ctx.robot.with_group(q, ctx.group, r))
                .T_base_frame(ctx.tool)
                .translation
            )[0]
            for r in traj.positions
        ]
    )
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
