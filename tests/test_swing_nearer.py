"""Where a pull door's swing ends the hand: nearer the base if the take-over allows it.

`swing.swing_door` tries the strategy's `ctx.hand_ends_nearer` before `ctx.hand_end` (the base
then ends the swing nearer the doorway's centre line and the gap), each only if that swing is
shorter (the base, not the leaf, sets its pace), the arm follows all of it, it need not wait
for the other arm, the take-over has a goal however the leaf is felt (`nearer_ok`) and its move
is clear to send during it (`during` returns what sends it). The swing's planning, its wait and
the carrying itself are stood in for here: what is checked is which end is chosen.
"""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from dooropen.opener import swing
from dooropen.opener.swing import SwingPlan


class _Sender:
    sent = None

    def __call__(self, t: float) -> None:
        pass


def _fake_swing(partial_at: set[tuple[float, float]], paced_by_leaf: bool) -> Any:
    def make(ctx: Any, sweep: float, rel1: np.ndarray) -> swing._Swing:
        key = (round(float(rel1[0]), 3), round(float(rel1[1]), 3))
        partial = key in partial_at
        # The base's path is shorter to the nearer end: so is the swing, if the base sets
        # its pace.
        duration = 3.0 if paced_by_leaf or key[0] > 0.52 else 2.7
        return swing._Swing(
            share=0.5 if partial else 1.0,
            partial=partial,
            sweep=0.5 * sweep if partial else sweep,
            rel1=np.array(rel1, dtype=float),
            plan=np.zeros((2, 2)),
            duration=duration,
            ramp=0.2,
            track=(),
            hinge=(np.zeros(3), np.array([0.0, 0.0, 1.0])),
        )

    return make


def _ctx(moving: bool = True, right: bool = True) -> SimpleNamespace:
    return SimpleNamespace(
        swing_to=1.6,
        door_angle=0.3,
        moving_arm=("traj", 0.0) if moving else None,
        hand_end=(0.55, -0.28),
        hand_ends_nearer=((0.5, -0.32),),
        hinge_right=lambda: right,
        wait=lambda t, deadline: None,
        rng=np.random.default_rng(0),
    )


def _run(
    monkeypatch: pytest.MonkeyPatch,
    ctx: SimpleNamespace,
    clear: set[tuple[float, float]],
    partial_at: frozenset[tuple[float, float]] = frozenset(),
    waits: dict[tuple[float, float], float] | None = None,
    reachable: bool = True,
    paced_by_leaf: bool = False,
) -> tuple[np.ndarray, list[tuple[float, float]]]:
    """Run the swing; the hand end it carried the leaf to, and the ends `during` was asked
    about (each a take-over clear to send if in `clear`)."""
    carried: list[np.ndarray] = []
    asked: list[tuple[float, float]] = []

    def key(rel1: np.ndarray) -> tuple[float, float]:
        return (round(float(rel1[0]), 3), round(float(rel1[1]), 3))

    def during(sp: SwingPlan) -> _Sender | None:
        k = key(sp_rel[id(sp)])
        asked.append(k)
        return _Sender() if k in clear else None

    sp_rel: dict[int, np.ndarray] = {}
    real_plan = swing._Swing.swing_plan

    def swing_plan(self: swing._Swing, moving: Any) -> SwingPlan:
        sp = real_plan(self, moving)
        sp_rel[id(sp)] = self.rel1
        return sp

    monkeypatch.setattr(swing._Swing, "swing_plan", swing_plan)
    monkeypatch.setattr(swing, "_swing", _fake_swing(set(partial_at), paced_by_leaf))
    monkeypatch.setattr(swing, "_wait_for", lambda c, m, sw: (waits or {}).get(key(sw.rel1), 0.0))

    def carry(
        ctx: Any,
        sweep: float,
        duration: float,
        deadline: float,
        what: str,
        rel1: Any,
        *a: Any,
        **k: Any,
    ) -> float:
        carried.append(np.array(rel1))
        return sweep

    monkeypatch.setattr(swing, "carry_leaf", carry)
    monkeypatch.setattr(swing, "arm_arrived", lambda *a, **k: None)
    ok = swing.swing_door(ctx, 100.0, during, lambda sp: reachable)  # type: ignore[arg-type]
    assert ok == "done"
    assert len(carried) == 1
    return carried[0], asked


def test_the_nearer_end_is_taken_when_the_take_over_is_clear_during_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    rel1, asked = _run(monkeypatch, _ctx(), clear={(0.5, -0.32), (0.55, -0.28)})
    assert np.allclose(rel1, (0.5, -0.32))
    assert asked == [(0.5, -0.32)]


def test_the_strategy_end_when_the_take_over_is_not_clear_from_the_nearer_one(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    rel1, asked = _run(monkeypatch, _ctx(), clear={(0.55, -0.28)})
    assert np.allclose(rel1, (0.55, -0.28))
    assert asked == [(0.5, -0.32), (0.55, -0.28)]


def test_a_nearer_end_the_arm_cannot_follow_or_that_waits_is_not_tried(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    both = {(0.5, -0.32), (0.55, -0.28)}
    rel1, asked = _run(monkeypatch, _ctx(), clear=both, partial_at=frozenset({(0.5, -0.32)}))
    assert np.allclose(rel1, (0.55, -0.28)) and asked == [(0.55, -0.28)]
    rel1, asked = _run(monkeypatch, _ctx(), clear=both, waits={(0.5, -0.32): 0.3})
    assert np.allclose(rel1, (0.55, -0.28)) and asked == [(0.55, -0.28)]


def test_no_nearer_end_where_the_leaf_sets_the_swings_pace(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    both = {(0.5, -0.32), (0.55, -0.28)}
    rel1, asked = _run(monkeypatch, _ctx(), clear=both, paced_by_leaf=True)
    assert np.allclose(rel1, (0.55, -0.28)) and asked == [(0.55, -0.28)]


def test_no_nearer_end_where_the_take_over_could_miss_the_leaf_as_felt(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # `nearer_ok` (`takeover.reachable_around`): no goal with the leaf a little off.
    both = {(0.5, -0.32), (0.55, -0.28)}
    rel1, asked = _run(monkeypatch, _ctx(), clear=both, reachable=False)
    assert np.allclose(rel1, (0.55, -0.28)) and asked == [(0.55, -0.28)]


def test_without_a_take_over_to_send_the_swing_ends_where_the_strategy_says(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    rel1, asked = _run(monkeypatch, _ctx(moving=False), clear={(0.5, -0.32)})
    assert np.allclose(rel1, (0.55, -0.28))
    assert asked == []


def test_a_hinge_on_the_left_mirrors_the_nearer_end(monkeypatch: pytest.MonkeyPatch) -> None:
    rel1, asked = _run(monkeypatch, _ctx(right=False), clear={(0.5, 0.32)})
    assert np.allclose(rel1, (0.5, 0.32))
    assert asked == [(0.5, 0.32)]
