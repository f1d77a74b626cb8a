"""The arm's move to the front (`dooropen.opener.front_path`): a straight move that passes
near the frame backs off first, and the base does not drive on while the hand is still to pass
near the hinge."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest

from _at_door import context_at
from dooropen import DoorSpec
from dooropen.messages import PushPull
from dooropen.opener.front_path import (
    MIN_PUSH_RADIUS,
    hand_near_hinge_until,
    hinge_radii,
    line_clear,
)
from dooropen.opener.leaf import LEAF_READY
from dooropen.opener.through import ARM_LAG_S, front_goal
from dooropen.planning import JointPath, time_parameterize
from dooropen.sweeps.spec import EpisodeSpec

#: Soak episode 39 (seed 11's draw): a latched push lever 0.77 m wide (hinge left: the right
#: arm works), let go of before the arm comes forward. OMPL's path to the front (the straight
#: one passed within 4 cm of the latch-side jamb) swung the hand to 0.26 m from the hinge while
#: the base drove on: 203 N on the fingertips, `the arm is blocked while driving through`.
EPISODE_39 = {
    "index": 39,
    "door": {
        "width": 0.7659567576734309,
        "hinge": "left",
        "handle_height": 1.0961935311938107,
        "unlatch_angle": 1.1335723341712853,
    },
    "start": [-1.456207856016825, 0.7239789303816612, -1.0564857777488452],
    "profile": "fast",
    "noise_pos": 0.009805004747710356,
    "noise_ang": 0.008970578192318808,
    "odometry_noise": True,
    "seed": 39,
}


def test_a_straight_move_through_the_frame_is_not_clear() -> None:
    ctx = context_at(DoorSpec())
    goal = front_goal("left", 0.0)
    q = ctx.robot.with_group(ctx.q_full(), ctx.group, LEAF_READY)
    ctx.q_full = lambda: q  # type: ignore[method-assign]  # the arm at its ready pose
    assert line_clear(ctx, goal)
    # A jamb moved to where the hand passes halfway: the straight move is not clear.
    mid = ctx.configuration(ctx.robot.with_group(q, ctx.group, (LEAF_READY + goal) / 2))
    p = mid.T_base_frame(ctx.tool).translation
    world = ctx.world
    moved = [
        replace(o, T_base=pin.SE3(np.eye(3), p)) if o.name == "frame_jamb_right" else o
        for o in world.obstacles
    ]
    world.set_obstacles(moved)
    assert not line_clear(ctx, goal)


def _traj(ctx, rows):  # type: ignore[no-untyped-def]
    names = tuple(ctx.robot.groups[ctx.group])
    return time_parameterize(JointPath(names, np.array(rows)), ctx.robot, vel_scale=1.0)


def test_the_base_waits_while_the_hand_is_still_to_pass_near_the_hinge() -> None:
    ctx = context_at(DoorSpec(width=0.77, latch="unlatched"))  # hinge right: the left arm
    front = front_goal("left", 0.0)
    ahead = _traj(ctx, [LEAF_READY, front])
    assert hinge_radii(ctx, ahead).min() > MIN_PUSH_RADIUS
    assert hand_near_hinge_until(ctx, ahead, ARM_LAG_S) == 0.0
    # The hand swung toward the hinge (the shoulder panned to the right) and back.
    swung = front.copy()
    swung[0] -= 0.9
    detour = _traj(ctx, [LEAF_READY, swung, front])
    radii = hinge_radii(ctx, detour)
    assert radii.min() < MIN_PUSH_RADIUS < radii[-1]
    last = int(np.flatnonzero(radii < MIN_PUSH_RADIUS)[-1])
    t = hand_near_hinge_until(ctx, detour, ARM_LAG_S)
    assert t == min(float(detour.times[last + 1]) + ARM_LAG_S, float(detour.duration))
    assert 0.0 < t < detour.duration
    # Ending near the hinge: the whole move; a pulled door is not pushed by the hand.
    assert hand_near_hinge_until(ctx, _traj(ctx, [LEAF_READY, swung]), ARM_LAG_S) == (
        _traj(ctx, [LEAF_READY, swung]).duration
    )
    ctx.desc = replace(ctx.description, push_pull=PushPull.PULL)
    assert hand_near_hinge_until(ctx, detour, ARM_LAG_S) == 0.0


def test_soak_episode_39_comes_forward_clear_of_the_jamb_and_the_hinge() -> None:
    from dooropen import open_door

    s = EpisodeSpec.from_dict(EPISODE_39)
    res = open_door(**s.open_door_kwargs())
    assert res.status == "SUCCESS", res.reason
    assert res.strategy == "push_lever"
    assert res.max_frame_contact_N < 1.0


@pytest.mark.parametrize("height", [0.84, 0.86])
def test_a_base_rolling_on_stops_before_an_arm_beside_the_jamb_backs_off(
    caplog: pytest.LogCaptureFixture, height: float
) -> None:
    """A held lever 0.84-0.86 m up (`thesis`, σ 1 cm / 0.02 rad): after the hold the upper
    arm, its elbow out to the low handle, is within 2 cm of the latch-side jamb, so the hand
    backs off before coming forward; the base rolled on meanwhile and carried the upper arm
    into the jamb (1533 N and 1735 N, then `the arm is blocked coming forward`). It stops
    first now (`front_path.stop_rolling`). Since `hold_front.straight_until` the hold foresees
    that the straight move to the front from its end would meet the frame and is not driven:
    the base stands and the arm comes straight (1.2 s sooner at both heights)."""
    import logging

    from dooropen import open_door

    door = DoorSpec(handle_height=height)
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(door, profile="thesis", noise=(0.01, 0.02), seed=3)
    assert "the arm's straight way to the front would meet the door frame" in caplog.text
    assert "rolling on" not in caplog.text  # the base stood: nothing to carry the arm on
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
