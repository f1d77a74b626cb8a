"""The door-opening state machine: transitions, protocol, BAD_INFO, unsupported doors."""

from __future__ import annotations

import itertools
import math
import re

import numpy as np
import pytest

from dooropen import DoorDescription, DoorSpec, FrameTree, LatchState, ProgressStatus, PushPull
from dooropen.backend import MuJoCoBackend
from dooropen.detector import DoorDetector
from dooropen.opener import SEQUENCE, TERMINAL, TRANSITIONS, DoorOpener, OpenerConfig, State


def test_transition_table_reads_as_the_protocol() -> None:
    table = {
        (t, s if isinstance(s, State) else None): d
        for t, s, d in TRANSITIONS
        if isinstance(s, State)
    }
    assert table[("receive", State.IDLE)] is State.VALIDATING
    assert table[("invalid", State.VALIDATING)] is State.REJECTED
    assert table[("valid", State.VALIDATING)] is State.PREPARING
    for a, b in itertools.pairwise(SEQUENCE):
        assert table[("done", a)] is b
    assert table[("done", SEQUENCE[-1])] is State.SUCCEEDED
    fail = [t for t in TRANSITIONS if t[0] == "fail"]
    assert len(fail) == 1 and set(fail[0][1]) == set(SEQUENCE) and fail[0][2] is State.FAILED
    assert set(TERMINAL) == {State.SUCCEEDED, State.FAILED, State.REJECTED}


def _setup(door: DoorSpec, start=(-1.8, 0.3, 0.0)):
    sim = MuJoCoBackend(door, start=start)
    tree = FrameTree()
    desc = DoorDetector(sim, door).detect(tree)
    return sim, tree, desc


@pytest.mark.parametrize(
    ("changes", "expected"),
    [
        ({"width": float("nan")}, "width is NaN"),
        ({"height": -2.0}, "height must be > 0"),
        ({"latch_state": "OPEN"}, "latch_state must be one of"),
        ({"handle_rot_angle": 0.0}, "handle_rot_angle"),
    ],
)
def test_bad_info_moves_nothing(changes: dict, expected: str) -> None:
    sim, tree, desc = _setup(DoorSpec())
    fields = {**desc.to_dict(), **changes}
    bad = DoorDescription(
        width=fields["width"],
        height=fields["height"],
        latch_state=changes.get("latch_state", desc.latch_state),
        handle_rot_angle=fields["handle_rot_angle"],
        rot_dir=desc.rot_dir,
        push_pull=desc.push_pull,
    )
    ctrl0 = sim.data.ctrl.copy()
    qpos0 = sim.data.qpos.copy()
    res = DoorOpener(sim, tree).run(bad)
    assert res.status is ProgressStatus.BAD_INFO
    assert [p.status for p in res.progress] == [ProgressStatus.BAD_INFO]
    assert expected in res.reason
    assert sim.commands_sent == 0
    assert np.array_equal(sim.data.ctrl, ctrl0) and np.array_equal(sim.data.qpos, qpos0)
    assert sim.time == 0.0


def test_bad_info_when_the_frames_are_missing() -> None:
    sim = MuJoCoBackend(DoorSpec())
    res = DoorOpener(sim, FrameTree()).run(DoorSpec().description())
    assert res.status is ProgressStatus.BAD_INFO
    assert "frame 'handle_grip' is not in the frame tree" in res.reason
    assert sim.commands_sent == 0


@pytest.mark.parametrize(
    ("door", "what"),
    [
        (DoorSpec(latch="locked"), "unsupported: locked door"),
        (DoorSpec(latch="locked", opening="pull"), "unsupported: locked door"),
        (
            DoorSpec(opening="pull", max_open_angle=1.5),
            "unsupported: a pull door that stops at 86° (max_open_angle 1.50 rad): the base"
            " passes a 0.90 m doorway's leaf from 89° (1.55 rad) on",
        ),
    ],
)
def test_unsupported_doors_fail_before_moving(door: DoorSpec, what: str) -> None:
    sim, tree, desc = _setup(door)
    res = DoorOpener(sim, tree).run(desc)
    assert [p.status for p in res.progress] == [ProgressStatus.STARTING, ProgressStatus.FAILURE]
    assert res.status is ProgressStatus.FAILURE
    assert what in res.reason and res.failed_state == "preparing"
    assert sim.commands_sent == 0


