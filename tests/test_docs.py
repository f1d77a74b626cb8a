"""Docs that cannot go stale: the names exist, the examples run, the generated parts are current.

Generic on purpose: the names, command lines, examples and benchmark sections are discovered in
README.md and docs/*.md (and the usage lines of the scripts), so the tests stay true as modules
and options are added.
"""

from __future__ import annotations

import contextlib
import dataclasses
import importlib
import importlib.util
import io
import os
import pkgutil
import re
import runpy
import shlex
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

import dooropen

ROOT = Path(__file__).resolve().parents[1]
DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
SCRIPTS = [
    *sorted((ROOT / "examples").glob("*.py")),
    *sorted((ROOT / "benchmarks").glob("*.py")),
    *sorted((ROOT / "scripts").glob("*.py")),
]
MISSING = object()


def _load(path: Path) -> Any:
    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault(spec.name, mod)  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def _code_spans(text: str) -> list[str]:
    """Fenced blocks and inline code of a Markdown text."""
    fenced = re.findall(r"^```[^\n]*\n(.*?)^```", text, re.M | re.S)
    rest = re.sub(r"^```[^\n]*\n.*?^```", "", text, flags=re.M | re.S)
    return fenced + re.findall(r"`([^`\n]+)`", rest)


# -- generated reference ---------------------------------------------------------------------


def test_the_reference_of_options_and_arguments_is_current() -> None:
    writer = _load(ROOT / "scripts" / "write_reference.py")
    committed = (ROOT / "docs" / "reference.md").read_text()
    assert committed == writer.render(), "run: python scripts/write_reference.py"


def test_the_reference_lists_every_option_and_argument() -> None:
    import inspect

    from dooropen.cli import _parser

    text = (ROOT / "docs" / "reference.md").read_text()
    top = _parser()
    (sub,) = (a for a in top._actions if a.__class__.__name__ == "_SubParsersAction")
    for name, parser in sub.choices.items():  # type: ignore[attr-defined]
        assert f"## `python -m dooropen {name}`" in text
        for action in parser._actions:
            for opt in action.option_strings:
                if opt not in ("-h", "--help"):
                    assert re.search(rf"`[^`]*{re.escape(opt)}\b", text), (name, opt)
    for p in inspect.signature(dooropen.open_door).parameters:
        assert f"| `{p}` |" in text, p
    for f in dataclasses.fields(dooropen.DoorSpec):
        assert f"`DoorSpec({f.name}=)`" in text, f.name


# -- every dooropen name the docs mention exists -----------------------------------------------


def _resolve(parts: list[str]) -> Any:
    """Import `dooropen.a.b` as far as modules go, then the attributes; MISSING if absent."""
    obj: Any = None
    i = len(parts)
    while i > 0:
        try:
            obj = importlib.import_module(".".join(parts[:i]))
            break
        except ModuleNotFoundError:
            i -= 1
    if obj is None:
        return MISSING
    for attr in parts[i:]:
        obj = _attribute(obj, attr)
        if obj is MISSING:
            return MISSING
    return obj


def _attribute(obj: Any, attr: str) -> Any:
    """An attribute, a dataclass field or an annotated attribute (e.g. a NamedTuple's)."""
    try:
        return getattr(obj, attr)
    except AttributeError:
        pass
    if dataclasses.is_dataclass(obj) and attr in {f.name for f in dataclasses.fields(obj)}:
        return None
    for klass in getattr(obj, "__mro__", ()):
        if attr in getattr(klass, "__annotations__", {}):
            return None
    return MISSING


def _public_names() -> dict[str, Any]:
    """Every public name of every dooropen module (and the flat API), name -> object."""
    names: dict[str, Any] = {}
    for info in pkgutil.walk_packages(dooropen.__path__, "dooropen."):
        if info.name.endswith("__main__"):
            continue
        mod = importlib.import_module(info.name)
        for n in dir(mod):
            if not n.startswith("_"):
                names.setdefault(n, getattr(mod, n))
    for n in dooropen.__all__:
        names[n] = getattr(dooropen, n)
    return names


# Dotted names in the docs that belong to other libraries (first part).
FOREIGN = {
    "Rotation",  # scipy
    "Quaternion",  # pinocchio
    "MjSpec",  # mujoco
    "MjModel",
    "MjData",
    "SE3",
}
FILE_SUFFIX = re.compile(r"\.(py|md|xml|png|mp4|gif|msg|sh|txt|toml|json|jsonl|rrd|urdf|srdf|X)$")


