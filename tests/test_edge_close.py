"""End to end: pull doors of the soaks whose edge hand struck the leaf, now opened (strict).

In `pull_spring` the edge hand closes on the leaf's latch edge while the other hand still
holds the handle, so the leaf cannot give way. The fingers closed at once with the full
squeeze (60 N), and with the frames' error (found while the detector never saw a pull door's
marker after the first look, so the frames drifted with odometry; fixed in the twentieth
session) one finger struck the leaf first:

* one-process soak (`soak_jobs(200, 11)`) episode 170: the fingertips 10 mm past the edge and
  the leaf 18 mm off-centre across them; the nearer fingertip swept onto the edge's corner,
  1288 N on the left wrist (`SafetyStopError`);
* fresh-process soak (`soak_jobs(200, 13)`) episode 37: the leaf 17 mm off-centre; the near
  pad met its face, the tendon drove the free finger into the other face, 676 N.

Now the hand placed by the frames alone first closes with `pull.CLOSE_GENTLY` (15 N) and
squeezes once the fingers have stopped (`pull._close_gently`): the wrist reads at most some
130 N while they close, and the edge is taken by feel.
"""

from __future__ import annotations

import math
from typing import Any

import pytest

from dooropen import open_door
from dooropen.faults import MarkerOccluded
from dooropen.opener import pull
from dooropen.sweeps.spec import EpisodeSpec

SPECS: dict[str, dict[str, Any]] = {
    "soak-170": {
        "index": 170,
        "door": {
            "width": 0.9598986700328025,
            "opening": "pull",
            "handle_height": 1.0796698441329726,
            "unlatch_angle": 1.1492568253564501,
            "latch": "unlatched",
        },
        "start": [-1.8447815493093531, -0.1539901841276855, 1.0342436521196596],
        "profile": "fast",
        "noise_pos": 0.008888010385239125,
        "noise_ang": 0.006999563294037197,
        "odometry_noise": True,
        "seed": 170,
    },
    "fresh-37": {
        "index": 37,
        "door": {
            "width": 0.9519925981122718,
            "hinge": "left",
            "opening": "pull",
            "handle_height": 0.9571474690574653,
            "unlatch_angle": 1.092828540871479,
            "closing_spring": 5.0,
        },
        "start": [-2.279693743794911, 0.22708813471997458, 2.240434567083132],
        "profile": "fast",
        "noise_pos": 0.001126354678109145,
        "noise_ang": 0.0005764193558661158,
        "odometry_noise": True,
        "seed": 37,
    },
}


@pytest.mark.parametrize("name", sorted(SPECS))
def test_the_edge_hand_closes_on_the_leaf_without_striking_it(
    name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    peaks: list[float] = []
    close = pull._close_gently

    def watched(ctx: Any, deadline: float) -> Any:
        b = ctx.backend
        peak = 0.0
        step = b.step

        def stepping(n: int = 1) -> None:
            nonlocal peak
            step(n)
            peak = max(peak, math.hypot(*b.wrist_wrench(ctx.side).force.tolist()))

        monkeypatch.setattr(b, "step", stepping)
        try:
            return close(ctx, deadline)
        finally:
            monkeypatch.setattr(b, "step", step)
            peaks.append(peak)

    monkeypatch.setattr(pull, "_close_gently", watched)
    res = open_door(
        **EpisodeSpec.from_dict(SPECS[name]).open_door_kwargs(), inject=MarkerOccluded()
    )
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    assert res.door_angle_max_rad > 1.2
    assert peaks and max(peaks) < 200.0, peaks  # 676-1288 N closed with the full squeeze
