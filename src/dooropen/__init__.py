"""dooropen: a PR2 opens a hinged door and drives through it, in MuJoCo physics."""

from __future__ import annotations

import logging

from dooropen.door import DoorGeometry, DoorSpec
from dooropen.exceptions import DoorOpenError, InvalidSpecError
from dooropen.messages import (
    DoorDescription,
    LatchState,
    Progress,
    ProgressStatus,
    PushPull,
    RotDir,
)

logging.getLogger(__name__).addHandler(logging.NullHandler())

__version__ = "0.1.0"

__all__ = [
    "DoorDescription",
    "DoorGeometry",
    "DoorOpenError",
    "DoorSpec",
    "InvalidSpecError",
    "LatchState",
    "Progress",
    "ProgressStatus",
    "PushPull",
    "RotDir",
    "__version__",
]
