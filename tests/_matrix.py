"""The coverage matrix's doors (`benchmarks/matrix.py` `episode`) for seed regression tests."""

from __future__ import annotations

from typing import Any

from dooropen import DoorSpec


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
    closer [N·m/rad]; a knob on a 0.09 m backset, as the matrix has it."""
    return DoorSpec(
        width=width,
        handle_height=height,
        hinge=hinge,  # type: ignore[arg-type]
        opening=opening,  # type: ignore[arg-type]
        handle_type=handle,  # type: ignore[arg-type]
        handle_backset=0.09 if handle == "knob" else DoorSpec().handle_backset,
        latch=latch,  # type: ignore[arg-type]
        closing_spring=closer,
    )


def assert_passed(res: Any) -> None:
    """Strict success: the base 0.5 m past the doorway inside the corridor, nothing on the
    frame above 50 N."""
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
