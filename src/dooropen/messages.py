"""The messages between the door detector and the door-opening node.

They rebuild the thesis' two ROS messages:

* ``Doors.msg``: ``float32 width``, ``float32 height``, ``int32 latch_state``,
  ``float32 handle_rot_angle``, ``int32 rot_dir``, ``int32 push_pull`` -> `DoorDescription`,
  with the ``int32`` codes replaced by str-valued enums so that JSON stays readable, and four
  optional fields the thesis' message lacks (``leaf_thickness``, ``wall_thickness``,
  ``frame_width``: the planning world is built with them; ``max_open_angle``, the door stop,
  which a map of the building gives and no camera sees: a door that cannot open as far as
  the doorway needs is refused before anything moves); a message without them (the thesis'
  six fields) gets the defaults 0.04 / 0.1 / 0.06 m and 1.9 rad.
* ``Opening_progress.msg``: ``progress`` -> `Progress`, whose `ProgressStatus` is BAD_INFO
  (invalid or insufficient information) or STARTING in answer to a description, then SUCCESS
  (door open, robot drove through) or FAILURE at the end.

A `DoorDescription` can be built from invalid values: the opening node answers BAD_INFO with
every problem that `DoorDescription.validate` finds instead of the sender crashing.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, fields
from enum import Enum
from types import MappingProxyType
from typing import Any

from dooropen.exceptions import InvalidSpecError

__all__ = [
    "OPTIONAL_DEFAULTS",
    "DoorDescription",
    "LatchState",
    "Progress",
    "ProgressLog",
    "ProgressStatus",
    "PushPull",
    "RotDir",
]


class LatchState(Enum):
    """State of the door's latch."""

    LOCKED = "LOCKED"
    LATCHED = "LATCHED"
    UNLATCHED = "UNLATCHED"


class RotDir(Enum):
    """Rotation direction of the opening door, seen from above (z up)."""

    CLOCKWISE = "CLOCKWISE"
    COUNTERCLOCKWISE = "COUNTERCLOCKWISE"


class PushPull(Enum):
    """Whether the door opens away from the robot (PUSH) or toward it (PULL)."""

    PUSH = "PUSH"
    PULL = "PULL"


class ProgressStatus(Enum):
    """Status reported by the opening node."""

    BAD_INFO = "BAD_INFO"
    STARTING = "STARTING"
    SUCCESS = "SUCCESS"
    FAILURE = "FAILURE"


_ENUM_FIELDS: dict[str, type[Enum]] = {
    "latch_state": LatchState,
    "rot_dir": RotDir,
    "push_pull": PushPull,
}
# Plausible ranges of the numeric fields: (low, high, unit, range as shown in messages).
# Every field must also be > 0; the handle angle's range is open at 0.
_RANGES: dict[str, tuple[float, float, str, str]] = {
    "width": (0.5, 2.5, "m", "[0.5, 2.5]"),
    "height": (1.5, 3.0, "m", "[1.5, 3.0]"),
    "handle_rot_angle": (0.0, math.pi / 2, "rad", "(0, pi/2]"),
    "leaf_thickness": (0.01, 0.15, "m", "[0.01, 0.15]"),
    "wall_thickness": (0.05, 0.6, "m", "[0.05, 0.6]"),
    "frame_width": (0.02, 0.3, "m", "[0.02, 0.3]"),
    "max_open_angle": (0.1, math.pi, "rad", "[0.1, pi]"),
}
#: The optional fields (not in the thesis' message) and their defaults [m, rad] (door stops
#: sit at 100-110°: `feasibility.Feasibility.open_angle`).
OPTIONAL_DEFAULTS: Mapping[str, float] = MappingProxyType(
    {"leaf_thickness": 0.04, "wall_thickness": 0.1, "frame_width": 0.06, "max_open_angle": 1.9}
)
# Slack on the upper bounds so that float32 values (the thesis' type) of pi/2 still pass.
_RANGE_TOL = 1e-6


def _is_number(value: object) -> bool:
    return isinstance(value, numbers.Real) and not isinstance(value, bool)


def _as_float(value: object) -> object:
    """`value` as a float if it is a real number that fits one, else unchanged (for
    `validate` to report)."""
    if not _is_number(value):
        return value
    try:
        return float(value)  # type: ignore[arg-type]
    except OverflowError:
        return value


