"""The hand kept on the handle (`push_hold`): the door's profile, the base rolling on while the
hand lets go, and the recoveries from perception error (issue 10 item 2)."""

from __future__ import annotations

import logging

import numpy as np
import pytest

from dooropen import DoorSpec, open_door
from dooropen.opener.hold import _angle_profile, _profile_time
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


def test_an_open_hand_in_the_perceived_frame_moves_toward_the_centre(caplog) -> None:
    # benchmarks/robustness.py sigma3 #28 (hold): the arm's way to the front could not be
    # planned from a start the perceived (3 cm off) jamb put in collision.
    caplog.set_level(logging.INFO, logger="dooropen.opener.letting_go")
    res = open_door(
        DoorSpec(),
        start=(-1.6, 0.0, 1.2),
        profile="fast",
        noise=(0.03, 0.087),
        seed=1028,
        hold_handle=True,
    )
    assert "toward the centre" in caplog.text
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
