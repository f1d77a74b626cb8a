"""A knob's centre along the pads from one slide: the gap's fall behind the pads' edges, and
end to end, the knob held centred after one slide, from either side of the pads' middle."""

from __future__ import annotations

import logging
import math

import numpy as np
import pytest

from dooropen import DoorSpec, open_door
from dooropen.opener import handle
from dooropen.opener.knob import ASIDE, TIP_HALF_Z
from dooropen.opener.knob_sweep import FALL_FROM, Sweep, centre_of
from dooropen.sweeps.spec import EpisodeSpec


def _sweep(r: float, centre: float, travel: np.ndarray, stop_below: float = 0.003) -> Sweep:
    """The gap of pads `TIP_HALF_Z` long either side of their middle sliding along a round
    knob of radius `r` whose centre is `centre` from their start, until `stop_below` under
    the widest gap so far (the edges `u` off the centre along the pads rest on its flank)."""
    gaps: list[float] = []
    for t in travel:
        u = abs(centre - t) - TIP_HALF_Z  # from the nearer edge to the centre, along the pads
        gaps.append(2 * r if u <= 0 else 2 * math.sqrt(max(r * r - u * u, 0.0)))
        if gaps[-1] < max(gaps) - stop_below:
            return Sweep(tuple(travel[: len(gaps)]), tuple(gaps), float(t), None)
    return Sweep(tuple(travel), tuple(gaps), None, None)


@pytest.mark.parametrize("r", [0.02, 0.0325])  # 40 and 65 mm knobs
@pytest.mark.parametrize("centre", [-0.008, 0.0, 0.006, 0.02])  # behind the middle, ahead
def test_the_centre_from_the_fall_behind_the_pads(r: float, centre: float) -> None:
    sw = _sweep(r, centre, np.arange(0.0, 0.07, 0.0024))
    c = centre_of(sw, TIP_HALF_Z)
    assert c is not None and c == pytest.approx(centre, abs=2e-4)


def test_a_fall_from_the_start_says_the_pads_began_on_the_flank() -> None:
    # The centre 6 mm behind the trailing edges: the gap falls at once; its widest is not the
    # knob's top, so the formula would put the centre too near: not trusted.
    sw = _sweep(0.02, -(TIP_HALF_Z + 0.006), np.arange(0.0, 0.07, 0.0024))
    assert sw.felt is not None and sw.gaps[0] < 0.04 - FALL_FROM
    assert centre_of(sw, TIP_HALF_Z) is None


def test_nothing_felt_is_no_centre() -> None:
    sw = Sweep((0.0, 0.01, 0.02), (0.04, 0.04, 0.04), None, None)
    assert centre_of(sw, TIP_HALF_Z) is None


def _held_offsets(monkeypatch: pytest.MonkeyPatch) -> list[np.ndarray]:
    """Where the knob's axis is from the tool frame [m, tool frame] each time the turn begins
    (the knob as grasped): evaluation only, from the ground truth (`.inner`, unguarded)."""
    seen: list[np.ndarray] = []
    turn = handle.turn_by_feel

    def spy(ctx, *args, **kwargs):  # type: ignore[no-untyped-def]
        truth = ctx.backend.ground_truth.inner
        T_tool = truth.T_world_frame(f"{ctx.side[0]}_gripper_tool_frame")
        seen.append(T_tool.actInv(truth.T_world_frame("door_handle").translation))
        return turn(ctx, *args, **kwargs)

    monkeypatch.setattr(handle, "turn_by_feel", spy)
    return seen


@pytest.mark.parametrize(
    ("toward_jamb", "slides"),
    [(-0.006, 1), (0.006, 1), (0.014, 2)],
)
def test_a_knob_off_the_pads_middle_is_found_by_one_slide_and_held_aside(
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
    toward_jamb: float,
    slides: int,
) -> None:
    # The knob truly lies `toward_jamb` from where the frames put it, along the leaf. The
    # first slide goes away from the jamb: a knob toward the hinge (or within the pads) is
    # found by it; one 14 mm toward the jamb lies beyond the pads' trailing edges (on their
    # corners): the gap falls at once, and the second slide crosses the whole knob.
    door = DoorSpec(handle_type="knob", handle_backset=0.09, hinge="left")
    side = -1.0  # the latch side's y in `doors` (hinge left)
    seen = _held_offsets(monkeypatch)
    with caplog.at_level(logging.INFO, logger="dooropen.opener.knob_sweep"):
        res = open_door(
            door,
            start=(-1.6, 0.2, 0.0),
            profile="fast",
            handle_bias=(0.0, -side * toward_jamb, 0.0),
        )
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
    assert [s["name"] for s in res.states].count("grasping") == 1
    felt = [m for m in caplog.messages if "along the pads: centre" in m]
    assert len(felt) == 1 and f"slide {slides} along" in felt[0], caplog.messages
    assert len(seen) == 1
    # Held `ASIDE` off the pads' middle towards the hinge (the knob's centre on the latch
    # side of the tool frame: tool z, hinge left, this start) within 2.5 mm
    assert seen[0][2] == pytest.approx(ASIDE, abs=0.0025)
    assert abs(seen[0][1]) < 0.002  # and centred across the fingers


def test_an_unlatched_pull_doors_knob_is_centred_between_its_two_sides(
    caplog: pytest.LogCaptureFixture,
) -> None:
    # The latch does not hold the leaf: squeezed lightly, the knob went with the pads for 5 cm
    # of one slide along them (the leaf swinging), and one slide placed its centre 16 mm off
    # (the pull then lost the leaf). There the middle between its two sides is taken.
    door = DoorSpec(
        width=0.892,
        handle_height=0.929,
        hinge="left",
        opening="pull",
        handle_type="knob",
        handle_backset=0.09,
        latch="unlatched",
    )
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(
            door, start=(-1.2, -1.0, 0.0), profile="fast", noise=(0.01, 0.02), seed=22001
        )
    assert res.status == "SUCCESS", res.reason
    assert not [m for m in caplog.messages if "along the pads: centre" in m]
    assert [m for m in caplog.messages if "its sides felt" in m]


def test_a_latched_pull_doors_knob_is_centred_between_its_two_sides(
    caplog: pytest.LogCaptureFixture,
) -> None:
    # Soak-fresh episode 103 (a 0.90 m latched pull door, knob): held after one slide along
    # the pads, the pull lost the leaf (pads 0 / 0 N at 0.6 s of 1.0 s); the pull loads the
    # grip along the knob's axis, and there the knob is found between its two sides.
    spec = EpisodeSpec.from_dict(
        {
            "index": 103,
            "door": {
                "width": 0.9000341181897824,
                "opening": "pull",
                "handle_height": 0.9515766133614607,
                "unlatch_angle": 1.1535732680229525,
                "handle_type": "knob",
                "handle_backset": 0.09,
            },
            "start": [-2.217298889056042, -0.8313979911878954, -2.8108828901707485],
            "profile": "fast",
            "noise_pos": 0.0023784188401890015,
            "noise_ang": 0.015003653607319412,
            "odometry_noise": False,
            "seed": 103,
        }
    )
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(**spec.open_door_kwargs())
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N <= 50.0
    assert not [m for m in caplog.messages if "along the pads: centre" in m]
    assert [m for m in caplog.messages if "its sides felt" in m]
