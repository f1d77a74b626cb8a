"""Pull doors with the handle 0.80-0.85 m up (the wide sampler's, `benchmarks/reliability.py
--part wide`; the matrix's and the soaks' handles are 0.9-1.1 m up), each a few seconds:

* the usual pre-grasp 0.2 m before such a handle is nearer the base than the arm reaches
  with the hand that low: every one ended `pregrasping: INVALID_GOAL` (wide episodes 9 and
  78, and 26 of 26 such doors drawn for it); the nearer pre-grasps of push doors
  (`handle.SHORTER_STANDOFFS`) now serve pull doors too;
* grasped so, the door was pulled open and then lost: the edge taken 0.2 m below the handle
  (0.60 m up) was too low for the arm to follow the swing from (`swinging_door: the arm
  follows only 56-61% of the swing`, 14 of 20), and the edge taken over 0.15 m above it
  (0.95 m up) too low for the arm to keep as the base came up to the leaf into the gap
  (`entering_gap: lost the leaf`, the elbow at its stop). Both are now taken no lower than
  the matrix's doors take them (`edge_grip.EDGE_LOW`, `takeover.TAKEOVER_LOW`), which leaves every
  door with its handle 0.9 m up or higher as it was.
"""

from __future__ import annotations

import logging

import numpy as np
import pinocchio as pin
import pytest

from dooropen import DoorSpec, open_door
from dooropen.opener import edge_grip, pull, spring, takeover


class _Tree:
    def __init__(self, z: float) -> None:
        self.z = z

    def lookup_transform(self, _a: str, _b: str) -> pin.SE3:
        return pin.SE3(np.eye(3), np.array([0.0, 0.0, self.z]))


class _Ctx:
    def __init__(self, z: float) -> None:
        self.tree = _Tree(z)


def test_the_edge_heights_of_a_handle_0_9_m_up_or_higher_are_unchanged() -> None:
    """The matrix's and the soaks' doors (handles 0.9-1.1 m up; the frames' height of a
    level lever is the model's) take the edge and take it over as before, to the bit."""
    for z in np.linspace(0.9, 1.2, 31):
        assert edge_grip.edge_height(float(z), pull.BELOW_HANDLE) == float(z) - pull.BELOW_HANDLE
        over = takeover.over_handle(_Ctx(float(z)), spring.OVER_HANDLE)  # type: ignore[arg-type]
        assert over == spring.OVER_HANDLE


@pytest.mark.parametrize("z", [0.8, 0.82, 0.85, 0.88])
def test_a_low_handle_s_edge_is_taken_no_lower_than_the_matrix_s(z: float) -> None:
    over = takeover.over_handle(_Ctx(z), spring.OVER_HANDLE)  # type: ignore[arg-type]
    assert z + over == pytest.approx(max(takeover.TAKEOVER_LOW, z + spring.OVER_HANDLE))
    # the edge hand stays clear of the bolt, 0.06 m below the handle's axis
    assert z - edge_grip.edge_height(z, pull.BELOW_HANDLE) >= 0.11 - 1e-9


@pytest.mark.parametrize(
    ("door", "profile", "start", "seed"),
    [
        (
            DoorSpec(opening="pull", handle_height=0.8, width=1.108),
            "thesis",
            (-1.8, 0.3, 0.3),
            2,
        ),
        (
            DoorSpec(
                opening="pull",
                hinge="left",
                handle_type="knob",
                handle_backset=0.09,
                handle_height=0.8,
                width=0.957,
                closing_spring=10.0,
            ),
            "fast",
            (-1.8, -0.3, 0.0),
            4,
        ),
    ],
)
def test_a_low_pull_handle_opens(
    caplog: pytest.LogCaptureFixture,
    door: DoorSpec,
    profile: str,
    start: tuple[float, float, float],
    seed: int,
) -> None:
    """A pull door 0.8 m up (a lever on a 1.1 m doorway; a knob with a 10 N·m/rad closer):
    on fafdf84 `pregrasping: INVALID_GOAL`; now through it, 0 N on the frame."""
    with caplog.at_level(logging.INFO, logger="dooropen.opener.handle"):
        res = open_door(door, start=start, profile=profile, noise=(0.01, 0.02), seed=seed)
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    assert "within the arm's reach" in caplog.text  # from a nearer pre-grasp
