"""The judge's per-step fast paths give exactly what the plain definitions give, every step.

`MuJoCoTruth.handle_torque` reads the robot's net contact wrench on the lever that MuJoCo sums
inside `mj_step` (a `netforce` contact sensor); `judge_sample` reads the door and the base at
once. Both are checked against the plain per-contact loop and `GroundTruth.judge_sample` at
every physics step of a whole episode (grasp, turn and push included).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend
from dooropen.backend.base import GroundTruth
from dooropen.backend.mujoco_truth import MuJoCoTruth


def plain_handle_torque(truth: MuJoCoTruth) -> float:
    """The definition: Σ over robot↔lever contacts of (r × f + t) · axis (t: the contact's own
    torque, torsional friction), one contact at a time."""
    m, d = truth._m, truth._d
    axis = d.xaxis[truth._handle_jnt]
    anchor = d.xanchor[truth._handle_jnt]
    lever = m.body("door_handle").id
    f6 = np.zeros(6)
    tau = 0.0
    for i in range(d.ncon):
        c = d.contact[i]
        g1, g2 = int(c.geom1), int(c.geom2)
        on1 = m.geom_bodyid[g1] == lever and truth._robot_geom[g2]
        on2 = m.geom_bodyid[g2] == lever and truth._robot_geom[g1]
        if not (on1 or on2):
            continue
        mujoco.mj_contactForce(m, d, i, f6)
        R = c.frame.reshape(3, 3).T
        sign = -1.0 if on1 else 1.0  # on the lever
        f_world, t_world = sign * (R @ f6[:3]), sign * (R @ f6[3:])
        tau += float((np.cross(c.pos - anchor, f_world) + t_world) @ axis)
    return abs(tau)


def test_fast_paths_equal_the_definitions_every_step(monkeypatch: pytest.MonkeyPatch) -> None:
    import dooropen.episode as episode

    seen = {"steps": 0, "touching": 0}
    made: list[MuJoCoBackend] = []

    class Checked(MuJoCoBackend):
        def __init__(self, *a, **k) -> None:  # type: ignore[no-untyped-def]
            super().__init__(*a, **k)
            made.append(self)
            self.add_step_hook(after=check)

    def check(b: MuJoCoBackend) -> None:
        truth = b._truth
        want = plain_handle_torque(truth)
        assert truth.handle_torque() == pytest.approx(want, rel=1e-9, abs=1e-12)
        fast = truth.judge_sample()
        plain = GroundTruth.judge_sample(truth)
        assert fast[:6] == pytest.approx(plain[:6], abs=1e-12)
        assert fast[6] == pytest.approx(plain[6], rel=1e-12, abs=1e-15)
        assert fast[7] == plain[7]
        seen["steps"] += 1
        seen["touching"] += want > 0.0

    monkeypatch.setattr(episode, "MuJoCoBackend", Checked)
    res = episode.open_door(DoorSpec(), start=(-1.2, 0.3, 0.0), profile="fast")
    assert res.status == "SUCCESS", res.reason
    assert made and seen["steps"] > 1000
    assert seen["touching"] > 200  # the hand held the lever for many steps
    assert math.isfinite(res.max_handle_torque_Nm) and res.max_handle_torque_Nm > 0.1
