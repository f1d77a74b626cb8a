"""A fold's route bent locally towards an earlier start of the base (`pull_through`).

The last fold of a pull door (`pull_through.fold_on_the_way`) starts with the arm wrapped
round the leaf's edge beside the base's front corner: the upper arm out past the flank, the
elbow beyond the leaf's plane. The base may drive on once the rest of the fold stays clear
of the leaf however far the base can have driven by then (`pull_through.clear_to_pass`), so
what sets the base's wait is how soon the route brings the arm within the flank, not its
length, which the sampling planner's routes (shortened for length) are not chosen for: of
36 seeds the soonest let the base drive on 2.5 s into a 4.0 s fold (coverage matrix seed
16000: a 0.96 m lever door without closer, `thesis`), its elbow lingering at the flank for
0.5 s while the pan came round.

`refine` bends the chosen route by local changes (a waypoint moved, dropped, or one put
between two), each kept only if every segment passes the planner's own motion check and the
route, timed and checked as the routes of the seeds are, lets the base drive on sooner (or
as soon, in less time). The safety of the result is the same check's as for any seed's
route: only the choice among valid routes changes. Half the changes bend the route at the
sample the base waited for last: on that door 60 changes so let it drive on after 1.82 s,
as many changes anywhere after 2.0 s; 30/60/120 changes 1.94/1.82/1.58 s (its `fast`
episode: 2.20 -> 2.14/1.94/1.86 s, a knob door `thesis`: 2.26 -> 2.14/2.10/2.02 s), and
`REFINE_TRIES` 1.8 s.

Measured (2026-12-17, `benchmarks/matrix.py --only 'pull/*'`, the matrix's 80 pull
episodes, against fbc7ac2's run of the same doors and seeds): the same 79 of 80 succeed
(24002 fails on both, in the swing), 0 N on the frame; optimal pose -> 0.5 m past, every
episode faster: `thesis` median 34.88 -> 34.72 s (47 of 47 faster by 0.12-0.96 s, median
0.30 s), `fast` 20.02 -> 19.71 s (32 of 32, 0.02-0.66 s, median 0.18 s). Leaf contact
peaks: `thesis` within 1 N; the `fast` closer doors' peaks (the latch edge bouncing on the
base's flank as the base drives through) moved by -200 to +158 N (largest 1243 -> 1297 N).
On the next 5 episodes of each pull cell (`--first 5`, against main's run of fbc7ac2): 80 of
80 on both, 0 N; `thesis` 34.54 -> 34.20 s (32 of 32 faster, median 0.24 s), `fast` 20.06
-> 19.80 s (46 of 48 faster, two the same; median 0.20 s); leaf peaks likewise (largest
1337 -> 1288 N).
The CPU it costs: 4-9 s a pull episode (seed 16000 `thesis`: 9.4 -> 18 s of user CPU
on a loaded machine). Since a segment's check is asked once (`segment_memo`) and the samples
where earlier routes waited are swept first (`pull_through.clear_to_pass`'s `hint`), the same
routes to the bit: the robot's rows collision-checked while refining seed 16000's fold 163 k
-> 92 k, the whole episode's 313 k -> 243 k (counted, so independent of the machine's load).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from itertools import pairwise

import numpy as np

from dooropen.planning import JointPath, Trajectory

__all__ = ["REFINE_TRIES", "refine", "segment_memo"]

#: Local changes tried on the chosen route.
REFINE_TRIES = 80
#: A moved waypoint's joints move by a normal step of this many seconds of each joint's
#: (scaled) velocity limit [s].
STEP_S = 0.15
#: Seed of the changes' generator (deterministic).
SEED = 0

#: Key of a timed route: (when the base may drive on [s], its duration [s]); less is better.
Key = tuple[float, float]


def refine(
    path: JointPath,
    traj: Trajectory,
    key: Key,
    segment_ok: Callable[[np.ndarray, np.ndarray], bool],
    timed: Callable[[JointPath], Trajectory],
    start_of: Callable[[Trajectory, float, list[float]], float],
    speed: np.ndarray,
    limits: tuple[np.ndarray, np.ndarray],
    tries: int = REFINE_TRIES,
) -> tuple[Key, JointPath, Trajectory]:
    """The route `path` (timed `traj`, whose `key` is known) bent locally where that lowers
    its key.

    Half the changes bend the route where the base waits for it: the sample the base waited
    for last (`start_of`'s binding time) is put into the route as a waypoint and moved; the
    others move, drop or add a waypoint anywhere.

    Args:
        path: The route (its first and last waypoints are kept).
        traj: It timed (`timed(path)`).
        key: Its (start of the base, duration) [s].
        segment_ok: Whether a straight joint-space segment is valid (the planner's check).
        timed: A route timed as the seeds' routes are (corners rounded).
        start_of: When the base may drive on for a timed route, given the best so far (no
            sooner: `math.inf`), appending to the list the time of the sample it waited for
            last (`pull_through.clear_to_pass` with its `beat` and `binding`).
        speed: Each joint's scaled velocity limit [rad/s].
        limits: The joints' lower and upper limits (infinite for continuous joints).
        tries: Changes tried.

    Returns:
        The best key, its route and its trajectory.
    """
    rng = np.random.default_rng(SEED)
    lo, hi = limits
    rows = [np.array(r, dtype=float) for r in path.positions]
    cols = [list(traj.names).index(n) for n in path.names]
    binding: list[float] = []
    start_of(traj, math.inf, binding)
    for _ in range(tries):
        new = [r.copy() for r in rows]
        u = rng.random()
        if u < 0.5 and binding:  # bend the route at the sample the base waited for
            k = int(np.searchsorted(traj.times, binding[-1]))
            at = traj.positions[min(k, len(traj.times) - 1), cols]
            i = _nearest_segment(new, at)
            new.insert(i + 1, at)
            i += 1
        elif u < 0.6 and len(new) > 2:
            del new[int(rng.integers(1, len(new) - 1))]
            i = -1
        elif u < 0.7:
            i = int(rng.integers(0, len(new) - 1))
            new.insert(i + 1, 0.5 * (new[i] + new[i + 1]))
            i += 1
        elif len(new) > 2:
            i = int(rng.integers(1, len(new) - 1))
        else:
            continue
        if i > 0:
            new[i] = np.clip(new[i] + rng.normal(0.0, 1.0, len(speed)) * speed * STEP_S, lo, hi)
        if not all(segment_ok(a, b) for a, b in pairwise(new)):
            continue
        t = timed(JointPath(path.names, np.array(new)))
        found: list[float] = []
        k2 = (start_of(t, key[0] + 1e-9, found), float(t.duration))
        if k2 < key:
            key, rows, traj, binding = k2, new, t, found
    return key, JointPath(path.names, np.array(rows)), traj


def segment_memo(
    segment_ok: Callable[[np.ndarray, np.ndarray], bool],
) -> Callable[[np.ndarray, np.ndarray], bool]:
    """`segment_ok` answering a segment it was asked before from memory.

    The motion check is a pure function of the segment's ends while the world and the rest
    of the robot stand still, as they do while a route is refined; a change moves one
    waypoint, so all but two or three of a route's segments, and of its rounded corners'
    arcs (`round_corners` cuts the same arcs from the same three waypoints), were checked
    for an earlier route. The answers are the check's, bit for bit.
    """
    seen: dict[tuple[bytes, bytes], bool] = {}

    def ok(a: np.ndarray, b: np.ndarray) -> bool:
        k = (np.asarray(a, dtype=float).tobytes(), np.asarray(b, dtype=float).tobytes())
        if k not in seen:
            seen[k] = bool(segment_ok(a, b))
        return seen[k]

    return ok


def _nearest_segment(rows: list[np.ndarray], q: np.ndarray) -> int:
    """Index i of the route's segment rows[i] -> rows[i + 1] nearest to `q`."""
    best, out = math.inf, 0
    for i, (a, b) in enumerate(pairwise(rows)):
        d = b - a
        s = float(np.clip((q - a) @ d / max(float(d @ d), 1e-12), 0.0, 1.0))
        dist = float(np.linalg.norm(a + s * d - q))
        if dist < best:
            best, out = dist, i
    return out
