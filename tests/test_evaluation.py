"""The strict judge refuses every SUCCESS the ground truth does not confirm; the guard fires."""

from __future__ import annotations

import dataclasses

import pinocchio as pin
import pytest

from dooropen import DoorSpec, open_door
from dooropen.backend import Contact, DoorTruth, GroundTruth, MuJoCoBackend
from dooropen.detector import DoorDetector
from dooropen.evaluation import (
    BOLT_CLEAR_M,
    Evaluator,
    GroundTruthAccessError,
    TruthGuard,
)
from dooropen.frames import FrameTree
from dooropen.opener import DoorOpener, OpenerConfig


class ScriptedTruth(GroundTruth):
    """A ground truth whose values the test sets step by step."""

    def __init__(self) -> None:
        self.hinge = self.handle = self.bolt = 0.0
        self.pose = (-1.0, 0.0, 0.0)
        self.contacts: tuple[Contact, ...] = ()

    def door(self) -> DoorTruth:
        return DoorTruth(0.0, self.hinge, self.handle, self.bolt, self.bolt > BOLT_CLEAR_M)

    def base_pose(self) -> tuple[float, float, float]:
        return self.pose

    def base_velocity(self) -> tuple[float, float, float]:
        return (0.0, 0.0, 0.0)

    def T_world_odom(self) -> pin.SE3:
        return pin.SE3.Identity()

    def robot_contacts(self) -> tuple[Contact, ...]:
        return self.contacts

    def T_world_frame(self, body: str) -> pin.SE3:
        return pin.SE3.Identity()


DOOR = DoorSpec()


def _episode(bolt_at_unlatch: float, *, contacts=(), final_x: float = 0.7) -> Evaluator:
    """A scripted episode: turn the handle (bolt to `bolt_at_unlatch`), open, drive through."""
    gt, ev = ScriptedTruth(), Evaluator(DOOR)
    t = 0.0
    for k in range(20):  # the handle turns with the door closed
        gt.handle = DOOR.unlatch_angle * k / 19
        gt.bolt = bolt_at_unlatch * k / 19
        ev.observe(gt, t := t + 0.01)
    for k in range(50):  # the door opens, the base drives through
        gt.hinge = 1.5 * k / 49
        gt.pose = (-1.0 + (final_x + 1.0) * k / 49, 0.0, 0.0)
        gt.contacts = contacts if k == 25 else ()
        ev.observe(gt, t := t + 0.01)
    return ev


def test_an_honest_episode_passes() -> None:
    ev = _episode(BOLT_CLEAR_M - 0.001)
    v = ev.verdict(True, (0.7, 0.0, 0.0))
    assert v.success and v.reasons == () and v.latch_released
    assert v.t_bolt_cleared is not None and v.t_door_moved is not None
    assert v.t_bolt_cleared < v.t_door_moved


def test_a_drive_that_stops_short_is_refused() -> None:
    ev = _episode(BOLT_CLEAR_M - 0.001, final_x=0.3)
    v = ev.verdict(True, (0.3, 0.0, 0.0))
    assert not v.success and "0.30 m past the doorway" in v.reasons[0]


def test_the_bolt_still_in_the_strike_is_refused() -> None:
    # At 0.9 x the unlatch angle the bolt still overlaps the strike (the old test's threshold).
    g = DOOR.geometry
    bolt = -g.bolt_per_rad * (0.9 * DOOR.unlatch_angle - g.handle_play)
    assert BOLT_CLEAR_M < bolt < 0
    v = _episode(bolt).verdict(True, (0.7, 0.0, 0.0))
    assert not v.success and not v.latch_released
    assert "forced, not unlatched" in v.reasons[0]


def test_a_door_opened_before_the_bolt_cleared_is_refused() -> None:
    gt, ev = ScriptedTruth(), Evaluator(DOOR)
    gt.hinge = 0.3  # forced open first ...
    ev.observe(gt, 0.1)
    gt.bolt, gt.handle = BOLT_CLEAR_M - 0.002, DOOR.unlatch_angle  # ... the handle turned after
    ev.observe(gt, 0.2)
    v = ev.verdict(True, (0.7, 0.0, 0.0))
    assert not v.success and v.t_bolt_cleared is None and v.t_door_moved == 0.1


