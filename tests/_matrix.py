"""The coverage matrix's doors (`benchmarks/matrix.py` `door_of`) for seed regression tests."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from dooropen import DoorSpec

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))
from matrix import door_of


def matrix_door(
    width: float,
    height: float,
    hinge: str,
    opening: str,
    handle: str,
    latch: str,
    closer: float,
) -> DoorSpec:
    """The door of a matrix episode: its width and handle height [m], its cell's kind and
    closer [N·m/rad] (`matrix.door_of`: a knob on a 0.09 m backset)."""
    return door_of(width, height, (opening, hinge, handle, latch, closer))


def assert_passed(res: Any) -> None:
    """Strict success: the base 0.5 m past the doorway inside the corridor, nothing on the
    frame above 50 N."""
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
