"""The house rules of ../shared/ARCHITECTURE.md, checked on the source."""

from __future__ import annotations

import ast
import re
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "dooropen"
CONTROLLERS = (
    "opener",
    "driving",
    "arm.py",
    "planning",
    "collision",
    "kinematics.py",
    "ik.py",
)


def _code(path: Path) -> str:
    """The text of a module, or of every module of a package (a directory)."""
    if path.is_dir():
        return "\n".join(p.read_text() for p in sorted(path.rglob("*.py")))
    return path.read_text()


def test_only_the_backend_imports_mujoco() -> None:
    offenders = [
        p.relative_to(SRC).as_posix()
        for p in SRC.rglob("*.py")
        if re.search(r"^\s*(import mujoco|from mujoco)", _code(p), re.M)
        and p.parent.name != "backend"
    ]
    assert offenders == []


def test_controllers_never_read_the_ground_truth() -> None:
    for name in CONTROLLERS:
        assert "ground_truth" not in _code(SRC / name), name


def test_nothing_below_the_faces_imports_them() -> None:
    faces = ("dooropen.cli", "dooropen.recording", "dooropen.episode")
    for p in SRC.rglob("*.py"):
        if p.name in ("cli.py", "recording.py", "episode.py", "__init__.py", "__main__.py"):
            continue
        if p.parent.name == "sweeps":  # the sweep runner is a face too: it runs episodes
            continue
        for face in faces:
            assert f"import {face}" not in _code(p) and f"from {face}" not in _code(p), (p, face)


def test_the_opener_talks_to_the_backend_interface_only() -> None:
    code = _code(SRC / "opener")
    assert "mujoco_backend" not in code and "MuJoCoBackend" not in code


# -- room sizes --------------------------------------------------------------------------------
MAX_LINES = 500
#: Modules allowed past MAX_LINES until an issue splits them. Only the opener may ever be listed
#: (the "every door" issue splits it); it is a package now, so nothing is exempt.
EXEMPT: frozenset[str] = frozenset()
#: Temporary exemptions for splits in progress by other issues' owners, removed as each lands.
#: (planning.py, collision.py and backend/mujoco_backend.py were listed here; all are split.)
TEMPORARY: frozenset[str] = frozenset()


def _line_counts() -> dict[str, int]:
    return {
        p.relative_to(SRC).as_posix(): len(p.read_text().splitlines())
        for p in sorted(SRC.rglob("*.py"))
    }


def test_no_module_passes_500_lines() -> None:
    counts = _line_counts()
    assert len(counts) > 10
    too_long = {m: n for m, n in counts.items() if n > MAX_LINES and m not in EXEMPT | TEMPORARY}
    assert too_long == {}, f"split these modules along their concepts: {too_long}"


def test_exemptions_are_few_and_still_needed() -> None:
    assert set(EXEMPT) <= {"opener.py"}
    counts = _line_counts()
    stale = sorted(m for m in EXEMPT | TEMPORARY if counts.get(m, 0) <= MAX_LINES)
    assert stale == [], f"no longer over {MAX_LINES} lines (or gone): remove from the lists"


