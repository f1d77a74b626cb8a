#!/usr/bin/env python3
"""Write docs/reference.md: every command-line option and every argument of the Python API.

Generated, never hand-written: the options come from the command line's argparse parser
(`dooropen.cli._parser`), the Python arguments from the signatures and Google docstrings of the
function behind each command (`open` → `open_door`, any other command `X` → `dooropen.X`) and
of the dataclasses those take (e.g. `DoorSpec`), and the result's fields from `EpisodeResult`.
An option and an argument share a row when the option's name is the argument's (`--seed` ↔
`seed`, `--no-plots` ↔ `plots`) or is listed in `ALIASES`; everything else gets a row of its own,
so a new option or argument shows up without anyone editing this script.
tests/test_docs.py fails when the committed file differs from what this writes.

Usage:
    python scripts/write_reference.py [--check]
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import enum
import inspect
import re
import sys
import typing
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "reference.md"

# Options whose name is not the name of the argument they set (command, dest) -> argument.
ALIASES = {
    ("open", "opens"): "DoorSpec.opening",
    ("open", "noise_pos"): "noise[0]",
    ("open", "noise_ang"): "noise[1]",
}
MISSING = object()
# The Python function behind a command when it is not `dooropen.<command>`.
FUNCTIONS = {"open": "open_door"}

HEADER = """# Reference: every option and argument

Written by `python scripts/write_reference.py` from the command line's parser and the
signatures and docstrings of the Python API; `tests/test_docs.py` fails when it is out of date.
Units are SI, in brackets in the docstrings. Every command also runs as the `dooropen` console
script (`dooropen open ...` is `python -m dooropen open ...`); a value with a leading minus sign
needs `=` (`--start=-1.8,0.3,0`). Poses are in the doorway frame (see
[conventions](conventions.md)).
"""


def docstring_entries(obj: Any) -> dict[str, str]:
    """The `Args:` and `Attributes:` entries of a Google docstring, name -> text."""
    doc = inspect.getdoc(obj) or ""
    out: dict[str, str] = {}
    section = False
    name = ""
    for line in doc.splitlines():
        if re.match(r"^(Args|Arguments|Attributes|Parameters):\s*$", line):
            section, name = True, ""
            continue
        if section and line and not line.startswith(" "):
            section = False
        if not section:
            continue
        m = re.match(r"^    (\*{0,2}\w+)(?: \([^)]*\))?: ?(.*)$", line)
        if m:
            name = m.group(1).lstrip("*")
            out[name] = m.group(2).strip()
        elif name and line.startswith("     "):
            out[name] += " " + line.strip()
    return out


UNIT_ATOMS = {"m", "mm", "cm", "s", "ms", "µs", "N", "rad", "deg", "°", "kg", "px", "Hz", "1", "%"}


def units(text: str) -> str:
    """The units in brackets in a description (`[m]`, `[rad]`, `[N·m/rad]`), in order."""
    out = []
    for found in re.findall(r"\[([^\[\]]{1,24})\]", text):
        parts = [u.strip() for u in found.split(",")]
        atoms = [a for u in parts for a in re.split(r"[·/²³ ]+", u) if a]
        if atoms and all(a in UNIT_ATOMS for a in atoms):
            out += parts
    return ", ".join(out)


def fmt(value: Any) -> str:
    if value is inspect.Parameter.empty:
        return "required"
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, (tuple, list)):
        return ",".join(fmt(v) for v in value) if value else "empty"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, enum.Enum):
        return str(value.value)
    if isinstance(value, dict):
        return ", ".join(f"{fmt(k)} {fmt(v)}" for k, v in value.items()) if value else "empty"
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        name = getattr(value, "name", None)
        return f"{type(value).__name__}({name!r})" if name else f"{type(value).__name__}()"
    if callable(value):
        return getattr(value, "__name__", repr(value))
    return str(value)


def cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ").strip()


@dataclasses.dataclass
class Row:
    """One row: an option, an argument or both.

    (The docstring also keeps Python < 3.11.4 from computing one from the signature, which
    fails on the `inspect.Parameter.empty` default.)
    """

    cli: str = ""
    api: str = ""
    cli_default: Any = None
    api_default: Any = inspect.Parameter.empty
    has_cli: bool = False
    has_api: bool = False
    values: str = ""
    unit: str = ""
    cli_help: str = ""
    api_doc: str = ""

    def render(self) -> str:
        if self.has_cli and self.has_api and fmt(self.cli_default) != fmt(self.api_default):
            default = f"{fmt(self.cli_default)} (Python: {fmt(self.api_default)})"
        elif self.has_cli:
            default = fmt(self.cli_default)
        else:
            default = fmt(self.api_default)
        unit = self.unit or units(self.api_doc) or units(self.cli_help) or "—"
        meaning = self.api_doc or self.cli_help or "—"
        if self.values:
            meaning = f"{meaning} ({self.values})" if meaning != "—" else self.values
        return (
            f"| {cell(self.cli) or '—'} | {cell(self.api) or '—'} | {cell(default)} | "
            f"{cell(unit)} | {cell(meaning)} |"
        )


def api_arguments(func: Callable[..., Any]) -> list[tuple[str, Any, str, Any]]:
    """(name, default, doc, dataclass or None) of each argument of `func`."""
    docs = docstring_entries(func)
    out = []
    for p in inspect.signature(func).parameters.values():
        if p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue
        cls = None
        for t in annotation_types(func, p.annotation):
            if dataclasses.is_dataclass(t) and isinstance(t, type) and all_defaults(t):
                cls = t
        out.append((p.name, p.default, docs.get(p.name, ""), cls))
    return out


def annotation_types(func: Callable[..., Any], annotation: Any) -> list[Any]:
    """The types named in a parameter's annotation (also a string one, `X | None`); names that
    are only imported for type checking are looked up in dooropen's flat API."""
    if not isinstance(annotation, str):
        return list(typing.get_args(annotation)) or [annotation]
    import dooropen

    out = []
    for name in re.findall(r"[A-Za-z_][\w.]*", annotation):
        obj = func.__globals__.get(name, MISSING)
        if obj is MISSING:
            obj = getattr(dooropen, name, MISSING)
        if obj is not MISSING:
            out.append(obj)
    return out


