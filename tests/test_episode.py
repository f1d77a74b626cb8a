"""End to end on MuJoCo: the PR2 opens push doors and drives through; failures fail."""

from __future__ import annotations

import json

import imageio.v3 as iio
import numpy as np
import pytest

from dooropen import DoorSpec, open_door
from dooropen.cli import main

STARTS = [(-1.8, 0.3, 0.0), (-2.2, -0.8, 1.2), (-1.2, 0.9, 3.0)]


@pytest.mark.parametrize("start", STARTS)
@pytest.mark.parametrize("hinge", ["right", "left"])
def test_push_door_success(hinge: str, start: tuple[float, float, float]) -> None:
    door = DoorSpec(hinge=hinge)  # type: ignore[arg-type]
    res = open_door(door, start=start, profile="fast")
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.latch_released and res.handle_angle_max_rad > door.unlatch_angle * 0.9
    assert res.max_frame_contact_N <= 50.0
    assert [p["status"] for p in res.progress] == ["STARTING", "SUCCESS"]
    assert res.max_base_speed_mps <= 0.5 * 1.01


def test_thesis_profile_keeps_the_thesis_caps() -> None:
    res = open_door(DoorSpec(), start=(-1.6, 0.2, 0.3), profile="thesis")
    assert res.status == "SUCCESS", res.reason
    # The thesis' caps limit what is commanded; the true speed adds the servo's tracking error.
    assert res.max_base_command_mps <= 0.15 + 1e-9
    assert res.max_base_command_yaw_radps <= 0.75 + 1e-9
    assert res.max_base_speed_mps <= 0.15 * 1.01
    assert res.max_base_yaw_rate_radps <= 0.75 * 1.01
    assert res.time_from_optimal_s is not None and res.time_from_optimal_s <= 20.0


def test_grasp_fails_when_the_handle_is_not_where_the_detector_says() -> None:
    # 20 cm off: beyond what the regrasps' search by touch covers (3 x 3 cm).
    res = open_door(
        DoorSpec(), start=(-1.8, 0.3, 0.0), profile="fast", handle_bias=(0.0, 0.0, 0.20)
    )
    assert res.status == "FAILURE"
    assert res.machine_status == "FAILURE"
    assert "grasp" in res.reason and res.retries == 3
    assert res.door_angle_max_rad < 0.05
    grasping = [s for s in res.states if s["name"] == "grasping"]
    assert len(grasping) == 4  # the first attempt and the three bounded regrasps


def test_locked_doors_report_failure_with_the_reason() -> None:
    for door in (DoorSpec(latch="locked"), DoorSpec(latch="locked", opening="pull")):
        res = open_door(door, profile="fast")
        assert res.status == "FAILURE" and "unsupported: locked door" in res.reason


def test_video_and_plot_are_written_and_not_blank(tmp_path) -> None:
    video, plot = tmp_path / "ep.mp4", tmp_path / "ep.png"
    res = open_door(
        DoorSpec(),
        start=(-1.5, 0.0, 0.0),
        profile="fast",
        video=video,
        video_fps=5,
        video_size=(240, 180),
        plot=plot,
    )
    assert res.status == "SUCCESS", res.reason
    frames = iio.imread(video, index=None)
    assert frames.shape[0] >= 20 and frames.shape[1:] == (180, 240, 3)
    assert frames.std() > 10 and not np.array_equal(frames[0], frames[-1])
    img = iio.imread(plot)
    assert img.shape[0] > 300 and img.std() > 10


def test_cli_json_has_the_keys(capsys) -> None:
    status = main(["open", "--json", "--profile", "fast", "--start=-1.6,0.0,0.0"])
    out = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    for key in (
        "status",
        "reason",
        "sim_time_s",
        "wall_time_s",
        "base_past_doorway_m",
        "door_angle_max_rad",
        "latch_released",
        "max_frame_contact_N",
        "max_base_speed_mps",
        "max_base_yaw_rate_radps",
        "states",
        "progress",
    ):
        assert key in out
    assert out["status"] == "SUCCESS" and status == 0
    assert {"name", "t_start_s", "t_end_s"} <= set(out["states"][0])


@pytest.mark.parametrize(
    "argv",
    [
        ["open", "--width", "-1"],
        ["open", "--hinge", "up"],
        ["open", "--start=1,2"],
        ["open", "--noise-pos=-0.1"],
    ],
)
def test_cli_bad_options_exit_2(argv: list[str], capsys) -> None:
    with pytest.raises(SystemExit) as exc:
        main(argv)
    assert exc.value.code == 2
    assert "error" in capsys.readouterr().err


def test_success_with_perception_and_odometry_noise() -> None:
    res = open_door(
        DoorSpec(hinge="left"),
        start=(-2.0, -0.4, 0.5),
        profile="fast",
        noise=(0.01, 0.02),
        odometry_noise=True,
        seed=3,
    )
    assert res.status == "SUCCESS", res.reason


def test_a_door_in_a_thick_wall_is_opened_with_the_wall_planned_for() -> None:
    """A 0.2 m wall (twice the default): the planning world takes the described thickness.

    With the default 0.1 m the right forearm hit the wall with about 100 N."""
    door = DoorSpec(wall_thickness=0.2, hinge="left")
    res = open_door(door, start=(-1.8, 0.3, 0.0), profile="fast")
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
