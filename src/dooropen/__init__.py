"""dooropen: a PR2 opens a hinged door and drives through it, in MuJoCo physics.

The flat public API. Values, frames and robot knowledge import without MuJoCo; `open_door`,
`EpisodeResult` and the MuJoCo backend load it on first use.
"""

from __future__ import annotations

import logging
from typing import TYPE_CHECKING, Any

from dooropen.door import DoorGeometry, DoorSpec
from dooropen.exceptions import BackendError, DoorOpenError, InvalidSpecError, UnknownNameError
from dooropen.frames import (
    ConnectivityError,
    ExtrapolationError,
    FrameTree,
    TransformError,
    UnknownFrameError,
)
from dooropen.messages import (
    DoorDescription,
    LatchState,
    Progress,
    ProgressLog,
    ProgressStatus,
    PushPull,
    RotDir,
)

if TYPE_CHECKING:
    from dooropen.backend.mujoco_backend import MuJoCoBackend
    from dooropen.episode import open_door
    from dooropen.results import EpisodeResult
    from dooropen.sweeps import EpisodeSpec, SweepReport, SweepSpec, sweep

logging.getLogger(__name__).addHandler(logging.NullHandler())

__version__ = "0.1.0"

_LAZY = {
    "open_door": "dooropen.episode",
    "EpisodeResult": "dooropen.results",
    "MuJoCoBackend": "dooropen.backend.mujoco_backend",
    "DoorOpener": "dooropen.opener",
    "OpenerConfig": "dooropen.opener",
    "DoorDetector": "dooropen.detector",
    "DetectorNoise": "dooropen.detector",
    "RobotModel": "dooropen.kinematics",
    "solve_ik": "dooropen.ik",
    "BaseDriver": "dooropen.driving",
    "ArmPlanner": "dooropen.planning",
    "CollisionWorld": "dooropen.collision",
    "sweep": "dooropen.sweeps",
    "SweepSpec": "dooropen.sweeps",
    "SweepReport": "dooropen.sweeps",
    "EpisodeSpec": "dooropen.sweeps",
    "Evaluator": "dooropen.evaluation",
    "TruthGuard": "dooropen.evaluation",
    "GroundTruthAccessError": "dooropen.evaluation",
    "feasibility_problems": "dooropen.feasibility",
    "SafetyMonitor": "dooropen.safety",
    "SafetyLimits": "dooropen.safety",
    "SafetyStopError": "dooropen.safety",
    "Injection": "dooropen.faults",
    "make_fault": "dooropen.faults",
    "SensorNoise": "dooropen.backend.base",
    "fit_circle": "dooropen.estimation",
    "project_upright": "dooropen.estimation",
    "GuardedMove": "dooropen.control",
    "Admittance": "dooropen.control",
}

__all__ = [
    "Admittance",
    "ArmPlanner",
    "BackendError",
    "BaseDriver",
    "CollisionWorld",
    "ConnectivityError",
    "DetectorNoise",
    "DoorDescription",
    "DoorDetector",
    "DoorGeometry",
    "DoorOpenError",
    "DoorOpener",
    "DoorSpec",
    "EpisodeResult",
    "EpisodeSpec",
    "Evaluator",
    "ExtrapolationError",
    "FrameTree",
    "GroundTruthAccessError",
    "GuardedMove",
    "Injection",
    "InvalidSpecError",
    "LatchState",
    "MuJoCoBackend",
    "OpenerConfig",
    "Progress",
    "ProgressLog",
    "ProgressStatus",
    "PushPull",
    "RobotModel",
    "RotDir",
    "SafetyLimits",
    "SafetyMonitor",
    "SafetyStopError",
    "SensorNoise",
    "SweepReport",
    "SweepSpec",
    "TransformError",
    "TruthGuard",
    "UnknownFrameError",
    "UnknownNameError",
    "__version__",
    "feasibility_problems",
    "fit_circle",
    "make_fault",
    "open_door",
    "project_upright",
    "solve_ik",
    "sweep",
]


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'dooropen' has no attribute {name!r}")
