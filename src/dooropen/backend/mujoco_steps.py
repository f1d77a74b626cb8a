"""`Stepper`: `MuJoCoBackend.step`'s physics steps, in C where nothing needs Python per step.

A call's controls are computed at once, before its steps: the arm's trajectories sampled at
every step's time (`JointServos.plan`), the base's velocity command turned by its extrapolated
heading (`BaseServo.controls`), the other controls as they are. With no step hooks the steps
then run in one `mujoco.rollout` call (no Python per step), which returns
every step's state and sensor rows; the judge's `TruthWatch` takes its rows from them. Only a
step that touches the wall or frame before a call's last step needs its contacts listed (the
per-body force sum): those calls are stepped again one by one from the saved state (MuJoCo
is deterministic, so a run repeats to the bit; `mujoco.rollout` and `mj_step` one by one may
round differently, ~1e-11 in `qpos` after a few hundred steps). With hooks (a video, a
recording, a watch of the arm) or watchers the rows cannot serve, the same controls are applied
step by step with the hooks around each step: the physics is the same either way, to that
rounding. Noisy wheel odometry is integrated from
the rollout's state rows after it, step by step in the same arithmetic.
"""

from __future__ import annotations

import mujoco
import numpy as np
from mujoco import rollout

from dooropen.backend.base import Backend
from dooropen.backend.mujoco_robot import LEAD_STEPS, BaseServo, JointServos
from dooropen.backend.mujoco_watch import ROWS, TruthWatch, _count

__all__ = ["PLAN_STEPS", "Stepper"]

_STATE = mujoco.mjtState.mjSTATE_FULLPHYSICS  # what rollout starts from and returns per step
_CTRL = int(mujoco.mjtState.mjSTATE_CTRL)
#: Calls of fewer steps are stepped a step at a time (computing their rows costs more).
PLAN_STEPS = 4


