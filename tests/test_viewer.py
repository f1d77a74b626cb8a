"""The passive viewer without a working display: a clear error, no MUJOCO_LOG.TXT, no exit.

MuJoCo's viewer treats a failing ``glfwInit`` as fatal: it writes ``MUJOCO_LOG.TXT`` into the
working directory and exits the process. Each case runs in a child process (so that a
regression fails the test instead of ending the test run) in an empty working directory.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
SCRIPT = """
import sys
import mujoco
from dooropen.backend.mujoco_viewer import SceneViewer
from dooropen.exceptions import BackendError

m = mujoco.MjModel.from_xml_string('<mujoco><worldbody><geom size="0.1"/></worldbody></mujoco>')
try:
    SceneViewer(m, mujoco.MjData(m)).open_viewer()
except BackendError as exc:
    print("BackendError:", exc)
    sys.exit(0)
print("the viewer started")
sys.exit(3)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="X11/Wayland displays")
@pytest.mark.parametrize(
    ("display", "message"),
    [(None, "needs a display"), (":4095", "GLFW cannot initialize")],
    ids=["no_display", "display_that_does_not_answer"],
)
def test_viewer_without_a_working_display_is_a_clear_error_and_writes_no_log(
    tmp_path: Path, display: str | None, message: str
) -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    if display is not None:
        env["DISPLAY"] = display
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(SRC), env.get("PYTHONPATH")) if p)
    r = subprocess.run(
        [sys.executable, "-c", SCRIPT],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert r.returncode == 0, r.stdout + r.stderr
    assert message in r.stdout and "run without it" in r.stdout
    assert list(tmp_path.iterdir()) == []  # no MUJOCO_LOG.TXT, nothing else either
