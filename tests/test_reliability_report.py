"""The reliability benchmark itemises every failed soak episode so it can be replayed."""

from __future__ import annotations

import json
import sys
from pathlib import Path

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
