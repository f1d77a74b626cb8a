"""`TruthWatch`: the judge's ground truth gathered inside `MuJoCoBackend.step`'s loop.

Per physics step it only copies the state (`qpos`, `qvel`, time) into preallocated rows and
looks at MuJoCo's contact counters (`judge_touch_*`, `judge_handle_contacts`, computed inside
`mj_step`): the per-body wall/frame sum and the handle torque are summed in Python only in the
steps where MuJoCo counted such a contact, while the contacts of that step still exist. Every
`ROWS` steps (and on `flush`) the rows become one `TruthSamples` (the door, the base pose and
speed of all those steps at once), so the judge sees every step without Python per step.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from dooropen.backend.mujoco_truth import MuJoCoTruth
from dooropen.backend.truth_samples import TruthSamples, TruthWatcher

__all__ = ["ROWS", "TruthWatch"]

#: Steps gathered before they are handed to the watchers (0.5 s of simulation at 2 ms).
ROWS = 256


class TruthWatch:
    """Gathers `TruthSamples` for the watchers of one `MuJoCoBackend`.

    Args:
        model: The compiled scene. data: Its state (read only).
        truth: The backend's ground truth (the contact sums and loads of a touching step).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, truth: MuJoCoTruth) -> None:
        self._d, self._truth = data, truth
        self.watchers: list[tuple[TruthWatcher, Callable[[], bool]]] = []
        self._door = truth._door_idx
        self._base_q = truth._base_idx
        self._base_v = truth._base_vidx
        # views into the live data (they follow every step)
        self._qpos, self._qvel, sd = data.qpos, data.qvel, data.sensordata
        frame, handle = truth._touch, truth._handle_gate
        self._frame = sd[frame] if frame is not None else None
        self._handle = sd[handle : handle + 1] if handle is not None else None
        spans = [(s.start, s.stop) for s in (frame,) if s is not None]
        spans += [(handle, handle + 1)] if handle is not None else []
        self._gate = (  # every counter the judge looks at, at once
            sd[min(a for a, _ in spans) : max(b for _, b in spans)] if spans else None
        )
        self._q = np.empty((ROWS, model.nq))
        self._v = np.empty((ROWS, model.nv))
        self._t = np.empty(ROWS)
        self._f = np.zeros(ROWS)
        self._tau = np.zeros(ROWS)
        self._load = np.full(ROWS, np.nan)
        self._body = [""] * ROWS
        self._n = 0
        self._hand = False

    def prepare(self) -> None:
        """Ask the watchers whether to measure the hands' loads in the next steps."""
        self._hand = any(want() for _w, want in self.watchers)

    def sample(self) -> None:
        """Take the step just made (after `mj_step`, before anything else moves the state)."""
        i = self._n
        if i == ROWS:
            self.flush()
            i = 0
        self._q[i] = self._qpos
        self._v[i] = self._qvel
        self._t[i] = self._d.time
        gate = self._gate
        if gate is None or gate.any():  # MuJoCo counted a contact that counts
            truth = self._truth
            if self._frame is None or self._frame.any():
                self._f[i], self._body[i] = truth.frame_contact_peak()
            if self._handle is None or self._handle.any():
                self._tau[i] = truth.handle_torque()
        if self._hand:
            truth = self._truth
            self._load[i] = max(truth.hand_load("left"), truth.hand_load("right"))
        self._n = i + 1

    def flush(self) -> None:
        """Hand the steps gathered so far to the watchers, in order."""
        k = self._n
        if k == 0:
            return
        q, v = self._q[:k], self._v[:k]
        judge = np.empty((k, 8))
        judge[:, 0:3] = q[:, self._door]
        judge[:, 3:6] = q[:, self._base_q]
        judge[:, 5] = (judge[:, 5] + math.pi) % (2 * math.pi) - math.pi  # as wrap_angle
        vw = v[:, self._base_v]
        judge[:, 6] = np.hypot(vw[:, 0], vw[:, 1])
        judge[:, 7] = vw[:, 2]
        samples = TruthSamples(
            self._t[:k].copy(),
            judge,
            self._f[:k].copy(),
            tuple(self._body[:k]),
            self._tau[:k].copy(),
            self._load[:k].copy(),
        )
        self._n = 0
        self._f[:k] = 0.0
        self._tau[:k] = 0.0
        self._load[:k] = np.nan
        self._body[:k] = [""] * k
        for watcher, _want in self.watchers:
            watcher(samples)
