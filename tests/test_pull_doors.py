"""End to end: pull doors (issue 10), each SUCCESS with the strict (ground-truth) checks.

The leaf opens towards the robot: the hand unlatches and pulls it ajar by the handle, takes
its edge, swings it past 90° with the arm and the base moving together, lets go, and the base
drives past the leaf's back face. Short episodes: the fast profile from the staging pose.
"""

from __future__ import annotations

import pytest

from dooropen import DoorSpec, open_door
from dooropen.episode import EpisodeResult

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
