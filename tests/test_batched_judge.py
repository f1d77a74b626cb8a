"""The judge fed in batches (`Backend.watch_truth`) keeps exactly what a per-step hook keeps.

`MuJoCoBackend.step(n)` gathers the ground truth of its steps without Python per step and
hands it over in batches; the judge must still see every 2 ms step: a contact peak between two
control periods, the first step the bolt cleared, the trace.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend
from dooropen.evaluation import Evaluator, LoadMonitor
from dooropen.opener import State


def _judges(sim: MuJoCoBackend, door: DoorSpec) -> tuple[Evaluator, Evaluator, list[float]]:
    """A per-step judge (hook), a batched one (watch) and every step's frame peak."""
    per_step, batched = Evaluator(door), Evaluator(door)
    peaks: list[float] = []
    gt = sim.ground_truth

    def hook(b: MuJoCoBackend) -> None:
        per_step.observe(gt, b.time)
        peaks.append(gt.frame_contact_peak()[0])

    sim.add_step_hook(after=hook)
    sim.watch_truth(batched.observe_samples)
    return per_step, batched, peaks


def test_a_contact_peak_between_control_periods_is_caught() -> None:
    # The base bumps into the wall beside the door, commanded only every 10 steps (a control
    # period) as the machine does: the batched judge keeps the largest per-step push, also
    # when it falls between two periods, where a judge sampling periods would miss it.
    door = DoorSpec()
    sim = MuJoCoBackend(door, start=(-0.45, 1.0, 0.0))
    per_step, batched, peaks = _judges(sim, door)
    for _ in range(40):
        sim.set_base_velocity(0.3, 0.0, 0.0)
        sim.step(10)
    sim.flush_truth()
    f = np.array(peaks)
    assert f.max() > 50.0  # the push is real
    at_periods = f[9::10].max()  # what a judge reading once per control period would see
    assert at_periods < f.max()  # the peak falls between periods
    assert batched.max_frame == per_step.max_frame == f.max()
    assert batched.max_frame_body == per_step.max_frame_body == "base_link"
    assert dataclasses.asdict(batched.verdict(True, sim.ground_truth.base_pose())) == (
        dataclasses.asdict(per_step.verdict(True, sim.ground_truth.base_pose()))
    )
    assert dataclasses.asdict(batched.trace) == dataclasses.asdict(per_step.trace)
    assert batched.pose == per_step.pose and batched.n == per_step.n == 400


def test_an_episode_judged_in_batches_equals_the_per_step_judge(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    # A whole episode (grasp, turn, push, drive through): what the episode's batched judge and
    # load monitor report equals what per-step ones keep, to the bit.
    import dooropen.episode as episode

    ev, loads = Evaluator(DoorSpec()), LoadMonitor()
    batches: list[int] = []

    class Watched(MuJoCoBackend):
        def __init__(self, *a, **k) -> None:  # type: ignore[no-untyped-def]
            super().__init__(*a, **k)
            gt = self.ground_truth

            def hook(b: MuJoCoBackend) -> None:
                ev.observe(gt, b.time)
                loads.observe(gt)

            self.add_step_hook(after=hook)
            self.watch_truth(lambda s: batches.append(len(s)))

    def on_state(state: State, _t: float) -> None:  # as the episode's own monitor is told
        loads.active = state in (State.TURNING_HANDLE, State.PUSHING_DOOR)

    monkeypatch.setattr(episode, "MuJoCoBackend", Watched)
    res = episode.open_door(
        DoorSpec(), start=(-1.2, 0.3, 0.0), profile="fast", on_state=on_state, hold_handle=False
    )
    assert res.status == "SUCCESS", res.reason
    assert max(batches) > 10 and sum(batches) == ev.n  # batches of many steps, every step
    assert res.max_handle_torque_Nm == loads.max_handle_torque > 0.1
    assert res.max_hand_force_N == loads.max_hand_force > 1.0
    assert res.door_angle_max_rad == ev.max_door and res.handle_angle_max_rad == ev.max_handle
    assert res.max_base_speed_mps == ev.max_speed
    assert res.max_base_yaw_rate_radps == ev.max_yaw_rate
    assert res.time_to_past_s == ev.t_past and res.latch_released == ev.latch_released
    assert res.max_frame_contact_N == ev.max_frame
    assert res.max_leaf_contact_N == ev.max_leaf > 1.0  # the hand pushes the leaf open
    assert res.max_leaf_contact_part == ev.max_leaf_part != ""
    assert res.max_leaf_contact_t_s == ev.t_max_leaf