def test_contact_forces_are_summed_per_body_per_step() -> None:
    three = tuple(Contact(f"g{i}", "frame_jamb", "frame", 20.0, "base_link") for i in range(3))
    v = _episode(BOLT_CLEAR_M - 0.001, contacts=three).verdict(True, (0.7, 0.0, 0.0))
    assert not v.success and v.max_frame_contact_N == pytest.approx(60.0)
    assert v.max_frame_contact_body == "base_link" and "60 N" in v.reasons[0]
    spread = tuple(Contact(f"g{i}", "wall_a", "wall", 20.0, f"link{i}") for i in range(3))
    v = _episode(BOLT_CLEAR_M - 0.001, contacts=spread).verdict(True, (0.7, 0.0, 0.0))
    assert v.success and v.max_frame_contact_N == pytest.approx(20.0)
    leaf = (Contact("g", "door_leaf", "leaf", 500.0, "base_link"),)  # pushing the leaf is fine
    assert _episode(BOLT_CLEAR_M - 0.001, contacts=leaf).verdict(True, (0.7, 0.0, 0.0)).success


def test_the_machine_claims_success_after_stopping_short_and_the_judge_refuses() -> None:
    # The machine's goal is set 0.2 m past the hinge: it reports SUCCESS there.
    cfg = dataclasses.replace(OpenerConfig.for_profile("fast"), drive_past=0.2)
    res = open_door(DOOR, start=(-1.6, 0.0, 0.0), config=cfg)
    assert res.machine_status == "SUCCESS"
    assert res.status == "FAILURE" and "past the doorway (needs 0.5)" in res.reason


def test_a_door_forced_open_with_the_latch_engaged_is_refused() -> None:
    # No strike lip, and a description that asks for a turn too small to move the bolt: the
    # door swings open with the bolt out, the machine says SUCCESS, the judge refuses.
    def no_strike(spec) -> None:  # type: ignore[no-untyped-def]
        g = spec.geom("frame_strike")
        g.contype = g.conaffinity = 0

    sim = MuJoCoBackend(DOOR, start=(-1.6, 0.0, 0.0), customize=no_strike)
    tree = FrameTree()
    desc = DoorDetector(sim, DOOR, handle_rot_angle=0.05).detect(tree)
    ev = Evaluator(DOOR)
    sim.add_step_hook(after=ev)
    guard = TruthGuard()
    sim.guard_ground_truth(guard.view)
    with guard.armed():
        cfg = dataclasses.replace(OpenerConfig.for_profile("fast"), hold_handle=False)
        out = DoorOpener(sim, tree, cfg).run(desc)
    assert out.status.value == "SUCCESS"
    v = ev.verdict(True, sim.ground_truth.base_pose())
    assert not v.success and not v.latch_released
    assert any("bolt still in the strike" in r for r in v.reasons)
    assert guard.refused == 0


def test_the_guard_fires_when_a_hook_reads_the_truth_while_the_machine_runs() -> None:
    sim = MuJoCoBackend(DOOR, start=(-1.6, 0.0, 0.0))
    tree = FrameTree()
    desc = DoorDetector(sim, DOOR).detect(tree)  # perception reads it before the run: allowed
    guard = TruthGuard()
    sim.guard_ground_truth(guard.view)
    sim.add_step_hook(after=Evaluator(DOOR))  # the judge may read it every step

    def peek(b) -> None:  # type: ignore[no-untyped-def]
        b.ground_truth.door()  # a controller cheating

    sim.add_step_hook(after=peek)
    opener = DoorOpener(sim, tree, OpenerConfig.for_profile("fast"))
    with guard.armed(), pytest.raises(GroundTruthAccessError, match="test_evaluation read"):
        opener.run(desc)
    assert guard.refused == 1
    assert opener.progress.last is not None and "internal error" in opener.progress.last.reason
    sim.ground_truth.door()  # disarmed again: tests and plots may read


def test_the_guard_refuses_the_machines_own_modules() -> None:
    sim = MuJoCoBackend(DOOR)
    guard = TruthGuard()
    sim.guard_ground_truth(guard.view)
    code = compile("sim.ground_truth.base_pose()", "<opener>", "exec")
    with guard.armed():
        for module in ("dooropen.opener", "dooropen.driving", "dooropen.arm"):
            with pytest.raises(GroundTruthAccessError, match=module):
                exec(code, {"__name__": module, "sim": sim})
        exec(code, {"__name__": "dooropen.evaluation", "sim": sim})  # the judge
        exec(code, {"__name__": "dooropen.detector", "sim": sim})  # simulated perception
