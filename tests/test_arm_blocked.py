"""The robot-side watch for an arm held by the door frame while it comes forward."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from dooropen.backend.base import JointState
from dooropen.kinematics import RobotModel
from dooropen.opener.through import BLOCKED_LAG, arm_blocked

NAMES = (
    "r_shoulder_pan_joint",
    "r_shoulder_lift_joint",
    "r_upper_arm_roll_joint",
    "r_elbow_flex_joint",
    "r_forearm_roll_joint",
    "r_wrist_flex_joint",
    "r_wrist_roll_joint",
)


def _backend(t: float, q: np.ndarray, effort: np.ndarray) -> SimpleNamespace:
    js = JointState(t, NAMES, q, np.zeros(7), effort)
    return SimpleNamespace(time=t, joint_state=lambda: js)


def test_a_held_shoulder_is_blocked_a_lagging_or_loaded_wrist_is_not() -> None:
    ctx = SimpleNamespace(robot=RobotModel())
    times = np.array([0.0, 2.0])
    positions = np.array([np.zeros(7), np.full(7, 1.0)])
    look = arm_blocked(ctx, NAMES, times, positions, t0=10.0)  # type: ignore[arg-type]
    want = np.full(7, 0.5)  # halfway at t = 11 s
    assert look(_backend(11.0, want, np.zeros(7))) is None
    held = want.copy()
    held[0] -= 2 * BLOCKED_LAG
    # Behind but not pushing hard (slow servo): not blocked; pushing at its limit: blocked.
    assert look(_backend(11.0, held, np.full(7, 1.0))) is None
    why = look(_backend(11.0, held, np.array([30.0, 0, 0, 0, 0, 0, 0])))
    assert why is not None and "r_shoulder_pan_joint" in why
    # The wrist's small motors saturate on the swinging leaf: not watched.
    wrist = want.copy()
    wrist[6] -= 2 * BLOCKED_LAG
    assert look(_backend(11.0, wrist, np.array([0, 0, 0, 0, 0, 0, 10.0]))) is None


def test_the_path_to_the_front_keeps_clear_of_the_frame_not_of_the_leaf() -> None:
    import pinocchio as pin

    from dooropen.collision.obstacles import Obstacle
    from dooropen.opener.front_path import FRAME_CLEARANCES, _grown

    jamb = Obstacle("frame_jamb_left", "box", pin.SE3.Identity(), (0.03, 0.05, 1.0))
    leaf = Obstacle("door_leaf", "box", pin.SE3.Identity(), (0.02, 0.45, 1.0))
    c = FRAME_CLEARANCES[0]
    assert c >= 0.03  # beyond the frames' perception error and the arm's lag
    assert np.allclose(_grown(jamb, c).size, np.array(jamb.size) + c)
    assert _grown(leaf, c) is leaf  # the leaf may be pushed
    assert _grown(jamb, 0.0) is jamb


def test_the_base_waits_while_the_arm_could_meet_the_swept_jamb() -> None:
    import pinocchio as pin

    from dooropen.collision.obstacles import Obstacle
    from dooropen.opener.through import SWEEP, SWEEP_CLEARANCE, swept_frame

    # A jamb 0.1 m deep in a doorway-aligned frame 1 m ahead of the base, beside the doorway.
    jamb = Obstacle(
        "frame_jamb_left", "box", pin.SE3(np.eye(3), np.array([1.0, 0.48, 1.0])), (0.05, 0.03, 1.0)
    )
    swept = swept_frame(jamb)
    lo = swept.T_base.translation - np.array(swept.size)
    hi = swept.T_base.translation + np.array(swept.size)
    # It reaches back toward the robot by the whole sweep, not past the jamb's far face ...
    assert np.isclose(lo[0], 1.0 - 0.05 - SWEEP - SWEEP_CLEARANCE)
    assert np.isclose(hi[0], 1.0 + 0.05 + SWEEP_CLEARANCE)
    # ... and keeps the doorway's clear width free (only the clearance narrows it).
    assert np.isclose(lo[1], 0.48 - 0.03 - SWEEP_CLEARANCE)
    leaf = Obstacle("door_leaf", "box", pin.SE3.Identity(), (0.02, 0.45, 1.0))
    assert swept_frame(leaf) is leaf


def test_the_base_reach_from_rest_accelerates_then_cruises() -> None:
    from dooropen.opener.through import BASE_REACH_MARGIN, base_reach

    # thesis caps: 0.15 m/s, 1 m/s^2 -> at the cap after 0.15 s (11.25 mm)
    d = base_reach(np.array([-1.0, 0.0, 0.1, 0.15, 1.15]), 0.15, 1.0) / BASE_REACH_MARGIN
    assert np.allclose(d, [0.0, 0.0, 0.005, 0.01125, 0.01125 + 0.15])
    assert np.all(np.diff(base_reach(np.linspace(0, 3, 50), 0.5, 0.8)) > 0)


def test_the_front_goal_rolls_the_wrist_to_the_nearest_half_turn() -> None:
    import math

    from dooropen.opener.through import WRIST_ROLL, front_goal

    for roll, want in ((3.81, math.pi), (-0.2, 0.0), (5.0, 2 * math.pi), (-2.0, -math.pi)):
        goal = front_goal("left", roll)
        assert math.isclose(goal[WRIST_ROLL], want, abs_tol=1e-12)
        assert abs(goal[WRIST_ROLL] - roll) <= math.pi / 2 + 1e-12
    left, right = front_goal("left", 0.0), front_goal("right", 0.0)
    assert left[0] == -right[0] and np.array_equal(left[1:], right[1:])


def test_the_base_drives_on_only_once_the_arm_is_pushing_the_leaf() -> None:
    """A lever turned 1.2 rad is held with the wrist rolled, beside the latch-side jamb: the
    arm swings into the leaf late in its move to the front. With the base started as soon as
    the frame was clear, the fingertip met the leaf with the base's speed added (846 N at
    the wrist, a safety stop); it now waits until the arm pushes the leaf."""
    from dooropen import DoorSpec, open_door

    door = DoorSpec(hinge="right", handle_height=0.9, unlatch_angle=1.2)
    r = open_door(door, start=(-1.8, 0.3, 0.0), profile="thesis", hold_handle=False)
    assert r.status == "SUCCESS", r.reason
    assert r.max_frame_contact_N < 50.0
