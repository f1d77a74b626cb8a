"""The hand kept on a knob beside the latch-side jamb (`push_hold`): the hold's Cartesian
move is watched against the perceived frame (`frame_guard.FrameGuard`), so the finger is
not driven into the jamb (issue 11's rule: nothing pushes the wall or frame above 50 N); and
which handles are held at all is decided from the detected handle before anything moves
(`hold_reach.hold_problem`)."""

from __future__ import annotations

import dataclasses

from dooropen import DoorSpec, open_door
from dooropen.evaluation import MAX_FRAME_CONTACT_N
from dooropen.opener import OpenerConfig, State


def test_a_knob_held_beside_the_jamb_does_not_push_a_finger_into_it() -> None:
    # Before the guard: FAILURE "robot hit the wall/frame with 231 N (l_gripper_r_finger_link)",
    # the finger meeting the jamb's edge 0.29 s into the hold (the wrist read 26 N). The
    # detector places the 6.5 cm knob 2.5 cm nearer the hinge than it is: it looks clear of
    # the jamb held (9 cm), so it is held; the fingers find the real knob.
    r = open_door(
        DoorSpec(handle_type="knob"),
        profile="thesis",
        odometry_noise=True,
        seed=3,
        handle_bias=(0.0, -0.025, 0.0),
    )
    assert r.strategy == "push_hold"
    assert r.max_frame_contact_N <= MAX_FRAME_CONTACT_N, r.reason
    # A success, or a failure the robot names itself (not the judge's ground truth).
    assert r.status == "SUCCESS" or not r.reason.startswith("ground truth"), r.reason


def test_whether_the_hand_is_kept_on_the_handle_follows_the_detected_handle() -> None:
    # The same 9 cm knob, its detection true or 3 cm nearer the latch edge (a 6 cm backset,
    # which the held hand would swing within the frame guard's clearance of the jamb). The
    # episodes end at approaching's (shortened) deadline: the strategy is chosen before. (3 s:
    # the optimal pose, 1.1 m away, must be within the 0.5 m/s cap's reach of the deadline,
    # else the start is refused before anything moves, `feasibility`; the approach takes 6 s.)
    cfg = OpenerConfig.for_profile("fast")
    cfg = dataclasses.replace(cfg, deadlines={**cfg.deadlines, State.APPROACHING: 3.0})
    door = DoorSpec(handle_type="knob", handle_backset=0.09)
    seen_true = open_door(door, config=cfg)
    seen_near = open_door(door, config=cfg, handle_bias=(0.0, 0.03, 0.0))
    assert (seen_true.strategy, seen_near.strategy) == ("push_hold", "push_lever")
    assert seen_true.status == seen_near.status == "FAILURE"
    for r in (seen_true, seen_near):
        assert r.reason.startswith("approaching:") and "deadline" in r.reason, r.reason


def test_the_held_arm_stops_short_of_the_frame_where_the_moving_base_would_carry_it() -> None:
    # The one-process soak's episode 25 (2026-12-16): a 0.81 m lever door with a closer, the
    # base driving at about 0.35 m/s (`fast`) with the hand on the handle. The guard saw the
    # forearm within 1 cm of the perceived frame and stopped the base, but the braking base
    # carried it on into the jamb: FAILURE "robot hit the wall/frame with 541 N
    # (r_forearm_link)". Checked also from where the base will stand once braked
    # (`frame_guard.stopping_offset`), the hold was cut before that, and the arm was then
    # blocked coming forward (a named FAILURE); now the hold is foreseen to be one the guard
    # stops (`FrameGuard.foresee`): the base stands while the hand pushes the leaf ajar.
    door = DoorSpec(
        width=0.8144548314591742,
        hinge="left",
        handle_height=0.9004315556358967,
        unlatch_angle=0.7693728564478779,
        closing_spring=5.0,
    )
    r = open_door(
        door,
        start=(-1.9351304797898712, -0.8085581442612644, 0.3406547422559689),
        profile="fast",
        noise=(0.006241677145870827, 0.014989309356362624),
        seed=25,
    )
    assert r.strategy == "push_hold"
    assert r.max_frame_contact_N <= MAX_FRAME_CONTACT_N, r.reason
    assert r.status == "SUCCESS" or not r.reason.startswith("ground truth"), r.reason


def test_the_arm_is_not_carried_into_the_jamb_by_a_hold_the_guard_would_stop() -> None:
    # The fresh soak's episode 394 (2026-12-16): a 0.81 m latched lever door, hinge left,
    # odometry noise, `fast`. The right arm held the lever with the upper arm out beside the
    # base, the forearm running in to the hand from outside the doorway's width; as the base
    # drove in, the guard stopped it with the forearm 0.2 cm from the perceived jamb (its
    # braked point was checked only from a stop sent now, and moved 1.2 cm a control period),
    # and the forearm met the real jamb at 44 N, then 219 N as the hand let go: FAILURE
    # "robot hit the wall/frame with 219 N (r_forearm_link)" where the machine said SUCCESS.
    # The hold, predicted from the measured arm before the base moves, is one the guard would
    # stop: the base stands, the hand pushes the leaf ajar and lets go (released first).
    door = DoorSpec(
        width=0.8103512703461381,
        hinge="left",
        handle_height=0.919396614077088,
        unlatch_angle=0.7947270662197683,
    )
    r = open_door(
        door,
        start=(-1.3414709242516838, -0.4137364075329892, 0.7313658902968774),
        profile="fast",
        noise=(0.009495541169320566, 0.01512498206834403),
        odometry_noise=True,
        seed=394,
    )
    assert r.strategy == "push_hold"
    assert r.max_frame_contact_N <= MAX_FRAME_CONTACT_N, r.reason
    assert r.status == "SUCCESS" or not r.reason.startswith("ground truth"), r.reason
    held = next(s for s in r.states if s["name"] == "driving_holding")
    assert held["t_end_s"] - held["t_start_s"] < 0.7  # the hand alone pushed the leaf ajar


def test_a_braking_base_stands_farther_on_the_faster_it_moves() -> None:
    from dooropen.opener.frame_guard import stopping_offset

    slow, fast = stopping_offset(0.1, 0.0, 0.02, 1.0), stopping_offset(0.3, 0.0, 0.02, 1.0)
    assert slow[1] == fast[1] == 0.0 and 0.0 < slow[0] < fast[0]
    # Stopped only at the next look: this period and the next, speeding up, then braking.
    assert abs(fast[0] - (0.3 * 0.02 + 0.32 * 0.02 + 0.32**2 / 2.0)) < 1e-12
    side = stopping_offset(0.0, -0.2, 0.02, 1.0)  # along the velocity, in base_footprint
    assert side[0] == 0.0 and side[1] < 0.0
    assert not stopping_offset(0.0, 0.0, 0.02, 1.0).any()
