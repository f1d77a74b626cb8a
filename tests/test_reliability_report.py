"""The reliability benchmark itemises every failed soak episode so it can be replayed."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

import reliability

from dooropen.sweeps.spec import EpisodeSpec


def test_a_failed_soak_episode_is_listed_with_a_spec_that_replays_it() -> None:
    job = reliability.soak_jobs(3, 11)[2]
    rec = reliability._over_record(job, 12.5, "FAILURE", "grasping: nothing between the fingers")
    line = reliability._failed_line(rec)
    spec = EpisodeSpec.from_dict(job)
    assert line.startswith(f"- episode {spec.index}, {spec.door_spec().kind}: FAILURE grasping")
    assert "(12.5 N)" in line
    replay_json = line.split("`--replay '", 1)[1].rsplit("'`", 1)[0]
    assert EpisodeSpec.from_dict(json.loads(replay_json)) == spec


def test_the_soak_jobs_are_the_same_every_time_and_differ_by_seed() -> None:
    assert reliability.soak_jobs(5, 11) == reliability.soak_jobs(5, 11)
    assert reliability.soak_jobs(5, 11) != reliability.soak_jobs(5, 13)


def test_the_soaks_alternate_the_drive_profiles_over_the_same_doors(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    jobs = reliability.soak_jobs(40, 11)
    assert [j["profile"] for j in jobs[:4]] == ["fast", "thesis", "fast", "thesis"]
    # both profiles meet pull doors with odometry noise (the class all-`fast` soaks missed)
    pulls = {j["profile"] for j in jobs if j["door"].get("opening") == "pull"}
    odo = {j["profile"] for j in jobs if j["door"].get("opening") == "pull" and j["odometry_noise"]}
    assert pulls == odo == {"fast", "thesis"}
    # the profile draws nothing: every other field is what an all-`fast` soak draws
    monkeypatch.setattr(reliability, "SOAK_PROFILES", ("fast",))
    fast = reliability.soak_jobs(40, 11)
    assert [{**j, "profile": "fast"} for j in jobs] == fast


def test_the_wide_sampler_covers_the_valid_door_space_reproducibly() -> None:
    from dooropen import DoorSpec

    jobs = reliability.wide_jobs(200, 1)
    assert jobs == reliability.wide_jobs(200, 1) != reliability.wide_jobs(200, 2)
    specs = [EpisodeSpec.from_dict(j) for j in jobs]
    doors = [s.door_spec() for s in specs]  # every one valid
    for k, (lo, hi, _) in DoorSpec._RANGES.items():
        if k in ("closing_spring", "handle_max_angle", "wall_half_length"):
            continue
        levers = k == "handle_backset"  # (a knob's backset starts at KNOB_BACKSET)
        values = {getattr(d, k) for d in doors if not levers or d.handle_type == "lever"}
        assert min(values) == lo, k  # both ends drawn
        assert max(values) == hi, k
    assert all(
        d.handle_backset >= reliability.KNOB_BACKSET for d in doors if d.handle_type == "knob"
    )
    assert {d.opening for d in doors} == {"push", "pull"}
    assert {d.latch for d in doors} == {"latched", "unlatched"}
    assert {d.closing_spring for d in doors} == set(reliability.WIDE_CLOSERS)
    assert {s.profile for s in specs} == {"thesis", "fast"}
    for s in specs:
        x, y, yaw = s.start
        assert -2.5 <= x <= -1.0 and -1.0 <= y <= 1.0 and abs(yaw) <= 3.1416
        assert s.noise_pos <= 0.01 and s.noise_ang <= 0.02
