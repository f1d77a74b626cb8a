"""A handle-sized test bar (22 mm capsule, 0.3 kg, gravity-compensated) at the left tool frame."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np
import pinocchio as pin

from dooropen.backend import MuJoCoBackend


def tool_bar(b0: MuJoCoBackend, **geom: Any) -> tuple[pin.SE3, Callable[[mujoco.MjSpec], None]]:
    """The world pose of `b0`'s left tool frame and a scene customizer adding a free bar there.

    Args:
        b0: A backend in the pose the bar is placed for.
        **geom: Extra attributes of the bar's geom (e.g. contype, conaffinity).
    """
    T = b0.ground_truth.T_world_frame("l_gripper_tool_frame")

    def add_bar(spec: mujoco.MjSpec) -> None:
        body = spec.worldbody.add_body(name="bar", pos=T.translation, gravcomp=1.0)
        body.add_freejoint(name="bar")
        z = T.rotation[:, 2]
        body.add_geom(
            name="bar",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=np.r_[-0.08 * z, 0.08 * z],
            size=[0.011, 0, 0],
            mass=0.3,
            **geom,
        )

    return T, add_bar
