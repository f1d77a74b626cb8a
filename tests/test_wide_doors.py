"""Doors of the valid `DoorSpec` space that no benchmark lists (the wide sampler,
`benchmarks/reliability.py --part wide`), each a few seconds:

* a pull door whose handle is 1.15-1.2 m up: the take-over `spring.OVER_HANDLE` above it
  (1.30-1.35 m) is out of the arm's reach with the torso down, and the edge arm's forearm
  lay within the checks' 3 cm of the leaf it holds, so no IK solution was valid
  (`handing_over: INVALID_GOAL`); now, where the usual way has none, the holding arm's links
  may be near the leaf and the edge is taken over lower (`takeover.heights`);
* a door stop short of what the doorway needs (`max_open_angle`, now in the description):
  refused before anything moves (push: the clear width at the stop, `feasibility`; pull:
  `kinds.unsupported`, from `gap.pass_angle`), where the base stalled against the stopped
  leaf or the swing pulled the leaf out of the hand;
* a 2.6 m doorway: its header reached above the 2.6 m wall, whose part above it then had a
  negative size, and building the scene raised `ValueError`.
"""

from __future__ import annotations

import itertools
import logging
import math

import pytest

from dooropen import DoorSpec, open_door
from dooropen.episode import EpisodeResult
from dooropen.opener import spring, takeover


def _strict(res: EpisodeResult) -> None:
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0


@pytest.mark.parametrize(
    ("handle_height", "closer", "noise", "seed"),
    [(1.15, 0.0, (0.0, 0.0), 0), (1.18, 5.0, (0.01, 0.02), 3)],
)
def test_a_high_pull_handle_is_taken_over_lower(
    caplog: pytest.LogCaptureFixture,
    handle_height: float,
    closer: float,
    noise: tuple[float, float],
    seed: int,
) -> None:
    door = DoorSpec(opening="pull", handle_height=handle_height, closing_spring=closer)
    with caplog.at_level(logging.INFO, logger="dooropen.opener"):
        res = open_door(door, profile="fast", noise=noise, seed=seed)
    _strict(res)
    assert "taking the edge over" in caplog.text and "mm above the handle" in caplog.text


def test_take_over_heights_stay_within_reach_and_clear_of_the_lever() -> None:
    class _Tree:
        def __init__(self, z: float) -> None:
            self.z = z

        def lookup_transform(self, _a: str, _b: str) -> object:
            import numpy as np
            import pinocchio as pin

            return pin.SE3(np.eye(3), np.array([0.0, 0.0, self.z]))

    class _Ctx:
        def __init__(self, z: float) -> None:
            self.tree = _Tree(z)

    for z in (0.9, 1.0, 1.1, 1.2):
        hs = takeover.heights(_Ctx(z), spring.OVER_HANDLE)  # type: ignore[arg-type]
        assert hs[0] == -spring.OVER_HANDLE  # the usual height first
        assert all(a < b for a, b in itertools.pairwise(hs))  # then lower and lower
        assert all(z - b <= takeover.TAKEOVER_TOP + 1e-9 for b in hs[1:])  # within reach
        assert all(-b >= takeover.OVER_HANDLE_MIN - 1e-9 for b in hs)  # over the lever
    assert len(takeover.heights(_Ctx(1.2), spring.OVER_HANDLE)) > 1  # type: ignore[arg-type]
    assert len(takeover.heights(_Ctx(1.21), spring.OVER_HANDLE)) == 1  # type: ignore[arg-type]


def test_a_door_stop_short_of_the_doorway_s_need_is_refused_before_anything_moves() -> None:
    from dooropen.opener.gap import pass_angle
    from dooropen.opener.kinds import unsupported

    for width in (0.8, 0.9, 1.2, 1.5):  # a wider leaf passes from a smaller angle
        need = pass_angle(width, 0.04)
        short = DoorSpec(opening="pull", width=width, max_open_angle=need - 0.05)
        (why,) = unsupported(short.description())
        assert f"stops at {math.degrees(need - 0.05):.0f}°" in why and f"{width:.2f} m" in why
        assert unsupported(DoorSpec(opening="pull", width=width).description()) == []
        assert unsupported(DoorSpec(width=width, max_open_angle=need - 0.05).description()) == []
    assert pass_angle(1.2, 0.04) < pass_angle(0.9, 0.04) < DoorSpec().max_open_angle


@pytest.mark.parametrize(
    ("door", "words"),
    [
        (DoorSpec(max_open_angle=1.3), "open to 74° (its stop)"),  # push: the clear width
        (DoorSpec(opening="pull", width=1.2, max_open_angle=1.2), "unsupported: a pull door"),
    ],
)
def test_a_door_stopped_short_ends_before_the_robot_moves(door: DoorSpec, words: str) -> None:
    res = open_door(door, profile="fast")
    assert res.status in ("BAD_INFO", "FAILURE") and words in res.reason, res.reason
    assert res.max_frame_contact_N == 0.0 and res.door_angle_max_rad < 0.01
    assert [s["name"] for s in res.states][-1] in ("validating", "preparing")


