"""End to end: pull doors (issue 10), each SUCCESS with the strict (ground-truth) checks.

The leaf opens towards the robot: the hand unlatches and pulls it ajar by the handle, takes
its edge, swings it past 90° with the arm and the base moving together, lets go, and the base
drives past the leaf's back face. Short episodes: the fast profile from the staging pose.
"""

from __future__ import annotations

import dataclasses

import pytest

from dooropen import DoorSpec, open_door
from dooropen.episode import EpisodeResult
from dooropen.opener.config import OpenerConfig

STAGING = (-1.25, 0.0, 0.0)  # the approach's staging pose before a 0.9 m door's optimal pose


def _strict(res: EpisodeResult) -> None:
    assert res.status == "SUCCESS", res.reason
    assert res.machine_status == "SUCCESS"
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.latch_released
    assert res.max_frame_contact_N <= 50.0
    assert [p["status"] for p in res.progress] == ["STARTING", "SUCCESS"]


@pytest.mark.parametrize("hinge", ["right", "left"])
def test_latched_pull_door_with_a_lever(hinge: str) -> None:
    door = DoorSpec(opening="pull", hinge=hinge)  # type: ignore[arg-type]
    res = open_door(door, start=STAGING, profile="fast")
    _strict(res)
    assert res.strategy == "pull_lever"
    names = [s["name"] for s in res.states]
    for step in ("turning_handle", "pulling_door", "hooking_edge", "swinging_door"):
        assert step in names
    # Past 90°: the leaf stands beside the doorway (it moved only because the robot moved it).
    assert res.door_angle_max_rad > 1.5
    assert res.handle_angle_max_rad > door.unlatch_angle


def test_pull_door_with_a_closer_is_never_let_go_of() -> None:
    # `pull_spring` (experimental, `pull_prop`): a 5 N·m/rad closer shuts the leaf the moment
    # nothing holds it, so the arms and the base take turns holding it: the hinge-side arm on
    # the handle while the other takes the edge, the swing, the first arm propping the leaf
    # from behind, the base's side; the default start (the thesis' Figure 4.3 default pose).
    door = DoorSpec(opening="pull", hinge="right", closing_spring=5.0)
    cfg = dataclasses.replace(OpenerConfig.for_profile("fast"), pull_prop=True)
    res = open_door(door, profile="fast", config=cfg)
    _strict(res)
    assert res.strategy == "pull_spring"
    names = [s["name"] for s in res.states]
    for step in ("hooking_edge", "swinging_door", "propping_leaf", "entering_gap"):
        assert step in names
    assert res.door_angle_max_rad > 1.5  # held past 90° against the closer by the robot alone