def all_defaults(cls: type) -> bool:
    """Every field has a default (so `cls()` is a value worth listing field by field)."""
    missing = dataclasses.MISSING
    fields = dataclasses.fields(cls)  # type: ignore[arg-type]
    return all(f.default is not missing or f.default_factory is not missing for f in fields)


def dataclass_fields(cls: type) -> list[tuple[str, Any, str]]:
    docs = docstring_entries(cls)
    out = []
    for f in dataclasses.fields(cls):  # type: ignore[arg-type]
        if f.default is not dataclasses.MISSING:
            default: Any = f.default
        elif f.default_factory is not dataclasses.MISSING:
            default = f.default_factory()
        else:
            default = inspect.Parameter.empty
        out.append((f.name, default, docs.get(f.name, "")))
    return out


def option_name(action: argparse.Action) -> str:
    names = sorted(action.option_strings, key=len)
    text = ", ".join(names)
    if action.nargs != 0:
        metavar = action.metavar or action.dest.upper()
        text += f" {metavar}"
    return f"`{text}`"


def help_text(action: argparse.Action) -> str:
    text = action.help or ""
    if text == argparse.SUPPRESS:
        return ""
    with contextlib.suppress(KeyError, TypeError, ValueError):
        text = text % {**vars(action), "prog": ""}
    return text