def test_a_machine_runs_once() -> None:
    sim, tree, desc = _setup(DoorSpec())
    bad = DoorDescription(float("nan"), 2.0, LatchState.LATCHED, 0.6, desc.rot_dir, PushPull.PUSH)
    op = DoorOpener(sim, tree)
    op.run(bad)
    with pytest.raises(Exception, match="already ran"):
        op.run(desc)


def test_profiles() -> None:
    assert OpenerConfig.for_profile("thesis").drive.max_lin == pytest.approx(0.15)
    assert OpenerConfig.for_profile("fast").drive.max_lin == pytest.approx(0.5)
    with pytest.raises(Exception, match="available"):
        OpenerConfig.for_profile("turbo")
    assert all(math.isfinite(v) for v in OpenerConfig().deadlines.values())


def test_the_documented_diagram_is_the_transition_table() -> None:
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "scripts" / "draw_state_machine.py"
    assert subprocess.run([sys.executable, str(script), "--check"], check=False).returncode == 0


def test_the_machine_holds_exclusive_control_while_it_runs() -> None:
    from dooropen import BackendError

    sim, tree, desc = _setup(DoorSpec(latch="locked"))
    seen = []

    def on_progress(p) -> None:  # type: ignore[no-untyped-def]
        if p.status is ProgressStatus.STARTING:
            with pytest.raises(BackendError, match="controlled by 'DoorOpener"):
                sim.claim("someone else")
            seen.append(sim.owner)

    res = DoorOpener(sim, tree, on_progress=on_progress).run(desc)
    assert res.status is ProgressStatus.FAILURE and seen and seen[0].startswith("DoorOpener")
    assert sim.owner is None
    sim.claim("someone else")  # free again after the end


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        ({"reach": -0.1}, "reach must be a finite number > 0"),
        ({"arm_speed": 1.5}, "arm_speed must be in (0, 1]"),
        ({"max_retries": 100}, "max_retries must be an int in [0, 5]"),
        ({"deadlines": {State.PREPARING: 1.0}}, "deadlines missing for"),
    ],
)
def test_bad_configuration_is_rejected(changes: dict, message: str) -> None:
    from dooropen import InvalidSpecError

    with pytest.raises(InvalidSpecError, match=re.escape(message)):
        OpenerConfig(**changes)


def test_through_problem_needs_the_distance_inside_the_corridor() -> None:
    from dooropen.opener.through import through_problem

    cfg = OpenerConfig()
    assert through_problem(0.55, 0.0, 0.45, cfg) is None  # past, short of the 0.62 m aim
    assert through_problem(0.9, 0.2, 0.45, cfg) is None  # further and off-centre: still fine
    assert "short" in (through_problem(0.45, 0.0, 0.45, cfg) or "")
    assert "centre line" in (through_problem(0.7, 0.3, 0.45, cfg) or "")


@pytest.mark.parametrize(("x0", "ok"), [(0.62, True), (0.45, False)])
def test_driving_through_ends_well_when_past_by_the_required_distance(x0: float, ok: bool) -> None:
    """The base stops (its deadline) short of the drive goal: past enough is done, not at an
    exact point; too short fails with the distance."""
    from dooropen import RobotModel
    from dooropen.opener.config import CheckError
    from dooropen.opener.context import OpenerContext
    from dooropen.opener.through import drive_through

    door = DoorSpec()
    sim, tree, desc = _setup(door, start=(x0, 0.0, 0.0))
    cfg = OpenerConfig(drive_past=2.5)  # far beyond: the drive cannot reach it in 0.3 s
    ctx = OpenerContext(sim, tree, cfg, RobotModel())
    ctx.desc = desc
    if ok:
        assert drive_through(ctx, sim.time + 0.3) == "done"
    else:
        with pytest.raises(CheckError, match=re.escape("short of 0.50 m past")):
            drive_through(ctx, sim.time + 0.3)
    assert sim.ground_truth.base_pose()[0] > x0  # it did drive
