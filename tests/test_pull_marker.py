"""End to end: a pull door's marker is seen at the door, so odometry's drift is corrected.

The marker is printed on the leaf's robot-side face. Until the twentieth session the
detector took a pull door's marker frame's z (which points away from the robot, doorway +x)
for its face and never saw it after the first look, so by the grasp the frames had drifted
with odometry, several centimetres on a 2 m approach. A new random sample (`benchmarks/
reliability.py`'s `soak_jobs(120, 21)`, odd episodes at the `thesis` caps) lost 5 of its 34
pull doors with odometry noise that way, none of its other 86 doors. Two of them:

* episode 84 (0.86 m lever, closer 5 N·m/rad, `fast`): the lever turned about the drifted
  axis stayed latched: `pulling the door: it opened only 0.20 rad (still latched?)`;
* episode 55 (0.80 m lever, hinge left; here at `fast`, it fails at both caps): the fingers
  closed 2.8 cm beyond the bar's free end (6 cm along it from the grip), then the grasp by
  touch ran out of time: `grasping: deadline of 14.0 s passed`.

Both now see the marker twice on the way in (at about 1.2 and 0.75 m) and open. With the
marker occluded after the first look (`faults.MarkerOccluded`, the old conditions to the
bit) episode 84 fails as before.
"""

from __future__ import annotations

from typing import Any

import pytest
from tests._matrix import assert_passed

from dooropen import open_door
from dooropen.faults import MarkerOccluded
from dooropen.sweeps.spec import EpisodeSpec

SPECS: dict[int, dict[str, Any]] = {
    84: {
        "index": 84,
        "door": {
            "width": 0.8648842007863042,
            "opening": "pull",
            "handle_height": 0.982990421888268,
            "unlatch_angle": 1.0989081051445195,
            "closing_spring": 5.0,
        },
        "start": [-1.9033092262547089, 0.17866230806752126, 2.7745209916405242],
        "profile": "fast",
        "noise_pos": 0.009084102585134266,
        "noise_ang": 0.00037111390804468015,
        "odometry_noise": True,
        "seed": 84,
    },
    55: {
        "index": 55,
        "door": {
            "width": 0.7991051200120303,
            "hinge": "left",
            "opening": "pull",
            "handle_height": 0.954070146137271,
            "unlatch_angle": 0.9208311880785882,
        },
        "start": [-1.5709962751174067, 0.5476761206839112, -1.3128882903349735],
        "profile": "fast",
        "noise_pos": 0.009388477218395608,
        "noise_ang": 0.015465003424904656,
        "odometry_noise": True,
        "seed": 55,
    },
}


@pytest.mark.parametrize("index", sorted(SPECS))
def test_a_pull_door_seen_at_the_door_opens_despite_odometry_drift(
    index: int, caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level("INFO", logger="dooropen.detector"):
        res = open_door(**EpisodeSpec.from_dict(SPECS[index]).open_door_kwargs())
    assert_passed(res)
    assert res.latch_released
    assert caplog.text.count("marker seen at") >= 2  # looks on the way in, not only the first
    assert "faces away" not in caplog.text


def test_with_the_marker_occluded_after_the_first_look_the_drift_stays() -> None:
    fault = MarkerOccluded()
    res = open_door(**EpisodeSpec.from_dict(SPECS[84]).open_door_kwargs(), inject=fault)
    assert fault.report().fired  # the machine looked, and saw nothing
    assert res.status == "FAILURE"
    assert "still latched" in res.reason, res.reason
    assert res.max_frame_contact_N <= 50.0