def command_table(name: str, parser: argparse.ArgumentParser) -> list[str]:
    """The table of one command: its options joined with its Python function's arguments."""
    import dooropen

    func_name = FUNCTIONS.get(name, name)
    func = getattr(dooropen, func_name, None)
    rows: dict[str, Row] = {}
    order: list[str] = []

    def row(key: str, after: str = "") -> Row:
        if key not in rows:
            rows[key] = Row()
            order.insert(order.index(after) + 1 if after in order else len(order), key)
        return rows[key]

    api_keys: dict[str, str] = {}  # argument name (or alias target) -> row key
    if callable(func):
        for arg, default, doc, cls in api_arguments(func):
            r = row(arg)
            r.api, r.api_default, r.api_doc, r.has_api = f"`{arg}`", default, doc, True
            api_keys[arg] = arg
            if cls is not None:
                for field, fdefault, fdoc in dataclass_fields(cls):
                    key = f"{cls.__name__}.{field}"
                    fr = row(key)
                    fr.api = f"`{cls.__name__}({field}=)`"
                    fr.api_default, fr.api_doc, fr.has_api = fdefault, fdoc, True
                    api_keys[key] = key
                    api_keys.setdefault(field, key)
    for action in parser._actions:
        if isinstance(action, argparse._HelpAction):
            continue
        dest = action.dest
        target = ALIASES.get((name, dest))
        negated = False
        if target is None and dest.startswith("no_") and dest[3:] in api_keys:
            target, negated = dest[3:], True
        if target is None:
            target = dest
        key = api_keys.get(target)
        if key is None:
            m = re.match(r"^(\w+)\[(\d+)\]$", target)
            if m and m.group(1) in api_keys:  # one element of an argument, e.g. noise[0]
                parent = rows[api_keys[m.group(1)]]
                key = f"{m.group(1)}:{target}"
                r = row(
                    key, after=max((k for k in order if k.startswith(m.group(1))), key=order.index)
                )
                r.api, r.has_api = f"`{target}`", True
                whole = parent.api_default
                idx = int(m.group(2))
                if isinstance(whole, (tuple, list)) and idx < len(whole):
                    r.api_default = whole[idx]
            else:
                key = f"cli:{dest}"
        r = row(key)
        r.cli, r.cli_default, r.cli_help, r.has_cli = option_name(action), action.default, "", True
        r.cli_help = help_text(action)
        if negated:
            r.api = f"`{target}=False`"
        if action.choices is not None:
            r.values = "one of " + ", ".join(f"`{c}`" for c in action.choices)
    head = (
        "| option | Python argument | default | unit | meaning |",
        "|---|---|---|---|---|",
    )
    title = f"## `python -m dooropen {name}`"
    if callable(func):
        title += f" and `dooropen.{func_name}(...)`"
    desc = (parser.description or "").strip()
    lines = [title, ""]
    if desc:
        lines += [desc, ""]
    return [*lines, *head, *(rows[k].render() for k in order), ""]


def result_table() -> list[str]:
    """The fields of `EpisodeResult` (the keys of `--json`)."""
    from dooropen.episode import EpisodeResult

    lines = [
        "## The episode's result (`EpisodeResult`, the keys of `open --json`)",
        "",
        "| key | unit | meaning |",
        "|---|---|---|",
    ]
    for name, _default, doc in dataclass_fields(EpisodeResult):
        lines.append(f"| `{name}` | {cell(units(doc)) or '—'} | {cell(doc) or '—'} |")
    props = [
        n
        for n, v in inspect.getmembers(EpisodeResult)
        if isinstance(v, property) and not n.startswith("_")
    ]
    for name in props:
        doc = (inspect.getdoc(getattr(EpisodeResult, name)) or "").splitlines()
        text = doc[0] if doc else ""
        lines.append(f"| `{name}` (also in `to_dict()`) | {units(text) or '—'} | {cell(text)} |")
    return [*lines, ""]


def render() -> str:
    """The whole of docs/reference.md."""
    from dooropen.cli import _parser

    top = _parser()
    sub = next(a for a in top._actions if isinstance(a, argparse._SubParsersAction))
    out = [HEADER]
    for name, parser in sub.choices.items():
        out += command_table(name, parser)
    out += result_table()
    return "\n".join(out).rstrip() + "\n"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="exit 1 if the file is out of date")
    args = ap.parse_args(argv)
    text = render()
    if args.check:
        current = OUT.read_text() if OUT.exists() else ""
        if current != text:
            print(f"{OUT} is out of date: run python scripts/write_reference.py", file=sys.stderr)
            return 1
        return 0
    OUT.write_text(text)
    print(f"wrote {OUT}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
