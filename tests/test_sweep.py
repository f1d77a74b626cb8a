"""Sweeps: the sampler, the options, and a 4-episode sweep on the pool and on Ray."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import imageio.v3 as iio
import pytest

from dooropen import InvalidSpecError, SweepSpec, sweep
from dooropen.cli import main
from dooropen.sweeps.cli import parse_param

# Two real episodes (fast profile, short) and two the opener refuses before moving.
PARAMS = {"hinge": ["right", "left"], "latch": ["latched", "locked"], "profile": ["fast"]}
PARAMS["start"] = [[-1.4, 0.2, 0.0]]


def test_grid_runs_every_combination_in_order() -> None:
    eps = SweepSpec(PARAMS).episodes()
    assert [(e.door["hinge"], e.door["latch"]) for e in eps] == [
        ("right", "latched"),
        ("right", "locked"),
        ("left", "latched"),
        ("left", "locked"),
    ]
    assert [e.index for e in eps] == [0, 1, 2, 3]
    assert all(e.start == (-1.4, 0.2, 0.0) and e.profile == "fast" for e in eps)


def test_random_sampler_is_seeded_and_stays_in_its_ranges() -> None:
    params = {"width": {"min": 0.75, "max": 1.1}, "start_y": {"min": -1.0, "max": 1.0}}
    params["profile"] = ["thesis", "fast"]
    a = SweepSpec(params, mode="random", n=30, seed=3).episodes()
    b = SweepSpec(params, mode="random", n=30, seed=3).episodes()
    c = SweepSpec(params, mode="random", n=30, seed=4).episodes()
    assert a == b and a != c
    assert all(0.75 <= e.door["width"] <= 1.1 and -1.0 <= e.start[1] <= 1.0 for e in a)
    assert {e.profile for e in a} == {"thesis", "fast"}
    assert [e.seed for e in a] == list(range(30))  # each episode its own noise seed


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"params": {"colour": ["red"]}}, "valid: ["),
        ({"params": {"width": {"min": 0.8, "max": 0.9}}}, "needs mode = 'random'"),
        ({"params": {"width": []}}, "empty"),
        ({"params": {"width": [0.1]}}, "episode 0"),
        ({"params": {"start": [[0.5, 0.0, 0.0]]}}, "robot's side"),
        ({"params": {"profile": ["slow"]}}, "['thesis', 'fast']"),
        ({"mode": "sobol"}, "['grid', 'random']"),
        ({"mode": "random", "n": 0}, "n > 0"),
    ],
)
def test_bad_sweeps_say_what_is_wrong(kwargs: dict[str, Any], needle: str) -> None:
    with pytest.raises(InvalidSpecError) as exc:
        SweepSpec(**kwargs)
    assert needle in str(exc.value)


def test_an_episode_spec_gives_open_door_its_arguments() -> None:
    import inspect

    from dooropen import DoorSpec, open_door
    from dooropen.sweeps.spec import EpisodeSpec

    spec = EpisodeSpec.from_dict(
        {
            "index": 3,
            "door": {"width": 0.85, "hinge": "left", "opening": "pull"},
            "start": [-2.0, 0.4, 0.5],
            "profile": "fast",
            "noise_pos": 0.01,
            "noise_ang": 0.02,
            "odometry_noise": True,
            "seed": 7,
        }
    )
    kw = spec.open_door_kwargs()
    assert kw["door_spec"] == DoorSpec(width=0.85, hinge="left", opening="pull")
    assert kw["start"] == (-2.0, 0.4, 0.5) and kw["profile"] == "fast"
    assert kw["noise"] == (0.01, 0.02) and kw["odometry_noise"] is True and kw["seed"] == 7
    assert set(kw) <= set(inspect.signature(open_door).parameters)


def test_toml_file(tmp_path: Path) -> None:
    p = tmp_path / "s.toml"
    p.write_text('mode = "random"\nn = 5\nseed = 2\n[params]\nwidth = { min = 0.8, max = 1.0 }\n')
    spec = SweepSpec.from_toml(p)
    assert spec == SweepSpec({"width": {"min": 0.8, "max": 1.0}}, mode="random", n=5, seed=2)
    (tmp_path / "bad.toml").write_text("mode = 'grid'\nepisodes = 3\n")
    with pytest.raises(InvalidSpecError, match="unknown keys"):
        SweepSpec.from_toml(tmp_path / "bad.toml")
    with pytest.raises(InvalidSpecError, match="cannot read"):
        SweepSpec.from_toml(tmp_path / "missing.toml")


def test_param_option_syntax() -> None:
    assert parse_param("hinge=left,right") == ("hinge", ["left", "right"])
    assert parse_param("seed=0,1") == ("seed", [0, 1])
    assert parse_param("width=0.75:1.1") == ("width", {"min": 0.75, "max": 1.1})
    assert parse_param("start=-1.8,0.3,0;-2,1,3") == ("start", [[-1.8, 0.3, 0.0], [-2, 1, 3]])
    with pytest.raises(argparse.ArgumentTypeError):
        parse_param("width")


def test_cli_refuses_a_bad_sweep_before_running(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["sweep", "-p", "colour=red", "--no-progress"])
    assert exc.value.code == 2
    assert "unknown parameter 'colour'" in capsys.readouterr().err


def _strip_wall(rec: dict[str, Any]) -> dict[str, Any]:
    out = {k: v for k, v in rec.items() if k not in ("wall_time_s", "recording")}
    if rec["result"] is not None:
        out["result"] = {
            k: v for k, v in rec["result"].items() if k not in ("wall_time_s", "realtime_factor")
        }
    return out


def _outcome(rec: dict[str, Any]) -> tuple[Any, ...]:
    """What an engine must not change: the spec and the discrete outcome of the episode."""
    r = rec["result"]
    return (
        json.dumps(rec["spec"], sort_keys=True),
        r["status"],
        r["reason"],
        r["machine_status"],
        r["latch_released"],
        tuple(s["name"] for s in r["states"]),
        tuple(p["status"] for p in r["progress"]),
    )


@pytest.fixture(scope="module")
def pool_sweep(tmp_path_factory: pytest.TempPathFactory) -> Any:
    out = tmp_path_factory.mktemp("pool")
    return sweep(SweepSpec(PARAMS), out, workers=2, progress=False, record_failures=True)


def test_pool_sweep_writes_episodes_summary_and_plots(pool_sweep: Any) -> None:
    rep = pool_sweep
    lines = [json.loads(s) for s in rep.episodes_path.read_text().splitlines()]
    assert [r["index"] for r in lines] == [0, 1, 2, 3]
    assert [r["spec"]["door"]["latch"] for r in lines] == ["latched", "locked"] * 2
    for r in lines:
        assert r["error"] is None
        want = "SUCCESS" if r["spec"]["door"]["latch"] == "latched" else "FAILURE"
        assert r["result"]["status"] == want, r["result"]["reason"]
    summary = json.loads(rep.summary_path.read_text())
    assert summary["n"] == 4 and summary["successes"] == 2
    assert summary["by_parameter"]["latch"] == {
        "latched": {"n": 2, "successes": 2},
        "locked": {"n": 2, "successes": 0},
    }
    assert [f["index"] for f in summary["failures"]] == [1, 3]
    # Every failure keeps its Rerun recording; the successes' are deleted.
    kept = sorted(p.name for p in (rep.episodes_path.parent / "failed").iterdir())
    assert kept == ["episode_1.rrd", "episode_3.rrd"]
    assert [r["recording"] is not None for r in lines] == [False, True, False, True]
    assert summary["episodes_per_min"] > 0
    assert sorted(p.name for p in rep.plots) == ["success_by_parameter.png", "time_histogram.png"]
    for p in rep.plots:
        img = iio.imread(p)
        assert img.ndim == 3 and img[..., :3].std() > 5


@pytest.fixture(scope="session")
def ray_cluster() -> Any:
    import ray  # in the `test` extra: CI runs this

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def test_ray_gives_the_pools_results(pool_sweep: Any, ray_cluster: Any, tmp_path: Path) -> None:
    rep = sweep(SweepSpec(PARAMS), tmp_path, engine="ray", workers=2, progress=False)
    assert rep.summary["engine"] == "ray"
    assert [_outcome(r) for r in rep.records] == [_outcome(r) for r in pool_sweep.records]
    # The refusals do no planning, so nothing in them can depend on the machine's load.
    for a, b in zip(rep.records, pool_sweep.records, strict=True):
        if a["spec"]["door"]["latch"] == "locked":
            assert _strip_wall(a) == _strip_wall(b)
