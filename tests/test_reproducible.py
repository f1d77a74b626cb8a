"""Reproducibility end to end: the same arguments and seed give the same JSON, byte for byte
apart from the wall-time fields, in this process and in a fresh one with another hash seed."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from dooropen import DoorSpec, open_door

WALL_FIELDS = ("wall_time_s", "realtime_factor")
ARGS = dict(start=(-2.0, 0.4, 2.0), profile="fast", noise=(0.01, 0.02), seed=4)


def _canonical(d: dict) -> str:  # type: ignore[type-arg]
    """The JSON without the wall-time fields (tuples and lists print alike)."""
    return json.dumps({k: v for k, v in d.items() if k not in WALL_FIELDS}, sort_keys=True)


def test_the_same_seed_twice_gives_the_same_json() -> None:
    door = DoorSpec(hinge="left", width=0.85)
    a = open_door(door, **ARGS).to_dict()  # type: ignore[arg-type]
    b = open_door(door, **ARGS).to_dict()  # type: ignore[arg-type]
    assert a["status"] == "SUCCESS", a["reason"]
    assert _canonical(a) == _canonical(b)
    # The CLI in a fresh process, with another string-hash seed, gives the same bytes.
    src = Path(__file__).resolve().parents[1] / "src"
    env = dict(os.environ, PYTHONHASHSEED="12345", PYTHONPATH=str(src))
    argv = [
        sys.executable, "-m", "dooropen", "open", "--json", "--hinge=left", "--width=0.85",
        "--start=-2.0,0.4,2.0", "--profile=fast", "--noise-pos=0.01", "--noise-ang=0.02",
        "--seed=4",
    ]  # fmt: skip
    out = subprocess.run(argv, capture_output=True, text=True, env=env, check=False, timeout=900)
    c = json.loads(out.stdout.strip().splitlines()[-1])
    assert _canonical(c) == _canonical(a)
