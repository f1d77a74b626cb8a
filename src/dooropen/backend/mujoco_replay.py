"""Pictures of recorded states, anywhere: a picklable renderer for another process.

A video need not be rendered while the physics runs: the episode records the scene's state at
the video's rate (`picture_state`: time and `qpos`, a few hundred bytes) and a
`FrameRenderer` sent to a worker process turns each state into the same picture the live
renderer would have drawn (positions fix every body; `mj_forward` places them and the cameras).
"""

from __future__ import annotations

import copy
import os
from dataclasses import dataclass
from typing import Any

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco
import numpy as np

from dooropen.backend.frame_worker import Painter
from dooropen.exceptions import BackendError, InvalidSpecError, UnknownNameError

__all__ = ["FrameRenderer", "GeomShape", "body_poses", "picture_state", "visual_geoms"]


def picture_state(data: mujoco.MjData) -> np.ndarray:
    """What a picture of the scene needs: ``[time, *qpos]`` (a copy)."""
    return np.concatenate([[data.time], data.qpos])


class FrameRenderer:
    """Renders `picture_state` arrays of a model from a named camera (picklable).

    Args:
        model: The compiled scene.
        camera: Camera name.
        width: Image width [px].
        height: Image height [px].
        samples: Multisamples per pixel (anti-aliasing); None: the model's (4). On the CPU
            (Mesa's llvmpipe) 0 draws a frame about 3x faster; only edges differ (about 2 %
            of a 400x300 frame's pixels by more than 8 of 255).

    Raises:
        UnknownNameError: No such camera (the message lists them).
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        camera: str,
        width: int,
        height: int,
        samples: int | None = None,
    ) -> None:
        cams = tuple(model.camera(i).name for i in range(model.ncam))
        if camera not in cams:
            raise UnknownNameError("camera", camera, cams)
        if samples is not None and not (isinstance(samples, int) and 0 <= samples <= 16):
            raise InvalidSpecError([f"samples must be None or an integer 0..16, got {samples!r}"])
        self.model, self.camera, self.width, self.height = model, camera, width, height
        self.samples = samples
        self._renderer: Any = None

    def __getstate__(self) -> dict[str, Any]:
        return {k: getattr(self, k) for k in ("model", "camera", "width", "height", "samples")}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self._renderer = None

    def __call__(self, state: np.ndarray) -> np.ndarray:
        """The RGB image (height, width, 3) uint8 of one recorded state.

        Raises:
            BackendError: No GL context in this process (the message says how to get one).
        """
        if self._renderer is None:
            model = self.model
            if self.samples is not None and model.vis.quality.offsamples != self.samples:
                model = self.model = copy.deepcopy(model)  # never the live model's setting
                model.vis.quality.offsamples = self.samples
            try:
                self._renderer = Painter(model, self.camera, self.width, self.height)
            except Exception as exc:  # no GL context: say how to get one
                raise BackendError(
                    f"offscreen rendering failed ({exc}); install the EGL libraries "
                    "(apt-get install -y libegl1 libegl-mesa0 libgl1-mesa-dri) and set "
                    "MUJOCO_GL=egl before importing mujoco"
                ) from None
        return self._renderer(state)  # type: ignore[no-any-return]

    def worker_config(self, folder: str | None) -> dict[str, Any]:
        """The settings of `frame_worker` processes; the model saved in `folder` for a fresh
        interpreter to load (None: not saved, for processes forked from this one)."""
        path = None
        if folder is not None:
            path = os.path.join(folder, "scene.mjb")
            mujoco.mj_saveModel(self.model, path, None)
        return {
            "model": path,
            "camera": self.camera,
            "width": self.width,
            "height": self.height,
            "samples": self.samples,
            "nq": int(self.model.nq),
        }

    def close(self) -> None:
        """Release the GL context."""
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


@dataclass(frozen=True)
class GeomShape:
    """A visible geom of the scene, in its body's frame (for recordings).

    Attributes:
        body: Name of the body that holds it.
        kind: `box`, `sphere`, `capsule`, `cylinder`, `ellipsoid` or `mesh`.
        size: MuJoCo's size (half sizes, radius and half length) [m].
        pos: Position in the body frame [m].
        quat_wxyz: Orientation in the body frame (w, x, y, z).
        rgba: Colour (0..1).
        vertices: Mesh vertices in the geom frame (n, 3) [m] (meshes only).
        faces: Mesh triangles (m, 3) (meshes only).
    """

    body: str
    kind: str
    size: tuple[float, float, float]
    pos: tuple[float, float, float]
    quat_wxyz: tuple[float, float, float, float]
    rgba: tuple[float, float, float, float]
    vertices: np.ndarray | None = None
    faces: np.ndarray | None = None


_KINDS = {
    int(mujoco.mjtGeom.mjGEOM_BOX): "box",
    int(mujoco.mjtGeom.mjGEOM_SPHERE): "sphere",
    int(mujoco.mjtGeom.mjGEOM_CAPSULE): "capsule",
    int(mujoco.mjtGeom.mjGEOM_CYLINDER): "cylinder",
    int(mujoco.mjtGeom.mjGEOM_ELLIPSOID): "ellipsoid",
    int(mujoco.mjtGeom.mjGEOM_MESH): "mesh",
}


def visual_geoms(model: mujoco.MjModel, groups: tuple[int, ...] = (0, 1, 2)) -> list[GeomShape]:
    """The geoms a picture shows (the default visible groups; planes left out)."""
    out = []
    for g in range(model.ngeom):
        kind = _KINDS.get(int(model.geom_type[g]))
        if kind is None or int(model.geom_group[g]) not in groups or model.geom_rgba[g, 3] == 0:
            continue
        verts = faces = None
        if kind == "mesh":
            k = int(model.geom_dataid[g])
            va, vn = int(model.mesh_vertadr[k]), int(model.mesh_vertnum[k])
            fa, fn = int(model.mesh_faceadr[k]), int(model.mesh_facenum[k])
            verts = np.array(model.mesh_vert[va : va + vn])
            faces = np.array(model.mesh_face[fa : fa + fn])
        out.append(
            GeomShape(
                body=model.body(int(model.geom_bodyid[g])).name,
                kind=kind,
                size=tuple(float(v) for v in model.geom_size[g]),  # type: ignore[arg-type]
                pos=tuple(float(v) for v in model.geom_pos[g]),  # type: ignore[arg-type]
                quat_wxyz=tuple(float(v) for v in model.geom_quat[g]),  # type: ignore[arg-type]
                rgba=tuple(float(v) for v in model.geom_rgba[g]),  # type: ignore[arg-type]
                vertices=verts,
                faces=faces,
            )
        )
    return out


def body_poses(
    model: mujoco.MjModel, states: np.ndarray
) -> tuple[tuple[str, ...], np.ndarray, np.ndarray]:
    """World poses of every body for each recorded `picture_state`.

    Returns:
        (body names, positions (T, nbody, 3) [m], orientations (T, nbody, 4) as w, x, y, z).
    """
    d = mujoco.MjData(model)
    states = np.atleast_2d(states)
    pos = np.empty((len(states), model.nbody, 3))
    quat = np.empty((len(states), model.nbody, 4))
    for k, s in enumerate(states):
        d.qpos[:] = s[1:]
        mujoco.mj_kinematics(model, d)
        pos[k], quat[k] = d.xpos, d.xquat
    names = tuple(model.body(i).name for i in range(model.nbody))
    return names, pos, quat