# -- no import cycles --------------------------------------------------------------------------
def _module_names(src: Path = SRC) -> dict[str, Path]:
    """{dotted module name: file} of every module of the package rooted at `src`."""
    out = {}
    for p in sorted(src.rglob("*.py")):
        parts = [src.name, *p.relative_to(src).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = p
    return out


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _import_nodes(tree: ast.AST, type_checking: bool) -> list[ast.Import | ast.ImportFrom]:
    """Every import statement, at any depth (functions too); `if TYPE_CHECKING:` bodies only
    if `type_checking` (their `else:` branch always).

    Imports needed only by the type checker never run, so they cannot make an import cycle at
    run time; `test_no_two_modules_import_each_other` leaves them out on purpose, and
    `test_type_only_cycles_do_not_grow` keeps count of the cycles they close.
    """
    found: list[ast.Import | ast.ImportFrom] = []

    def visit(node: ast.AST) -> None:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            found.append(node)
        if isinstance(node, ast.If) and _is_type_checking(node.test) and not type_checking:
            children: list[ast.AST] = list(node.orelse)
        else:
            children = list(ast.iter_child_nodes(node))
        for child in children:
            visit(child)

    visit(tree)
    return found


def imports_of(
    module: str,
    is_package: bool,
    source: str,
    known: set[str],
    type_checking: bool = False,
    parents: bool = True,
) -> set[str]:
    """The project modules that `module` imports at run time (the edges of the import graph).

    Resolves absolute and relative imports (`from . import x`, `from ..a import b`) and
    `from package import submodule`. Importing `a.b.c` also runs the packages `a.b` and `a`;
    those count too, except the importer's own enclosing packages (already being imported).

    Args:
        module: Dotted name of the importing module (a package's is that of its `__init__`).
        is_package: Whether `module` is a package (its relative imports start from itself).
        source: Its source text.
        known: Dotted names of all the project's modules; other imports are ignored.
        type_checking: Count the imports under `if TYPE_CHECKING:` too.
        parents: Count the enclosing packages of what is imported (they run first).
    """
    package = module if is_package else module.rpartition(".")[0]
    targets: set[str] = set()
    for node in _import_nodes(ast.parse(source), type_checking):
        if isinstance(node, ast.Import):
            targets |= {a.name for a in node.names}
            continue
        base = node.module or ""
        if node.level:
            parts = package.split(".")
            parts = parts[: len(parts) - (node.level - 1)]
            base = ".".join([*parts, base] if base else parts)
        for a in node.names:
            sub = f"{base}.{a.name}"
            targets.add(sub if sub in known else base)
    own = {".".join(module.split(".")[:k]) for k in range(1, module.count(".") + 1)}
    edges: set[str] = set()
    for t in targets:
        while t:
            if t in known and t not in own and t != module:
                edges.add(t)
            t = t.rpartition(".")[0] if parents else ""
    return edges


def find_cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The import cycles of `graph`: its strongly connected components of 2+ modules, sorted.

    Tarjan's algorithm (iterative). A self-import is not reported (it cannot happen here:
    `imports_of` drops it).
    """
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    cycles: list[list[str]] = []
    counter = 0
    for root in sorted(graph):
        if root in index:
            continue
        work = [(root, iter(sorted(graph.get(root, ()))))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(graph.get(child, ())))))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    m = stack.pop()
                    on_stack.discard(m)
                    component.append(m)
                    if m == node:
                        break
                if len(component) > 1:
                    cycles.append(sorted(component))
    return sorted(cycles)


def _import_graph(type_checking: bool = False, parents: bool = True) -> dict[str, set[str]]:
    modules = _module_names()
    known = set(modules)
    return {
        m: imports_of(m, p.name == "__init__.py", p.read_text(), known, type_checking, parents)
        for m, p in modules.items()
    }


def test_find_cycles_on_small_graphs() -> None:
    assert find_cycles({"a": {"b"}, "b": {"c"}, "c": set()}) == []
    assert find_cycles({"a": {"b"}, "b": {"a"}}) == [["a", "b"]]
    ring = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a", "e"}, "e": {"d"}, "f": {"d"}}
    assert find_cycles(ring) == [["a", "b", "c"], ["d", "e"]]
    assert find_cycles({"a": {"b", "c"}, "b": {"d"}, "c": {"d"}, "d": set()}) == []  # a diamond


def test_imports_of_resolves_every_form_of_import() -> None:
    known = {"p", "p.a", "p.b", "p.sub", "p.sub.c", "p.sub.d", "p.e", "p.f", "p.g"}
    source = """
import os
import p.a
from p import b
from p.sub import c
from . import e
from .sub.d import thing
from typing import TYPE_CHECKING
if TYPE_CHECKING:
    from p import f
else:
    import numpy
def later():
    from .g import name
