"""The hand holding a pull door's edge into the gap: held while the leaf is between its fingers.

`gap.edge_held` judges the grip by the fingers' gap (squeezed shut on nothing they close to
about -2 mm) and a pad pressing, not by both pads at once: the hand that took the edge over
holds it with 20-30 N a pad, and as the base sets off into the gap the pads chatter across
the leaf (one at 0 N while the other reads 30-40 N, the gap a steady 40 mm). One-process soak
episode 169 (`benchmarks/reliability.py`'s `soak_jobs(200, 11)`: a 1.05 m pull door with a
5 N·m/rad closer, perception and odometry noise, `fast`) failed in `entering_gap` on a 34/0 N
reading 0.2 s into the move with the leaf still between the fingers.
"""

from __future__ import annotations

from dooropen import open_door
from dooropen.backend.base import GripperState
from dooropen.faults import MarkerOccluded
from dooropen.opener.gap import edge_held
from dooropen.sweeps.spec import EpisodeSpec

SPEC_169 = {
    "index": 169,
    "door": {
        "width": 1.0541611702465343,
        "hinge": "left",
        "opening": "pull",
        "handle_height": 1.019301012465836,
        "unlatch_angle": 0.5418583509213526,
        "closing_spring": 5.0,
    },
    "start": [-2.017263095656106, -0.37305811419303037, -2.5538825181719895],
    "profile": "fast",
    "noise_pos": 0.004740464587596609,
    "noise_ang": 0.018848005485890593,
    "odometry_noise": True,
    "seed": 169,
}


def _gs(gap: float, left: float, right: float) -> GripperState:
    return GripperState(0.0, "left", gap, 30.0, (left, right), left > 0.5 and right > 0.5)


def test_edge_held_by_the_fingers_gap_and_a_pad() -> None:
    held = edge_held(0.04)
    assert held(_gs(0.040, 30.0, 28.0))
    assert held(_gs(0.040, 34.0, 0.0))  # one pad chattering off the leaf: still between
    assert held(_gs(0.035, 0.0, 14.0))
    assert not held(_gs(0.040, 0.0, 0.0))  # nothing presses
    assert not held(_gs(-0.002, 30.0, 30.0))  # the fingers closed on each other
    assert not held(_gs(0.02, 25.0, 0.0))  # one finger past the leaf's edge
    assert not held(_gs(0.09, 5.0, 0.0))  # opened


def test_the_hand_keeps_the_leaf_into_the_gap() -> None:
    res = open_door(**EpisodeSpec.from_dict(SPEC_169).open_door_kwargs(), inject=MarkerOccluded())
    assert res.status == "SUCCESS", res.reason
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
    assert res.max_frame_contact_N <= 50.0
    names = [s["name"] for s in res.states]
    assert names.index("handing_over") < names.index("entering_gap")
    assert names.index("entering_gap") < names.index("driving_through")