def test_every_dooropen_name_in_the_docs_exists() -> None:
    names = _public_names()
    dotted = re.compile(r"(?<![\w./-])([A-Za-z_]\w*(?:\.[A-Za-z_]\w*)+)")
    problems = []
    for doc in DOCS:
        for span in _code_spans(doc.read_text()):
            for name in dotted.findall(span):
                if FILE_SUFFIX.search(name):
                    continue
                parts = name.split(".")
                where = f"{doc.relative_to(ROOT)}: `{name}`"
                if parts[0] == "dooropen":
                    if _resolve(parts) is MISSING:
                        problems.append(where)
                elif parts[0] in names:
                    obj = names[parts[0]]
                    for attr in parts[1:]:
                        obj = _attribute(obj, attr) if obj is not None else None
                    if obj is MISSING:
                        problems.append(where)
                elif parts[0][0].isupper() and parts[0] not in FOREIGN:
                    problems.append(f"{where} (no dooropen name {parts[0]!r})")
    assert not problems, "names in the docs that do not exist:\n" + "\n".join(problems)


def test_the_name_check_catches_stale_names() -> None:
    assert _resolve(["dooropen", "frames", "FrameTree", "lookup_transform"]) is not MISSING
    assert _resolve(["dooropen", "DoorSpec", "width"]) is not MISSING
    assert _resolve(["dooropen", "frames", "Transform", "quat_xyzw"]) is MISSING
    assert _resolve(["dooropen", "no_such_module"]) is MISSING


# -- every command line in the docs parses -----------------------------------------------------

COMMAND = re.compile(
    r"^\s*(?:\$ )?((?:[A-Z_]+=\S+ )*(?:\.venv/bin/)?(?:python3? |dooropen )[^#`\n]*)", re.M
)


def _command_lines() -> list[tuple[str, str]]:
    """(where, command) for every python/dooropen command line in the docs and usage lines."""
    out: list[tuple[str, str]] = []
    for doc in DOCS:
        for span in _code_spans(doc.read_text()):
            out += [(str(doc.relative_to(ROOT)), m.strip()) for m in COMMAND.findall(span)]
    for script in SCRIPTS:
        doc = _load_docstring(script)
        out += [(str(script.relative_to(ROOT)), m.strip()) for m in COMMAND.findall(doc)]
    return out


def _load_docstring(path: Path) -> str:
    import ast

    return ast.get_docstring(ast.parse(path.read_text())) or ""


def _arguments(command: str) -> tuple[str, list[str]] | None:
    """The program (`dooropen` or a script's path) and its arguments, or None if not ours."""
    words = shlex.split(command.replace("[", " ").replace("]", " "))
    while words and re.match(r"^[A-Z_]+=", words[0]):
        words.pop(0)
    words = [w for w in words if w not in ("options", "...", "…")]
    words = ["1" if re.fullmatch(r"[A-Z]{1,6}", w) else w for w in words]  # N, FILE, PATH
    if not words:
        return None
    prog, *args = words
    if prog.endswith("dooropen"):
        return "dooropen", args
    if args[:2] == ["-m", "dooropen"]:
        return "dooropen", args[2:]
    if args and args[0].endswith(".py") and (ROOT / args[0]).exists():
        return args[0], args[1:]
    return None


def test_every_command_line_in_the_docs_parses(monkeypatch: pytest.MonkeyPatch) -> None:
    from dooropen.cli import _parser

    problems = []
    seen = set()
    for where, command in _command_lines():
        if "{" in command or command in seen:
            continue
        seen.add(command)
        parsed = _arguments(command)
        if parsed is None:
            continue
        prog, args = parsed
        err = io.StringIO()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            try:
                if prog == "dooropen":
                    if args:  # a bare `python -m dooropen` names the program
                        _parser().parse_args(args)
                    code: Any = 0
                else:
                    path = ROOT / prog
                    if "parse_args" not in path.read_text():
                        code = f"takes no arguments, given {args}" if args else 0
                    else:
                        # Parsing stops at --help, after checking every argument before it.
                        monkeypatch.setattr(sys, "argv", [str(path), *args, "--help"])
                        runpy.run_path(str(path), run_name="__main__")
                        code = "ran past --help"
            except SystemExit as exc:
                code = exc.code
        if code not in (0, None):
            problems.append(f"{where}: {command!r}: {code}: {err.getvalue().strip()[-300:]}")
    assert not problems, "\n".join(problems)


def test_a_command_line_with_a_wrong_option_is_caught() -> None:
    from dooropen.cli import _parser

    assert _arguments("python examples/open_door.py --start=-1.8,0.3,0") is not None
    with contextlib.redirect_stderr(io.StringIO()), pytest.raises(SystemExit):
        _parser().parse_args(["open", "--start", "-1.8,0.3,0"])