class Stepper:
    """Steps one `MuJoCoBackend`'s physics (see the module docstring).

    Args:
        model: The compiled scene. data: Its state.
        base: The base servo. joints: The joint servos. watch: The judge's rows.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        base: BaseServo,
        joints: JointServos,
        watch: TruthWatch,
    ) -> None:
        self._m, self._d = model, data
        self._base, self._joints, self._watch = base, joints, watch
        self._rollout = rollout.Rollout(nthread=0)  # (no thread pool: one rollout at a time)
        # its C function itself, as `Rollout.rollout(..., skip_checks=True)` calls it (a
        # private name of mujoco 4.0: without it, the public call, the same numbers)
        self._rollout_c = getattr(getattr(self._rollout, "rollout_", None), "rollout", None)
        self._models, self._datas = [model], [data]
        self._warm = np.empty((1, model.nv))
        self._state0 = np.empty((1, mujoco.mj_stateSize(model, _STATE)))
        self._rows: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._eq0 = model.eq_active0.copy()
        self._mocap = model.nmocap > 0

    def step(self, backend: Backend, n: int) -> None:
        """Advance `n` physics steps of `backend` (its hooks around each)."""
        hooks = backend._hooks
        watch = self._watch
        if watch.watchers:
            watch.prepare()
        if n < PLAN_STEPS:  # (for a step or two, a step at a time costs less)
            self._short(backend, n)
            return
        each = bool(hooks.before or hooks.after)
        each = each or (bool(watch.watchers) and not watch.rows_ok)
        skip_before = False
        left = n
        while left > 0:
            k = min(left, LEAD_STEPS if self._base.moving else ROWS)
            due = hooks.due()
            if due is not None:
                k = min(k, due)
            ctrl = self._controls(k)
            if each or not self._plain():
                done, skip_before = self._each(backend, ctrl, skip_before)
            else:
                done = self._roll(backend, ctrl)
            left -= done
            if due is not None:
                hooks.count(backend, done)

    def _short(self, backend: Backend, n: int) -> None:
        """A few steps, each with its own controls (`BaseServo.apply`, `JointServos.apply`:
        what `_controls` gives for one step)."""
        m, d = self._m, self._d
        before, after = backend._hooks.before, backend._hooks.after
        base, joints = self._base, self._joints
        integrate = base.integrate if base.noise is not None else None
        sample = self._watch.sample if self._watch.watchers else None
        periodic = bool(backend._hooks.every)
        for _ in range(n):
            for hook in before:
                hook(backend)
            base.apply()
            joints.apply()
            mujoco.mj_step(m, d)
            if integrate is not None:
                integrate(float(m.opt.timestep))
            if sample is not None:
                sample()
            for hook in after:
                hook(backend)
            if periodic:
                backend._hooks.count(backend, 1)

    def _controls(self, k: int) -> np.ndarray:
        """Every control before each of the next `k` steps (rows)."""
        d, dt = self._d, float(self._m.opt.timestep)
        times = np.empty(k)  # d.time before each step, accumulated as mj_step does
        times[0] = d.time
        times[1:] = dt
        times.cumsum(out=times)  # (the method: `np.cumsum` adds a Python dispatch)
        ctrl = np.empty((k, self._m.nu))
        ctrl[:] = d.ctrl
        self._joints.plan(times, ctrl)
        self._base.controls(times, ctrl)
        return ctrl

    def _plain(self) -> bool:
        """Nothing but the controls drives the physics (rollout resets the other inputs)."""
        d, count = self._d, _count
        return not (
            self._mocap
            or count(d.qfrc_applied)
            or count(d.xfrc_applied)
            or count(d.eq_active != self._eq0)
        )

    def _each(self, backend: Backend, ctrl: np.ndarray, skip_before: bool) -> tuple[int, bool]:
        """Step the rows of `ctrl` one by one, hooks around each; stop after a hook sent a
        command (the next rows are computed again).

        Returns:
            The steps taken, and whether the before hooks already ran for the next step.
        """
        m, d = self._m, self._d
        before, after = backend._hooks.before, backend._hooks.after
        base, watch = self._base, self._watch
        integrate = base.integrate if base.noise is not None else None
        dt = float(m.opt.timestep)
        sample = watch.sample if watch.watchers else None
        mj_step = mujoco.mj_step
        sent = backend.commands_sent
        done = 0
        try:
            for i in range(len(ctrl)):
                if not (skip_before and i == 0):
                    for hook in before:
                        hook(backend)
                    if backend.commands_sent != sent:
                        return i, True
                d.ctrl[:] = ctrl[i]
                mj_step(m, d)
                done = i + 1
                if integrate is not None:
                    integrate(dt)
                if sample is not None:
                    sample()
                for hook in after:
                    hook(backend)
                if backend.commands_sent != sent:
                    return done, False
            return done, False
        finally:
            self._joints.finish(done - 1)

    def _roll(self, backend: Backend, ctrl: np.ndarray) -> int:
        """Step all rows of `ctrl` in one rollout; the steps taken."""
        m, d = self._m, self._d
        k = len(ctrl)
        rows = self._rows.get(k)
        if rows is None:
            rows = self._rows[k] = (
                np.empty((1, k, self._state0.shape[1])),
                np.empty((1, k, m.nsensordata)),
            )
        state, sensordata = rows
        state0 = self._state0
        mujoco.mj_getState(m, d, state0[0], _STATE)
        warm = self._warm
        warm[0] = d.qacc_warmstart
        if self._rollout_c is not None:
            # (model, data, nstep, control_spec, initial_state, initial_warmstart, control,
            # state, sensordata, chunk_size)
            self._rollout_c(
                self._models,
                self._datas,
                k,
                _CTRL,
                state0,
                warm,
                ctrl[None],
                state,
                sensordata,
                None,
            )
        else:
            self._rollout.rollout(
                self._models,
                self._datas,
                state0,
                ctrl[None],
                control_spec=_CTRL,
                skip_checks=True,
                nstep=k,
                initial_warmstart=warm,
                state=state,
                sensordata=sensordata,
            )
        if self._watch.watchers and not self._watch.take_rows(state[0], sensordata[0]):
            # a wall/frame contact before the last step: again, step by step, to the same bits
            mujoco.mj_setState(m, d, state0[0], _STATE)
            d.qacc_warmstart[:] = warm[0]
            done, _ = self._each(backend, ctrl, False)
            return done
        self._joints.finish(k - 1)
        if self._base.noise is not None:  # the noisy odometry over the steps, from their rows
            self._base.integrate_rows(state[0], float(m.opt.timestep))
        return k
