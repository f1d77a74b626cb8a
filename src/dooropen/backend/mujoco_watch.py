"""`TruthWatch`: the judge's ground truth gathered inside `MuJoCoBackend.step`'s loop.

Per physics step it only copies the state (`qpos`, `qvel`, time) into preallocated rows and
looks at MuJoCo's contact counters (`judge_touch_*`, `judge_handle_contacts`, computed inside
`mj_step`): the per-body wall/frame sum is summed in Python only in the steps where MuJoCo
counted such a contact, while the contacts of that step still exist. The handle torque and
the hands' loads need no Python per contact: their inputs (the lever's net contact wrench,
which MuJoCo sums in `mj_step`, the lever's axis, the wrist sensors and the palms' attitude)
are copied into rows and reduced at once; so are the robot's parts' net contact forces on the
leaf (`judge_leaf_*`, summed per part inside `mj_step`). Every `ROWS` steps (and on `flush`)
the rows become one `TruthSamples` (the door, the base pose and speed of all those steps at
once), so the judge sees every step without Python per step.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import mujoco
import numpy as np

from dooropen.backend.mujoco_truth import MuJoCoTruth, handle_torques, leaf_peaks
from dooropen.backend.scene import FRAME_SENSORS
from dooropen.backend.truth_samples import TruthSamples, TruthWatcher

__all__ = ["ROWS", "TruthWatch"]

#: Steps gathered before they are handed to the watchers (0.5 s of simulation at 2 ms).
ROWS = 256
# (a C call: `ndarray.any` goes through Python)
try:  # numpy's C function itself: `np.count_nonzero` adds a Python dispatch (~0.3 us a call)
    from numpy._core._multiarray_umath import count_nonzero as _count
except ImportError:  # pragma: no cover (another numpy layout)
    _count = np.count_nonzero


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
        self._wrench = sd[handle : handle + 10] if handle is not None else None
        self._hb = truth._handle_body
        self._xpos = data.xpos
        # the hands' loads: wrist forces (left, right) and the palms' z rows of their attitude
        self._palms = np.array([truth._palm["l"], truth._palm["r"]], int)
        wf = truth._wrist_force
        self._wrists = np.r_[wf["l"] : wf["l"] + 3, wf["r"] : wf["r"] + 3]
        self._hand_weight = 9.81 * np.array([truth._hand_mass["l"], truth._hand_mass["r"]])
        self._xmat, self._sd = data.xmat, sd
        spans = [(s.start, s.stop) for s in (frame,) if s is not None]
        spans += [(handle, handle + 1)] if handle is not None else []
        self._gate = (  # every counter the judge looks at, at once
            sd[min(a for a, _ in spans) : max(b for _, b in spans)] if spans else None
        )
        # time, qpos, qvel of each step: the rows of `mujoco.rollout`'s state (FULLPHYSICS)
        self._s = np.empty((ROWS, 1 + model.nq + model.nv))
        self._f = np.zeros(ROWS)
        self._touch_handle = np.zeros(ROWS, bool)
        self._w = np.zeros((ROWS, 10))  # the lever's net contact wrench (HANDLE_WRENCH)
        self._axis = np.zeros((ROWS, 2, 3))  # the lever's anchor and axis
        self._hand_rows = np.zeros(ROWS, bool)
        self._wrist = np.zeros((ROWS, 6))
        self._zrow = np.zeros((ROWS, 2, 3))
        self._body = [""] * ROWS
        # the robot's parts' net contact forces on the leaf (`scene.add_leaf_sensors`)
        self._leaf_cols = truth._leaf
        self._leaf_mix = truth._leaf_mix
        self._leaf_names = np.array(("", *truth.leaf_parts), object)
        self._leaf_now = sd[truth._leaf] if truth._leaf is not None else None
        width = 3 * truth._leaf_mix.shape[1] if self._leaf_now is not None else 0
        self._leaf = np.zeros((ROWS, width))
        # a rollout's sensor rows, kept whole and read at `flush` (`_raw`: rows taken so)
        self._sd_rows = np.zeros((ROWS, model.nsensordata))
        self._raw = np.zeros(ROWS, bool)
        self._n = 0
        self._hand = False
        # where `take_rows` finds its columns: rollout's state rows (time, qpos, qvel) and
        # the sensor rows (the frame sensors of `scene.FRAME_SENSORS`)
        self._nq = model.nq
        self._frame_cols, self._hadr = frame, handle
        adr = {
            model.sensor(i).name: int(model.sensor_adr[i])
            for i in range(model.nsensor)
            if model.sensor(i).name in FRAME_SENSORS
        }
        #: The rows hold all the judge reads (the scene has the contact and frame sensors).
        self.rows_ok = frame is not None and handle is not None and len(adr) == len(FRAME_SENSORS)
        if self.rows_ok:
            hp, ha = adr["judge_handle_pos"], adr["judge_handle_axis"]
            self._handle_cols = np.r_[hp : hp + 3, ha : ha + 3]
            self._zcols = np.array(
                [adr[f"judge_{s}_palm_{a}"] + 2 for s in "lr" for a in "xyz"], int
            )

    def prepare(self) -> None:
        """Ask the watchers whether to measure the hands' loads in the next steps."""
        self._hand = any(want() for _w, want in self.watchers)

    def sample(self) -> None:
        """Take the step just made (after `mj_step`, before anything else moves the state)."""
        i = self._n
        if i == ROWS:
            self.flush()
            i = 0
        row = self._s[i]
        row[0] = self._d.time
        row[1 : 1 + self._nq] = self._qpos
        row[1 + self._nq :] = self._qvel
        gate = self._gate
        if gate is None or _count(gate):  # MuJoCo counted a contact that counts
            truth = self._truth
            if self._frame is None or _count(self._frame):
                self._f[i], self._body[i] = truth.frame_contact_peak()
            if self._handle is not None and self._handle[0]:
                self._touch_handle[i] = True
                self._w[i] = self._wrench  # (a view: set with the handle's)
                self._axis[i, 0] = self._xpos[self._hb]
                self._axis[i, 1] = self._xmat[self._hb, 0::3]
        if self._hand:
            self._hand_rows[i] = True
            self._wrist[i] = self._sd[self._wrists]
            self._zrow[i] = self._xmat[self._palms, 6:9]
        if self._leaf_now is not None:
            self._leaf[i] = self._leaf_now
        self._n = i + 1

    def take_rows(self, state: np.ndarray, sensordata: np.ndarray) -> bool:
        """Take the steps of a `mujoco.rollout` (its state rows: time, qpos, qvel; its sensor
        rows), as `sample` after each; the data holds the last step. The rows are copied
        whole; the columns the judge reads from the sensor rows (the lever's wrench and axis,
        the wrists and palms) are picked at `flush`, for all the rows at once.

        Returns:
            False, taking nothing, when the robot touched the wall or frame before the last
            step: the per-body sum needs that step's contacts (step those one by one).
        """
        frame = sensordata[:, self._frame_cols]
        touch_last = False
        if _count(frame):
            touch = np.asarray(frame.any(axis=1))
            if touch[:-1].any():
                return False
            touch_last = True
        k, width = len(state), self._s.shape[1]
        done = 0
        while done < k:
            i = self._n
            if i == ROWS:
                self.flush()
                i = 0
            j = min(k - done, ROWS - i)
            if j == k:
                self._s[i : i + j] = state[:, :width]
                self._sd_rows[i : i + j] = sensordata
            else:
                self._s[i : i + j] = state[done : done + j, :width]
                self._sd_rows[i : i + j] = sensordata[done : done + j]
            self._raw[i : i + j] = True
            if self._hand:
                self._hand_rows[i : i + j] = True
            self._n = i + j
            done += j
        if touch_last:  # the last step's contacts are the data's
            self._f[self._n - 1], self._body[self._n - 1] = self._truth.frame_contact_peak()
        return True

    def _read_raw(self, k: int) -> None:
        """Fill the judge's columns of the first `k` rows taken whole by `take_rows`."""
        raw = np.flatnonzero(self._raw[:k])
        if not len(raw):
            return
        sd = self._sd_rows
        h = int(self._hadr or 0)  # (set: `rows_ok`)
        on = raw[sd[raw, h] != 0]
        if len(on):
            self._touch_handle[on] = True
            self._w[on] = sd[on, h : h + 10]
            self._axis[on] = sd[on][:, self._handle_cols].reshape(-1, 2, 3)
        if self._leaf_cols is not None:
            self._leaf[raw] = sd[raw, self._leaf_cols]
        hand = raw[self._hand_rows[raw]]
        if len(hand):
            self._wrist[hand] = sd[hand][:, self._wrists]
            self._zrow[hand] = sd[hand][:, self._zcols].reshape(-1, 2, 3)
        self._raw[:k] = False

    def flush(self) -> None:
        """Hand the steps gathered so far to the watchers, in order."""
        k = self._n
        if k == 0:
            return
        self._read_raw(k)
        nq = self._nq
        q, v = self._s[:k, 1 : 1 + nq], self._s[:k, 1 + nq :]
        judge = np.empty((k, 8))
        judge[:, 0:3] = q[:, self._door]
        judge[:, 3:6] = q[:, self._base_q]
        judge[:, 5] = (judge[:, 5] + math.pi) % (2 * math.pi) - math.pi  # as wrap_angle
        vw = v[:, self._base_v]
        judge[:, 6] = np.hypot(vw[:, 0], vw[:, 1])
        judge[:, 7] = vw[:, 2]
        tau = np.zeros(k)
        on = np.flatnonzero(self._touch_handle[:k])
        if len(on):
            ax = self._axis[on]
            tau[on] = handle_torques(self._w[on], ax[:, 0], ax[:, 1])
        load = np.full(k, np.nan)
        hand = np.flatnonzero(self._hand_rows[:k])
        if len(hand):
            # |wrist force - the hand's weight in the palm's frame| (as `hand_load`), per hand
            f = self._wrist[hand].reshape(-1, 2, 3)
            weight = -self._hand_weight[None, :, None] * self._zrow[hand]
            load[hand] = np.linalg.norm(f - weight, axis=2).max(axis=1)
        leaf = np.zeros(k)
        leaf_part: tuple[str, ...] = ("",) * k
        if self._leaf.shape[1] and self._leaf[:k].any():
            # per part |net force| (as `MuJoCoTruth.leaf_contact_peak`), the largest a step
            leaf, j = leaf_peaks(self._leaf[:k], self._leaf_mix)
            leaf_part = tuple(self._leaf_names[np.where(leaf > 0, j + 1, 0)].tolist())
        samples = TruthSamples(
            self._s[:k, 0].copy(),
            judge,
            self._f[:k].copy(),
            tuple(self._body[:k]),
            tau,
            load,
            leaf,
            leaf_part,
        )
        self._n = 0
        self._f[:k] = 0.0
        self._touch_handle[:k] = False
        self._hand_rows[:k] = False
        self._body[:k] = [""] * k
        for watcher, _want in self.watchers:
            watcher(samples)
