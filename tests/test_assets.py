"""The assets are what their scripts derive: re-running them reproduces the committed files."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import mujoco

ROOT = Path(__file__).resolve().parents[1]


def _load(script: str):  # type: ignore[no-untyped-def]
    spec = importlib.util.spec_from_file_location(script, ROOT / "scripts" / f"{script}.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[script] = mod
    spec.loader.exec_module(mod)
    return mod


def test_pr2_mjcf_is_reproduced_by_its_script(tmp_path: Path) -> None:
    path = _load("build_pr2_mjcf").build(tmp_path)
    assert path.read_text() == (ROOT / "assets" / "pr2" / "pr2.xml").read_text()
    meshes = sorted(p.relative_to(tmp_path) for p in (tmp_path / "assets").rglob("*.stl"))
    committed = sorted(
        p.relative_to(ROOT / "assets" / "pr2")
        for p in (ROOT / "assets" / "pr2" / "assets").rglob("*.stl")
    )
    assert meshes == committed


def test_pr2_alone_and_its_scene_compile_with_keyframes() -> None:
    m = mujoco.MjModel.from_xml_path(str(ROOT / "assets" / "pr2" / "scene.xml"))
    assert {m.key(i).name for i in range(m.nkey)} == {"home", "tucked"}
    d = mujoco.MjData(m)
    for key in ("home", "tucked"):
        mujoco.mj_resetDataKeyframe(m, d, m.key(key).id)
        for _ in range(250):
            mujoco.mj_step(m, d)
        assert all(w.number == 0 for w in d.warning)
    # Visual meshes carry no contacts; every collision geom is a primitive box.
    for g in range(m.ngeom):
        if m.geom_contype[g] or m.geom_conaffinity[g]:
            assert m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX, m.geom(g).name
