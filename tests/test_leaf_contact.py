"""The judge measures how hard the robot presses on or strikes the door's leaf, per robot part
and every physics step (`MuJoCoTruth.leaf_contact_peak`, `EpisodeResult.max_leaf_contact_N`).
"""

from __future__ import annotations

import mujoco
import numpy as np

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend
from dooropen.backend.scene import LEAF_BODY, LEAF_PARTS, LEAF_SENSORS
from dooropen.evaluation import Evaluator

#: The base from 0.25 m before the closed, latched leaf at the doorway's centre, driving on.
START = (-0.6, 0.0, 0.0)


def _part_of(m: mujoco.MjModel) -> dict[int, str]:
    """Each robot body that can collide -> the `LEAF_PARTS` part it belongs to, by the
    kinematic tree (the plain definition: a body's own geoms, an arm cut at elbow and wrist)."""

    def chain(b: int) -> list[str]:
        out = []
        while b:
            out.append(m.body(b).name)
            b = int(m.body_parentid[b])
        return out

    parts: dict[int, str] = {}
    for g in range(m.ngeom):
        b = int(m.geom_bodyid[g])
        names = chain(b)
        if "base_footprint" not in names or not (m.geom_contype[g] or m.geom_conaffinity[g]):
            continue
        name = names[0]
        for s in "lr":
            if f"{s}_wrist_flex_link" in names:
                parts[b] = f"{s}_hand"
            elif f"{s}_elbow_flex_link" in names:
                parts[b] = f"{s}_forearm"
            elif f"{s}_shoulder_pan_link" in names:
                parts[b] = f"{s}_upper_arm"
        if b not in parts:
            parts[b] = {"base_link": "base", "torso_lift_link": "torso"}[name]
    return parts


def _plain_peak(m: mujoco.MjModel, d: mujoco.MjData, parts: dict[int, str]) -> tuple[float, str]:
    """The largest |net force| of one part's contacts with the leaf's own geoms, from
    `mj_contactForce` contact by contact (the definition)."""
    leaf = m.body(LEAF_BODY).id
    f6 = np.zeros(6)
    per: dict[str, np.ndarray] = {}
    for i in range(d.ncon):
        c = d.contact[i]
        b1, b2 = int(m.geom_bodyid[c.geom1]), int(m.geom_bodyid[c.geom2])
        if b2 == leaf and b1 in parts:
            robot, sign = b1, 1.0
        elif b1 == leaf and b2 in parts:
            robot, sign = b2, -1.0
        else:
            continue
        mujoco.mj_contactForce(m, d, i, f6)
        world = c.frame.reshape(3, 3).T @ f6[:3]  # the contact frame's rows are its axes
        per[parts[robot]] = per.get(parts[robot], np.zeros(3)) + sign * world
    best, name = 0.0, ""
    for p, f in per.items():
        if float(np.linalg.norm(f)) > best:
            best, name = float(np.linalg.norm(f)), p
    return best, name


def test_the_parts_cover_every_robot_body_that_can_collide_once() -> None:
    # The sensors' sums, added and taken away as `LEAF_PARTS` says, count each robot body
    # that can collide in exactly one part, the one the kinematic tree puts it in.
    sim = MuJoCoBackend(DoorSpec(), start=START)
    m = sim.model
    truth = sim._truth
    names = list(LEAF_SENSORS)

    def sensor_sees(sensor: str, body: int) -> bool:
        match, root = LEAF_SENSORS[sensor]
        r = m.body(root).id
        if match == mujoco.mjtObj.mjOBJ_BODY:
            return body == r
        while body and body != r:
            body = int(m.body_parentid[body])
        return body == r

    parts = _part_of(m)
    assert len(parts) == 28
    for body, part in parts.items():
        seen = np.array([sensor_sees(s, body) for s in names], float)
        counted = truth._leaf_mix @ seen
        assert counted.tolist() == [1.0 if p == part else 0.0 for p in LEAF_PARTS], m.body(
            body
        ).name


def test_the_base_driven_into_the_closed_leaf_reads_its_push_every_step() -> None:
    # The base drives into the closed, latched leaf: every step, the backend's reading (the
    # contact sensors' sums) equals the plain sum of the contacts' forces, and it is large.
    door = DoorSpec()
    sim = MuJoCoBackend(door, start=START)
    m, d = sim.model, sim.data
    parts = _part_of(m)
    gt = sim.ground_truth
    peaks: list[tuple[float, str]] = []
    plain: list[tuple[float, str]] = []

    def hook(_b: MuJoCoBackend) -> None:
        peaks.append(gt.leaf_contact_peak())
        plain.append(_plain_peak(m, d, parts))

    sim.add_step_hook(after=hook)
    for _ in range(60):
        sim.set_base_velocity(0.3, 0.0, 0.0)
        sim.step(10)
    f = np.array([p[0] for p in peaks])
    g = np.array([p[0] for p in plain])
    assert f.max() > 100.0  # the base pushes the latched leaf hard
    np.testing.assert_allclose(f, g, rtol=1e-9, atol=1e-9)
    touching = f > 1.0
    assert touching.sum() > 50
    assert {p[1] for p, t in zip(peaks, touching, strict=True) if t} == {"base"}
    assert {p[1] for p, t in zip(peaks, touching, strict=True) if not t and p[0] == 0} <= {""}
    assert gt.frame_contact_peak()[0] == 0.0  # the leaf, not the frame


def _drive_into_leaf(per_step: bool) -> Evaluator:
    """The base driven into the leaf, judged per step (a hook: single steps) or in batches
    (`watch_truth`: the steps rolled out in C, the rows read at once)."""
    door = DoorSpec()
    sim = MuJoCoBackend(door, start=START)
    ev = Evaluator(door)
    if per_step:
        gt = sim.ground_truth
        sim.add_step_hook(after=lambda b: ev.observe(gt, b.time))
    else:
        sim.watch_truth(ev.observe_samples)
    for _ in range(60):
        sim.set_base_velocity(0.3, 0.0, 0.0)
        sim.step(10)
    sim.flush_truth()
    return ev


def test_the_batched_judge_keeps_the_per_step_leaf_peak() -> None:
    # Rolled out in C with no Python per step, the judge still keeps every step's peak: the
    # same largest force, part and time as a judge reading every step.
    per_step, batched = _drive_into_leaf(True), _drive_into_leaf(False)
    assert per_step.max_leaf > 100.0 and per_step.max_leaf_part == "base"
    assert batched.max_leaf == per_step.max_leaf
    assert batched.max_leaf_part == per_step.max_leaf_part
    assert batched.t_max_leaf == per_step.t_max_leaf is not None
    v = batched.verdict(False, (-0.5, 0.0, 0.0))
    assert (v.max_leaf_contact_N, v.max_leaf_contact_part) == (batched.max_leaf, "base")
    assert v.max_frame_contact_N == 0.0


def test_no_leaf_contact_reads_zero() -> None:
    # Standing well before the door, nothing touches the leaf: 0 N, no part, no time.
    door = DoorSpec()
    sim = MuJoCoBackend(door, start=(-1.5, 0.0, 0.0))
    ev = Evaluator(door)
    sim.watch_truth(ev.observe_samples)
    sim.step(200)
    sim.flush_truth()
    assert (ev.max_leaf, ev.max_leaf_part, ev.t_max_leaf) == (0.0, "", None)
    assert sim.ground_truth.leaf_contact_peak() == (0.0, "")
