"""Simulation backends: the interface (`Backend`) and its MuJoCo implementation.

`from dooropen.backend import MuJoCoBackend` imports MuJoCo; the interface types alone
(`dooropen.backend.base`) do not, so the layers above the backend stay free of it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from dooropen.backend.base import (
    Backend,
    Contact,
    DoorTruth,
    GripperState,
    GroundTruth,
    JointState,
    Odometry,
    OdometryNoise,
    SensorNoise,
    Wrench,
    arm_joint_names,
)

if TYPE_CHECKING:
    from dooropen.backend.mujoco_backend import MuJoCoBackend

__all__ = [
    "Backend",
    "Contact",
    "DoorTruth",
    "GripperState",
    "GroundTruth",
    "JointState",
    "MuJoCoBackend",
    "Odometry",
    "OdometryNoise",
    "SensorNoise",
    "Wrench",
    "arm_joint_names",
]


def __getattr__(name: str) -> Any:
    if name == "MuJoCoBackend":
        from dooropen.backend.mujoco_backend import MuJoCoBackend

        return MuJoCoBackend
    raise AttributeError(f"module 'dooropen.backend' has no attribute {name!r}")
