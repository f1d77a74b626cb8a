"""The robot's force senses in MuJoCo: joint efforts, fingertip pads, wrist force/torque.

Every reading comes from a MuJoCo sensor or actuator (never from a ground-truth contact
lookup) and carries the `SensorNoise` model when one is given:

* joint efforts: the position servos' actuator forces (as the PR2 estimates them from motor
  currents);
* fingertip pads: a `touch` sensor over each pad (`*_finger_tip_touch`, the PR2's fingertip
  pressure arrays summed over the pad);
* wrist: a `force` and a `torque` sensor at the `*_wrist_ft` site between the wrist roll link
  and the palm (the ATI sensor PR2s were fitted with), in the palm frame.
"""

from __future__ import annotations

import mujoco
import numpy as np

from dooropen.backend.base import SensorNoise, Side, Wrench

__all__ = ["PAD_CONTACT_N", "ForceSenses"]

#: A fingertip touches when its pad force exceeds this [N] (or 3 σ of the pad noise).
PAD_CONTACT_N = 0.5


class ForceSenses:
    """Reads the force sensors of a model, with optional seeded noise.

    Args:
        model: The compiled scene. data: Its state.
        noise: Noise of every reading; None for exact readings.
    """

    def __init__(
        self, model: mujoco.MjModel, data: mujoco.MjData, noise: SensorNoise | None
    ) -> None:
        self._m, self._d = model, data
        self.noise = noise
        self._pad = {
            s: tuple(int(model.sensor(f"{s[0]}_gripper_{f}_finger_tip_touch").adr[0]) for f in "lr")
            for s in ("left", "right")
        }
        self._wrist = {
            s: (
                int(model.sensor(f"{s[0]}_wrist_force").adr[0]),
                int(model.sensor(f"{s[0]}_wrist_torque").adr[0]),
            )
            for s in ("left", "right")
        }
        self.reset()

    def reset(self) -> None:
        """Re-seed the noise (at the start of an episode)."""
        self._rng = np.random.default_rng(self.noise.seed if self.noise is not None else 0)

    @property
    def contact_threshold(self) -> float:
        """Pad force above which a fingertip counts as touching [N]."""
        sigma = self.noise.pad_sigma if self.noise is not None else 0.0
        return max(PAD_CONTACT_N, 3.0 * sigma)

    def _noisy(self, value: np.ndarray, sigma: float) -> np.ndarray:
        if sigma <= 0.0:
            return value
        return value + self._rng.normal(0.0, sigma, size=value.shape)

    def pad_forces(self, side: Side) -> tuple[float, float]:
        """Normal force on the left and right fingertip pads [N] (>= 0)."""
        d = self._d
        f = np.array([d.sensordata[a] for a in self._pad[side]])
        if self.noise is not None:
            f = np.maximum(self._noisy(f, self.noise.pad_sigma), 0.0)
        return float(f[0]), float(f[1])

    def wrist(self, side: Side) -> Wrench:
        """Force [N] and torque [N·m] at the wrist sensor, in the palm frame."""
        d = self._d
        fa, ta = self._wrist[side]
        force = d.sensordata[fa : fa + 3].copy()
        torque = d.sensordata[ta : ta + 3].copy()
        if self.noise is not None:
            force = self._noisy(force, self.noise.force_sigma)
            torque = self._noisy(torque, self.noise.torque_sigma)
        return Wrench(force, torque)

    def efforts(self, effort: np.ndarray, actuated: np.ndarray) -> np.ndarray:
        """Add the effort noise to the actuated joints' efforts [N·m or N]."""
        if self.noise is None or self.noise.effort_sigma <= 0.0:
            return effort
        noise = self._rng.normal(0.0, self.noise.effort_sigma, size=effort.shape)
        return effort + np.where(actuated, noise, 0.0)
