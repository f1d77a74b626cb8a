"""End to end on MuJoCo: noisy push episodes of the soaks that failed, and why they no longer do.

* One-process soak episode 186 (and fresh soak 176): while the hand held the handle, it slid
  a few millimetres along the lever's bar (radially), the circle fitted to its 0.13 rad path
  read a 0.85 m leaf as 1.17 m and the planning world's wall landed on the arm
  (`INVALID_START`). The hinge estimate now weighs the circle's radius against the frames'
  (`estimation/hinge.py`). Since the hold takes over from the turn (32deefa) this episode's
  path is another and passes either way: `test_estimation.py` carries the check.
* Fresh soak episodes 233 and 247: a lever turned 1.2 rad holds a finger a few centimetres
  from the latch-side jamb; the push's arc was checked in 0.01 rad steps (1 cm at the latch
  edge), so an arc free for 1.5 cm counted as free for 0.9 cm, short of the 1.5 cm that frees
  the latch. It is checked in steps of a tenth of that clearance (`push_lever`).
"""

from __future__ import annotations

import pytest

from dooropen import open_door
from dooropen.sweeps.spec import EpisodeSpec

EPISODES = {
    "soak-186": {
        "index": 186,
        "door": {
            "width": 0.9519232234099784,
            "handle_height": 1.0640178519018635,
            "unlatch_angle": 0.9696031395401667,
            "closing_spring": 5.0,
        },
        "start": [-1.2566666157128263, -0.6095592036720179, -2.1346526269669717],
        "profile": "fast",
        "noise_pos": 0.006488976669288521,
        "noise_ang": 0.011652396141724967,
        "odometry_noise": True,
        "seed": 186,
    },
    "fresh-233": {
        "index": 233,
        "door": {
            "width": 0.8603511588153605,
            "hinge": "left",
            "handle_height": 1.0296233686992666,
            "unlatch_angle": 1.1954846512163018,
        },
        "start": [-1.6211370290788856, 0.6674558259374322, 1.5821235278262966],
        "profile": "fast",
        "noise_pos": 0.008158970663303459,
        "noise_ang": 0.010183226806899795,
        "odometry_noise": False,
        "seed": 233,
    },
}


@pytest.mark.parametrize(
    ("name", "strategy"), [("soak-186", "push_hold"), ("fresh-233", "push_lever")]
)
def test_a_noisy_push_episode_that_failed_succeeds_without_touching_the_frame(
    name: str, strategy: str
) -> None:
    spec = EpisodeSpec.from_dict(EPISODES[name])
    res = open_door(**spec.open_door_kwargs())
    assert res.status == "SUCCESS", res.reason
    assert res.strategy == strategy
    assert res.max_frame_contact_N < 1.0
    assert res.base_past_doorway_m >= 0.5 and res.inside_corridor
