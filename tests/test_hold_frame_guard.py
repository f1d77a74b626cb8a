"""The hand kept on a knob beside the latch-side jamb (`push_hold`): the hold's Cartesian
move is watched against the perceived frame (`frame_guard.FrameGuard`), so the finger is
not driven into the jamb (issue 11's rule: nothing pushes the wall or frame above 50 N)."""

from __future__ import annotations

from dooropen import DoorSpec, open_door
from dooropen.evaluation import MAX_FRAME_CONTACT_N


def test_a_knob_held_beside_the_jamb_does_not_push_a_finger_into_it() -> None:
    # Before the guard: FAILURE "robot hit the wall/frame with 231 N (l_gripper_r_finger_link)",
    # the finger meeting the jamb's edge 0.29 s into the hold (the wrist read 26 N).
    r = open_door(
        DoorSpec(handle_type="knob"),
        profile="thesis",
        hold_handle=True,
        odometry_noise=True,
        seed=3,
    )
    assert r.max_frame_contact_N <= MAX_FRAME_CONTACT_N, r.reason
    # A success, or a failure the robot names itself (not the judge's ground truth).
    assert r.status == "SUCCESS" or not r.reason.startswith("ground truth"), r.reason
