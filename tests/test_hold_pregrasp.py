"""`push_hold` readies the working arm at the pre-grasp as seen from the optimal pose."""

from __future__ import annotations

import numpy as np

from dooropen import DoorSpec, open_door
from dooropen.opener import approach, handle, push_hold
from dooropen.opener.config import State
from dooropen.planning import Trajectory


def test_the_arm_is_at_the_pre_grasp_when_the_base_reaches_the_optimal_pose(monkeypatch) -> None:
    seen: list[float] = []

    def pregrasp(ctx, deadline: float) -> str:  # type: ignore[no-untyped-def]
        want = handle.grasp_pose(ctx, -ctx.config.pregrasp_distance).translation
        seen.append(float(np.linalg.norm(ctx.tool_pose_measured().translation - want)))
        return handle.pregrasp(ctx, deadline)

    monkeypatch.setitem(push_hold.PUSH_HOLD.steps, State.PREGRASPING, pregrasp)
    res = open_door(
        DoorSpec(width=1.0, handle_height=1.05),
        start=(-1.7, 0.3, 0.3),
        profile="fast",
        noise=(0.01, 0.02),
        seed=3,
        hold_handle=True,
    )
    assert res.status == "SUCCESS", res.reason
    # Only what the last looks moved the handle (the fixed ready pose is ~10 cm off).
    assert seen and seen[0] < 0.03, seen


def test_the_base_passes_the_staging_pose_while_the_arm_still_comes_to_the_pre_grasp(
    monkeypatch,
) -> None:
    seen: dict[str, float] = {}

    def pregrasp(ctx, deadline: float) -> str:  # type: ignore[no-untyped-def]
        seen["clear"], seen["ready"] = ctx.arm_clear_time, ctx.arm_goal_time
        # `within_final_reach`: from after the last sample reaching farther than the end.
        names = ctx.robot.groups[ctx.group]
        q = ctx.q_full()[ctx.robot.group_indices(ctx.group)]
        far = np.array([0.0, 0.0, 0.0, -0.05, 0.0, -0.05, 0.0])  # stretched out in front
        mid = 0.5 * (q + far)

        def traj(*rows: np.ndarray) -> Trajectory:
            p = np.array(rows)
            return Trajectory(names, np.arange(len(rows), dtype=float), p, np.zeros_like(p))

        seen["out_and_back"] = approach.within_final_reach(ctx, traj(q, far, q))
        seen["coming_in"] = approach.within_final_reach(ctx, traj(far, mid, q))
        seen["still"] = approach.within_final_reach(ctx, traj(q, q, q))
        return handle.pregrasp(ctx, deadline)

    monkeypatch.setitem(push_hold.PUSH_HOLD.steps, State.PREGRASPING, pregrasp)
    res = open_door(DoorSpec(), start=(-1.8, 0.3, 0.0), profile="fast", hold_handle=True)
    assert res.status == "SUCCESS", res.reason
    assert res.max_frame_contact_N == 0.0
    # The base was let through the staging pose before the arm's motions ended.
    assert seen["clear"] < seen["ready"] - 0.3, seen
    assert (seen["out_and_back"], seen["coming_in"], seen["still"]) == (2.0, 2.0, 0.0), seen