def _names(enum_cls: type[Enum]) -> str:
    return ", ".join(member.name for member in enum_cls)


def _number_problems(name: str, value: object) -> list[str]:
    if not _is_number(value):
        return [f"{name} must be a number, got {value!r}"]
    try:
        x = float(value)  # type: ignore[arg-type]
    except OverflowError:
        return [f"{name} must be finite, got an integer beyond the float range"]
    low, high, unit, shown = _RANGES[name]
    if math.isnan(x):
        return [f"{name} is NaN"]
    if math.isinf(x):
        return [f"{name} must be finite, got {x!r}"]
    if x <= 0.0:
        return [f"{name} must be > 0 {unit}, got {x!r}"]
    if x < low or x > high + _RANGE_TOL:
        return [f"{name} {x!r} {unit} is outside the plausible range {shown} {unit}"]
    return []


def _enum_problems(name: str, value: object, enum_cls: type[Enum]) -> list[str]:
    if isinstance(value, enum_cls):
        return []
    if isinstance(value, str) and value in enum_cls.__members__:
        return [
            f"{name} must be a {enum_cls.__name__} member, got the string {value!r} "
            f"(DoorDescription.from_dict converts names)"
        ]
    return [f"{name} must be one of {_names(enum_cls)}, got {value!r}"]


def _coerce_enum(value: object, enum_cls: type[Enum]) -> object:
    """Return the member named `value` (names equal values here), else `value` unchanged."""
    if isinstance(value, str) and value in enum_cls.__members__:
        return enum_cls[value]
    return value


