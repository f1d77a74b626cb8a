"""The house rules of ../shared/ARCHITECTURE.md, checked on the source."""

from __future__ import annotations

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
