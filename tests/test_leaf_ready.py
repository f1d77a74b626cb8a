"""The ready pose before an ajar leaf (`dooropen.opener.leaf_ready`): clear of a lever in its
way where the base will stand."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from _at_door import context_at
from dooropen import DoorSpec
from dooropen.collision.obstacles import Obstacle
from dooropen.opener.context import OpenerContext
from dooropen.opener.leaf import LEAF_READY
from dooropen.opener.leaf_ready import (
    READY_CLEARANCE,
    lever_at_optimal_pose,
    ready_clear_of_lever,
)
from dooropen.sweeps.spec import EpisodeSpec

#: Soak episode 13 (seed 11's draw): an unlatched push lever 0.76 m wide, its lever at
#: 0.93 m; the fingers at `LEAF_READY` met the lever's free end, 2 mm into it as perceived,
#: and the move to the front was refused (`INVALID_START ... l_gripper_l_finger_link-
#: door_lever`).
EPISODE_13 = {
    "index": 13,
    "door": {
        "width": 0.7600451652920395,
        "handle_height": 0.9309826172184051,
        "unlatch_angle": 1.0594850929924187,
        "latch": "unlatched",
    },
    "start": [-1.3178404078867345, 0.45994212600670037, -1.2642744808428465],
    "profile": "fast",
    "noise_pos": 0.0064486652621264275,
    "noise_ang": 0.00680164728718411,
    "odometry_noise": False,
    "seed": 13,
}

#: A door like episode 13's (hinge right: the left arm works).
NARROW = DoorSpec(width=0.76, handle_height=0.93, latch="unlatched")


def _lever_hits(ctx: OpenerContext, lever: Obstacle, arm: np.ndarray) -> list[tuple[str, str]]:
    """The working arm's pairs with `lever` alone at the arm's joint values `arm`."""
    world = ctx.world
    nominal = world.obstacles
    try:
        world.set_obstacles([lever])
        checker = world.group_checker(ctx.group)
        checker.set_fixed(ctx.q_full())
        return [p for p in checker.collisions(arm) if lever.name in p]
    finally:
        world.set_obstacles(nominal)


def test_a_lever_in_front_of_the_ready_hand_lowers_it_clear() -> None:
    ctx = context_at(NARROW)
    lever = next(o for o in ctx.world.obstacles if o.name == "door_lever")
    # At `LEAF_READY` the fingers are in the lever (what the move to the front refused).
    assert _lever_hits(ctx, lever, LEAF_READY)
    ready = ready_clear_of_lever(ctx, LEAF_READY)
    assert ready[1] > LEAF_READY[1]  # lowered: the shoulder lifted down
    np.testing.assert_array_equal(np.delete(ready, 1), np.delete(LEAF_READY, 1))
    grown = Obstacle(
        lever.name,
        lever.shape,
        lever.T_base,
        (lever.size[0] + READY_CLEARANCE - 1e-3, lever.size[1] + READY_CLEARANCE - 1e-3),
    )
    assert not _lever_hits(ctx, grown, ready)


def test_a_lever_out_of_the_way_leaves_the_ready_pose_as_it_is() -> None:
    ctx = context_at(DoorSpec(latch="unlatched"))  # 0.9 m wide, the lever at 1.0 m
    np.testing.assert_array_equal(ready_clear_of_lever(ctx, LEAF_READY), LEAF_READY)


def test_the_lever_is_seen_from_where_the_base_will_stand() -> None:
    at_optimal = next(o for o in context_at(NARROW).world.obstacles if o.name == "door_lever")
    for start in ((-2.0, 0.5, 1.0), (-1.4, -0.6, -0.5)):
        lever = lever_at_optimal_pose(context_at(NARROW, start=start))
        assert lever is not None
        err = pin.log(at_optimal.T_base.inverse() * lever.T_base).vector
        assert np.abs(err).max() < 1e-6
        assert lever.size == at_optimal.size


def test_soak_episode_13_comes_forward_from_a_ready_pose_clear_of_the_lever() -> None:
    from dooropen import open_door

    s = EpisodeSpec.from_dict(EPISODE_13)
    res = open_door(**s.open_door_kwargs())
    assert res.status == "SUCCESS", res.reason
    assert res.strategy == "push_ajar"
    assert res.max_frame_contact_N < 1.0
