"""Rerun recordings: written, read back, with the robot, door, frames, paths, forces and log."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import rerun as rr

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend, arm_joint_names
from dooropen.cli import main
from dooropen.detector import DetectorNoise, DoorDetector
from dooropen.frames import FrameTree
from dooropen.rerun_recording import RerunRecorder


def _read(path: Path) -> dict[str, tuple[set[str], int]]:
    """Entity path → (timelines, rows) of a recording file."""
    out: dict[str, tuple[set[str], int]] = {}
    for ch in rr.chunk.RrdReader(path).stream():
        tl, n = out.get(ch.entity_path, (set(), 0))
        out[ch.entity_path] = (tl | set(ch.timeline_names), n + ch.num_rows)
    return out


def test_recording_holds_robot_door_frames_paths_forces_and_log(tmp_path: Path) -> None:
    sim = MuJoCoBackend(DoorSpec(), start=(-1.6, 0.2, 0.0))
    tree = FrameTree()
    DoorDetector(sim, DoorSpec(), DetectorNoise(0.0, 0.0, 0)).detect(tree)
    path = tmp_path / "ep.rrd"
    rec = RerunRecorder(sim, tree, path, rate_hz=25.0)
    rec.watch_trajectories()
    sim.add_step_hook(after=rec)
    rec.on_state("approaching", sim.time)
    rec.on_progress("STARTING", "", sim.time)
    names = arm_joint_names("right")
    q0 = sim.joint_state().positions(names)
    sim.set_joint_trajectory(list(names), [0.0, 0.4], np.vstack([q0, q0 + 0.2]))
    sim.set_base_velocity(0.3, 0.0, 0.0)
    for _ in range(25):  # 0.5 s; the base command is renewed like a controller does
        sim.set_base_velocity(0.3, 0.0, 0.0)
        sim.step(10)
    rec.on_progress("FAILURE", "a test", sim.time)
    rec.on_result("FAILURE", "a test")
    rec.close()
    sim.close()
    ents = _read(path)
    for e in (
        "/world/bodies/base_footprint",
        "/world/bodies/r_shoulder_pan_link",
        "/world/bodies/door_leaf",
        "/world/bodies/door_handle",
        "/world/paths/base",
        "/world/paths/right_gripper",
        "/tf/doors",
        "/tf/handle_grip",
        "/joints/r_shoulder_pan_joint/planned",
        "/joints/r_shoulder_pan_joint/executed",
        "/forces/contact/frame",
        "/forces/wrist/right",
        "/log/states",
        "/log/progress",
        "/log/result",
    ):
        assert e in ents, (e, sorted(ents))
        assert "sim_time" in ents[e][0], e
    assert ents["/world/bodies/base_footprint"][1] >= 12  # one row per sample (0.5 s at 25 Hz)
    geoms = [e for e in ents if e.startswith("/world/bodies/base_link/geom_")]
    assert geoms and all(ents[g][0] == set() for g in geoms)  # shapes are static


def test_open_with_record_writes_the_recording(tmp_path: Path) -> None:
    path = tmp_path / "locked.rrd"
    code = main(["open", "--latch", "locked", "--profile", "fast", "--record", str(path)])
    assert code == 1 and path.exists()
    ents = _read(path)
    assert "/log/progress" in ents and "/log/result" in ents and "/world/bodies/base_link" in ents