# -- the examples of the README and the docs run ------------------------------------------


def _examples() -> list[tuple[str, str, str]]:
    """(file, language, code) of every python/bash block of the README (but the set-up's,
    which CI runs) and of docs/*.md, each distinct block once."""
    out: list[tuple[str, str, str]] = []
    seen = set()
    for doc in DOCS:
        text = doc.read_text()
        if doc.name == "README.md":
            setup = text.index("## Set-up")
            setup_end = text.index("```", text.index("```", setup) + 3) + 3
            text = text[:setup] + text[setup_end:]
        for lang, code in re.findall(r"^```(python|bash)\n(.*?)^```", text, re.M | re.S):
            if code not in seen:
                seen.add(code)
                out.append((doc.name, lang, code))
    return out


@pytest.mark.parametrize(
    ("doc", "lang", "code"),
    _examples(),
    ids=[f"{d}-{lang}-{c.split(chr(10))[0][:30]}" for d, lang, c in _examples()],
)
def test_the_example_runs(doc: str, lang: str, code: str, tmp_path: Path) -> None:
    env = {**os.environ, "MUJOCO_GL": os.environ.get("MUJOCO_GL", "egl")}
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), env.get("PYTHONPATH", "")])
    if lang == "python":
        cmd = [sys.executable, "-c", code]
    else:
        py = shlex.quote(sys.executable)
        script = re.sub(r"^(\.venv/bin/)?python3? ", py + " ", code, flags=re.M)
        script = re.sub(r"^(\.venv/bin/)?dooropen ", py + " -m dooropen ", script, flags=re.M)
        cmd = ["bash", "-euo", "pipefail", "-c", script]
    run = subprocess.run(
        cmd, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600, check=False
    )
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert "FAILURE" not in run.stdout and "BAD_INFO" not in run.stdout, run.stdout[-2000:]
    for path in re.findall(r"""["'](out/[^"']+)["']""", code):  # files it says it writes
        assert (tmp_path / path).stat().st_size > 0, path


# -- docs/benchmarks.md is written by the benchmarks -------------------------------------------


def test_every_benchmark_section_is_written_by_its_script_with_machine_and_date() -> None:
    text = (ROOT / "docs" / "benchmarks.md").read_text()
    sections = re.findall(r"<!-- (\S+):start -->\n(.*?)<!-- \1:end -->", text, re.S)
    assert sections
    sources = {p: p.read_text() for p in (ROOT / "benchmarks").glob("*.py")}
    for name, body in sections:
        writers = [
            p
            for p, src in sources.items()
            if re.search(rf"replace_section\(\s*[\"']{re.escape(name)}[\"']", src)
        ]
        assert len(writers) == 1, f"section {name!r} is written by {writers}"
        assert f"benchmarks/{writers[0].name}" in body, f"section {name!r} names no script"
        assert re.search(r"Machine: .+", body), f"section {name!r} names no machine"
        assert re.search(r"\b20\d\d-\d\d-\d\d\b", body), f"section {name!r} has no date"
    outside = re.sub(r"<!-- (\S+):start -->.*?<!-- \1:end -->", "", text, flags=re.S)
    header = _load(ROOT / "benchmarks" / "_docs.py").HEADER
    assert outside.strip() == header.strip(), "text outside the benchmarks' sections"


# -- what docs/conventions.md says about the marker frame --------------------------------------


@pytest.mark.parametrize(
    ("opening", "z", "x"),
    [("push", (-1.0, 0.0, 0.0), (0.0, -1.0, 0.0)), ("pull", (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))],
)
def test_the_marker_axes_are_as_the_conventions_say(
    opening: str, z: tuple[float, ...], x: tuple[float, ...]
) -> None:
    """push: z toward the robot (doorway −x), x to its right (−y); pull: z away, x to its left."""
    import numpy as np

    text = (ROOT / "docs" / "conventions.md").read_text()
    assert "push: z toward the robot (doorway −x), x to the robot's right (doorway −y)" in text
    assert "pull: z away from the robot (doorway +x), x to the robot's left (doorway +y)" in text
    for hinge in ("left", "right"):
        R = dooropen.DoorSpec(hinge=hinge, opening=opening).geometry.T_hinge_marker.rotation
        assert (
            np.allclose(R[:, 2], z) and np.allclose(R[:, 0], x) and np.allclose(R[:, 1], (0, 0, 1))
        )
