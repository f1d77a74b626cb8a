"""Path simplification: a greedy pass over the waypoints, then random shortcuts.

Every new segment is checked by the caller's motion check (as the planner's motions are). The
greedy pass links each kept waypoint to the farthest later one it reaches in a straight line;
then random shortcuts between two points of the path (drawn by arc length in the lever-arm
metric) replace the stretch between them when valid, each tried only if it would shorten the
path by :data:`_MIN_GAIN` of its length, until :data:`_SHORTCUT_FAILURES` in a row fail or
:data:`_SHORTCUT_TRIES` were tried.

OMPL's own ``PathSimplifier`` ran 2-3 times past its time cap here (its B-spline smoothing and
final checks are not bounded by it); see ``docs/planning.md`` for the measured comparison.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

__all__ = ["shortcut", "simplify"]

_SHORTCUT_FAILURES = 4  # random shortcuts failing in a row that end the simplification
_SHORTCUT_TRIES = 12  # at most this many random shortcuts
_MIN_GAIN = 0.01  # shortcuts shortening the path by less than this share of it are not tried

Row = list[float]
MotionCheck = Callable[[Row, Row], bool]
Repair = Callable[[Row, Row], "list[Row] | None"]


def simplify(
    rows: list[Row],
    motion_ok: MotionCheck,
    lever: Sequence[float],
    exhausted: Callable[[], bool],
    repair: Repair | None = None,
    seed: int = 0,
) -> list[Row] | None:
    """Shorten a path within a budget (every new segment checked like the others).

    Args:
        rows: The path's waypoints (joint values).
        motion_ok: ``motion_ok(a, b)``: whether the straight segment a -> b is valid (False
            once the budget is spent).
        lever: Lever arm of each joint [m] (the metric of the shortcuts' gain).
        exhausted: Whether the budget (collision checks; a wall-clock safety net) is spent.
        repair: With it, ``rows`` is a lazy OMPL path: an edge that the greedy pass keeps is
            passed to ``repair(a, b)``, whatever the budget, which checks it in full and
            returns it, a path around it, or None (then the result is None).
        seed: Seed of the random shortcuts (with the path's length).

    Returns:
        The simplified path (same start and end), or None if a repair failed.
    """
    pts = rows
    out, i = [pts[0]], 0
    while i < len(pts) - 1:
        j = len(pts) - 1
        while j > i + 1 and not (not exhausted() and motion_ok(pts[i], pts[j])):
            j -= 1
        if j == i + 1 and repair is not None:
            sub = repair(pts[i], pts[j])
            if sub is None:
                return None
            out += sub[1:-1]
        out.append(pts[j])
        i = j
    return shortcut(out, motion_ok, lever, exhausted, seed)


def shortcut(
    out: list[Row],
    motion_ok: MotionCheck,
    lever: Sequence[float],
    exhausted: Callable[[], bool],
    seed: int = 0,
) -> list[Row]:
    """The random shortcuts of :func:`simplify` (seeded by ``seed`` and the path's length)."""
    rng = np.random.default_rng([seed, len(out)] if seed else len(out))

    def length(a: Row, b: Row) -> float:
        return max(abs(y - x) * w for x, y, w in zip(a, b, lever, strict=True))

    failures = tries = 0
    while (
        len(out) > 2
        and tries < _SHORTCUT_TRIES
        and failures < _SHORTCUT_FAILURES
        and not exhausted()
    ):
        tries += 1
        seg = [length(out[k], out[k + 1]) for k in range(len(out) - 1)]
        cum = np.concatenate([[0.0], np.cumsum(seg)])
        t1, t2 = np.sort(rng.uniform(0.0, cum[-1], 2))
        k1 = min(int(np.searchsorted(cum, t1, side="right")) - 1, len(out) - 2)
        k2 = min(int(np.searchsorted(cum, t2, side="right")) - 1, len(out) - 2)
        if k1 == k2:
            failures += 1
            continue
        f1 = (t1 - cum[k1]) / max(seg[k1], 1e-12)
        f2 = (t2 - cum[k2]) / max(seg[k2], 1e-12)
        a = [x + f1 * (y - x) for x, y in zip(out[k1], out[k1 + 1], strict=True)]
        b = [x + f2 * (y - x) for x, y in zip(out[k2], out[k2 + 1], strict=True)]
        gain = t2 - t1 - length(a, b)
        if gain < max(_MIN_GAIN * cum[-1], 1e-6) or not motion_ok(a, b):
            failures += 1
            continue
        out = [*out[: k1 + 1], a, b, *out[k2 + 1 :]]
        failures = 0
    return [out[0]] + [r for k, r in enumerate(out[1:], 1) if length(out[k - 1], r) > 1e-9]
