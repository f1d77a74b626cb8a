#!/usr/bin/env python
"""Reliability benchmark: fuzzing, injected faults, safety, reproducibility and a soak.

    python benchmarks/reliability.py --json --write-docs
    python benchmarks/reliability.py --part faults --fault-n 10 --out faults.json
    python benchmarks/reliability.py --merge fuzz.json faults.json --json --write-docs

Parts (default all, in one process; run them as separate processes and `--merge` their
`--out` files to use both cores):

* `fuzz`: `--fuzz-n` generated bad inputs (door specs, descriptions, frames through the
  machine, CLI options in-process): each must be refused cleanly (the specific error or
  BAD_INFO, zero actuator commands, no other exception).
* `faults`: every fault class of `dooropen.faults` x `--fault-n` episodes on random doors and
  start poses: hangs, false SUCCESS, reasons naming the fault's symptom, recovery rate.
* `safety`: doorways of 0.60-0.75 m (both hinges, two start poses): refused or driven through,
  never more than 50 N on the wall or frame.
* `repro`: `--repro-n` seeds, each run twice through the CLI in fresh processes (different
  hash seeds): identical JSON apart from the wall-time fields.
* `soak`: `--soak-n` random episodes in this process (RSS growth after a warm-up) and
  `--soak-fresh-n` in a fresh process each: crashes and hangs.
* `wide` (not in the default parts): `--wide-n` episodes over the whole valid `DoorSpec`
  space (`wide_door`: every field over its range, ends included; start poses anywhere in
  front, either profile, noise up to 1 cm / 0.02 rad), each in a fresh process: statuses,
  crashes, failure classes, frame contact, each failure's spec (`--replay` it).

The last line with --json is one object with fuzz_n, fuzz_clean_rate, fault_classes,
false_success, hangs, max_frame_contact_N, reproducible, soak_n, soak_crashes,
soak_rss_growth_mb (and more). --write-docs writes docs/reliability.md.
"""

from __future__ import annotations

import argparse
import dataclasses
import itertools
import json
import math
import os
import signal
import statistics
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np
import pinocchio as pin

from dooropen import DoorDescription, DoorSpec, InvalidSpecError, open_door
from dooropen.faults import (
    FAULT_CLASSES,
    FaultReport,
    IKFails,
    PlannerFails,
    StepRaises,
    make_fault,
)

ROOT = Path(__file__).resolve().parents[1]
WALL_FIELDS = ("wall_time_s", "realtime_factor")
EPISODE_WALL_LIMIT_S = 600.0  # an episode longer than this (wall) counts as a hang

#: What the robot does with each fault class, and the words its reason must contain (the
#: symptom it can sense) when it does not recover.
FAULT_DOCS: dict[str, tuple[str, tuple[str, ...]]] = {
    "planner_fails": (
        "The arm planner fails its first 2 queries: the machine plans each query again with "
        "the next seed (3 attempts, counted) and carries on (bounded recovery); only a query "
        "failing all 3 ends in FAILURE in the state that planned, `PlanningError: ... "
        "injected planner failure`, before its motion.",
        ("injected planner failure",),
    ),
    "ik_fails": (
        "IK fails its first call: the machine plans to the pose with OMPL's goal region "
        "instead (bounded recovery), then carries on.",
        ("IK", "PlanningError"),
    ),
    "grip_slips": (
        "The squeeze drops 0.7 s after the fingers first close (mid-turn) and the fingers "
        "open: the fingertip pads feel the handle go; the machine grasps again by touch "
        "(3 counted retries) and carries on, or FAILURE `... lost the handle` / `grasp by "
        "touch: nothing between the fingers` (knobs).",
        ("lost the handle", "grasp", "turning the handle", "safety", "not held"),
    ),
    "stiff_lever": (
        "The handle's spring is 30x stiffer than the door's, with 60 N·m of friction: on a "
        "lever the hand feels more than 3.5 N·m before 30° and lets go, FAILURE `turning the "
        "handle: locked: it resists ... N·m`. A knob's grip (the pads' friction) gives way "
        "below that, at about 3 N·m: the wrist feels the torque collapse as the pads slip "
        "while it rolls on, the hand grasps the knob again once (a grip on the pads' corners "
        "slips too), and a second slip ends in FAILURE `turning the handle: the knob slips "
        "in the fingers ... stiffer than the grip can turn`. (Or the safety monitor's "
        "saturation limit.)",
        ("locked", "slips in the fingers", "safety"),
    ),
    "odometry_jump": (
        "Odometry jumps 5 cm at 6 s: the safety monitor sees the pose move 5 cm in one "
        "control period while odometry reports the base nearly still, and records it. A "
        "look after the jump, placed in odom by the robot's own odometry, is 5 cm from the "
        "fused estimate, so the detector restarts from it and the door is re-localised (push "
        "doors then open). Without a look after the jump (the fast profile is at the door by "
        "6 s) the hand grasps 5 cm off: FAILURE `turning the handle: locked ...` or `... lost "
        "the handle`, with `; odometry jumped 5.0 cm at 6.02 s` appended.",
        ("odometry jumped",),
    ),
    "base_blocked": (
        "A box 0.75 m past the doorway blocks the base: the safety monitor sees the base "
        "stalled for 2 s and stops everything, FAILURE `safety: base stalled` (or the "
        "driver's own `blocked while driving through`).",
        ("stalled", "blocked"),
    ),
    "detector_empty": (
        "No door frames are published: BAD_INFO `frame 'ar_code' is not in the frame tree`; "
        "nothing moves.",
        ("not in the frame tree",),
    ),
    "detector_stale": (
        "The door frames are a 5 s old detection: BAD_INFO `frame ... is stale`; nothing moves.",
        ("stale",),
    ),
    "step_raises": (
        "A physics step raises `BackendError` at a time drawn in 2-10 s: FAILURE in the "
        "running state with `BackendError: injected fault: the physics step ... failed`.",
        ("injected fault: the physics step",),
    ),
}


