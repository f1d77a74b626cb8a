"""`push_hold` readies the working arm at the pre-grasp as seen from the optimal pose."""

from __future__ import annotations

import numpy as np

from dooropen import DoorSpec, open_door
from dooropen.opener import handle, push_hold
from dooropen.opener.config import State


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
