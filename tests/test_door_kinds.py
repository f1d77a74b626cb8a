"""End to end, one episode per kind of door beyond the thesis' latched push door with a lever:
each SUCCESS with the strict (ground-truth) checks."""

from __future__ import annotations

import json

from dooropen import DoorSpec, open_door
from dooropen.backend.scene import LEAF_PARTS
from dooropen.cli import main
from dooropen.episode import EpisodeResult


def _strict(res: EpisodeResult, door: DoorSpec) -> None:
    assert res.status == "SUCCESS", res.reason
    assert res.machine_status == "SUCCESS"
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.latch_released
    assert res.max_frame_contact_N <= 50.0
    assert [p["status"] for p in res.progress] == ["STARTING", "SUCCESS"]


def test_ajar_push_door() -> None:
    door = DoorSpec(hinge="left", latch="unlatched", width=0.85)
    res = open_door(door, start=(-2.0, -0.4, 0.6), profile="fast")
    _strict(res, door)
    names = [s["name"] for s in res.states]
    assert names[-2:] == ["arm_forward", "driving_through"] and "turning_handle" not in names
    assert res.handle_angle_max_rad < 0.05  # nobody touched the handle


def test_spring_closing_push_door_from_the_cli(capsys) -> None:
    status = main(["open", "--closer", "5", "--profile", "fast", "--json"])
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert status == 0 and out["status"] == "SUCCESS", out["reason"]
    assert out["door_kind"] == "push/right/lever/latched/closer5"
    assert out["strategy"] == "push_hold"  # the default: the hand kept on the lever
    assert out["base_past_doorway_m"] >= 0.5 and out["inside_corridor"]
    assert out["latch_released"] and out["max_frame_contact_N"] <= 50.0
    assert out["door_angle_max_rad"] > 1.0  # held open against the closer while passing
    # How hard the robot pushed or struck the leaf is reported: by a robot part, while it
    # moved the door (the hand pushes the leaf open: more than a graze).
    assert out["max_leaf_contact_N"] > 5.0
    assert out["max_leaf_contact_part"] in LEAF_PARTS
    t_moved = next(s["t_start_s"] for s in out["states"] if s["name"] == "driving_holding")
    assert t_moved <= out["max_leaf_contact_t_s"] <= out["sim_time_s"]


def test_knob_door_from_the_cli(capsys) -> None:
    argv = ["open", "--handle", "knob", "--handle-backset", "0.08", "--hinge", "left"]
    status = main([*argv, "--profile", "fast", "--json", "--start=-1.6,0.2,0.3"])
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert status == 0 and out["status"] == "SUCCESS", out["reason"]
    assert out["door_kind"] == "push/left/knob/latched"
    # Unlatched by the wrist roll: the knob turned past its unlatch angle before the door moved.
    assert out["latch_released"] and out["handle_angle_max_rad"] > DoorSpec().unlatch_angle
    assert out["base_past_doorway_m"] >= 0.5 and out["inside_corridor"]
    assert out["max_frame_contact_N"] <= 50.0


def test_door_snapshots_are_reproduced() -> None:
    import subprocess
    import sys
    from pathlib import Path

    script = Path(__file__).resolve().parents[1] / "scripts" / "build_door_mjcf.py"
    assert subprocess.run([sys.executable, str(script), "--check"], check=False).returncode == 0


def test_push_door_with_the_hand_kept_on_the_handle(capsys) -> None:
    argv = ["open", "--push", "hold", "--profile", "fast", "--json", "--start=-1.3,0.0,0.0"]
    status = main(argv)
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert status == 0 and out["status"] == "SUCCESS", out["reason"]
    assert out["strategy"] == "push_hold"
    assert out["latch_released"] and out["max_frame_contact_N"] <= 50.0
    assert out["base_past_doorway_m"] >= 0.5 and out["inside_corridor"]
    names = [s["name"] for s in out["states"]]
    assert "driving_holding" in names and "pushing_door" not in names
    # The base drove while the hand held the handle (the door open further than the thesis'
    # short push before letting go).
    assert out["hand_on_handle_s"] > 0.5


def test_push_door_closed_behind(capsys) -> None:
    argv = ["open", "--close-behind", "--profile", "fast", "--json", "--start=-1.3,0.0,0.0"]
    status = main([*argv, "--push", "release"])  # the thesis' sequence, still selectable
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert status == 0 and out["status"] == "SUCCESS", out["reason"]
    assert out["strategy"] == "push_lever+close"
    assert out["latch_released"] and out["max_frame_contact_N"] <= 50.0
    assert out["door_angle_max_rad"] > 1.4  # it was wide open to pass ...
    assert out["closed_behind"] is True  # ... and ended shut with the bolt in the strike
    assert out["closing_behind_s"] < 25.0


def test_ajar_push_door_closed_behind(capsys) -> None:
    # The bolt of an `unlatched` door is held back: closed behind means shut (it cannot latch).
    argv = ["open", "--latch", "unlatched", "--close-behind", "--profile", "fast", "--json"]
    status = main([*argv, "--start=-1.3,0.0,0.0", "--width", "1.1"])
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert status == 0 and out["status"] == "SUCCESS", out["reason"]
    assert out["strategy"] == "push_ajar+close"
    assert out["door_angle_max_rad"] > 1.4 and out["closed_behind"] is True