#: What this benchmark found broken, and how it was fixed (kept with the figures).
FINDINGS = [
    "## Found broken and fixed",
    "",
    "- **A pull door's marker was never seen again after the first look** (a new random "
    "sample, `soak_jobs(120, 21)` with its odd episodes at the `thesis` caps: 5 of its 34 "
    "pull doors with odometry noise failed on d653c0d, none of its other 86 doors): the "
    "marker is printed on the leaf's robot-side face, but the detector's visibility test "
    "took the marker frame's z for its face, and on a pull door that z points away from "
    "the robot (doorway +x, `docs/conventions.md`), so every look on the way in read "
    "`behind the leaf (the marker faces away)` and by the grasp the frames had drifted "
    "with odometry (episode 55: the fingers closed 2.8 cm beyond the lever's free end, 6 "
    "cm along the bar from the grip; then `grasping: deadline of 14.0 s passed`; 63 the "
    "same; 84 `still latched` about the drifted axis; 8 a knob grasp that did not verify; "
    "103 the approach blocked by the leaf). The test now takes the face as the robot-side "
    "one for either opening (`DoorDetector.visibility`): the looks at about 1.2 and 0.75 "
    "m see the marker and correct the drift, and all five open "
    "(`tests/test_pull_marker.py` replays 84 and 55). The soak-found pull-door tests that "
    "check grasps by touch under drifted frames replay them with the marker occluded "
    "after the first look (`faults.MarkerOccluded`, the old conditions to the bit).",
    "- **Pull doors lost the lever they had not found** (one-process soak episodes 11, "
    "15, 155, 161, 185: `pulling the door: lost the leaf` x4 and a latched door felt "
    "`locked`): a pull door's marker faces away from the robot at the door, so by the "
    "grasp the frames have drifted with odometry, 2-8 cm along the bar and in depth "
    "(vertical error is nil: odometry is planar). Replayed with the ground truth, each "
    "had its own way of holding the bar wrong: (11) the grasp by the frames held the bar "
    "0.12 m from its axis, the frames' axis 35 mm beyond; the turn's only fit (after 0.25 "
    "rad, the lever's free play in it) took the frames' arc (0.083 m), so the wrist "
    "rolled 1.20 rad while the lever, rolling between the pads, turned 0.86 of its 1.05 "
    "rad unlatch angle, and the pull tore the latched lever out of the fingers at 106-131 "
    "N; (15, 161) the fingertips of a grasp by touch stopped on the leaf's face with the "
    "bar 42 mm deeper, on the fingers' inner links, and the pads, pressed on the face, "
    "verified it (or, slid back closed on the bar, dragged the unlatched leaf 6 cm open "
    "unmeasured); (155) a grasp by the frames 33 mm from the lever's axis, the frames' "
    "axis 52 mm beyond: about it the wrist read the lever's spring as 3.5 N·m, `locked`; "
    "(185) a bar 6 mm beyond the fingertips' ends read 18.6 mm for 22 mm and passed for a "
    "grasp. Now, once a later fit of the turn puts the axis more than 15 mm from the "
    "first (`turn.REFIT_MOVES`), the axis is fitted again to the whole path every 0.2 rad "
    "and the turn goes on until the lever has turned the described angle about the last "
    "fit (`turn.REFIT_EVERY`; refits within 15 mm are not taken: they left fresh-soak "
    "episode 64's lever 0.14 rad short); before a fit, a grasp by touch turns about the "
    "frames' axis moved by what the fingers learnt of the frames' error "
    "(`ctx.grip_shift`); a lock felt through a grasp placed by the frames alone is felt "
    "again once through a grasp by touch (`handle.turn_handle`, a counted retry; a locked "
    "door still ends `locked`, `tests/test_feel.py`); a grasp by touch stopped on "
    "something that is not a bar on both pads draws back off the face, closes again and, "
    "nothing on the pads, takes the bar the frames' standoff in front of the face "
    "(`touch.FACE_CLEAR`, `touch.bar_standoff`); the slide along the bar to its end goes "
    "as far as the longest lever (0.2 m, 8 cm before); a bar held 2.5 mm thinner than a "
    "bar (4 mm before) is taken deeper (`handle.SHALLOW_GAP`). The five episodes SUCCESS "
    "at 0 N (`tests/test_pull_grip.py` replays four). Episode 188 (`hooking_edge: not "
    "held after 3 corrections`) now succeeds too, its lever taken 8 mm deeper "
    "(`SHALLOW_GAP`) and the edge held at the last correction: the hook itself is "
    "unchanged. Not fixed then: episodes 26, 102 and 170 (next).",
    "- **The edge hand struck the leaf; a grasp round the rose searched up and down** "
    "(one-process soak episodes 170, 26; fresh soak (`soak_jobs(200, 13)`) episodes 37, "
    "140). "
    "(170, 37) In `pull_spring` the edge hand closes on the leaf's edge while the other hand "
    "holds the handle, so the leaf cannot give way; the fingers closed at once with the "
    "full squeeze (60 N). With the leaf 17-18 mm off-centre across them (the frames' "
    "drift), the near finger met the leaf first: the tendon drove the free finger into the "
    "other face (676 N on the right wrist, a safety stop), or, the fingertips 10 mm past the "
    "edge, the nearer one swept onto the edge's corner (1288 N). The hand placed by the "
    "frames alone now first closes with 15 N and squeezes once the fingers have stopped "
    "(`pull.CLOSE_GENTLY`): at most 48 and 129 N on the wrist while they close, and both "
    "SUCCESS; the corrections by feel close at once as before; since the seventeenth "
    "session the take-over at the swing's end closes gently too (at once, its close was "
    "the largest leaf contact of 10 of the matrix's 80 pull episodes, 700-820 N; now "
    "345-355 N there; `tests/test_takeover_close.py`) "
    "(`tests/test_edge_close.py`). (26, 140) The frames 6-8 cm off along the bar: the "
    "fingers closed round the 56-60 mm rose at the lever's axis on both pads, and the "
    "search stepped 3 cm up and down (for 140, 6 N across read as a finger on the bar's "
    "side); now both pads on something wider than a bar take the lever's axis where the "
    "hand is (`touch.grasp_by_touch`), and the next grasp finds the bar along it: both "
    "SUCCESS (`tests/test_pull_grip.py`). 102 (a knob 64 mm off along the leaf, its edge "
    "lost in the hand-over) stayed failing until the seventeenth session: `felt_hinge` "
    "had turned the frames' knob error by the knob's 1.2 rad turn (a knob's grip lies on "
    "its axis: the turn moves nothing), leaving the hinge 48 mm off along the leaf; no "
    "longer (`tests/test_pull_knob_soak.py`): SUCCESS.",
    "- **Memory**: the soak's process grew 345 MB over 100 episodes. An episode's objects "
    "hold each other in reference cycles (the `transitions` machine and its model, the "
    "planner and its OMPL callbacks, the ground-truth guard and its views), so only Python's "
    "cyclic collector frees them, with the ~25 MB of native MuJoCo/OMPL memory each holds "
    "that the collector does not count; its full pass ran every ten or so episodes. "
    "`open_door` now runs it as it returns (a few ms); `tests/test_memory.py` checks that "
    "no world is left behind with the automatic collector off.",
    "- **Memory, a plateau of +58 MB**: the cache of compiled scenes "
    "(`backend/mujoco_backend.py`, by `DoorSpec`, for sweeps that run one door's seeds one "
    "after another) kept 16 scenes of ~7 MB each, and the soak's random doors never repeat: "
    "each of its first 16 episodes added ~7 MB (measured: 212 -> 342 MB over 30 soak "
    "episodes, gc object counts flat), then the oldest was dropped for each new door. The "
    "cache now keeps the 2 last doors, least recently used out (a scene takes ~0.15 s to "
    "build and compile against ~3 s of an episode): in the same run, side by side, 30 soak "
    "episodes grew 211.6 -> 226.6 MB (+0.4 MB after the 10th) against 211.8 -> 342.1 MB "
    "(+65.6 MB after the 10th) with 16.",
    "- **Fault episodes were judged by their reason alone**: a fault that never fired (the "
    "step failure at 12 s of an episode that ended before; the box a pull door's base never "
    "reached) or one the machine got past before the door failed for its own reason (the "
    "pull doors' `hooking_edge` after a retried planner query) counted against the fault. "
    "Each fault now reports whether and when it fired and whether the machine got past it "
    "(`FaultReport`); an episode whose fault did not fire is drawn again, and the others are "
    "counted as SUCCESS, named, got past then own end, or unexplained.",
    "- **An odometry jump was reported as a locked handle**: with the fast profile the "
    "robot is at the door before the jump at 6 s and looks no more, so the hand grasps 5 cm "
    "off and the machine ended in `turning the handle: locked: it resists 3.5 N·m` (7 of 10 "
    "fault episodes), which the benchmark's loose words for this fault (`turning the "
    "handle`, `arm`, `grasp`, ...) counted as naming it. The robot can sense the jump: its "
    "odometry pose moves 5 cm in one 20 ms control period while its reported velocity is "
    "near zero. The safety monitor now records such jumps (more than 2 cm beyond what the "
    "reported velocity accounts for; none in 8 soak episodes, 5 with odometry noise, in the "
    "80 other fault episodes, or while driving at 0.5 m/s in "
    "`tests/test_safety_checks.py`) and a FAILURE after one ends with `; odometry "
    "jumped 5.0 cm at 6.02 s`; the benchmark now counts only that as naming the fault. Not "
    "done: acting on it (a new look at the door after a jump would re-localise it).",
    "- **Latch**: the base driven into a latched door at 0.2 m/s pushed it open with ~100 N "
    "and the bolt out: with MuJoCo's default soft contact (time constant 0.02 s, impedance "
    "0.9-0.95) and the light leaf behind it, the bolt sank 27 mm into the strike lip at "
    "~370 N and slipped past. The bolt-strike contact is now steel-stiff (solref 0.004 s, "
    "solimp 0.99-0.999; with the bevel starting inside the leaf-jamb gap, as `hold` "
    "found too, a closing door still cams the bolt in): 1 kN "
    "at the latch edge moves it 2 mm, the base at 0.2 and 0.5 m/s stalls against it; only "
    "the handle's turn retracts the bolt (tests in `tests/test_world.py`).",
    "- **Odometry faults were invisible to perception**: the detector placed its looks in "
    "odom with the simulation's odometry, not the robot's (the backend the machine drives, "
    "through which faults act), so after a 5 cm odometry jump the door stayed 5 cm off "
    "for the machine: false 'locked' turns, lost handles and the forearm pushed into the "
    "jamb with 297 N. The machine now looks with its own odometry, and a look far beyond "
    "both σ (at least 2 cm) from the fused estimate restarts the fusion (odometry moved).",
    "- **The base brought the frame to the arm** (0.8-6.0 kN, the largest frame contacts "
    "of the soaks: 5 of 457 fresh-process episodes on main before this fix, all push "
    "doors with a knob): the base started driving through once half the arm's move to the front "
    "was done (`drive_overlap`), while the arm still swung its elbow out from the knob beside "
    "the latch-side jamb; the upper arm or forearm met the jamb at the base's 0.5 m/s, up to "
    "4.8 kN in one physics step. No monitor can stop an impact that builds in 2 ms, so the "
    "cause is fixed: the base drives on only once the rest of the arm's trajectory stays "
    "clear of the wall and frame swept 2 m toward the robot (grown 3 cm), else after the "
    "whole move (`opener/through.py: clear_to_drive`). The five episodes replayed: "
    "4 SUCCESS with 0 N, 1 FAILURE `the arm is blocked while driving through` with 0 N; the nominal push door's timing is unchanged (the sweep is clear "
    "before the half-way point).",
    "- **The arm to the front passed the jamb within the planner's 1 cm** (matrix "
    "push/left/knob/latched seed 4000: 231 N, the forearm on the latch-side jamb; the "
    "`ik_fails` episode's 107 N finger graze): the frame is known to 1-2 cm and the arm lags "
    "its trajectory. The path to the front now keeps 4 cm from the wall and frame (else 2 cm, "
    "else 1 cm), and a hand that starts nearer (it has just let go of a knob 9 cm from the "
    "edge) first moves 6 cm toward the doorway's centre and 4 cm back: those episodes "
    "now succeed with 0 N.",
    "- **Planner failures were final**: one failed query (e.g. the injected `planner_fails`) "
    "ended the episode. Each query of the machine now gets 3 seeds (a start or goal in "
    "collision is not tried again): `planner_fails` recovers.",
    "- **A stiff knob was not felt** (`stiff_lever` on knob doors): a knob is held by the "
    "pads' friction, which gives way at about 3 N·m (2.3-3.1 N·m measured), below the "
    "3.5 N·m that reads `locked`, and the turn took a knob's angle from the hand's position, "
    "which stays on the knob's axis (noise). So the fingers slipped round the 30x stiffer "
    "knob while the wrist rolled to the unlatch angle, and the knob never moved (0.00 rad "
    "in the ground truth: not turned and twisted back, as first thought); the machine "
    "then pulled the latched door: `pulling the door: lost the leaf` (the 1 unexplained "
    "episode of 90), or a grip check caught a pad off the knob: `lost the handle` (5, "
    "counted as named only through the loose words `turning the handle`). The wrist now "
    "feels the slip (`opener/turn.py`): on a knob the torque about the axis falls by "
    "0.6-2.8 N·m within a 10 ms control period as a pad breaks loose, where a knob turning "
    "with the hand changes its torque by ~0.02 N·m a period; 2 such falls in one turn and "
    "the hand grasps the knob again (a grip on the pads' corners slips too), and a knob "
    "that slips in a second grasp ends in FAILURE `the knob slips in the fingers ... "
    "stiffer than the grip can turn`, the knob untouched; a knob's angle is the wrist's "
    "roll. Every stiff knob of the faults now ends so, after 0.02-0.06 rad of roll; no fall "
    "was felt in 12 normal knob episodes with perception noise (push and pull, both "
    "profiles, 10 SUCCESS, 2 FAILURE in the grasp before any turn) nor in the test "
    "suite's. The benchmark now counts only `locked`, `slips in the fingers` or the safety "
    "monitor as naming `stiff_lever`.",
    "- **A knob searched for in the door frame** (fresh soak episode 405, 144 N: an ajar "
    "pull door, knob 9 cm from the latch edge, odometry noise): the marker is on the far "
    "face of a pull door, so after the first look the frames drifted with odometry (the "
    "base turned half round and drove 1.6 m): by the grasp they put the knob 9 cm along the "
    "leaf towards the latch-side jamb and 3.4 cm too deep. Nothing between the fingers, the "
    "knob search went 2 cm deeper each attempt at the approach's pace; the third pressed "
    "the fingertips on the jamb's face (73 N), whose friction held the fingers apart like "
    "a knob, and the search squeezed, centred and slid on it for 3000 steps. The part of "
    "an attempt deeper than the frames put the knob is now felt for "
    "(`opener/knob_approach.py`): the open fingers advance through it at 2 cm/s and stop on "
    "anything pushing back along them (a knob they straddle pushes nothing), draw 2 cm back "
    "off it and search no deeper; nothing between the fingers then is FAILURE `... the "
    "knob is not where the frames put it`. Episode 405: 33.6 N for one 2 ms impact, "
    "FAILURE named after 2 retries.",
    "- **Letting go of a held knob grazed the jamb** (soak episode 132, 16.2 N for 30 ms): "
    "the wrist is rolled by the knob's turn, so the fingers opening in full moved the "
    "latch-side finger across the leaf into the jamb beside the knob. Since the hold is "
    "foreseen (c867c87) the same episode lets go clear of it: 0 N, SUCCESS. (Opening only "
    "2 cm wider than the knob, e851c86, was reverted: after a hold cut short the fingers "
    "caught the knob as the arm came forward, a 710 N wrist stop, matrix seed 12001.)",
    "- **The fault episodes left door kinds out**: drawn at random, `detector_stale` got "
    "no knob door and `stiff_lever` no push door with a knob. Each class's episodes now "
    "cycle through push/pull x lever/knob x no closer/closer (the table by door kind).",
    "- **The worst episodes could not be replayed**: the soaks now record every episode "
    "above 50 N with its `EpisodeSpec` (`soak_frame_over`, `soak_fresh_frame_over`; "
    "`--replay SPEC` runs one again) and the faults' with the whole door.",
    "- **The ready pose before an ajar leaf sat on its lever** (soak episodes 13, 28 and "
    "199: `arm_forward: PlanningError: INVALID_START`, unlatched push doors narrower than"
    " about 0.81 m): the closed hand waits 0.65 m ahead of the base at 0.82-0.99 m, and "
    "on these doors the lever's free end was right in front of it; driving to the optimal"
    " pose brought the fingers onto the lever (0-0.8 mm by the ground truth, 2-4 mm into "
    "it as perceived), and the move to the front, which may not touch the lever, was "
    "refused from its first point. Before the arm moves, the robot now places the "
    "perceived lever where it will be once the base stands at the optimal pose and keeps "
    "the ready pose only if the hand is 3 cm clear of it, else lowers the hand step by "
    "step, and draws it back if that is not enough (`opener/leaf_ready.py`): the three "
    "episodes SUCCESS at 0 N.",
    "- **The arm swung across the doorway while the base pushed the leaf** (soak episodes"
    " 39 and 101: `the arm is blocked while driving through`, latched lever doors of 0.77"
    " m released first): the straight move from the released lever to the front passed "
    "within 4 cm of the latch-side jamb, so the planner found a 3.4 s detour that swung "
    "the hand to 0.25-0.29 m from the hinge, where the base, already driving on, pushed "
    "the leaf onto the fingertips (203 N) and the shoulder fell 0.15 rad behind at its "
    "effort limit. A straight move not 4 cm clear of the frame now first backs the hand "
    "off 4 cm toward the robot and 6 cm toward the centre line (`opener/front_path.py`), "
    "and the base waits while the rest of the hand's path comes within 0.35 m of the "
    "hinge: both SUCCESS at 0 N.",
    "- **The hinge estimate read a sliding grip as a bent arc** (one-process soak episode"
    " 186, fresh soak 176: `arm_forward: PlanningError: INVALID_START`, latched lever "
    "push doors): the hand slides 1-3.5 mm along the lever's bar while it holds it, "
    "radially on the door's arc and smoothly, so the circle fitted to a 0.13 rad path "
    "passed the old test (sagitta 8x the residual) and read a 0.85 m leaf as 1.17 m; "
    "`refresh_world` moved the wall and frame with it onto the arm. The hinge now moves "
    "from the frames' radius toward the fitted circle only as far as the circle's radius "
    "is better known than the frames' (the sagitta to hypot(residual, 3 mm of slide), the"
    " frames' hinge to 2 cm): about none over a hold's arc, half at about 1.1 rad "
    "(`estimation/hinge.py`, db0f23d); on 120 recorded hold paths the radius error's p95 "
    "went 3.95 -> 0.51 cm. Also there: fresh soak 233 and 247 (`arc only 8 % feasible`, "
    "levers turned 1.2 rad released first) had their push arc checked in 0.01 rad steps, "
    "about 1 cm at the latch edge, coarser than the 1.5 cm it must clear; it is now "
    "checked in tenths of that clearance.",
    "- **A low held lever's arm was carried into the jamb** (not in any benchmark: a push "
    "door's lever 0.82-0.86 m up, `thesis`, σ 1 cm / 0.02 rad, seed 3: 1533-1764 N on the "
    "latch-side jamb by the working arm's upper arm): holding a low handle the elbow is "
    "out, the upper arm 2 cm from the jamb after the hold, so the hand backs off before "
    "coming forward (`front_path`), and the base, still rolling on at 0.14 m/s after the "
    "hold, carried the upper arm into the jamb 0.24 s into the back-off. The base now "
    "stops first (`front_path.stop_rolling`, 1.1 cm at the `thesis` deceleration): 0.84 "
    "and 0.86 m right-hinged SUCCESS at 0 N, 0.82 m left-hinged a named FAILURE at 0 N "
    "(the arm's way to the front from so low a hold, a 13 s detour or blocked, left "
    "alone); none of the 80 push matrix episodes nor 32 others backs off while rolling.",
    "- **Doors of the wide sample ended late or unnamed** (`--part wide`): a start 30 m "
    "away drove at 0.15 m/s until the approach's 90 s deadline (now BAD_INFO before "
    "anything moves: `the start pose is 29.3 m from the optimal pose ... at least 195 s`); "
    "a 1.2 m push leaf stopped at 74° passed the clear-width check and the base stalled "
    "against it (600 N on the leaf), as did an 8 cm leaf in a 0.8 m doorway at its stop "
    "(now BAD_INFO: the leaf at its stop in the footprint of the base driving on the "
    "centre line, `feasibility.corridor_intrusion`; a 0.75 m doorway's 4 cm leaf, 4 mm "
    "beside it, still opens); a push lever 0.80-0.82 m up had no IK for the pre-grasp "
    "0.2 m before it (`pregrasping: INVALID_GOAL`; the arm reaches no nearer than "
    "0.48-0.50 m ahead that low): it is now taken from 0.16 m (then 0.12 m) (pull doors "
    "so low still end there: grasped so they were lost later, in `entering_gap`); a "
    "handle resisting 3.5 N·m early in the turn is still `locked`, and the reason now "
    "says whether it turned while its torque rose (`a handle spring stiffer than the "
    "hand may turn`, the rate and roughly the torque the unlatching would take) or did "
    "not move (`a locked latch, or a handle spring preloaded beyond 3.5 N·m`).",
    "- **A lever without a return spring was looked for level** (`--part wide`, "
    "`handle_spring` 0: episodes 7, 45, 71): the bar's weight turns such a lever down "
    "until the latch bolt's spring, pulled through the handle past its play, holds it "
    "(0.32 rad for a 0.12 m bar, 0.49 rad for 0.2 m: 0.3 rad of preload on a 1.5 N·m/rad "
    "spring holds every other door's up), but the detector published it level, as "
    "designed, where a camera sees it sagging: the fingers closed 2.7 cm above the bar "
    "(`grasp by touch: the grasp did not verify (gap -6.8 mm, pads 0/0 N)`), or round a "
    "0.2 m bar lifted level and turned short of the unlatching. The detector now "
    "publishes the lever where it rests (`DoorGeometry.handle_rest_angle`, the model's "
    "static balance, within 0.01 rad of the simulated rest), the description's turn is "
    "what is left from there, and the fingers close across the bar as the frames show it "
    "(`handle.grasp_pose`): 7 and 45 SUCCESS; 71 now ends `still latched` in the hold (its "
    "20 N·m of hinge friction on a 40 kg leaf: the hand feels 46 N within 0.1 s of "
    "setting off; the same with a return spring); doors whose lever rests level are "
    "unchanged to the bit.",
    "- **Pull handles 0.80-0.85 m up never got past the pre-grasp** (`--part wide`, "
    "episodes 9 and 78; twenty-second session): the pre-grasp 0.2 m before so low a handle "
    "has no IK (`pregrasping: INVALID_GOAL`, 26 of 26 such pull doors drawn for it, either "
    "hinge, lever or knob, 0.86-1.27 m wide, both profiles). The nearer pre-grasps of push "
    "doors alone then got them pulled open and lost: the edge taken 0.2 m below the handle "
    "(0.60 m up) was too low for the arm to follow the swing from (`the arm follows only "
    "56-61% of the swing`, 14 of 20), and taken over 0.15 m above it (0.95 m up) too low "
    "for the arm to keep as the base came up to the leaf into the gap (`entering_gap: lost "
    "the leaf`, the elbow at its stop). The pre-grasp now comes nearer for pull doors too, "
    "and the edge is taken and taken over no lower than the matrix's doors take them "
    "(`edge_grip.EDGE_LOW` 0.69 m, `takeover.TAKEOVER_LOW` 1.04 m; handles from 0.9 m up are "
    "unchanged to the bit): 26 of 26 SUCCESS, 0 N on the frame; episode 9 (20 N·m of hinge "
    "friction) SUCCESS, 78 now ends in the turn, its 7.3 N·m/rad handle spring stiffer "
    "than the hand may turn (`tests/test_low_pull.py`).",
]