@dataclass(frozen=True)
class DoorDescription:
    """The detector's description of a door (the thesis' ``Doors.msg``).

    Construction never validates; call `validate`, `is_valid` or `require_valid`.

    Attributes:
        width: Clear width of the doorway [m] (as `DoorSpec.width`; the leaf is about as
            wide), plausible in [0.5, 2.5].
        height: Height of the doorway [m], plausible in [1.5, 3.0].
        latch_state: State of the latch.
        handle_rot_angle: Angle the handle must be turned to unlatch [rad], in (0, pi/2].
        rot_dir: Rotation direction of the opening door seen from above (z up).
        push_pull: Whether the door opens away from the robot or toward it.
        leaf_thickness: Thickness of the leaf [m], plausible in [0.01, 0.15] (optional).
        wall_thickness: Thickness of the wall and door frame [m], plausible in [0.05, 0.6]
            (optional).
        frame_width: Width of the jambs and the header, seen from the front [m], plausible in
            [0.02, 0.3] (optional).
        max_open_angle: How far the leaf opens before its door stop [rad], plausible in
            [0.1, pi] (optional: a map of the building gives it, no camera sees it).
    """

    width: float
    height: float
    latch_state: LatchState
    handle_rot_angle: float
    rot_dir: RotDir
    push_pull: PushPull
    leaf_thickness: float = OPTIONAL_DEFAULTS["leaf_thickness"]
    wall_thickness: float = OPTIONAL_DEFAULTS["wall_thickness"]
    frame_width: float = OPTIONAL_DEFAULTS["frame_width"]
    max_open_angle: float = OPTIONAL_DEFAULTS["max_open_angle"]

    def validate(self) -> list[str]:
        """Return every problem of the description, one specific message each (empty if valid)."""
        problems: list[str] = []
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in _ENUM_FIELDS:
                problems += _enum_problems(f.name, value, _ENUM_FIELDS[f.name])
            else:
                problems += _number_problems(f.name, value)
        return problems

    @property
    def is_valid(self) -> bool:
        """Whether `validate` finds no problem."""
        return not self.validate()

    def require_valid(self) -> DoorDescription:
        """Return self if valid.

        Raises:
            InvalidSpecError: With every problem `validate` found.
        """
        problems = self.validate()
        if problems:
            raise InvalidSpecError(problems)
        return self

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-ready dict: numbers as floats [m, rad], enums by name."""
        out: dict[str, Any] = {}
        for f in fields(self):
            value = getattr(self, f.name)
            out[f.name] = value.name if isinstance(value, Enum) else value
        return out

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> DoorDescription:
        """Build a description from a mapping such as the output of `to_dict`.

        Enum fields accept members or their exact names/values as strings; real numbers are
        converted to float. Other values are kept as given, for `validate` to report. The
        optional keys (`OPTIONAL_DEFAULTS`) may be missing: they take their defaults.

        Raises:
            InvalidSpecError: If `d` is not a mapping, or has missing or unknown keys (all
                listed, each message naming the valid keys).
        """
        if not isinstance(d, Mapping):
            raise InvalidSpecError([f"a door description must be a mapping, got {d!r}"])
        valid = [f.name for f in fields(cls)]
        hint = f"(valid keys: {', '.join(valid)})"
        problems = [
            f"missing key {k!r} {hint}" for k in valid if k not in d and k not in OPTIONAL_DEFAULTS
        ]
        problems += [f"unknown key {k!r} {hint}" for k in d if k not in valid]
        if problems:
            raise InvalidSpecError(problems)
        kwargs: dict[str, Any] = {}
        for name in valid:
            if name not in d:
                continue  # an optional field: its default
            value = d[name]
            if name in _ENUM_FIELDS:
                kwargs[name] = _coerce_enum(value, _ENUM_FIELDS[name])
            else:
                kwargs[name] = _as_float(value)
        return cls(**kwargs)


_NEEDS_REASON = (ProgressStatus.BAD_INFO, ProgressStatus.FAILURE)


@dataclass(frozen=True)
class Progress:
    """One progress report of the opening node (the thesis' ``Opening_progress.msg``).

    Attributes:
        status: The reported status.
        stamp: Simulation time of the report [s], finite and >= 0.
        reason: Why; required (non-blank) for BAD_INFO and FAILURE.
        state: The state-machine state in which the report was emitted.

    Raises:
        InvalidSpecError: (a ValueError) listing every problem of the fields.
    """

    status: ProgressStatus
    stamp: float
    reason: str = ""
    state: str = ""

    def __post_init__(self) -> None:
        problems: list[str] = []
        if not isinstance(self.status, ProgressStatus):
            problems.append(f"status must be one of {_names(ProgressStatus)}, got {self.status!r}")
        if not _is_number(self.stamp):
            problems.append(f"stamp must be a number, got {self.stamp!r}")
        elif not (math.isfinite(self.stamp) and self.stamp >= 0.0):
            problems.append(f"stamp must be finite and >= 0 s, got {float(self.stamp)!r}")
        for name in ("reason", "state"):
            if not isinstance(getattr(self, name), str):
                problems.append(f"{name} must be a str, got {getattr(self, name)!r}")
        if self.status in _NEEDS_REASON and not (
            isinstance(self.reason, str) and self.reason.strip()
        ):
            problems.append(f"a {self.status.name} progress needs a non-empty reason")
        if problems:
            raise InvalidSpecError(problems)

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-ready dict with the status by name and the stamp [s] as float."""
        return {
            "status": self.status.name,
            "stamp": float(self.stamp),
            "reason": self.reason,
            "state": self.state,
        }


class ProgressLog:
    """The one owner of the progress reports of a run, in order.

    Args:
        callback: Called with each report right after it is appended (exceptions propagate).
    """

    def __init__(self, callback: Callable[[Progress], None] | None = None) -> None:
        self._entries: list[Progress] = []
        self._callback = callback

    def append(self, progress: Progress) -> None:
        """Record `progress`, then call the callback with it.

        Raises:
            TypeError: If `progress` is not a `Progress`.
        """
        if not isinstance(progress, Progress):
            raise TypeError(f"expected a Progress, got {progress!r}")
        self._entries.append(progress)
        if self._callback is not None:
            self._callback(progress)

    def __iter__(self) -> Iterator[Progress]:
        return iter(tuple(self._entries))

    def __len__(self) -> int:
        return len(self._entries)

    @property
    def statuses(self) -> tuple[ProgressStatus, ...]:
        """The statuses of the reports, in order."""
        return tuple(p.status for p in self._entries)

    @property
    def last(self) -> Progress | None:
        """The latest report, or None if there is none yet."""
        return self._entries[-1] if self._entries else None
