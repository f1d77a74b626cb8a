"""The PR2's grippers in MuJoCo: gap commands with a squeeze limit, opening and pad forces."""

from __future__ import annotations

import math

import mujoco
import numpy as np

from dooropen.backend.base import GripperState, Side
from dooropen.backend.mujoco_senses import ForceSenses
from dooropen.exceptions import InvalidSpecError, UnknownNameError

__all__ = ["PAD_FORCE_PER_TENDON_FORCE", "SIDES", "Grippers", "check_side"]

SIDES: tuple[Side, Side] = ("left", "right")
# Squeeze per fingertip [N] per N·m of gripper tendon force limit (measured, see docs/world.md).
PAD_FORCE_PER_TENDON_FORCE = 5.5
_FINGER_JOINTS = (
    "gripper_l_finger_joint",
    "gripper_r_finger_joint",
    "gripper_l_finger_tip_joint",
    "gripper_r_finger_tip_joint",
)


def check_side(side: str) -> None:
    """Raise `UnknownNameError` unless `side` is `left` or `right`."""
    if side not in SIDES:
        raise UnknownNameError("side", side, SIDES)


class Grippers:
    """Both grippers: a tendon position servo per gripper, its opening and fingertip forces.

    Args:
        model: The compiled scene. data: Its state.
        senses: The force senses (the fingertip pads' touch sensors).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, senses: ForceSenses) -> None:
        self._m, self._d = model, data
        self._senses = senses
        self._act = {s: int(model.actuator(f"{s[0]}_gripper").id) for s in SIDES}
        self._finger_qadr = {
            s: int(model.joint(f"{s[0]}_gripper_l_finger_joint").qposadr[0]) for s in SIDES
        }
        self.tip_geoms = {
            s: (
                int(model.geom(f"{s[0]}_gripper_l_finger_tip_link_collision").id),
                int(model.geom(f"{s[0]}_gripper_r_finger_tip_link_collision").id),
            )
            for s in SIDES
        }
        self._gap_table = self._calibrate_gap()

    def _calibrate_gap(self) -> tuple[np.ndarray, np.ndarray]:
        """Fingertip gap [m] as a function of the finger angle, from the collision geoms."""
        m = self._m
        d = mujoco.MjData(m)
        qs = np.linspace(-0.1, 0.548, 60)
        gaps = []
        g1, g2 = self.tip_geoms["left"]
        for q in qs:
            for f in _FINGER_JOINTS:
                d.qpos[m.joint(f"l_{f}").qposadr[0]] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_collision(m, d)
            fromto = np.zeros(6)
            gaps.append(mujoco.mj_geomDistance(m, d, g1, g2, 0.5, fromto))
        return qs, np.array(gaps)

    def command(self, side: Side, gap: float, effort: float) -> None:
        """Command a fingertip gap [m] with a squeeze limit per finger [N]."""
        check_side(side)
        if not (math.isfinite(gap) and math.isfinite(effort) and effort > 0):
            raise InvalidSpecError(
                [f"gripper gap must be finite and effort > 0 N, got {gap}, {effort}"]
            )
        qs, gaps = self._gap_table
        if not -0.02 <= gap <= gaps[-1] + 1e-6:
            raise InvalidSpecError([f"gripper gap must be in [-0.02, {gaps[-1]:.4f}] m, got {gap}"])
        q = float(np.interp(gap, gaps, qs))  # below the table: squeeze at the finger's limit
        a = self._act[side]
        self._d.ctrl[a] = q
        limit = effort / PAD_FORCE_PER_TENDON_FORCE
        self._m.actuator_forcerange[a] = (-limit, limit)

    def state(self, side: Side) -> GripperState:
        """Opening, effort and pad forces of a gripper."""
        check_side(side)
        d = self._d
        q = d.qpos[self._finger_qadr[side]]
        qs, gaps = self._gap_table
        forces = self._senses.pad_forces(side)
        touch = self._senses.contact_threshold
        effort = abs(d.actuator_force[self._act[side]]) * PAD_FORCE_PER_TENDON_FORCE
        return GripperState(
            float(d.time),
            side,
            float(np.interp(q, qs, gaps)),
            float(effort),
            forces,
            forces[0] > touch and forces[1] > touch,
        )