def test_a_pull_door_stopped_between_pass_and_swing_end_swings_to_its_stop() -> None:
    # 0.9 m: the swing would end at 1.62 rad (gap.swing_end); the stop at 1.6 rad is past
    # what the base needs (1.55 rad): the swing ends short of the stop.
    res = open_door(DoorSpec(opening="pull", max_open_angle=1.6), profile="fast")
    _strict(res)


@pytest.mark.parametrize("height", [2.0, 2.55, 2.6])
def test_the_wall_rises_above_the_header_of_any_valid_doorway(height: float) -> None:
    """A 2.6 m doorway's header reached 2.66 m, above the 2.6 m wall: the wall above it had a
    negative size and building the scene raised `ValueError`."""
    import mujoco

    from dooropen.backend import MuJoCoBackend
    from dooropen.backend.scene import WALL_ABOVE_HEADER, WALL_HEIGHT
    from dooropen.door import DoorGeometry

    sim = MuJoCoBackend(DoorSpec(height=height), start=(-1.8, 0.3, 0.0))
    m = sim.model
    g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "wall_top")
    header = height + DoorGeometry.FRAME_WIDTH
    top = float(m.geom_pos[g][2] + m.geom_size[g][2])
    assert m.geom_size[g][2] > 0
    assert top == pytest.approx(max(WALL_HEIGHT, header + WALL_ABOVE_HEADER))


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"seed": -1}, "seed must be an integer in [0, 2**32), got -1"),
        ({"seed": 1.5}, "seed must be an integer in [0, 2**32), got 1.5"),
        ({"seed": True}, "seed must be an integer"),
        ({"door_spec": {"width": 0.9}}, "door_spec must be a DoorSpec"),
        ({"door_spec": "push"}, "door_spec must be a DoorSpec"),
    ],
)
def test_bad_api_inputs_are_refused_by_name_before_a_scene_exists(
    kwargs: dict[str, object], words: str
) -> None:
    """(numpy's `expected non-negative integer`, or `'str' object has no attribute` before)."""
    from dooropen.exceptions import InvalidSpecError

    with pytest.raises(InvalidSpecError) as err:
        open_door(**kwargs)  # type: ignore[arg-type]
    assert words in str(err.value)


@pytest.mark.parametrize(
    ("hinge", "profile", "start"),
    [("right", "fast", (-1.8, 0.3, 0.0)), ("left", "thesis", (-1.8, -0.3, 0.0))],
)
def test_a_low_handle_is_grasped_from_a_nearer_pre_grasp(
    caplog: pytest.LogCaptureFixture, hinge: str, profile: str, start: tuple[float, float, float]
) -> None:
    """A lever 0.8 m up: the usual pre-grasp 0.2 m before it, 0.476 m ahead of the base, is
    nearer than the arm reaches with the hand that low (0.48-0.50 m): `pregrasping:
    INVALID_GOAL`. The pre-grasp 0.16 m before it is within reach, and the door opens."""
    from dooropen.opener import handle

    door = DoorSpec(handle_height=0.8, hinge=hinge)  # type: ignore[arg-type]
    with caplog.at_level(logging.INFO, logger="dooropen.opener.handle"):
        res = open_door(door, start=start, profile=profile)
    _strict(res)
    assert "pre-grasp 0.16 m before the handle: within the arm's reach" in caplog.text
    assert handle.SHORTER_STANDOFFS[0] == 0.16


def test_a_handle_too_stiff_for_the_hand_is_told_from_a_locked_one() -> None:
    """Both resist the hand's 3.5 N·m early in the turn (`locked`); a lever that turns while
    its torque rises is a spring stiffer than the hand may turn, one that does not move is a
    locked latch (or a spring preloaded beyond 3.5 N·m)."""
    from dooropen.opener.turn import locked_why

    stiff = open_door(DoorSpec(handle_spring=5.0, unlatch_angle=1.2), profile="fast")
    assert stiff.status == "FAILURE" and stiff.reason.startswith("turning_handle")
    assert "locked: it resists" in stiff.reason
    assert "a handle spring stiffer than the hand may turn" in stiff.reason
    locked = open_door(DoorSpec(latch="locked"), profile="fast", described_latch="latched")
    assert "it did not turn: a locked latch" in locked.reason
    assert "stiffer than the hand" not in locked.reason
    why = locked_why((0.1, 1.75), (0.3, 3.55), 0.65)
    assert "turned 0.20 rad as its torque rose 9.0 N·m/rad" in why and "roughly 7 N·m" in why
    assert "did not turn" in locked_why((0.0, 1.75), (0.02, 3.6), 0.65)
    assert "did not turn" in locked_why(None, (0.0, 3.6), 0.65)
