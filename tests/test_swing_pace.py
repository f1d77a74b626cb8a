"""End to end: a noisy pull door whose edge grip a faster swing loses (strict success).

Fresh-process soak episode 163 (`benchmarks/reliability.py`'s `soak_jobs(200, 13)`: a 1.03 m
pull door, perception noise, `fast`). With the leaf swung at up to 0.6 rad/s (2fd98b9,
reverted as d7054bb) the edge hand lost the leaf 0.2 s into `swinging_door`, with 0 N on the
frame; at the swing's pace (`swing.MAX_RATE`) the robot keeps it and passes. Episodes 93 and
106 of the same soak flipped the same way, in `entering_gap`.
"""

from __future__ import annotations

from dooropen import open_door
from dooropen.sweeps.spec import EpisodeSpec

SPEC_163 = {
    "index": 163,
    "door": {
        "width": 1.0345267707432182,
        "opening": "pull",
        "handle_height": 1.036291783876085,
        "unlatch_angle": 0.7468228725188245,
    },
    "start": [-1.8442577357440069, 0.8767337665062281, -2.7433639813516844],
    "profile": "fast",
    "noise_pos": 0.00590490298195047,
    "noise_ang": 0.0014484998687862994,
    "odometry_noise": False,
    "seed": 163,
}


def test_the_edge_hand_keeps_the_leaf_through_the_swing() -> None:
    res = open_door(**EpisodeSpec.from_dict(SPEC_163).open_door_kwargs())
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    assert res.door_angle_max_rad > 1.2  # pulled, swung and held open by the robot
    names = [s["name"] for s in res.states]
    assert "swinging_door" in names and names.index("swinging_door") < names.index("entering_gap")
