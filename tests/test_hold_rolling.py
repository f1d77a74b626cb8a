"""The hand kept on the handle (`push_hold`): the door's profile, the base rolling on while the
hand lets go, and the recoveries from perception error (issue 10 item 2)."""

from __future__ import annotations

import logging

import numpy as np
import pinocchio as pin
import pytest

from dooropen import DoorSpec, open_door
from dooropen.opener import front_path
from dooropen.opener.handle import RELEASE_SHORT
from dooropen.opener.hold import (
    AJAR_ENOUGH,
    UNTWIST,
    _angle_profile,
    _profile_time,
    knob_heading,
)
from dooropen.opener.hold_clear import base_advance, free_angle
from dooropen.opener.letting_go import Rolling


@pytest.mark.parametrize(
    ("rate", "acc", "theta"), [(0.6, 0.8, 0.3), (0.2, 1.0, 0.5), (0.5, 1.0, 0.05)]
)
def test_the_profile_reaches_its_angle_when_it_says(rate: float, acc: float, theta: float) -> None:
    t = _profile_time(theta, rate, acc)
    th, w = _angle_profile(rate, acc, t)
    assert th == pytest.approx(theta, abs=1e-9)
    assert 0 < w <= rate + 1e-12  # not braked: still turning at the end
    assert _angle_profile(rate, acc, t - 0.01)[0] < theta


def test_the_hold_ends_before_the_leaf_holds_the_base_back() -> None:
    # A 1 m door's geometry as a hold saw it (base corners, then the idle arm's elbow, wrist
    # and fingers: ahead of the leaf's face, from the hinge along the doorway [m]).
    points = np.array([[0.409, 0.83], [0.417, 0.16], [0.221, 0.2], [0.23, 0.2], [0.305, 0.205]])
    radius = 0.889

    def advance(th: float) -> float:
        return base_advance(th, radius, points)

    free = free_angle(0.5, radius, advance)
    assert 0.15 < free < 0.25
    # Up to it the base follows the grip; a little farther the elbow holds it back.
    for th in np.linspace(0.01, free, 10):
        assert advance(float(th)) == pytest.approx(radius * np.sin(th), abs=1e-4)
    assert advance(free + 0.02) < radius * np.sin(free + 0.02) - 0.002
    # The base's corners alone hold it back only near 0.5 rad: a hold to 0.4 is free.
    assert free_angle(0.4, radius, lambda th: base_advance(th, radius, points[:2])) == 0.4
    # The idle arm already at the leaf: held back at once.
    assert free_angle(0.5, radius, lambda th: base_advance(th, radius, points - [0.2, 0])) == 0.0


class _Follower:
    def __init__(self) -> None:
        self.sent: list[tuple[float, ...]] = []

    def step_toward(self, *args: float) -> None:
        self.sent.append(args)

    def stop(self) -> tuple[float, float, float]:
        return (0.0, 0.0, 0.0)


def test_the_rolling_reference_moves_on_and_speeds_up_within_its_caps() -> None:
    f = _Follower()
    r = Rolling(np.zeros(2), 0.1, np.array([0.0, 1.0]), 0.3, 0.0, f, ())  # type: ignore[arg-type]
    r.step(0.5)
    assert f.sent[-1][:2] == pytest.approx((0.0, 0.05)) and f.sent[-1][4] == pytest.approx(0.1)
    for k in range(1, 101):  # speeds up at 1 m/s² to 0.5 m/s, never past it
        r.step(0.5 + 0.01 * k, (0.5, 1.0))
    assert r.speed == pytest.approx(0.5)
    assert f.sent[-1][1] > 0.05 + 0.1 * 1.0 and f.sent[-1][2] == 0.3  # on, heading held
    assert r.brake()


def test_a_handle_lost_on_an_unlatched_door_is_pushed_on_with_the_arm(caplog) -> None:
    # benchmarks/robustness.py sigma3 #5 (hold): the fingers lost the lever at 0.09 rad.
    caplog.set_level(logging.INFO, logger="dooropen.opener.hold")
    res = open_door(
        DoorSpec(hinge="left"),
        start=(-2.0, 0.4, -0.5),
        profile="fast",
        noise=(0.03, 0.087),
        seed=1005,
        hold_handle=True,
    )
    assert "letting go, the arm pushes it on" in caplog.text
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0


