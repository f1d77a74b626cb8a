"""The judge's per-step wall/frame peak, gated by MuJoCo's contact sensors, is the exact sum."""

from __future__ import annotations

import numpy as np

from dooropen import DoorSpec
from dooropen.backend import GroundTruth, MuJoCoBackend
from dooropen.evaluation import MAX_FRAME_CONTACT_N, Evaluator


def _python_sum(gt: GroundTruth) -> tuple[float, str]:
    """The per-body sum as the judge computed it before the sensors: every contact listed."""
    per_body: dict[str, float] = {}
    for c in gt.robot_contacts():
        if c.kind in ("wall", "frame"):
            per_body[c.robot_body] = per_body.get(c.robot_body, 0.0) + c.force
    return max(((f, b) for b, f in per_body.items()), default=(0.0, ""))


def test_the_sensor_gated_peak_equals_the_python_sum_while_the_base_pushes_the_wall() -> None:
    # The base drives into the wall beside the door and keeps pushing: every step, the judge's
    # peak (skipped while MuJoCo counts no robot contact with the wall/frame) equals the full
    # Python sum over the listed contacts, and the evaluator keeps the largest.
    door = DoorSpec()
    sim = MuJoCoBackend(door, start=(-0.45, 1.0, 0.0))
    gt = sim.ground_truth
    ev = Evaluator(door)
    sim.add_step_hook(after=ev)
    touching, slow_max = 0, (0.0, "")
    for _ in range(300):
        sim.set_base_velocity(0.3, 0.0, 0.0)
        sim.step(1)
        slow = _python_sum(gt)
        f, body = gt.frame_contact_peak()
        assert f == slow[0] and (body == slow[1] or f == 0.0)
        touching += f > 0.0
        slow_max = max(slow_max, slow)
    assert touching > 100  # the push lasts: the test sees the gated path, not only zeros
    assert slow_max[0] > MAX_FRAME_CONTACT_N and slow_max[1] == "base_link"
    v = ev.verdict(True, gt.base_pose())
    assert (v.max_frame_contact_N, v.max_frame_contact_body) == slow_max
    assert not v.success and any("hit the wall/frame" in r for r in v.reasons)


def test_every_robot_geom_is_under_the_sensors_root() -> None:
    # The gate counts contacts of base_footprint's subtree: a robot geom outside it would
    # touch the wall unseen.
    sim = MuJoCoBackend(DoorSpec())
    m = sim.model
    root = m.body("base_footprint").id
    for g in np.flatnonzero(m.geom_contype == 2):  # the robot's collision geoms (scene.py)
        b = int(m.geom_bodyid[g])
        while b not in (0, root):
            b = int(m.body_parentid[b])
        assert b == root, m.geom(int(g)).name
    names = [m.sensor(i).name for i in range(m.nsensor)]
    geoms = [m.geom(i).name for i in range(m.ngeom)]
    walls = [g for g in geoms if g.startswith(("wall_", "frame_"))]
    assert sorted(n for n in names if n.startswith("judge_touch_")) == sorted(
        "judge_touch_" + w for w in walls
    )
