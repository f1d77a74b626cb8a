"""Pictures of a MuJoCo scene: offscreen rendering from named cameras and the passive viewer.

Only for faces (video, the example, debugging); controllers never look at these images.
"""

from __future__ import annotations

import os
import sys
import warnings
from typing import Any

import mujoco
import numpy as np

from dooropen.backend.frame_worker import plain_floor
from dooropen.exceptions import BackendError, UnknownNameError

__all__ = ["SceneViewer"]


class SceneViewer:
    """Renders a model's cameras offscreen and shows the passive viewer on demand.

    Args:
        model: The compiled scene.
        data: Its state (read only).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self._m, self._d = model, data
        self.cameras = tuple(model.camera(i).name for i in range(model.ncam))
        self._renderer: mujoco.Renderer | None = None
        self._camera: str | None = None  # of the last update
        self._viewer: Any = None

    def render(
        self, camera: str = "overview", width: int = 640, height: int = 480, pretty: bool = False
    ) -> np.ndarray:
        """Render an RGB image (height, width, 3) uint8 from a named camera.

        Args:
            camera: One of `cameras`.
            width: Image width [px]. height: Image height [px].
            pretty: Shadows and reflections (about 3.5x slower on the CPU).

        Raises:
            UnknownNameError: No such camera (the message lists them).
            BackendError: No GL context (the message says how to get one).
        """
        if camera not in self.cameras:
            raise UnknownNameError("camera", camera, self.cameras)
        r = self._renderer
        if r is None or (r.width, r.height) != (width, height):
            if r is not None:
                r.close()
            try:
                r = mujoco.Renderer(self._m, height, width)
            except Exception as exc:  # no GL context: say how to get one
                raise BackendError(
                    f"offscreen rendering failed ({exc}); install the EGL libraries "
                    "(apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri) and set "
                    "MUJOCO_GL=egl before importing mujoco"
                ) from exc
            self._renderer, self._camera = r, None
        if camera != self._camera:  # an infinite plane is placed by the camera of the
            r.update_scene(self._d, camera=camera)  # update before (the floor)
            self._camera = camera
        r.update_scene(self._d, camera=camera)
        r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = pretty
        r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = pretty
        plain_floor(self._m, r.scene)  # the same floor, 4x4 quads (see `plain_floor`)
        return r.render().copy()

    def open_viewer(self) -> Any:
        """Start MuJoCo's passive viewer (needs a display) and return its handle.

        Raises:
            BackendError: There is no display or the viewer cannot start.
        """
        import mujoco.viewer

        if sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")
        ):
            raise BackendError("the viewer needs a display (DISPLAY is not set); run without it")
        _check_glfw()  # else MuJoCo's viewer exits the process and writes MUJOCO_LOG.TXT
        try:
            view = mujoco.viewer.launch_passive(self._m, self._d)
        except Exception as exc:  # no GLFW or no GL
            raise BackendError(f"the viewer could not start ({exc}); run without it") from exc
        self._viewer = view
        return view

    def close(self) -> None:
        """Release the renderer's GL context and close the viewer."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
        if self._viewer is not None:
            self._viewer.close()
            self._viewer = None


def _check_glfw() -> None:
    """Raise `BackendError` unless GLFW can initialize (a display that answers).

    MuJoCo's viewer treats a failing ``glfwInit`` as a fatal error: it writes
    ``MUJOCO_LOG.TXT`` into the working directory and exits the process. Asking GLFW first
    turns that into a clear error (a successful ``glfw.init`` is kept for the viewer).
    """
    import glfw

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        try:
            ok, why = bool(glfw.init()), ""
        except Exception as exc:  # glfw.ERROR_REPORTING = "raise"
            ok, why = False, str(exc)
    if not ok:
        why = why or "; ".join(str(w.message) for w in caught) or "glfw.init() failed"
        raise BackendError(
            f"the viewer cannot start, GLFW cannot initialize ({why}); run without it"
        )
