"""Taking a leaf's edge by feel (`pull.close_on_edge`, `edge_grip.recenter`) against a model of
the hand on the edge: coupled fingers, an arm servo that pushes the hand across the leaf with
its offset, a leaf held still across its faces by the other hand."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from dooropen.backend.base import GripperState
from dooropen.opener import edge_grip, pull

THICK = 0.04
SQUEEZE = 30.0  # each pad's share of the grip: the squeeze commanded per finger [N]
STIFF = 2000.0  # the arm's servo across the leaf [N/m]


class HandOnEdge:
    """The hand's tool x runs along the fingers (deeper onto the leaf), y across its faces
    (the left finger on +y). `depth`: how far the leaf's edge is in from the fingertips [m]
    (negative: beyond them). Closed on the leaf the hand stays where the leaf is across it
    (y = 0) and the arm pushes with its servo's offset; open, it goes where commanded."""

    def __init__(self, depth: float, sag: float) -> None:
        self.time = 0.0
        self.timestep = 0.002
        self.x = depth  # the hand's depth, the edge at x = 0 beyond the fingertips
        self.y = 0.0
        self.cmd = np.array([self.x, 0.0])
        self.sag = sag  # the servo's equilibrium this far from where it is synced to [m]
        self.closed = False
        self.moves_x: list[float] = []
        #: From this depth on [m] the edge wedges between the proximal links: they take most
        #: of the squeeze (None: never).
        self.links_from: float | None = None

    # the backend
    def step(self, n: int = 1) -> None:
        self.time += n * self.timestep
        self.x = float(self.cmd[0])
        if not self.closed:
            self.y = float(self.cmd[1])

    def set_gripper(self, side: str, gap: float, effort: float = 50.0) -> None:
        self.closed = gap < THICK

    def _holds(self) -> bool:
        return self.closed and 0.0 <= self.x < 0.03 and abs(self.y) < 0.025

    def gripper_state(self, side: str) -> GripperState:
        if not self.closed:
            return GripperState(self.time, side, 0.09, 0.0, (0.0, 0.0), False)
        if self.x < 0.0:  # nothing between the fingers
            return GripperState(self.time, side, -0.002, 60.0, (0.0, 0.0), False)
        if not self._holds():  # the leaf past the pads, on the proximal links
            return GripperState(self.time, side, THICK + 0.02, 60.0, (0.0, 0.0), False)
        push = STIFF * (self.y - float(self.cmd[1]))  # the leaf on the hand along +y: L - R
        share = 0.4 if self.links_from is not None and self.x >= self.links_from else 1.0
        left, right = max(share * SQUEEZE + push / 2, 0.0), max(share * SQUEEZE - push / 2, 0.0)
        return GripperState(self.time, side, THICK, 60.0, (left, right), left > 1 and right > 1)


class Servo:
    """`CartesianServo`'s use here: sync, measured pose, command (the tool's axes = base's)."""

    def __init__(self, hand: HandOnEdge) -> None:
        self.hand = hand

    def sync(self) -> None:
        self.hand.cmd = np.array([self.hand.x, self.hand.y - self.hand.sag])

    def measured_pose(self) -> pin.SE3:
        return pin.SE3(np.eye(3), np.array([self.hand.x, self.hand.y, 0.0]))

    def command(self, T: pin.SE3) -> float:
        if abs(T.translation[0] - self.hand.cmd[0]) > 1e-9:
            self.hand.moves_x.append(float(T.translation[0]))
        self.hand.cmd = np.array([T.translation[0], T.translation[1] - self.hand.sag])
        return 0.0


def _ctx(
    monkeypatch: pytest.MonkeyPatch, depth: float, sag: float, cmd_y: float
) -> tuple[SimpleNamespace, HandOnEdge]:
    hand = HandOnEdge(depth, sag)
    hand.cmd[1] = cmd_y
    for mod in (pull, edge_grip):
        monkeypatch.setattr(mod, "CartesianServo", lambda b, robot, side: Servo(b))
    ctx = SimpleNamespace(
        backend=hand,
        robot=None,
        side="left",
        config=SimpleNamespace(gripper_effort=SQUEEZE),
        description=SimpleNamespace(leaf_thickness=THICK),
    )
    return ctx, hand


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_uneven_pads_move_the_hand_the_way_the_leaf_pushes_it_until_even(
    monkeypatch: pytest.MonkeyPatch, sign: float
) -> None:
    # The servo's equilibrium 12 mm beyond the leaf (and its sag as far): 54/6 N.
    ctx, hand = _ctx(monkeypatch, 0.01, sign * 0.012, -sign * 0.012)
    hand.closed = True
    before = hand.gripper_state("left").finger_forces
    assert not edge_grip.pads_even(before)
    done, gs = edge_grip.recenter(ctx, deadline=10.0)  # type: ignore[arg-type]
    assert edge_grip.pads_even(gs.finger_forces) and gs.in_contact
    assert done.before == before and done.after == gs.finger_forces
    # Towards the stronger pad's side (the left finger on +y): the push released.
    assert np.sign(done.moved) == np.sign(before[0] - before[1]) == sign
    assert 1 <= done.steps <= edge_grip.TRIES
    assert abs(done.moved) <= edge_grip.TOTAL_MAX


