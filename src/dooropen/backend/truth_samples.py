"""`TruthSamples`: the ground truth of every physics step of one `Backend.step` call.

The judge (`dooropen.evaluation`) must see every 2 ms step (the largest contact with the
wall, the first step the bolt cleared the strike), but reading the ground truth through a
Python hook after every step costs more than the step. A backend that steps in batches gathers
the steps' samples while it steps and hands them over at once; the judge folds the rows in
order, so it keeps exactly what a per-step hook would.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from dooropen.exceptions import BackendError

__all__ = ["TruthSamples", "TruthWatcher", "leaf_peak_of", "samples_of"]


@dataclass(frozen=True)
class TruthSamples:
    """The ground truth after each physics step of one `Backend.step` call (evaluation only).

    Row i is what `GroundTruth` answered right after the call's i-th step, so a judge that
    folds the rows in order sees every step, peaks included, as a per-step hook would.

    Attributes:
        t: Simulation time after each step [s], shape (k,).
        judge: `GroundTruth.judge_sample` after each step, shape (k, 8).
        frame_peak: `GroundTruth.frame_contact_peak` force [N], shape (k,).
        frame_body: Its robot body ("" without a contact), k names.
        handle_torque: `GroundTruth.handle_torque` [N·m], shape (k,) (0 where not measured).
        hand_load: Larger of `GroundTruth.hand_load` of both hands [N], shape (k,); NaN in
            the steps it was not asked for.
        leaf_peak: `MuJoCoTruth.leaf_contact_peak` force [N], shape (k,) (0 where not
            measured).
        leaf_part: Its robot part ("" without a contact), k names.
    """

    t: np.ndarray
    judge: np.ndarray
    frame_peak: np.ndarray
    frame_body: tuple[str, ...]
    handle_torque: np.ndarray
    hand_load: np.ndarray
    leaf_peak: np.ndarray
    leaf_part: tuple[str, ...]

    def __len__(self) -> int:
        return len(self.t)


#: Called with the ground truth of every physics step, a batch per `Backend.step` call.
TruthWatcher = Callable[[TruthSamples], None]


def leaf_peak_of(gt: Any) -> tuple[float, str]:
    """A ground truth's robot↔leaf contact peak now [N] and its robot part
    (`GroundTruth.leaf_contact_peak`); (0.0, "") from one that does not measure it."""
    try:
        return gt.leaf_contact_peak()
    except BackendError:  # not measured (e.g. a scene without the leaf sensors)
        return 0.0, ""


def samples_of(gt: Any, t: float, hand_load: bool) -> TruthSamples:
    """One step's samples, read from a `GroundTruth` the plain way (the definition).

    Args:
        gt: The ground truth right after the step. t: Its simulation time [s].
        hand_load: Measure the hands' loads (NaN otherwise).
    """
    f, body = gt.frame_contact_peak()
    try:
        torque = gt.handle_torque()
    except BackendError:  # not measured: 0, as documented
        torque = 0.0
    load = max(gt.hand_load("left"), gt.hand_load("right")) if hand_load else math.nan
    leaf, leaf_part = leaf_peak_of(gt)
    return TruthSamples(
        np.array([t]),
        np.array([gt.judge_sample()], float),
        np.array([f]),
        (body,),
        np.array([torque]),
        np.array([load]),
        np.array([leaf]),
        (leaf_part,),
    )
