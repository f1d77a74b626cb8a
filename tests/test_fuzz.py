"""Fuzzing (hypothesis): bad door specs, descriptions, frames and CLI options always end in a
clear error or BAD_INFO, zero actuator commands, never a traceback."""

from __future__ import annotations

import json
import math
from dataclasses import fields

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from dooropen import DoorDescription, DoorSpec, InvalidSpecError
from dooropen.backend import MuJoCoBackend
from dooropen.cli import main
from dooropen.detector import DOOR_FRAMES, DoorDetector
from dooropen.door import HINGE_SIDES, LATCH_STATES, OPENINGS
from dooropen.frames import FrameTree, InvalidTransformError
from dooropen.kinematics import RobotModel
from dooropen.messages import OPTIONAL_DEFAULTS
from dooropen.opener import DoorOpener, OpenerConfig

FAST = settings(  # derandomized: the same examples on every run (CI is reproducible)
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
NUMERIC = [f.name for f in fields(DoorSpec) if f.name in DoorSpec._RANGES]
CHOICES = {
    "hinge": HINGE_SIDES,
    "opening": OPENINGS,
    "handle_type": ("lever",),
    "latch": LATCH_STATES,
}

finite = st.floats(allow_nan=False, allow_infinity=False)
bad_number = st.one_of(
    st.sampled_from([math.nan, math.inf, -math.inf, -0.0, 0.0, 1e308, -1e-300, 10**400]),
    st.floats(max_value=-1e-9, allow_nan=False, allow_infinity=True),
    st.floats(min_value=1e4, allow_nan=False),
    st.text(max_size=6),
    st.none(),
    st.booleans(),
    st.lists(finite, max_size=3),
    st.complex_numbers(max_magnitude=3.0),
    st.just(object()),
)
word = st.text(min_size=0, max_size=10)


def _in_range(name: str, v: object) -> bool:
    lo, hi, _ = DoorSpec._RANGES[name]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return False
    try:
        return math.isfinite(v) and lo <= v <= hi and not (v == 0 and lo > 0)
    except OverflowError:
        return False


@FAST
@given(data=st.data())
def test_door_spec_rejects_every_bad_field_by_name(data: st.DataObject) -> None:
    name = data.draw(st.sampled_from(NUMERIC + list(CHOICES)))
    if name in CHOICES:
        value = data.draw(word.filter(lambda w: w not in CHOICES[name]))
    else:
        value = data.draw(bad_number.filter(lambda v: not _in_range(name, v)))
    with pytest.raises(InvalidSpecError) as err:
        DoorSpec(**{name: value})
    msg = str(err.value)
    assert name in msg and "\n" not in msg
    if name in CHOICES:  # the valid alternatives are listed
        assert all(c in msg for c in CHOICES[name])


GOOD_DESC = DoorSpec().description().to_dict()
ENUM_WORDS = {"latch_state": "LATCHED", "rot_dir": "CLOCKWISE", "push_pull": "PUSH"}
MEMBERS = ("LOCKED", "LATCHED", "UNLATCHED", "CLOCKWISE", "COUNTERCLOCKWISE", "PUSH", "PULL")


def _number_in(v: object, lo: float, hi: float) -> bool:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return False
    try:
        return math.isfinite(v) and lo <= v <= hi
    except OverflowError:
        return False


@st.composite
def bad_description_dict(draw: st.DrawFn) -> dict[str, object]:
    d: dict[str, object] = dict(GOOD_DESC)
    kind = draw(st.sampled_from(["missing", "unknown", "number", "enum", "several"]))
    keys = list(GOOD_DESC)
    if kind == "missing":  # the optional sizes may be left out: only required keys
        required = [k for k in keys if k not in OPTIONAL_DEFAULTS]
        for k in draw(st.lists(st.sampled_from(required), min_size=1, unique=True)):
            del d[k]
    elif kind == "unknown":
        d[draw(word.filter(lambda w: w not in GOOD_DESC))] = draw(bad_number)
    elif kind == "number":
        ranges = {
            "width": (0.5, 2.5),
            "height": (1.5, 3.0),
            "handle_rot_angle": (1e-9, 1.5708),
            "leaf_thickness": (0.01, 0.15),
            "wall_thickness": (0.05, 0.6),
            "frame_width": (0.02, 0.3),
            "max_open_angle": (0.1, math.pi),
        }
        k = draw(st.sampled_from(list(ranges)))
        lo, hi = ranges[k]
        d[k] = draw(bad_number.filter(lambda v: not _number_in(v, lo, hi)))
    elif kind == "enum":
        k = draw(st.sampled_from(list(ENUM_WORDS)))
        d[k] = draw(st.one_of(word, st.integers(), st.none()).filter(lambda w: w not in MEMBERS))
    else:
        for k in draw(st.lists(st.sampled_from(keys), min_size=2, unique=True)):
            d[k] = draw(bad_number)
    return d


def _bad_description(d: dict[str, object]) -> DoorDescription | None:
    """The description built from `d`, or None if `from_dict` refused it cleanly."""
    try:
        desc = DoorDescription.from_dict(d)
    except InvalidSpecError as exc:
        assert exc.problems and "valid keys" in str(exc)
        return None
    problems = desc.validate()
    assert problems, f"{d} was accepted"
    return desc


@settings(FAST, max_examples=150)
@given(d=bad_description_dict())
def test_door_description_reports_every_problem(d: dict[str, object]) -> None:
    desc = _bad_description(d)
    if desc is not None:
        for p in desc.validate():
            assert any(p.startswith(f.name) for f in fields(DoorDescription)), p


# -- the machine: BAD_INFO and not one command ----------------------------------------------
ROBOT = RobotModel()
SIM = MuJoCoBackend(DoorSpec(), start=(-1.8, 0.3, 0.0))
SIM.step(1000)  # 2 s of standing still (no command): frames can be stale
assert SIM.commands_sent == 0


def _machine(desc: object, tree: FrameTree) -> tuple[str, str]:
    out = DoorOpener(SIM, tree, OpenerConfig.for_profile("fast"), robot=ROBOT).run(desc)  # type: ignore[arg-type]
    assert SIM.commands_sent == 0, "a refused description moved the robot"
    assert SIM.owner is None
    return out.status.value, out.reason


def _tree() -> tuple[FrameTree, DoorDescription]:
    tree = FrameTree()
    return tree, DoorDetector(SIM, DoorSpec()).detect(tree)


@settings(FAST, max_examples=60)
@given(d=bad_description_dict())
def test_the_machine_answers_bad_descriptions_with_bad_info(d: dict[str, object]) -> None:
    desc = _bad_description(d)
    tree, _ = _tree()
    status, reason = _machine(desc if desc is not None else d, tree)
    assert status == "BAD_INFO" and reason


vec3 = st.tuples(finite, finite, finite).map(np.array)


@st.composite
def bad_frames(draw: st.DrawFn) -> tuple[FrameTree, DoorDescription, str]:
    tree, desc = _tree()
    now = SIM.time
    kind = draw(st.sampled_from(["missing", "detached", "stale", "future", "off_leaf", "tilted"]))
    if kind in ("missing", "detached"):
        drop = draw(st.sampled_from(DOOR_FRAMES))
        new = FrameTree()
        for f in DOOR_FRAMES:
            parent = tree.parent_of(f)
            assert parent is not None
            T = tree.lookup_transform(parent, f)
            if f == drop:
                if kind == "missing":
                    continue
                parent = draw(st.sampled_from(["map", "camera", "nowhere"]))
            new.set_transform(parent, f, T, 0.0, static=True)
        return new, desc, "frame"
    if kind in ("stale", "future"):
        new = FrameTree()
        age = draw(st.floats(2.5, 1e6) if kind == "stale" else st.floats(0.01, 1e6))
        stamp = now - age if kind == "stale" else now + age
        for f in DOOR_FRAMES:
            parent = tree.parent_of(f)
            assert parent is not None
            static = f != "ar_code"
            new.set_transform(parent, f, tree.lookup_transform(parent, f), stamp, static=static)
        return new, desc, "stale"
    if kind == "off_leaf":  # the handle somewhere the described door has no leaf
        T = tree.lookup_transform("doors", "handle_axis")
        p = draw(
            vec3.filter(
                lambda p: (
                    not (0 < p[1] < desc.width and 0 < p[2] < desc.height and -0.4 < p[0] < 0.4)
                    and np.all(np.abs(p) < 1e6)
                )
            )
        )
        tree.set_transform("doors", "handle_axis", pin.SE3(T.rotation, p), 0.0, static=True)
        return tree, desc, "contradict"
    phi, tilt = draw(st.floats(-math.pi, math.pi)), draw(st.floats(0.2, 3.0))
    R = pin.AngleAxis(tilt, np.array([math.cos(phi), math.sin(phi), 0.0])).matrix()
    T = tree.lookup_transform("odom_combined", "doors")  # tilted about a horizontal axis
    T_ar_doors = tree.lookup_transform("ar_code", "odom_combined") * pin.SE3(R, np.zeros(3)) * T
    tree.set_transform("ar_code", "doors", T_ar_doors, 0.0, static=True)
    return tree, desc, "contradict"


@settings(FAST, max_examples=60)
@given(case=bad_frames())
def test_missing_stale_or_contradicting_frames_get_bad_info(
    case: tuple[FrameTree, DoorDescription, str],
) -> None:
    tree, desc, word_ = case
    status, reason = _machine(desc, tree)
    assert status == "BAD_INFO", reason
    assert word_ in reason


@settings(FAST, max_examples=80)
@given(
    edges=st.lists(
        st.tuples(
            st.sampled_from("abcde"), st.sampled_from("abcde"), vec3, st.floats(allow_nan=True)
        ),
        min_size=1,
        max_size=8,
    )
)
def test_the_frame_tree_refuses_cycles_and_non_finite_transforms(edges: list) -> None:  # type: ignore[type-arg]
    tree = FrameTree()
    for parent, child, p, stamp in edges:
        try:
            tree.set_transform(parent, child, pin.SE3(np.eye(3), p), stamp, static=True)
        except InvalidTransformError as exc:  # self-loop, cycle, reparenting, non-finite
            assert str(exc)
    for f in tree.frames():  # what it accepted is still a tree: every frame has one root
        seen = {f}
        while (parent := tree.parent_of(f)) is not None:
            assert parent not in seen, "a cycle was accepted"
            seen.add(parent)
            f = parent


# -- the CLI: exit 2, one line -------------------------------------------------------------
def _not_float_in(lo: float, hi: float):  # type: ignore[no-untyped-def]
    def bad(text: str) -> bool:
        try:
            return not lo <= float(text) <= hi
        except (ValueError, OverflowError):
            return True

    return bad


OPTIONS = {
    "--width": bad_number.map(str).filter(_not_float_in(0.6, 1.5)),
    "--height": st.sampled_from(["nan", "inf", "-1", "1e9", "x", ""]),
    "--hinge": word.filter(lambda w: w not in HINGE_SIDES),
    "--opens": word.filter(lambda w: w not in OPENINGS),
    "--latch": word.filter(lambda w: w not in LATCH_STATES),
    "--handle-height": st.sampled_from(["nan", "-inf", "0", "5", "one"]),
    "--unlatch-angle": st.sampled_from(["nan", "-0.5", "9", "pi"]),
    "--start": st.one_of(
        word,
        st.tuples(finite, finite).map(lambda t: f"{t[0]},{t[1]}"),
        st.sampled_from(["nan,0,0", "0,0,0", "-1,inf,0", "1,2,3,4"]),
    ),
    "--profile": word.filter(lambda w: w not in ("thesis", "fast")),
    "--noise-pos": st.sampled_from(["-0.1", "nan", "inf", "x", "5"]),
    "--noise-ang": st.sampled_from(["-1", "nan", "10"]),
    "--seed": st.one_of(
        st.integers(max_value=-1),
        st.integers(min_value=2**32),
        word.filter(lambda w: not w.strip().isdigit()),
    ).map(str),
}


@settings(FAST, max_examples=100)
@given(
    data=st.data(),
    json_out=st.booleans(),
)
def test_cli_bad_options_exit_2_with_one_line(
    data: st.DataObject, json_out: bool, capsys: pytest.CaptureFixture[str], monkeypatch
) -> None:  # type: ignore[no-untyped-def]
    def no_sim(*a, **k):  # type: ignore[no-untyped-def]
        raise AssertionError("a bad option reached the simulation")

    monkeypatch.setattr("dooropen.episode.MuJoCoBackend", no_sim)
    opt = data.draw(st.sampled_from(sorted(OPTIONS)))
    value = data.draw(OPTIONS[opt])
    argv = ["open", f"{opt}={value}"] + (["--json"] if json_out else [])
    with pytest.raises(SystemExit) as exc:
        main(argv)
    cap = capsys.readouterr()
    assert exc.value.code == 2, (argv, cap)
    out = cap.out if json_out else cap.err
    lines = out.strip().splitlines()
    assert len(lines) == 1, (argv, out)
    assert "Traceback" not in cap.err + cap.out
    if json_out:
        obj = json.loads(lines[0])
        assert obj["status"] == "BAD_INFO" and obj["error"]
    else:
        assert "error" in lines[0]


def test_cli_negative_seed_exits_2_with_one_line(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["open", "--seed", "-3"])
    err = capsys.readouterr().err.strip().splitlines()
    assert exc.value.code == 2 and len(err) == 1 and "seed" in err[0]


def test_cli_refused_door_exits_2_with_one_json_object(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["open", "--width", "0.7", "--json"]) == 2
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 1 and json.loads(lines[0])["status"] == "BAD_INFO"
    assert main(["open", "--width", "0.7"]) == 2
    out = capsys.readouterr().out.strip().splitlines()
    assert len(out) == 1 and out[0].startswith("BAD_INFO: ") and "clear width" in out[0]