def test_even_pads_are_left_alone(monkeypatch: pytest.MonkeyPatch) -> None:
    ctx, hand = _ctx(monkeypatch, 0.01, 0.0, 0.001)
    hand.closed = True
    done, _ = edge_grip.recenter(ctx, deadline=10.0)  # type: ignore[arg-type]
    assert done.steps == 0 and done.moved == 0.0


def test_recentering_is_bounded_when_the_pads_do_not_even_out(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # A servo whose equilibrium follows every command 50 mm beyond it: nothing evens out.
    ctx, hand = _ctx(monkeypatch, 0.01, 0.05, -0.05)
    hand.closed = True
    t0 = hand.time
    done, gs = edge_grip.recenter(ctx, deadline=10.0)  # type: ignore[arg-type]
    assert not edge_grip.pads_even(gs.finger_forces)
    assert done.steps <= edge_grip.TRIES
    assert abs(done.moved) <= edge_grip.TOTAL_MAX + 1e-12
    assert hand.time - t0 < 1.0
    # And the simulation's deadline stops it.
    ctx, hand = _ctx(monkeypatch, 0.01, 0.05, -0.05)
    hand.closed = True
    done, _ = edge_grip.recenter(ctx, deadline=0.0)  # type: ignore[arg-type]
    assert done.steps == 0


def test_an_edge_found_one_step_deeper_is_taken_deeper_still(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The edge 9 mm beyond the fingertips: the first close finds nothing, one step deeper
    # holds it 3 mm in from the tips (what the pads and the gap cannot tell from a good
    # grasp), so the hand goes half a step deeper.
    ctx, hand = _ctx(monkeypatch, -0.009, 0.0, 0.0)
    pull.close_on_edge(ctx, deadline=10.0)  # type: ignore[arg-type]
    assert hand._holds()
    assert hand.x == pytest.approx(-0.009 + pull.EDGE_STEP + pull.EDGE_STEP / 2)


def test_an_edge_held_at_the_first_close_is_not_moved_along_the_fingers(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    ctx, hand = _ctx(monkeypatch, 0.012, 0.0, 0.0)
    pull.close_on_edge(ctx, deadline=10.0)  # type: ignore[arg-type]
    assert hand._holds() and hand.x == pytest.approx(0.012) and not hand.moves_x


def test_a_leaf_pressed_onto_one_pad_alone_is_recentred_onto_both(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The servo's equilibrium 30 mm beyond the leaf (following each command): 60 N across,
    # the left pad pressed off the leaf (0/60 N: the leaf between the fingers on the right
    # pad alone), as when the other hand has let go of the handle
    # (`spring.release_handle_arm`).
    ctx, hand = _ctx(monkeypatch, 0.01, -0.03, 0.03)
    hand.closed = True
    before = hand.gripper_state("left")
    assert not before.in_contact and before.finger_forces[0] == 0.0 < before.finger_forces[1]
    done, _ = edge_grip.recenter(ctx, deadline=10.0)  # type: ignore[arg-type]
    assert done.steps == 0  # (by default both pads must touch: `pull.close_on_edge`'s use)
    done, gs = edge_grip.recenter(ctx, deadline=10.0, one_pad=True)  # type: ignore[arg-type]
    assert gs.in_contact and min(gs.finger_forces) > edge_grip.PAD_TOUCH  # on both pads
    assert done.steps >= 1 and done.moved < 0.0  # towards the pad that felt it (right: -y)
    assert abs(done.moved) <= edge_grip.TOTAL_MAX + 1e-12


def test_nothing_between_the_fingers_is_not_recentred(monkeypatch: pytest.MonkeyPatch) -> None:
    ctx, hand = _ctx(monkeypatch, -0.01, 0.0, -0.04)  # the edge beyond the fingertips
    hand.closed = True
    done, _ = edge_grip.recenter(ctx, deadline=10.0, one_pad=True)  # type: ignore[arg-type]
    assert done.steps == 0


def test_an_edge_wedged_between_the_proximal_links_is_taken_shallower(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # The edge 22 mm in, on the proximal links from 18 mm: the pads read 40 % of the squeeze
    # (the matrix's 30/28 N of 60 N), and the hand backs off a step onto the pads.
    ctx, hand = _ctx(monkeypatch, 0.022, 0.0, 0.0)
    hand.links_from = 0.018
    assert edge_grip.on_links(
        GripperState(0.0, "left", THICK, 60.0, (0.4 * SQUEEZE,) * 2, True), THICK, SQUEEZE
    )
    pull.close_on_edge(ctx, deadline=10.0)  # type: ignore[arg-type]
    assert hand._holds()
    assert hand.x == pytest.approx(0.022 - pull.EDGE_STEP)
    gs = hand.gripper_state("left")
    assert not edge_grip.on_links(gs, THICK, SQUEEZE) and min(gs.finger_forces) == SQUEEZE