def test_an_open_hand_in_the_perceived_frame_moves_toward_the_centre(caplog, monkeypatch) -> None:
    # benchmarks/robustness.py sigma3 #28 (hold; #2 since the arm is readied at the
    # pre-grasp): the arm's way to the front could not be planned from a start the perceived
    # (3 cm off) jamb put in collision. Since the approach sets off from near the pre-grasp
    # and the hold takes over from the turn's last command (`handle.near_pregrasp`,
    # `turn.take_over`), that episode lets go elsewhere (nor do 24 others tried: seeds
    # 1000-1011, both profiles, two starts): here the perceived frame holds the open hand at
    # the first look.
    caplog.set_level(logging.INFO, logger="dooropen.opener.front_path")
    looks: list[bool] = []

    def start_clear(ctx) -> bool:  # type: ignore[no-untyped-def]
        looks.append(real(ctx))
        return len(looks) > 1 and looks[-1]

    real = front_path.start_clear  # `letting_go` steps out through `front_path.clear_of_frame`
    monkeypatch.setattr(front_path, "start_clear", start_clear)
    res = open_door(
        DoorSpec(),
        start=(-1.8, 0.3, 0.0),
        profile="thesis",
        noise=(0.03, 0.087),
        seed=1002,
        hold_handle=True,
    )
    assert "toward the centre" in caplog.text
    assert len(looks) >= 2  # looked again after the step toward the centre
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0


@pytest.mark.parametrize("phi", [0.0, 0.65, -0.9])
def test_a_held_knob_stays_square_to_the_closing_direction_and_is_turned_back(
    phi: float,
) -> None:
    k = np.array([0.0, 0.0, 1.0])  # the hinge
    a0 = np.array([0.8, 0.6, 0.0])  # the knob's axis (the door's normal), in odom
    up = np.column_stack([a0, k, np.cross(a0, k)])  # the hand upright, fingers along it
    R0 = pin.AngleAxis(phi, a0).matrix() @ up  # ... rolled by the knob's turn
    heading = knob_heading(R0, k)
    assert heading(0.0) == pytest.approx(R0)
    for th in np.linspace(0.0, 0.6, 25):
        R = heading(float(th))
        a = pin.AngleAxis(float(th), k).matrix() @ a0
        assert abs(float(R[:, 1] @ a)) < 1e-9  # the axis parallel to the pads
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-9)
    R_end = heading(AJAR_ENOUGH + UNTWIST)
    # turned back to `RELEASE_SHORT` before its rest (not pressed into its rest stop)
    rest = np.cos(min(abs(phi), RELEASE_SHORT))
    assert abs(float(R_end[:, 1] @ k)) == pytest.approx(rest)
    assert abs(float(heading(0.6)[:, 1] @ k)) == pytest.approx(rest)
    # still turned until the leaf is ajar enough
    assert abs(float(heading(AJAR_ENOUGH)[:, 1] @ k)) == pytest.approx(np.cos(phi))


def test_a_knob_held_while_driving_is_kept_between_both_pads() -> None:
    # benchmarks/matrix.py --push hold, push/left/knob/latched/noclose seed 4001: kept in the
    # room, the hand rolled by the knob's turn tilted the knob toward one pad as the door
    # turned, and lost it at 0.03 rad (pad forces 0/61 N). (`thesis` here: at `fast` the
    # frame guard stops this hold at 0.15-0.18 rad, the forearm within 1 cm of the jamb from
    # where the 0.4 m/s base would stand braked, 11 cm on; so the base now stands and the
    # hand only pushes the leaf ajar: `FrameGuard.foresee`.)
    res = open_door(
        DoorSpec(
            width=0.827,
            handle_height=1.012,
            hinge="left",
            handle_type="knob",
            handle_backset=0.09,
        ),
        start=(-2.4, -0.35, 0.0),
        profile="thesis",
        noise=(0.01, 0.02),
        seed=4001,
        hold_handle=True,
    )
    assert res.status == "SUCCESS", res.reason
    assert res.hand_on_handle_s > 0.5
    assert res.max_frame_contact_N <= 50.0


def test_a_held_knob_turned_back_is_held_to_the_end_of_the_hold(caplog) -> None:
    # The default knob door (backset 0.09 m): turned back all the way to its rest as the
    # leaf opened, the hand pressed the knob into its rest stop (2.6 N·m on it, where the turn
    # needs 1.6 N·m) and, grasped as before, lost it at 0.20 rad (pad forces 0/63 N); the base
    # then stopped for the hand to let go.
    caplog.set_level(logging.INFO, logger="dooropen.opener.hold")
    res = open_door(
        DoorSpec(handle_type="knob", handle_backset=0.09),
        start=(-1.3, 0.0, 0.0),
        profile="thesis",
        hold_handle=True,
    )
    assert res.status == "SUCCESS", res.reason
    assert "lost it" not in caplog.text
    assert "held the handle" in caplog.text
    assert res.max_handle_torque_Nm < 2.0
    assert res.max_frame_contact_N <= 50.0


def test_after_an_ik_failure_the_ready_pose_keeps_the_elbow_in() -> None:
    # benchmarks/reliability.py faults, ik_fails #0 with the hand kept on the handle: the
    # machine's IK failed at the ready pose and the planner's goal region gave the arm's other
    # posture (upper arm rolled out), whose forearm then met the frame at 818 N. The goals
    # nearest the seed (elbow in) come first.
    from dooropen.faults import IKFails

    res = open_door(
        DoorSpec(width=0.8),
        start=(-1.91, 0.09, -2.97),
        profile="fast",
        hold_handle=True,
        inject=IKFails(1),
    )
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
