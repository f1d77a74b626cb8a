"""`MuJoCoBackend.step` in C (`mujoco.rollout`) equals the same steps taken one at a time.

Without step hooks a call's steps run in one rollout and the judge's rows come from its state
and sensor rows; with a hook they run one by one with the hook around each. The physics and
what the judge sees must be the same to the bit, also when the robot pushes the wall between
two control periods (those calls are stepped again one by one) and while the hand holds the
lever (the handle torque and the hand's load from the frame sensors).
"""

from __future__ import annotations

import numpy as np

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend
from dooropen.backend.truth_samples import TruthSamples


def _run(hooked: bool, start: tuple[float, float, float], drive: tuple[float, float, float]):  # type: ignore[no-untyped-def]
    sim = MuJoCoBackend(DoorSpec(), start=start)
    rows: list[TruthSamples] = []
    sim.watch_truth(rows.append, hand_load=lambda: True)
    steps = [0]
    if hooked:
        sim.add_step_hook(after=lambda _b: steps.__setitem__(0, steps[0] + 1))
    names = [n for n in sim.joint_names if n.startswith("l_") and "gripper" not in n][:7]
    q0 = sim.joint_state().positions(names)
    sim.set_joint_trajectory(names, [0.3, 0.8], np.stack([q0 + 0.2, q0 - 0.1]))
    for _ in range(60):
        sim.set_base_velocity(*drive)
        sim.step(10)
    sim.step(3)  # a short call: a step at a time either way
    sim.flush_truth()
    return sim, rows, steps[0]


def _concat(rows: list[TruthSamples]) -> dict[str, np.ndarray]:
    return {
        "t": np.concatenate([r.t for r in rows]),
        "judge": np.concatenate([r.judge for r in rows]),
        "frame": np.concatenate([r.frame_peak for r in rows]),
        "body": np.array([b for r in rows for b in r.frame_body]),
        "torque": np.concatenate([r.handle_torque for r in rows]),
        "load": np.concatenate([r.hand_load for r in rows]),
    }


def test_rollout_steps_equal_steps_one_by_one_also_against_the_wall() -> None:
    # The base drives and turns into the wall beside the door while the arm moves.
    rolled, a, _ = _run(False, (-0.6, 1.0, 0.0), (0.3, 0.05, 0.3))
    single, b, hooked = _run(True, (-0.6, 1.0, 0.0), (0.3, 0.05, 0.3))
    assert hooked == 603  # the hook ran after every step
    np.testing.assert_array_equal(rolled.data.qpos, single.data.qpos)
    np.testing.assert_array_equal(rolled.data.qvel, single.data.qvel)
    ra, rb = _concat(a), _concat(b)
    assert len(ra["t"]) == 603
    assert ra["frame"].max() > 20.0  # the push is real (and seen)
    for key in ra:
        np.testing.assert_array_equal(ra[key], rb[key], err_msg=key)


def test_an_episode_in_rollouts_equals_it_stepped_one_by_one(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    # A whole episode (grasp, turn, push: the hand on the lever, its torque and the hand's
    # load from the frame sensors' rows; drive through) with no hook, and with a hook that
    # only counts (every step one by one): the same result to the bit.
    import dataclasses

    import dooropen.episode as episode

    calls = {"hooked": 0}

    class Hooked(MuJoCoBackend):
        def __init__(self, *a, **k) -> None:  # type: ignore[no-untyped-def]
            super().__init__(*a, **k)
            self.add_step_hook(after=lambda _b: calls.__setitem__("hooked", calls["hooked"] + 1))

    def run() -> dict:  # type: ignore[type-arg]
        res = episode.open_door(DoorSpec(), start=(-1.2, 0.3, 0.0), profile="fast")
        out = dataclasses.asdict(res)
        return {k: v for k, v in out.items() if "wall" not in k}

    plain = run()
    monkeypatch.setattr(episode, "MuJoCoBackend", Hooked)
    hooked = run()
    assert calls["hooked"] == round(plain["sim_time_s"] / 0.002)
    assert plain["status"] == "SUCCESS", plain["reason"]
    assert plain["max_handle_torque_Nm"] > 0.1 and plain["max_hand_force_N"] > 1.0
    assert plain == hooked


def test_a_hook_every_few_steps_runs_on_its_steps() -> None:
    sim = MuJoCoBackend(DoorSpec(), start=(-1.8, 0.3, 0.0))
    seen: list[int] = []
    steps = round(0.0 / sim.timestep)

    def hook(b: MuJoCoBackend) -> None:
        seen.append(round(b.time / b.timestep))

    sim.add_step_hook(after=hook, every=7)
    for n in (10, 3, 25, 1, 1, 40):
        sim.set_base_velocity(0.2, 0.0, 0.1)
        sim.step(n)
        steps += n
    assert seen == list(range(7, steps + 1, 7))
    sim.remove_step_hook(hook)
    sim.step(20)
    assert seen[-1] <= steps


def test_noisy_odometry_in_rollouts_equals_it_integrated_step_by_step() -> None:
    """Wheel odometry with its error model is integrated from the rollout's state rows (issue
    12): the same pose, velocity and slips to the bit as after each step, turning and driving."""
    from dooropen.backend import OdometryNoise

    def run(hooked: bool, noise: OdometryNoise | None):  # type: ignore[no-untyped-def]
        sim = MuJoCoBackend(DoorSpec(), start=(-2.0, 0.3, 0.0), odometry_noise=noise)
        if hooked:
            sim.add_step_hook(after=lambda _b: None)
        seen = []
        for k in range(80):
            sim.set_base_velocity(0.3, 0.1 * (k % 3 - 1), 0.4)
            sim.step(10)
            seen.append(sim.odometry())
        return sim, seen

    rolled, a = run(False, OdometryNoise(seed=5))
    single, b = run(True, OdometryNoise(seed=5))
    np.testing.assert_array_equal(rolled.data.qpos, single.data.qpos)
    assert a == b  # every reading: pose and velocity, bias and slip included
    _, exact = run(False, None)  # the same drive (the commands do not read odometry)
    assert abs(a[-1].x - exact[-1].x) + abs(a[-1].y - exact[-1].y) > 1e-3  # the noise is there
