"""The held push door's start from the optimal pose: no pre-grasp stop when the arm is already
there, no settle between the turn and the hold (the hold's servo goes on from the turn's
last command)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from _at_door import context_at
from dooropen import DoorSpec, open_door
from dooropen.control import CartesianServo
from dooropen.kinematics import Configuration
from dooropen.opener import OpenerConfig, handle, turn


def _bent(ctx, dq: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    """The measured joints with the working arm's elbow bent by `dq` [rad]."""
    q = ctx.q_full()
    q[ctx.robot.joint_index(f"{ctx.side[0]}_elbow_flex_joint")] += dq
    return q


def test_a_servo_synced_to_another_command_goes_on_toward_it() -> None:
    ctx = context_at(DoorSpec())
    servo = CartesianServo(ctx.backend, ctx.robot, ctx.side)
    q = _bent(ctx, -0.05)
    servo.sync(q)
    assert np.allclose(servo.commanded_joints(), q)
    want = Configuration(ctx.robot, q).T_base_frame(ctx.tool).translation
    assert np.allclose(servo.commanded_pose().translation, want)
    servo.sync()  # the measured joints again
    assert np.allclose(servo.commanded_joints(), ctx.q_full())


def test_the_hold_takes_the_arm_over_from_the_turns_last_command_only_if_fresh() -> None:
    ctx = context_at(DoorSpec())
    servo = CartesianServo(ctx.backend, ctx.robot, ctx.side)
    measured = servo.measured_pose().translation
    q = _bent(ctx, -0.05)  # the arm 0.05 rad behind its command
    want = Configuration(ctx.robot, q).T_base_frame(ctx.tool).translation
    ctx.arm_command = (ctx.backend.time, q)
    T = turn.take_over(ctx, servo)
    assert ctx.arm_command is None  # consumed
    assert np.allclose(T.translation, want) and np.allclose(servo.commanded_joints(), q)
    # Left before the simulation stepped on: stale, the arm is taken where it is.
    ctx.arm_command = (ctx.backend.time, q)
    ctx.backend.step(1)
    assert np.allclose(turn.take_over(ctx, servo).translation, measured, atol=1e-4)
    # An arm farther than `TAKE_OVER` from the command: not that command.
    ctx.arm_command = (ctx.backend.time, _bent(ctx, -1.5 * turn.TAKE_OVER))
    assert np.allclose(turn.take_over(ctx, servo).translation, measured, atol=1e-4)
    assert np.allclose(servo.commanded_joints(), ctx.q_full())


def test_the_approach_sets_off_from_a_hand_near_the_pre_grasp(monkeypatch) -> None:
    ctx = context_at(DoorSpec())
    G = handle.grasp_pose(ctx, -ctx.config.pregrasp_distance)
    for off, near in ((0.01, True), (handle.PREGRASP_NEAR + 0.005, False)):
        T = pin.SE3(G.rotation, G.translation + np.array([0.0, off, 0.0]))
        monkeypatch.setattr(ctx, "tool_pose_measured", lambda T=T: T)
        ctx.flip = True
        assert handle.near_pregrasp(ctx) is near
        assert ctx.flip is False  # the upright pre-grasp
    # Turned too far about the fingers: not near either.
    T = pin.SE3(G.rotation @ pin.AngleAxis(0.1, np.array([1.0, 0, 0])).matrix(), G.translation)
    monkeypatch.setattr(ctx, "tool_pose_measured", lambda: T)
    assert handle.near_pregrasp(ctx) is False


def test_a_turn_ends_once_the_hand_has_caught_up_with_the_arc_if_asked() -> None:
    took = {}
    for caught_up in (None, turn.CAUGHT_UP):
        ctx = context_at(DoorSpec())
        ctx.backend.set_gripper(ctx.side, 0.08, 60.0)
        assert handle.pregrasp(ctx, 10.0) == "done"
        assert handle.grasp(ctx, ctx.backend.time + 14.0) == "done"
        t0 = ctx.backend.time
        assert handle.turn_handle(ctx, t0 + 6.0, caught_up=caught_up) == "done"
        took[caught_up] = ctx.backend.time - t0
        assert ctx.arm_command is not None and ctx.arm_command[0] == ctx.backend.time
    arc = 0.06 + OpenerConfig.for_profile("fast").contact_time  # the hand-over, the arc
    assert took[None] == pytest.approx(arc + turn.SETTLE, abs=0.04), took
    assert arc - 0.01 < took[turn.CAUGHT_UP] < took[None] - 0.03, took


def test_a_held_push_door_neither_stops_at_the_pre_grasp_nor_settles_after_the_turn() -> None:
    res = open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), profile="fast", hold_handle=True)
    assert res.status == "SUCCESS", res.reason
    assert res.strategy.startswith("push_hold") and res.latch_released
    assert res.max_frame_contact_N == 0.0
    dt = {s["name"]: s["t_end_s"] - s["t_start_s"] for s in res.states}
    assert dt["pregrasping"] == 0.0  # the prepared arm is at the pre-grasp
    # The hand-over (0.06 s) and the arc (`contact_time`, 0.7 s in `fast`), then only until
    # the hand is within `CAUGHT_UP` of the arc's end, not the whole `SETTLE`.
    assert dt["turning_handle"] < 0.06 + 0.7 + turn.SETTLE - 0.02, dt
    assert res.hand_on_handle_s > 0.3