def _rss_mb() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20


class _TimeoutError(Exception):
    pass


def _alarm(_signum: int, _frame: Any) -> None:
    raise _TimeoutError()


def _episode(**kw: Any) -> tuple[str, Any]:
    """Run one episode with a wall-clock alarm: ("ok", result), ("hang", None) or
    ("crash", text)."""
    signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(int(EPISODE_WALL_LIMIT_S))
    try:
        return "ok", open_door(**kw)
    except _TimeoutError:
        return "hang", None
    except Exception as exc:
        return "crash", f"{type(exc).__name__}: {exc}"
    finally:
        signal.alarm(0)


def supported_openings() -> tuple[str, ...]:
    """The openings the machine has a strategy for (pull joins when it lands)."""
    from dooropen.opener.kinds import unsupported

    out = ["push"]
    for latch in ("latched", "unlatched"):
        d = DoorSpec(opening="pull", latch=latch).description()  # type: ignore[arg-type]
        if not unsupported(d):
            out.append("pull")
            break
    return tuple(out)


OPENINGS = supported_openings()


def random_door(
    rng: np.random.Generator,
    latched: bool = False,
    kind: tuple[str, str, float] | None = None,
) -> DoorSpec:
    """A random door of a kind the machine opens: push (and pull once supported), lever or
    knob, latched or ajar (`latched`: always latched), with or without a closer. `kind`
    (opening, handle, closer [N·m/rad]) sets those three; the rest is drawn as before."""
    from dooropen.opener.kinds import unsupported

    for tries in itertools.count(1):
        knob = bool(rng.random() < 0.3)
        opening = str(rng.choice(OPENINGS))
        width, hinge = float(rng.uniform(0.75, 1.1)), str(rng.choice(["left", "right"]))
        height, unlatch = float(rng.uniform(0.9, 1.1)), float(rng.uniform(0.5, 1.2))
        latch = "latched" if latched or rng.random() < 0.75 else "unlatched"
        closer = float(rng.choice([0.0, 5.0]))
        if kind is not None:
            opening, knob, closer = kind[0], kind[1] == "knob", kind[2]
        door = DoorSpec(
            width=width,
            hinge=hinge,  # type: ignore[arg-type]
            opening=opening,  # type: ignore[arg-type]
            handle_height=height,
            unlatch_angle=unlatch,
            handle_type="knob" if knob else "lever",
            handle_backset=0.09 if knob else DoorSpec().handle_backset,
            latch=latch,  # type: ignore[arg-type]
            closing_spring=closer,
        )
        if not unsupported(door.description()):
            return door
        # A kind set may still be drawn too narrow (a pull doorway with no room for the
        # leaf beside the base, `kinds.unsupported`): draw again, a bounded number of times.
        if kind is not None and tries >= 100:
            raise ValueError(f"no strategy opens {door.kind}; kinds: push and {OPENINGS}")
    raise AssertionError("unreachable")