"""
    assert "p.f" in imports_of("p.mod", False, source, known, type_checking=True)
    assert imports_of("p.mod", False, source, known) == {
        "p.a",
        "p.b",
        "p.sub",
        "p.sub.c",
        "p.sub.d",
        "p.e",
        "p.g",
    }
    # Inside a package: relative imports start from the package; its own package is skipped.
    inside = "from . import d\nfrom .. import e\nfrom ..sub import c\nfrom p.sub import helper\n"
    assert imports_of("p.sub.c", False, inside, known) == {"p.sub.d", "p.e"}
    assert imports_of("p.x", False, "from p.sub.d import y\n", known, parents=False) == {"p.sub.d"}
    assert imports_of("p.sub", True, "from . import c\nfrom .d import x\n", known) == {
        "p.sub.c",
        "p.sub.d",
    }


def test_the_cycle_test_sees_a_cycle_in_real_source(tmp_path: Path) -> None:
    pkg = tmp_path / "pkg"
    (pkg / "inner").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "a.py").write_text("from pkg.inner import b\n")
    (pkg / "inner" / "__init__.py").write_text("from .b import B\n")
    (pkg / "inner" / "b.py").write_text("def f():\n    from ..a import A\n")
    modules = _module_names(pkg)
    graph = {
        m: imports_of(m, p.name == "__init__.py", p.read_text(), set(modules))
        for m, p in modules.items()
    }
    assert find_cycles(graph) == [["pkg.a", "pkg.inner", "pkg.inner.b"]]


def test_no_two_modules_import_each_other() -> None:
    graph = _import_graph()
    assert "dooropen.ik" in graph["dooropen.kinematics"]  # the graph is real: spot checks
    assert "dooropen.driving.loop" in graph["dooropen.driving.driver"]
    assert sum(map(len, graph.values())) > 100
    assert find_cycles(graph) == []


#: Cycles closed only by imports under `if TYPE_CHECKING:` (annotations; they never run).
#: Known ones, to be removed when fixed; the list may shrink, never grow.
TYPE_ONLY_CYCLES: list[list[str]] = []


def test_type_only_cycles_do_not_grow() -> None:
    assert find_cycles(_import_graph(type_checking=True)) == TYPE_ONLY_CYCLES


# -- docs/architecture.md: every module in its layer, imports go down ----------------------------
ARCHITECTURE = SRC.parents[1] / "docs" / "architecture.md"


def _doc_layers() -> tuple[dict[str, int], list[str]]:
    """({module path under src/dooropen: layer}, paths listed twice) from the doc's tables.

    A row's first cell names a module (`arm.py`) or a package (`driving/`, whose modules the
    second cell lists); a package's `__init__.py` takes the highest layer that names it.
    """
    layers: dict[str, int] = {}
    twice: list[str] = []
    packages: dict[str, int] = {}
    layer = 0

    def add(path: str, n: int) -> None:
        if path in layers:
            twice.append(path)
        layers[path] = n

    for line in ARCHITECTURE.read_text().splitlines():
        heading = re.match(r"## Layer (\d+)", line)
        if heading:
            layer = int(heading.group(1))
        elif line.startswith("## "):
            layer = 0
        elif layer and line.startswith("| `"):
            cells = line.split("|")
            for room in re.findall(r"`([^`]+)`", cells[1]):
                if not room.endswith("/"):
                    add(room, layer)
                    continue
                packages[room] = max(packages.get(room, 0), layer)
                for module in re.findall(r"`([^`]+)`", cells[2]):
                    add(room + module, layer)
    for room, n in packages.items():
        add(room + "__init__.py", n)
    return layers, twice


def test_architecture_doc_lists_every_module_once() -> None:
    layers, twice = _doc_layers()
    files = {p.relative_to(SRC).as_posix() for p in SRC.rglob("*.py")}
    assert twice == []
    assert sorted(files - set(layers)) == [], "add these modules to docs/architecture.md"
    assert sorted(set(layers) - files) == [], "docs/architecture.md lists modules that are gone"
    assert set(layers.values()) == {1, 2, 3, 4, 5}


def test_imports_go_down_the_layers() -> None:
    layers, _ = _doc_layers()
    modules = _module_names()
    layer = {m: layers.get(p.relative_to(SRC).as_posix(), 0) for m, p in modules.items()}
    up = sorted(
        f"{m} (layer {layer[m]}) imports {e} (layer {layer[e]})"
        for m, edges in _import_graph(parents=False).items()
        for e in edges
        if layer[e] > layer[m]
    )
    assert up == []
    assert layer["dooropen.driving.loop"] == 2 and layer["dooropen.backend.base"] == 2  # parsed
