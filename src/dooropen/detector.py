"""The door detector: stands in for the thesis' detection node (Botka's UpD).

It "sees" the AR marker on the leaf relative to the robot, adds perception noise, and publishes
the thesis' frames into a `FrameTree` over the robot's own odometry:

    odom_combined -> ar_code -> doors -> handle_axis -> handle_grip

It also builds the door description. It is simulated perception: it reads the backend's ground
truth (the marker's true pose relative to the base) and the door's known geometry (marker
placement, handle position), which a real detector knows from its marker database. The
controllers only ever see what it publishes.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Backend
from dooropen.door import DoorSpec
from dooropen.exceptions import InvalidSpecError, range_problems
from dooropen.frames import FrameTree
from dooropen.messages import DoorDescription

__all__ = ["BASE", "DOOR_FRAMES", "ODOM", "DetectorNoise", "DoorDetector"]

log = logging.getLogger(__name__)

ODOM = "odom_combined"
BASE = "base_footprint"
DOOR_FRAMES = ("ar_code", "doors", "handle_axis", "handle_grip")


@dataclass(frozen=True)
class DetectorNoise:
    """Perception noise of the marker pose, drawn once per detection.

    Attributes:
        sigma_pos: 1 σ of the position error on each axis [m].
        sigma_ang: 1 σ of the rotation error about each axis [rad].
        seed: Seed of the noise's random generator.
    """

    sigma_pos: float = 0.0
    sigma_ang: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        problems = range_problems(
            ("sigma_pos", self.sigma_pos, 0.0, 0.2), ("sigma_ang", self.sigma_ang, 0.0, 0.5)
        )
        if problems:
            raise InvalidSpecError(problems)


class DoorDetector:
    """Publishes the door's frames and description for a backend's door.

    Args:
        backend: The simulated robot and door.
        door_spec: The door the backend was built from.
        noise: Perception noise (default none).
        handle_bias: A systematic error of the reported handle position in `doors` [m]
            (x, y, z), e.g. to test what happens when perception is wrong.
        handle_rot_angle: The handle angle the description asks for [rad]; default from the
            door spec (`DoorSpec.description`).
    """

    def __init__(
        self,
        backend: Backend,
        door_spec: DoorSpec,
        noise: DetectorNoise | None = None,
        handle_bias: tuple[float, float, float] = (0.0, 0.0, 0.0),
        handle_rot_angle: float | None = None,
    ) -> None:
        self.backend = backend
        self.door_spec = door_spec
        self.noise = noise or DetectorNoise()
        self.handle_bias = np.asarray(handle_bias, float)
        if self.handle_bias.shape != (3,) or not np.all(np.isfinite(self.handle_bias)):
            raise InvalidSpecError([f"handle_bias must be 3 finite numbers, got {handle_bias!r}"])
        self.handle_rot_angle = handle_rot_angle
        self._rng = np.random.default_rng(self.noise.seed)

    def _measured_T_base_marker(self) -> pin.SE3:
        gt = self.backend.ground_truth
        g = self.door_spec.geometry
        x, y, yaw = gt.base_pose()
        c, s = math.cos(yaw), math.sin(yaw)
        T_world_base = pin.SE3(
            np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]), np.array([x, y, 0.0])
        )
        T_world_marker = gt.T_world_frame("door_leaf") * g.T_hinge_marker
        T = T_world_base.actInv(T_world_marker)
        n = self.noise
        if n.sigma_pos > 0 or n.sigma_ang > 0:
            dp = self._rng.normal(0.0, n.sigma_pos, 3) if n.sigma_pos > 0 else np.zeros(3)
            dw = self._rng.normal(0.0, n.sigma_ang, 3) if n.sigma_ang > 0 else np.zeros(3)
            T = pin.SE3(pin.exp3(dw) @ T.rotation, T.translation + dp)
        return T

    def detect(self, tree: FrameTree, odom_to_base: pin.SE3 | None = None) -> DoorDescription:
        """Detect the door and publish its frames into `tree` (as static transforms).

        Args:
            tree: The frame tree to publish into.
            odom_to_base: The robot's belief `T_odom_base` at this instant; default the
                backend's odometry.

        Returns:
            The door description (the thesis' `Doors` message).
        """
        g = self.door_spec.geometry
        stamp = self.backend.time
        if odom_to_base is None:
            odom_to_base = self.backend.odometry().T_odom_base
        T_odom_marker = odom_to_base * self._measured_T_base_marker()
        T_marker_doors = g.T_hinge_marker.inverse()
        T_doors_handle = g.T_hinge_handle_axis
        T_doors_handle = pin.SE3(
            T_doors_handle.rotation, T_doors_handle.translation + self.handle_bias
        )
        tree.set_transform(ODOM, "ar_code", T_odom_marker, stamp, static=True)
        tree.set_transform("ar_code", "doors", T_marker_doors, stamp, static=True)
        tree.set_transform("doors", "handle_axis", T_doors_handle, stamp, static=True)
        tree.set_transform("handle_axis", "handle_grip", g.T_handle_axis_grip, stamp, static=True)
        log.debug("door detected at t=%.3f s", stamp)
        return self.door_spec.description(self.handle_rot_angle)