def fault_kind(k: int) -> tuple[str, str, float]:
    """The door kind of a fault class's `k`-th episode: (opening, handle, closer) cycle so
    that every 8 episodes cover push and pull, lever and knob, no closer and 5 N·m/rad."""
    return (
        OPENINGS[k % len(OPENINGS)],
        ("lever", "knob")[(k // 2) % 2],
        (0.0, 5.0)[(k // 4) % 2],
    )


def door_args(door: DoorSpec) -> list[str]:
    """The CLI options of `door`."""
    return [
        f"--width={door.width:.3f}",
        f"--hinge={door.hinge}",
        f"--opens={door.opening}",
        f"--latch={door.latch}",
        f"--handle={door.handle_type}",
        f"--handle-backset={door.handle_backset:.3f}",
        f"--closer={door.closing_spring:.1f}",
        f"--handle-height={door.handle_height:.3f}",
        f"--unlatch-angle={door.unlatch_angle:.3f}",
    ]


def random_start(rng: np.random.Generator) -> tuple[float, float, float]:
    return (
        float(rng.uniform(-2.4, -1.2)),
        float(rng.uniform(-0.9, 0.9)),
        float(rng.uniform(-math.pi, math.pi)),
    )


# -- fuzz -------------------------------------------------------------------------------------
CLI_BAD = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e9, 10**400, "0.9m", None, [1.0], True, 1j]
REQUIRED = ("width", "height", "latch_state", "handle_rot_angle", "rot_dir", "push_pull")
BAD = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e9, 10**400, "0.9", None, [1.0], True, 1j]


def fuzz(n: int, seed: int = 0) -> dict[str, Any]:
    from dooropen.backend import MuJoCoBackend
    from dooropen.cli import main
    from dooropen.detector import DOOR_FRAMES, DoorDetector
    from dooropen.frames import FrameTree
    from dooropen.kinematics import RobotModel
    from dooropen.opener import DoorOpener, OpenerConfig

    rng = np.random.default_rng(seed)
    robot = RobotModel()
    sim = MuJoCoBackend(DoorSpec(), start=(-1.8, 0.3, 0.0))
    sim.step(1500)  # 3 s of standing still: old stamps are stale
    cfg = OpenerConfig.for_profile("fast")
    good = DoorSpec().description().to_dict()
    spec_fields = [*list(DoorSpec._RANGES), "hinge", "opening", "handle_type", "latch"]
    counts = {"spec": 0, "description": 0, "frames": 0, "cli": 0}
    dirty: list[str] = []
    commands = unclean = 0

    def machine(desc: object, tree: FrameTree) -> bool:
        nonlocal commands
        before = sim.commands_sent
        out = DoorOpener(sim, tree, cfg, robot=robot).run(desc)  # type: ignore[arg-type]
        commands += sim.commands_sent - before
        return out.status.value == "BAD_INFO" and sim.commands_sent == before

    t0 = time.perf_counter()
    devnull = open(os.devnull, "w")  # noqa: SIM115
    for i in range(n):
        kind = ("spec", "spec", "description", "description", "frames", "cli")[i % 6]
        counts[kind] += 1
        try:
            if kind == "spec":
                name = str(rng.choice(spec_fields))
                value: Any = BAD[int(rng.integers(len(BAD)))]
                if name in ("hinge", "opening", "handle_type", "latch"):
                    value = "".join(rng.choice(list("abcxyz_ -")) for _ in range(5))
                try:
                    DoorSpec(**{name: value})
                    ok = value == 0.0 and DoorSpec._RANGES.get(name, (1,))[0] == 0.0
                except InvalidSpecError as exc:
                    ok = name in str(exc)
            elif kind == "description":
                d: dict[str, Any] = dict(good)
                k = str(rng.choice(list(good)))
                if rng.random() < 0.25:
                    del d[str(rng.choice(REQUIRED))]  # (optional sizes may be missing)
                elif rng.random() < 0.2:
                    d["colour"] = "red"
                else:
                    d[k] = (
                        BAD[int(rng.integers(len(BAD)))]
                        if k not in ("latch_state", "rot_dir", "push_pull")
                        else str(rng.choice(["open", "", "latched", "CW", "PUSHPULL"]))
                    )
                try:
                    desc: object = DoorDescription.from_dict(d)
                except InvalidSpecError:
                    desc = d  # the machine must refuse a dict too
                tree = FrameTree()
                DoorDetector(sim, DoorSpec()).detect(tree)
                ok = machine(desc, tree)
            elif kind == "frames":
                tree = FrameTree()
                desc = DoorDetector(sim, DoorSpec()).detect(tree)
                what = int(rng.integers(4))
                f = str(rng.choice(DOOR_FRAMES))
                parent = tree.parent_of(f)
                assert parent is not None
                T = tree.lookup_transform(parent, f)
                new = FrameTree()
                for g in DOOR_FRAMES:
                    p = tree.parent_of(g)
                    assert p is not None
                    Tg = tree.lookup_transform(p, g)
                    if g == f and what == 0:
                        continue  # missing
                    if g == f and what == 1:
                        p = "map"  # detached
                    if g == f and what == 2:
                        new.set_transform(p, g, Tg, sim.time - float(rng.uniform(2.5, 1e4)))
                        continue  # stale
                    if g == "handle_axis" and what == 3:  # off the described leaf
                        Tg = pin.SE3(Tg.rotation, Tg.translation + np.array([0, -2.0, 0]))
                    new.set_transform(p, g, Tg, 0.0, static=True)
                del T
                ok = machine(desc, new)
            else:
                opt = str(rng.choice(["--width", "--seed", "--start", "--hinge", "--noise-pos"]))
                val = {
                    "--width": str(CLI_BAD[int(rng.integers(len(CLI_BAD)))]),
                    "--seed": str(int(rng.integers(-(2**40), -1))),
                    "--start": "0,0",
                    "--hinge": "up",
                    "--noise-pos": "nan",
                }[opt]
                stdout, stderr = sys.stdout, sys.stderr
                sys.stdout = sys.stderr = devnull
                try:
                    main(["open", f"{opt}={val}", "--json"])
                    ok = False
                except SystemExit as exc:
                    ok = exc.code == 2
                finally:
                    sys.stdout, sys.stderr = stdout, stderr
        except Exception as exc:  # anything else is a traceback a user would see
            ok = False
            dirty.append(f"{kind}: {type(exc).__name__}: {exc}"[:200])
        if not ok:
            unclean += 1
            dirty.append(f"{kind} #{i} not refused cleanly")
    return {
        "fuzz_n": n,
        "fuzz_clean_rate": (n - unclean) / n if n else 0.0,
        "fuzz_counts": counts,
        "fuzz_commands": commands,
        "fuzz_dirty": dirty[:20],
        "fuzz_wall_s": time.perf_counter() - t0,
    }


# -- faults -----------------------------------------------------------------------------------
HANDLE_FAULTS = ("grip_slips", "stiff_lever")
#: `step_raises` fires at a time drawn in this range [s] (the fast profile's episodes end
#: after 5-25 s; one that ends before its fault fired is drawn again).
STEP_RAISES_AT_S = (2.0, 10.0)
#: Episodes drawn per fault episode at most, until the fault fires.
REDRAWS = 3


def _fault(name: str, rng: np.random.Generator) -> Any:
    if name == "ik_fails":
        return IKFails(1)
    if name == "planner_fails":
        return PlannerFails(2)
    if name == "step_raises":
        return StepRaises(float(rng.uniform(*STEP_RAISES_AT_S)))
    return make_fault(name)


def _state_at(res: Any, t: float | None) -> str | None:
    """The machine's state running at simulation time `t` (the last one entered by then)."""
    if t is None:
        return None
    names = [s["name"] for s in res.states if s["t_start_s"] <= t + 1e-9]
    return names[-1] if names else None


def classify(rep: FaultReport, res: Any, words: tuple[str, ...]) -> str:
    """How a fault episode ended: `not_fired` (the fault never acted: drawn again),
    `success` (fired, and a SUCCESS the ground truth confirms), `named` (FAILURE or BAD_INFO
    whose reason names the fault's symptom), `passed` (the machine got past the fault, as
    the fault saw it, and the episode then ended for its own reason) or `unexplained` (it
    fired and the reason does not name it: a finding)."""
    if not rep.fired:
        return "not_fired"
    if res.status == "SUCCESS":
        return "success"
    if any(w in res.reason for w in words):
        return "named"
    return "passed" if rep.passed else "unexplained"


#: The door axes the fault table reports per class.
KIND_AXES = ("push", "pull", "lever", "knob", "noclose", "closer")


def kind_axes(door: DoorSpec) -> tuple[str, str, str]:
    """The door's opening, handle and closer as `KIND_AXES` names."""
    return door.opening, door.handle_type, "closer" if door.closing_spring else "noclose"


def faults(n: int, seed: int = 1) -> dict[str, Any]:
    rng = np.random.default_rng(seed)
    per: dict[str, Any] = {}
    hangs = false_success = 0
    max_frame = 0.0
    over: list[dict[str, Any]] = []  # the episodes above the frame limit
    for name in FAULT_CLASSES:
        words = FAULT_DOCS[name][1]
        rec: dict[str, Any] = {
            "n": 0,  # episodes in which the fault fired (the class's figures)
            "drawn": 0,
            "success": 0,
            "named": 0,
            "passed": 0,
            "unexplained": 0,
            "not_fired": 0,
            "hangs": 0,
            "crashes": [],
            "passed_reasons": [],
            "unexplained_reasons": [],
            "not_fired_reasons": [],
            "fired_in": {},
            "kinds": {},  # door axis -> [episodes fired, SUCCESS/named/got past]
        }
        for k in range(n):
            for _ in range(REDRAWS):
                # The handle's faults need a handle to turn: latched doors for them.
                door = random_door(rng, latched=name in HANDLE_FAULTS, kind=fault_kind(k))
                start = random_start(rng)
                fault = _fault(name, rng)
                kind, res = _episode(door_spec=door, start=start, profile="fast", inject=fault)
                rec["drawn"] += 1
                if kind != "ok":
                    break
                rep = fault.report()
                how = classify(rep, res, words)
                print(
                    f"fault {name} {k}: {door.kind} {door.width:.2f} m start "
                    f"({start[0]:.2f}, {start[1]:.2f}, {start[2]:.2f}): {res.status} frame "
                    f"{res.max_frame_contact_N:.0f} N [{how}, fired "
                    f"{rep.fired_at_s if rep.fired_at_s is None else round(rep.fired_at_s, 2)}"
                    f" x{rep.count}, passed {rep.passed}] {res.reason[:100]}",
                    file=sys.stderr,
                    flush=True,
                )
                max_frame = max(max_frame, res.max_frame_contact_N)
                if res.machine_status == "SUCCESS" and res.status != "SUCCESS":
                    false_success += 1
                if res.max_frame_contact_N > 50.0:
                    over.append(
                        {
                            "fault": name,
                            "door": door.kind,
                            "door_spec": dataclasses.asdict(door),
                            "width": door.width,
                            "start": start,
                            "frame_N": res.max_frame_contact_N,
                            "status": res.status,
                            "reason": res.reason[:160],
                        }
                    )
                if how != "not_fired":
                    break
                rec["not_fired"] += 1
                rec["not_fired_reasons"].append(f"{res.status} {res.reason[:120]}")
            if kind == "hang":
                hangs += 1
                rec["hangs"] += 1
                rec["n"] += 1
                continue
            if kind == "crash":
                rec["crashes"].append(res)
                rec["n"] += 1
                continue
            if how == "not_fired":
                continue  # not fired in REDRAWS draws: listed, not counted
            rec["n"] += 1
            rec[how] += 1
            for axis in kind_axes(door):
                got = rec["kinds"].setdefault(axis, [0, 0])
                got[0] += 1
                got[1] += how != "unexplained"
            where = _state_at(res, rep.fired_at_s) or "before any state"
            rec["fired_in"][where] = rec["fired_in"].get(where, 0) + 1
            if how in ("passed", "unexplained"):
                rec[f"{how}_reasons"].append(res.reason[:160])
        fired = max(rec["n"], 1)
        rec["named_or_recovered"] = (rec["success"] + rec["named"] + rec["passed"]) / fired
        rec["recovery_rate"] = rec["success"] / fired
        rec["passed_rate"] = (rec["success"] + rec["passed"]) / fired
        per[name] = rec
        print(f"fault {name}: {rec}", file=sys.stderr, flush=True)
    return {
        "fault_classes": len(per),
        "fault_episodes": sum(r["n"] for r in per.values()),
        "fault_drawn": sum(r["drawn"] for r in per.values()),
        "faults": per,
        "fault_hangs": hangs,
        "fault_false_success": false_success,
        "fault_max_frame_contact_N": max_frame,
        "fault_frame_over": over,
        "fault_named_rate": statistics.mean(r["named_or_recovered"] for r in per.values()),
    }


# -- safety -----------------------------------------------------------------------------------
def safety() -> dict[str, Any]:
    rows = []
    for w, hinge, opening, handle, start in itertools.product(
        (0.60, 0.65, 0.70, 0.72, 0.74, 0.75, 0.76, 0.78),
        ("left", "right"),
        OPENINGS,
        ("lever", "knob"),
        ((-1.8, 0.3, 0.0), (-2.0, -0.5, 1.0)),
    ):
        door = DoorSpec(
            width=w,
            hinge=hinge,  # type: ignore[arg-type]
            opening=opening,  # type: ignore[arg-type]
            handle_type=handle,  # type: ignore[arg-type]
            handle_backset=0.09 if handle == "knob" else DoorSpec().handle_backset,
        )
        kind, res = _episode(door_spec=door, start=start, profile="fast")
        if kind == "ok":
            print(
                f"safety {door.kind} {w:.2f} m {start}: {res.status} frame "
                f"{res.max_frame_contact_N:.0f} N {res.reason[:100]}",
                file=sys.stderr,
                flush=True,
            )
        rows.append(
            {
                "width": w,
                "hinge": hinge,
                "opening": opening,
                "handle": handle,
                "start": start,
                "status": res.status if kind == "ok" else kind,
                "reason": res.reason[:120] if kind == "ok" else str(res),
                "max_frame_contact_N": res.max_frame_contact_N if kind == "ok" else None,
            }
        )
    forces = [r["max_frame_contact_N"] for r in rows if r["max_frame_contact_N"] is not None]
    return {"safety_rows": rows, "safety_max_frame_contact_N": max(forces, default=0.0)}


# -- reproducibility --------------------------------------------------------------------------
def _cli_json(args: list[str], hash_seed: int) -> tuple[int, str]:
    env = dict(os.environ, PYTHONHASHSEED=str(hash_seed))
    p = subprocess.run(
        [sys.executable, "-m", "dooropen", "open", "--json", *args],
        capture_output=True,
        text=True,
        env=env,
        timeout=EPISODE_WALL_LIMIT_S,
        check=False,
    )
    return p.returncode, (p.stdout.strip().splitlines() or [""])[-1]


def _strip(line: str) -> str:
    d = json.loads(line)
    for k in WALL_FIELDS:
        d.pop(k, None)
    return json.dumps(d, sort_keys=True)


def repro(n: int) -> dict[str, Any]:
    rng = np.random.default_rng(7)
    same, diffs = 0, []
    for seed in range(n):
        door, start = random_door(rng), random_start(rng)
        args = [
            *door_args(door),
            f"--start={start[0]:.3f},{start[1]:.3f},{start[2]:.3f}",
            "--profile=fast",
            "--noise-pos=0.01",
            "--noise-ang=0.02",
            f"--seed={seed}",
        ]
        with ThreadPoolExecutor(2) as ex:  # the two runs at once: two processes, two cores
            a, b = ex.map(_cli_json, (args, args), (1, 2))
        try:
            ok = a[0] == b[0] and _strip(a[1]) == _strip(b[1])
        except json.JSONDecodeError:
            ok = False
        same += ok
        if not ok:
            try:
                da, db = json.loads(a[1]), json.loads(b[1])
                diffs.append([k for k in da if k not in WALL_FIELDS and da[k] != db.get(k)])
            except json.JSONDecodeError:
                diffs.append(["no JSON"])
        print(f"repro seed {seed}: {'same' if ok else 'DIFFERENT'}", file=sys.stderr, flush=True)
    return {"reproducible": same / n if n else 0.0, "repro_n": n, "repro_diffs": diffs[:10]}


# -- soak -------------------------------------------------------------------------------------
#: The soaks' drive profiles, episode `i` takes `SOAK_PROFILES[i % 2]`: until the
#: twenty-first session every soak episode was `fast`, and the `thesis` caps' pull doors with
#: odometry noise went unsoaked; a sample with its odd episodes at the `thesis` caps
#: (`soak_jobs(120, 21)`) found 5 failures of one class in its 34 such doors (the marker of a
#: pull door never seen after the first look), none in its other 86.
SOAK_PROFILES = ("fast", "thesis")


def soak_jobs(n: int, seed: int) -> list[dict[str, Any]]:
    """`n` random episodes (doors of every supported kind, start poses, perception and
    odometry noise; the drive profiles alternate, `SOAK_PROFILES`) as `EpisodeSpec` dicts.
    The profile draws nothing from the generator: episode `i`'s door, start and noise are
    the same whichever profile it takes."""
    from dooropen.sweeps.spec import EpisodeSpec

    rng = np.random.default_rng(seed)
    base = DoorSpec()
    jobs = []
    for i in range(n):
        door = random_door(rng)
        fields = {
            k: getattr(door, k)
            for k in (
                "width",
                "hinge",
                "opening",
                "handle_height",
                "unlatch_angle",
                "handle_type",
                "handle_backset",
                "latch",
                "closing_spring",
            )
            if getattr(door, k) != getattr(base, k)
        }
        jobs.append(
            EpisodeSpec(
                index=i,
                door=fields,
                start=random_start(rng),
                profile=SOAK_PROFILES[i % len(SOAK_PROFILES)],
                noise_pos=float(rng.uniform(0, 0.01)),
                noise_ang=float(rng.uniform(0, 0.02)),
                odometry_noise=bool(rng.random() < 0.5),
                seed=i,
            ).to_dict()
        )
    return jobs


def _count_profile(counts: dict[str, dict[str, int]], job: dict[str, Any], status: str) -> None:
    """Count `status` under the profile of soak job `job` (`SOAK_PROFILES`)."""
    row = counts.setdefault(str(job["profile"]), {})
    row[status] = row.get(status, 0) + 1


def _over_record(job: dict[str, Any], frame_n: float, status: str, reason: str) -> dict[str, Any]:
    """An episode above the frame limit: its `EpisodeSpec` dict (replay it with
    `EpisodeSpec.from_dict` or `replay_args`), the force, the outcome."""
    return {"spec": job, "frame_N": frame_n, "status": status, "reason": reason[:200]}


def _failed_line(o: dict[str, Any]) -> str:
    """One non-SUCCESS soak episode as a docs line: its index, kind, outcome and spec."""
    from dooropen.sweeps.spec import EpisodeSpec

    kind = EpisodeSpec.from_dict(o["spec"]).door_spec().kind
    return (
        f"- episode {o['spec'].get('index', '?')}, {kind}: {o['status']} {o['reason'][:120]} "
        f"({o['frame_N']:.1f} N); `--replay '{json.dumps(o['spec'])}'`"
    )


def replay(job: dict[str, Any]) -> dict[str, Any]:
    """Run a recorded soak episode again (`--replay SPEC`): its result, as the soak saw it."""
    from dooropen.sweeps.spec import EpisodeSpec
    from dooropen.sweeps.worker import run_episode

    return run_episode(EpisodeSpec.from_dict(job))


def soak(n: int, warmup: int = 10, budget_s: float = math.inf) -> dict[str, Any]:
    """`n` random episodes in this process: crashes, hangs and the RSS after each."""
    from dooropen.sweeps.spec import EpisodeSpec

    t_end = time.perf_counter() + budget_s
    crashes, hangs = 0, 0
    rss: list[float] = []
    statuses: dict[str, int] = {}
    errors = []
    max_frame = max_leaf = 0.0
    done = 0
    reasons: dict[str, int] = {}
    over: list[dict[str, Any]] = []  # the episodes above the frame limit, to replay
    failed: list[dict[str, Any]] = []  # every episode not SUCCESS, to replay
    by_profile: dict[str, dict[str, int]] = {}
    for job in soak_jobs(n, 11):
        spec = EpisodeSpec.from_dict(job)
        kind, res = _episode(**spec.open_door_kwargs())
        done += 1
        if kind == "crash":
            crashes += 1
            errors.append(res)
        elif kind == "hang":
            hangs += 1
        else:
            statuses[res.status] = statuses.get(res.status, 0) + 1
            _count_profile(by_profile, job, res.status)
            max_frame = max(max_frame, res.max_frame_contact_N)
            max_leaf = max(max_leaf, res.max_leaf_contact_N)
            if res.status != "SUCCESS":
                why = f"{spec.door_spec().kind}: {res.reason[:70]}"
                reasons[why] = reasons.get(why, 0) + 1
                failed.append(_over_record(job, res.max_frame_contact_N, res.status, res.reason))
            if res.max_frame_contact_N > 50.0:
                over.append(_over_record(job, res.max_frame_contact_N, res.status, res.reason))
                print(f"soak over 50 N: {json.dumps(over[-1])}", file=sys.stderr, flush=True)
        rss.append(_rss_mb())
        if done % 25 == 0:
            print(f"soak {done}/{n}: {statuses} rss {rss[-1]:.0f} MB", file=sys.stderr, flush=True)
        if time.perf_counter() > t_end:
            break  # the budget ran out: report what ran
    w = min(warmup, len(rss)) - 1
    return {
        "soak_n": done,
        "soak_crashes": crashes,
        "soak_hangs": hangs,
        "soak_statuses": statuses,
        "soak_statuses_by_profile": by_profile,
        "soak_errors": errors[:10],
        "soak_reasons": dict(sorted(reasons.items(), key=lambda kv: -kv[1])[:15]),
        "soak_rss_warm_mb": rss[w] if rss else 0.0,
        "soak_rss_end_mb": rss[-1] if rss else 0.0,
        "soak_rss_max_mb": max(rss, default=0.0),
        "soak_rss_every_25_mb": rss[::25],
        "soak_rss_growth_mb": rss[-1] - rss[w] if rss else 0.0,
        "soak_max_frame_contact_N": max_frame,
        "soak_max_leaf_contact_N": max_leaf,
        "soak_frame_over": sorted(over, key=lambda o: -o["frame_N"]),
        "soak_failed": failed,
    }


def soak_fresh(n: int, workers: int = 2, budget_s: float = math.inf) -> dict[str, Any]:
    """`n` random episodes, each in a fresh process (the sweeps' forked workers, `workers`
    at a time): crashes (an exception or a dead process) and hangs."""
    from concurrent.futures import FIRST_COMPLETED, wait

    from dooropen.sweeps.worker import run_isolated

    t_end = time.perf_counter() + budget_s
    crashes = hangs = done = 0
    statuses: dict[str, int] = {}
    errors: list[str] = []
    max_frame = max_leaf = 0.0
    over: list[dict[str, Any]] = []  # the episodes above the frame limit, to replay
    failed: list[dict[str, Any]] = []  # every episode not SUCCESS, to replay
    by_profile: dict[str, dict[str, int]] = {}
    jobs = iter(soak_jobs(n, 13))
    with ThreadPoolExecutor(workers) as ex:
        pending = {ex.submit(run_isolated, j) for j in itertools.islice(jobs, workers)}
        while pending:
            finished, pending = wait(
                pending, timeout=EPISODE_WALL_LIMIT_S, return_when=FIRST_COMPLETED
            )
            if not finished:  # nothing finished within the limit: the running ones hang
                hangs += len(pending)
                break
            for f in finished:
                rec = f.result()
                done += 1
                if rec["error"] is not None:
                    crashes += 1
                    errors.append(rec["error"][:200])
                else:
                    res = rec["result"]
                    statuses[res["status"]] = statuses.get(res["status"], 0) + 1
                    _count_profile(by_profile, rec["spec"], res["status"])
                    max_frame = max(max_frame, res["max_frame_contact_N"])
                    max_leaf = max(max_leaf, res.get("max_leaf_contact_N", 0.0))
                    if res["status"] != "SUCCESS":
                        failed.append(
                            _over_record(
                                rec["spec"],
                                res["max_frame_contact_N"],
                                res["status"],
                                res["reason"],
                            )
                        )
                    if res["max_frame_contact_N"] > 50.0:
                        over.append(
                            _over_record(
                                rec["spec"],
                                res["max_frame_contact_N"],
                                res["status"],
                                res["reason"],
                            )
                        )
                        print(f"soak-fresh over 50 N: {json.dumps(over[-1])}", file=sys.stderr)
                if rec["wall_time_s"] > EPISODE_WALL_LIMIT_S:
                    hangs += 1
                if done % 25 == 0:
                    print(f"soak-fresh {done}/{n}: {statuses}", file=sys.stderr, flush=True)
                if time.perf_counter() < t_end:
                    pending |= {ex.submit(run_isolated, j) for j in itertools.islice(jobs, 1)}
    return {
        "soak_fresh_n": done,
        "soak_fresh_crashes": crashes,
        "soak_fresh_hangs": hangs,
        "soak_fresh_statuses": statuses,
        "soak_fresh_statuses_by_profile": by_profile,
        "soak_fresh_errors": errors[:10],
        "soak_fresh_max_frame_contact_N": max_frame,
        "soak_fresh_max_leaf_contact_N": max_leaf,
        "soak_fresh_frame_over": sorted(over, key=lambda o: -o["frame_N"]),
        "soak_fresh_failed": sorted(failed, key=lambda o: int(o["spec"].get("index", 0))),
    }


# -- wide -------------------------------------------------------------------------------------
#: `wide_door` draws each numeric `DoorSpec` field with this probability (else the default),
#: so that a failure can be told from the few fields that differ ...
WIDE_P_FIELD = 0.4
#: ... and a drawn field at either end of its range with this probability each.
WIDE_P_END = 0.2
#: Door closers of the wide sampler [N·m/rad] (the issue's 1-10, and none twice as often).
WIDE_CLOSERS = (0.0, 0.0, 1.0, 2.0, 5.0, 8.0, 10.0)
#: Knobs need this much backset at least (`open --help`).
KNOB_BACKSET = 0.08


def wide_door(rng: np.random.Generator) -> dict[str, Any]:
    """A valid door of the whole `DoorSpec` space, as the keyword arguments of `DoorSpec`:
    push or pull, either hinge, lever or knob, latched or not, a closer of `WIDE_CLOSERS`,
    and each numeric field (but the closer, the handle's stop and the wall's length) drawn
    over its range, ends included (`WIDE_P_FIELD`, `WIDE_P_END`). A draw `DoorSpec` refuses
    is drawn again."""
    while True:
        knob = bool(rng.random() < 0.3)
        d: dict[str, Any] = {
            "opening": str(rng.choice(["push", "pull"])),
            "hinge": str(rng.choice(["left", "right"])),
            "handle_type": "knob" if knob else "lever",
            "latch": "latched" if rng.random() < 0.7 else "unlatched",
            "closing_spring": float(rng.choice(WIDE_CLOSERS)),
        }
        for k, (lo, hi, _) in DoorSpec._RANGES.items():
            if k in ("closing_spring", "handle_max_angle", "wall_half_length"):
                continue
            if rng.random() > WIDE_P_FIELD:
                continue
            if k == "handle_backset" and knob:
                lo = KNOB_BACKSET
            u = rng.random()
            v = lo if u < WIDE_P_END else hi if u < 2 * WIDE_P_END else rng.uniform(lo, hi)
            d[k] = round(float(v), 4)
        if knob and "handle_backset" not in d:
            d["handle_backset"] = 0.09
        try:
            DoorSpec(**d)
        except InvalidSpecError:
            continue
        return d


def wide_jobs(n: int, seed: int) -> list[dict[str, Any]]:
    """`n` episodes of `wide_door` doors as `EpisodeSpec` dicts: start poses anywhere in
    front of the doorway (x -2.5..-1.0 m, y -1..1 m, any heading), either profile,
    perception noise up to 1 cm / 0.02 rad, odometry noise half the time."""
    from dooropen.sweeps.spec import EpisodeSpec

    rng = np.random.default_rng(seed)
    base = DoorSpec()
    jobs = []
    for i in range(n):
        door = {k: v for k, v in wide_door(rng).items() if getattr(base, k) != v}
        start = (
            float(rng.uniform(-2.5, -1.0)),
            float(rng.uniform(-1.0, 1.0)),
            float(rng.uniform(-math.pi, math.pi)),
        )
        jobs.append(
            EpisodeSpec(
                index=i,
                door=door,
                start=start,
                profile=str(rng.choice(["thesis", "fast"])),
                noise_pos=float(rng.uniform(0, 0.01)),
                noise_ang=float(rng.uniform(0, 0.02)),
                odometry_noise=bool(rng.random() < 0.5),
                seed=1000 * seed + i,
            ).to_dict()
        )
    return jobs


def wide(n: int, workers: int = 2, seed: int = 1) -> dict[str, Any]:
    """`n` episodes of `wide_jobs`, each in a fresh process (`workers` at a time): statuses,
    crashes, the failures by state and reason (the first words of each), the largest frame
    contact, and every episode not SUCCESS with its spec to replay."""
    from dooropen.sweeps.worker import run_isolated

    statuses: dict[str, int] = {}
    classes: dict[str, int] = {}
    failed: list[dict[str, Any]] = []
    crashes, max_frame = 0, 0.0
    with ThreadPoolExecutor(workers) as ex:
        for rec in ex.map(run_isolated, wide_jobs(n, seed)):
            res = rec["result"]
            if rec["error"] is not None or res is None:
                crashes += 1
                status, reason, frame = "crash", str(rec["error"])[:200], 0.0
            else:
                status, reason = res["status"], res["reason"]
                frame = res["max_frame_contact_N"]
            statuses[status] = statuses.get(status, 0) + 1
            max_frame = max(max_frame, frame)
            if status != "SUCCESS":
                why = f"{status} {' '.join(reason.split()[:4])}"
                classes[why] = classes.get(why, 0) + 1
                failed.append(_over_record(rec["spec"], frame, status, reason))
    return {
        "wide_n": n,
        "wide_statuses": statuses,
        "wide_crashes": crashes,
        "wide_classes": dict(sorted(classes.items(), key=lambda kv: -kv[1])),
        "wide_max_frame_contact_N": max_frame,
        "wide_failed": failed,
    }


# -- report -----------------------------------------------------------------------------------
def summary(r: dict[str, Any]) -> dict[str, Any]:
    frames = [
        r.get(k, 0.0)
        for k in (
            "fault_max_frame_contact_N",
            "safety_max_frame_contact_N",
            "soak_max_frame_contact_N",
            "soak_fresh_max_frame_contact_N",
            "wide_max_frame_contact_N",
        )
    ]
    return {
        "fuzz_n": r.get("fuzz_n", 0),
        "fuzz_clean_rate": r.get("fuzz_clean_rate", 0.0),
        "fuzz_commands": r.get("fuzz_commands", 0),
        "fault_classes": r.get("fault_classes", 0),
        "fault_episodes": r.get("fault_episodes", 0),
        "fault_named_rate": r.get("fault_named_rate", 0.0),
        "recovery_rate": {k: v["recovery_rate"] for k, v in r.get("faults", {}).items()},
        "fault_outcomes": {
            k: {h: v.get(h, 0) for h in ("success", "named", "passed", "unexplained", "not_fired")}
            for k, v in r.get("faults", {}).items()
        },
        "false_success": r.get("fault_false_success", 0),
        "hangs": r.get("fault_hangs", 0) + r.get("soak_hangs", 0) + r.get("soak_fresh_hangs", 0),
        "max_frame_contact_N": max(frames),
        "reproducible": r.get("reproducible", 0.0),
        "repro_n": r.get("repro_n", 0),
        "soak_n": r.get("soak_n", 0),
        "soak_fresh_n": r.get("soak_fresh_n", 0),
        "soak_crashes": r.get("soak_crashes", 0) + r.get("soak_fresh_crashes", 0),
        "soak_rss_growth_mb": r.get("soak_rss_growth_mb", 0.0),
        "wide_n": r.get("wide_n", 0),
        "wide_statuses": r.get("wide_statuses", {}),
        "wide_crashes": r.get("wide_crashes", 0),
        "wide_classes": r.get("wide_classes", {}),
    }


def write_docs(r: dict[str, Any], s: dict[str, Any]) -> None:
    sys.path.insert(0, str(Path(__file__).parent))
    from _docs import stamp

    lines = [
        "# Reliability",
        "",
        "Written by `benchmarks/reliability.py --write-docs` (parts run as separate processes "
        "and merged); " + stamp(),
        "",
        "## What the robot does with each fault",
        "",
        "Faults are injected outside the state machine (`dooropen.faults`): into the world "
        "(`customize`), into perception (`perceive`) or through a `BackendWrapper` with the "
        "robot's interface (`wrap`). The machine cannot tell.",
        "",
        "Each fault reports whether and when it fired and, where that can be seen from "
        "outside the machine, whether the machine got past it (`FaultReport`). An episode in "
        f"which the fault never fired is drawn again (up to {REDRAWS} draws) and not counted. "
        "Of the episodes in which it fired: SUCCESS (confirmed by the ground truth); "
        "FAILURE/BAD_INFO whose reason names the fault's symptom; got past the fault (a "
        "failed query answered by the next, a lost grasp closed again on the handle), then "
        "ended for the door's own reason; unexplained (fired, not named, not got past).",
        "",
        "| fault | what the robot does | fired | SUCCESS | FAILURE naming it | got past, "
        "then own end | unexplained | not fired (drawn again) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for name, (text, _) in FAULT_DOCS.items():
        f = r.get("faults", {}).get(name)
        if f:
            lines.append(
                f"| `{name}` | {text} | {f['n']} | {f['success']} | {f['named']} | "
                f"{f['passed']} | {f['unexplained'] + len(f['crashes'])} | {f['not_fired']} |"
            )
        else:
            lines.append(f"| `{name}` | {text} | – | – | – | – | – | – |")
    for key, what in (
        ("unexplained_reasons", "Fired, not named, not got past (findings)"),
        ("passed_reasons", "Got past the fault, then ended for the door's own reason"),
        ("not_fired_reasons", "Episodes in which the fault never fired (drawn again)"),
    ):
        got = {k: v[key] for k, v in r.get("faults", {}).items() if v.get(key)}
        if got:
            lines += ["", f"{what}:", ""]
            for k, v in got.items():
                lines += [f"- `{k}`: " + "; ".join(f"`{x}`" for x in v[:4])]
    kinds = {k: v["kinds"] for k, v in r.get("faults", {}).items() if v.get("kinds")}
    if kinds:
        lines += [
            "",
            "By door kind (each class's episodes cycle through push/pull x lever/knob x no "
            "closer/closer 5 N·m/rad): episodes fired, of which SUCCESS, named or got past:",
            "",
            "| fault | " + " | ".join(KIND_AXES) + " |",
            "|---|" + "---|" * len(KIND_AXES),
        ]
        for k, v in kinds.items():
            cells = (f"{v[a][1]}/{v[a][0]}" if a in v else "–" for a in KIND_AXES)
            lines.append(f"| `{k}` | " + " | ".join(cells) + " |")
    where = {k: v["fired_in"] for k, v in r.get("faults", {}).items() if v.get("fired_in")}
    if where:
        lines += ["", "The states the faults fired in:", ""]
        lines += [f"- `{k}`: {v}" for k, v in where.items()]
    lines += [
        "",
        "## Figures",
        "",
        f"- Fuzzing: {s['fuzz_n']} generated bad inputs (specs, descriptions, frames through the "
        f"machine, CLI options): {s['fuzz_clean_rate']:.1%} refused cleanly, "
        f"{s['fuzz_commands']} actuator commands.",
        f"- Faults: {s['fault_classes']} classes, {s['fault_episodes']} episodes in which the "
        f"fault fired ({r.get('fault_drawn', 0)} drawn; the rest did not fire): "
        f"{s['false_success']} false SUCCESS, {r.get('fault_hangs', 0)} hangs, "
        f"{s['fault_named_rate']:.0%} SUCCESS, FAILURE naming the symptom or got past the "
        "fault (mean over the classes).",
        f"- Safety: doorways 0.60-0.78 m ({', '.join(OPENINGS)}; lever and knob): max "
        "frame/wall contact "
        f"{r.get('safety_max_frame_contact_N', 0.0):.1f} N; over every episode of the run "
        f"{s['max_frame_contact_N']:.1f} N (summed per robot body per step; limit 50 N); "
        f"episodes above 50 N: {len(r.get('fault_frame_over', []))} of the faults', "
        f"{len(r.get('soak_frame_over', []))} of the one-process soak's, "
        f"{len(r.get('soak_fresh_frame_over', []))} of the fresh soak's.",
        f"- Reproducibility: {s['repro_n']} seeds run twice in fresh processes (different "
        f"hash seeds): {s['reproducible']:.0%} identical apart from {', '.join(WALL_FIELDS)}.",
        f"- Soak: {s['soak_n']} random episodes in one process, {s['soak_fresh_n']} in a fresh "
        f"process each: {s['soak_crashes']} crashes, {s['hangs']} hangs in all, RSS growth "
        f"{s['soak_rss_growth_mb']:.1f} MB after a 10-episode warm-up "
        f"({r.get('soak_rss_warm_mb', 0.0):.0f} -> {r.get('soak_rss_end_mb', 0.0):.0f} MB, "
        f"largest {r.get('soak_rss_max_mb', 0.0):.0f} MB).",
        "",
    ]
    for o in r.get("fault_frame_over", []):
        lines.append(
            f"- above 50 N: `{o['fault']}` {o['door']} {o['width']:.2f} m start "
            f"{tuple(round(v, 2) for v in o['start'])}: {o['frame_N']:.0f} N, {o['status']} "
            f"{o['reason']}"
        )
    for key, where in (("soak_frame_over", "soak"), ("soak_fresh_frame_over", "fresh soak")):
        for o in r.get(key, []):
            lines.append(
                f"- above 50 N ({where}): {o['frame_N']:.0f} N, {o['status']} {o['reason']}; "
                f"replay: `--replay '{json.dumps(o['spec'])}'`"
            )
    if any(r.get(k) for k in ("fault_frame_over", "soak_frame_over", "soak_fresh_frame_over")):
        lines.append("")
    if r.get("soak_statuses"):
        lines += [
            f"Soak outcomes (one process): {r['soak_statuses']} (by drive profile: "
            f"{r.get('soak_statuses_by_profile', {})}); fresh processes: "
            f"{r.get('soak_fresh_statuses', {})} (by drive profile: "
            f"{r.get('soak_fresh_statuses_by_profile', {})}). Most frequent non-SUCCESS reasons in the "
            "long process:",
            "",
        ]
        lines += [f"- {k} ({v})" for k, v in r.get("soak_reasons", {}).items()]
        lines.append("")
    for key, where in (("soak_failed", "one process"), ("soak_fresh_failed", "fresh processes")):
        if r.get(key):
            lines += [f"Every non-SUCCESS soak episode ({where}), to replay with `--replay`:", ""]
            lines += [_failed_line(o) for o in r[key]]
            lines.append("")
    if r.get("wide_n"):
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(r.get("wide_statuses", {}).items()))
        lines += [
            "## Doors over the whole valid `DoorSpec` space (`--part wide`)",
            "",
            f"{r['wide_n']} episodes, each in a fresh process (`wide_jobs`: push or pull, either "
            "hinge, lever or knob, latched or not, closers 0-10 N·m/rad, every other numeric "
            "field drawn over its whole valid range with its ends; start poses x -2.5..-1.0 m, "
            "y -1..1 m, any heading; either profile; perception noise up to 1 cm / 0.02 rad, "
            f"odometry noise half the time): {outcomes}; crashes {r.get('wide_crashes', 0)}; "
            f"largest frame contact {r.get('wide_max_frame_contact_N', 0.0):.1f} N. Unlike the "
            "soaks these doors go beyond what a strategy was built for (door stops, stiff "
            "handle springs, 0.3 m walls, 0.6 m doorways): a door refused before anything moves "
            "(BAD_INFO, `unsupported`) is the right outcome where no strategy can do it safely.",
            "",
            "| outcome (status and the reason's first words) | episodes |",
            "|---|---|",
            *[f"| {k} | {v} |" for k, v in r.get("wide_classes", {}).items()],
            "",
            "Every episode not SUCCESS, to replay with `--replay`:",
            "",
            *[_failed_line(o) for o in r.get("wide_failed", [])],
            "",
        ]
    lines += [*FINDINGS, ""]
    if r.get("notes"):
        lines += ["## Notes on this run", "", *r["notes"], ""]
    if "safety_rows" in r:
        lines += [
            "| width [m] | opening | hinge | handle | start | status | max frame contact [N] |",
            "|---|---|---|---|---|---|---|",
        ]
        for row in r["safety_rows"]:
            f = row["max_frame_contact_N"]
            lines.append(
                f"| {row['width']:.2f} | {row.get('opening', 'push')} | {row['hinge']} | "
                f"{row.get('handle', 'lever')} | "
                f"{tuple(row['start'])} | {row['status']} | {'–' if f is None else f'{f:.1f}'} |"
            )
        lines.append("")
    if r.get("repro_diffs"):
        lines += ["Fields that differed between the two runs: " + json.dumps(r["repro_diffs"]), ""]
    lines += ["## Raw summary", "", "```json", json.dumps(s, indent=1), "```", ""]
    (ROOT / "docs" / "reliability.md").write_text("\n".join(lines))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument(
        "--part",
        action="append",
        choices=("fuzz", "faults", "safety", "repro", "soak", "soak-fresh", "wide"),
    )
    ap.add_argument("--fuzz-n", type=int, default=5000)
    ap.add_argument("--fault-n", type=int, default=10)
    ap.add_argument("--repro-n", type=int, default=20)
    ap.add_argument("--soak-n", type=int, default=500)
    ap.add_argument("--soak-fresh-n", type=int, default=500)
    ap.add_argument("--wide-n", type=int, default=80, help="episodes of the wide sampler")
    ap.add_argument("--workers", type=int, default=2, help="processes of the fresh soak, wide")
    ap.add_argument("--budget-s", type=float, default=math.inf, help="time budget of a soak [s]")
    ap.add_argument("--out", type=Path)
    ap.add_argument("--merge", nargs="+", type=Path)
    ap.add_argument(
        "--replay",
        metavar="SPEC",
        help="run one recorded episode again (a `spec` of `soak_frame_over`, as JSON)",
    )
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--write-docs", action="store_true")
    a = ap.parse_args()
    r: dict[str, Any] = {}
    if a.replay:
        print(json.dumps(replay(json.loads(a.replay))))
        return
    if a.merge:
        for p in a.merge:
            r.update(json.loads(p.read_text()))
    else:
        parts = a.part or ["fuzz", "faults", "safety", "repro", "soak", "soak-fresh"]
        for part in parts:
            t0 = time.perf_counter()
            if part == "fuzz":
                r.update(fuzz(a.fuzz_n))
            elif part == "faults":
                r.update(faults(a.fault_n))
            elif part == "safety":
                r.update(safety())
            elif part == "repro":
                r.update(repro(a.repro_n))
            elif part == "soak":
                r.update(soak(a.soak_n, budget_s=a.budget_s))
            elif part == "wide":
                r.update(wide(a.wide_n, a.workers))
            else:
                r.update(soak_fresh(a.soak_fresh_n, a.workers, budget_s=a.budget_s))
            r[f"{part}_wall_s"] = time.perf_counter() - t0
            print(
                f"part {part} done in {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True
            )
    if a.out:
        a.out.write_text(json.dumps(r))
    s = summary(r)
    if a.write_docs:
        write_docs(r, s)
    print(json.dumps(s) if a.json else json.dumps(s, indent=1))


if __name__ == "__main__":
    main()
