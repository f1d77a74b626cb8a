"""Tests of dooropen.messages: validation messages, dict round-trips, progress reports."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from dooropen.exceptions import InvalidSpecError
from dooropen.messages import (
    DoorDescription,
    LatchState,
    Progress,
    ProgressLog,
    ProgressStatus,
    PushPull,
    RotDir,
)

THESIS_KEYS = ["width", "height", "latch_state", "handle_rot_angle", "rot_dir", "push_pull"]
KEYS = [*THESIS_KEYS, "leaf_thickness", "wall_thickness", "frame_width", "max_open_angle"]


def thesis_door(**changes: object) -> DoorDescription:
    door = DoorDescription(
        width=0.9,
        height=2.0,
        latch_state=LatchState.LATCHED,
        handle_rot_angle=0.7,
        rot_dir=RotDir.CLOCKWISE,
        push_pull=PushPull.PUSH,
    )
    return dataclasses.replace(door, **changes)  # type: ignore[arg-type]


def test_valid_description_validates_clean() -> None:
    door = thesis_door()
    assert door.validate() == []
    assert door.is_valid
    assert door.require_valid() is door


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        ("width", math.nan, "width is NaN"),
        ("width", math.inf, "width must be finite, got inf"),
        ("width", -math.inf, "width must be finite, got -inf"),
        ("width", -0.9, "width must be > 0 m, got -0.9"),
        ("width", 0.0, "width must be > 0 m, got 0.0"),
        ("width", 5.0, "width 5.0 m is outside the plausible range [0.5, 2.5] m"),
        ("width", 0.3, "width 0.3 m is outside the plausible range [0.5, 2.5] m"),
        ("width", "abc", "width must be a number, got 'abc'"),
        ("width", None, "width must be a number, got None"),
        ("width", True, "width must be a number, got True"),
        ("height", math.nan, "height is NaN"),
        ("height", -2.0, "height must be > 0 m, got -2.0"),
        ("height", 1.0, "height 1.0 m is outside the plausible range [1.5, 3.0] m"),
        ("height", 3.5, "height 3.5 m is outside the plausible range [1.5, 3.0] m"),
        ("handle_rot_angle", 0.0, "handle_rot_angle must be > 0 rad, got 0.0"),
        ("handle_rot_angle", -0.2, "handle_rot_angle must be > 0 rad, got -0.2"),
        (
            "handle_rot_angle",
            2.0,
            "handle_rot_angle 2.0 rad is outside the plausible range (0, pi/2] rad",
        ),
        ("handle_rot_angle", math.inf, "handle_rot_angle must be finite, got inf"),
        ("leaf_thickness", 0.0, "leaf_thickness must be > 0 m, got 0.0"),
        (
            "leaf_thickness",
            0.3,
            "leaf_thickness 0.3 m is outside the plausible range [0.01, 0.15] m",
        ),
        ("wall_thickness", math.nan, "wall_thickness is NaN"),
        ("wall_thickness", "thick", "wall_thickness must be a number, got 'thick'"),
        (
            "wall_thickness",
            1.0,
            "wall_thickness 1.0 m is outside the plausible range [0.05, 0.6] m",
        ),
        ("frame_width", -0.06, "frame_width must be > 0 m, got -0.06"),
        ("frame_width", None, "frame_width must be a number, got None"),
        ("max_open_angle", math.nan, "max_open_angle is NaN"),
        (
            "max_open_angle",
            4.0,
            "max_open_angle 4.0 rad is outside the plausible range [0.1, pi] rad",
        ),
    ],
)
def test_each_numeric_problem_has_its_own_message(field: str, value: object, message: str) -> None:
    door = thesis_door(**{field: value})
    assert door.validate() == [message]
    assert not door.is_valid
    with pytest.raises(InvalidSpecError) as info:
        door.require_valid()
    assert info.value.problems == (message,)


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("width", 0.5),
        ("width", 2.5),
        ("height", 1.5),
        ("height", 3.0),
        ("handle_rot_angle", math.pi / 2),
        ("handle_rot_angle", np.float32(math.pi / 2)),  # the thesis' float32 rounds up
        ("width", np.float64(0.9)),
        ("height", 2),
    ],
)
def test_range_bounds_and_number_types_are_accepted(field: str, value: object) -> None:
    assert thesis_door(**{field: value}).validate() == []


@pytest.mark.parametrize(
    ("field", "value", "message"),
    [
        (
            "latch_state",
            "OPEN",
            "latch_state must be one of LOCKED, LATCHED, UNLATCHED, got 'OPEN'",
        ),
        ("latch_state", None, "latch_state must be one of LOCKED, LATCHED, UNLATCHED, got None"),
        ("latch_state", 1, "latch_state must be one of LOCKED, LATCHED, UNLATCHED, got 1"),
        ("rot_dir", "cw", "rot_dir must be one of CLOCKWISE, COUNTERCLOCKWISE, got 'cw'"),
        ("push_pull", "push", "push_pull must be one of PUSH, PULL, got 'push'"),
        (
            "push_pull",
            RotDir.CLOCKWISE,
            "push_pull must be one of PUSH, PULL, got <RotDir.CLOCKWISE: 'CLOCKWISE'>",
        ),
    ],
)
def test_unknown_enum_values_list_the_valid_names(field: str, value: object, message: str) -> None:
    assert thesis_door(**{field: value}).validate() == [message]


def test_known_name_as_raw_string_in_field_points_to_from_dict() -> None:
    (problem,) = thesis_door(latch_state="LATCHED").validate()
    assert "latch_state must be a LatchState member, got the string 'LATCHED'" in problem
    assert "from_dict" in problem


def test_all_problems_are_reported_together() -> None:
    door = DoorDescription(
        width=math.nan,
        height=-1.0,
        latch_state="OPEN",  # type: ignore[arg-type]
        handle_rot_angle=3.0,
        rot_dir="UP",  # type: ignore[arg-type]
        push_pull="abc",  # type: ignore[arg-type]
    )
    expected = [
        "width is NaN",
        "height must be > 0 m, got -1.0",
        "latch_state must be one of LOCKED, LATCHED, UNLATCHED, got 'OPEN'",
        "handle_rot_angle 3.0 rad is outside the plausible range (0, pi/2] rad",
        "rot_dir must be one of CLOCKWISE, COUNTERCLOCKWISE, got 'UP'",
        "push_pull must be one of PUSH, PULL, got 'abc'",
    ]
    assert door.validate() == expected
    with pytest.raises(InvalidSpecError) as info:
        door.require_valid()
    assert info.value.problems == tuple(expected)
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize("latch", list(LatchState))
@pytest.mark.parametrize("rot_dir", list(RotDir))
@pytest.mark.parametrize("push_pull", list(PushPull))
def test_dict_round_trip_through_json(
    latch: LatchState, rot_dir: RotDir, push_pull: PushPull
) -> None:
    door = thesis_door(latch_state=latch, rot_dir=rot_dir, push_pull=push_pull)
    d = door.to_dict()
    assert list(d) == KEYS
    assert d["latch_state"] == latch.name
    assert DoorDescription.from_dict(json.loads(json.dumps(d))) == door


def test_from_dict_coerces_names_numbers_and_members() -> None:
    d = {
        "width": 1,
        "height": np.float32(2.0),
        "latch_state": LatchState.UNLATCHED,
        "handle_rot_angle": 0.5,
        "rot_dir": "COUNTERCLOCKWISE",
        "push_pull": "PULL",
    }
    door = DoorDescription.from_dict(d)
    assert door == thesis_door(
        width=1.0,
        height=2.0,
        latch_state=LatchState.UNLATCHED,
        handle_rot_angle=0.5,
        rot_dir=RotDir.COUNTERCLOCKWISE,
        push_pull=PushPull.PULL,
    )
    assert type(door.width) is float
    assert type(door.height) is float


def test_from_dict_keeps_bad_values_for_validate() -> None:
    d = thesis_door().to_dict() | {"latch_state": "latched", "width": "abc"}
    door = DoorDescription.from_dict(d)
    assert door.validate() == [
        "width must be a number, got 'abc'",
        "latch_state must be one of LOCKED, LATCHED, UNLATCHED, got 'latched'",
    ]


def test_from_dict_reports_missing_and_unknown_keys_together() -> None:
    d = thesis_door().to_dict()
    del d["width"], d["rot_dir"]
    d["colour"] = "red"
    with pytest.raises(InvalidSpecError) as info:
        DoorDescription.from_dict(d)
    problems = info.value.problems
    assert [p.split(" (")[0] for p in problems] == [
        "missing key 'width'",
        "missing key 'rot_dir'",
        "unknown key 'colour'",
    ]
    for p in problems:
        assert p.endswith(f"(valid keys: {', '.join(KEYS)})")


def test_the_thesis_message_gets_the_default_sizes() -> None:
    """The thesis' six fields alone: leaf, wall and frame take today's defaults."""
    d = {k: v for k, v in thesis_door().to_dict().items() if k in THESIS_KEYS}
    door = DoorDescription.from_dict(d)
    assert door == thesis_door()
    assert (door.leaf_thickness, door.wall_thickness, door.frame_width) == (0.04, 0.1, 0.06)
    assert door.max_open_angle == 1.9
    thick = DoorDescription.from_dict(
        d | {"wall_thickness": 0.2, "leaf_thickness": np.float32(0.05)}
    )
    assert thick.wall_thickness == 0.2 and type(thick.leaf_thickness) is float
    assert thick.validate() == []


def test_from_dict_rejects_non_mapping() -> None:
    with pytest.raises(InvalidSpecError, match="must be a mapping, got"):
        DoorDescription.from_dict([1, 2, 3])  # type: ignore[arg-type]


@pytest.mark.parametrize("status", [ProgressStatus.FAILURE, ProgressStatus.BAD_INFO])
@pytest.mark.parametrize("reason", ["", "   "])
def test_progress_requires_reason_for_failure_and_bad_info(
    status: ProgressStatus, reason: str
) -> None:
    with pytest.raises(
        InvalidSpecError, match=f"a {status.name} progress needs a non-empty reason"
    ):
        Progress(status, 1.0, reason=reason)
    with pytest.raises(ValueError):
        Progress(status, 1.0, reason=reason)


@pytest.mark.parametrize("status", list(ProgressStatus))
def test_progress_with_reason_is_accepted(status: ProgressStatus) -> None:
    p = Progress(status, 2.5, reason="handle slipped", state="UNLATCH")
    assert p.to_dict() == {
        "status": status.name,
        "stamp": 2.5,
        "reason": "handle slipped",
        "state": "UNLATCH",
    }


@pytest.mark.parametrize("status", [ProgressStatus.STARTING, ProgressStatus.SUCCESS])
def test_progress_reason_optional_otherwise(status: ProgressStatus) -> None:
    assert Progress(status, 0.0).reason == ""


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"status": "SUCCESS", "stamp": 0.0}, "status must be one of BAD_INFO, STARTING"),
        ({"status": ProgressStatus.SUCCESS, "stamp": -1.0}, "stamp must be finite and >= 0 s"),
        ({"status": ProgressStatus.SUCCESS, "stamp": math.nan}, "stamp must be finite and >= 0 s"),
        ({"status": ProgressStatus.SUCCESS, "stamp": "now"}, "stamp must be a number, got 'now'"),
        ({"status": ProgressStatus.SUCCESS, "stamp": 0.0, "state": 3}, "state must be a str"),
    ],
)
def test_progress_rejects_bad_fields(kwargs: dict[str, object], message: str) -> None:
    with pytest.raises(InvalidSpecError, match=message.replace("(", r"\(")):
        Progress(**kwargs)  # type: ignore[arg-type]


def test_progress_reports_all_problems_together() -> None:
    with pytest.raises(InvalidSpecError) as info:
        Progress(ProgressStatus.FAILURE, -1.0, reason="", state=None)  # type: ignore[arg-type]
    assert len(info.value.problems) == 3


def test_progress_log_calls_callback_after_each_append_in_order() -> None:
    seen: list[tuple[int, ProgressStatus]] = []

    def record(p: Progress) -> None:
        seen.append((len(log), p.status))

    log = ProgressLog(callback=record)
    assert log.last is None
    assert log.statuses == ()
    reports = [
        Progress(ProgressStatus.STARTING, 0.0, state="IDLE"),
        Progress(ProgressStatus.FAILURE, 12.0, reason="handle not reached", state="GRASP"),
    ]
    for p in reports:
        log.append(p)
    assert seen == [(1, ProgressStatus.STARTING), (2, ProgressStatus.FAILURE)]
    assert list(log) == reports
    assert len(log) == 2
    assert log.statuses == (ProgressStatus.STARTING, ProgressStatus.FAILURE)
    assert log.last is reports[-1]


def test_progress_log_without_callback_and_type_check() -> None:
    log = ProgressLog()
    log.append(Progress(ProgressStatus.SUCCESS, 30.0))
    assert log.statuses == (ProgressStatus.SUCCESS,)
    with pytest.raises(TypeError, match="expected a Progress"):
        log.append("SUCCESS")  # type: ignore[arg-type]
