"""`Painter`: a video's pictures drawn in layers, the same pixels as MuJoCo's full drawing.

What is welded to the world is drawn once with its depth (the still layer); each picture then
draws the moving geoms in at most two layers over it (the second only with what the first
may hide: `frame_cull.Occlusion`) and keeps, pixel by pixel, the nearest.

Imports nothing of `dooropen`: `frame_worker` runs as a script without the package.
"""

from __future__ import annotations

from typing import Any

if __package__:
    from dooropen.backend.frame_cull import Occlusion
else:  # (`frame_worker` run as a script)
    from frame_cull import Occlusion  # type: ignore[import-not-found,no-redef]

__all__ = ["HIDDEN_GROUP", "SEEN_EVERY", "SLABS", "TEST_AREA", "Painter", "layered", "plain_floor"]

#: A geom group MuJoCo's default `mjvOption` does not show: `Painter` hides the moving geoms
#: a layer does not draw in it.
HIDDEN_GROUP = 5
#: [px] `Painter` tests whether a moving geom is hidden only when its span in the picture
#: holds at most this many pixels (larger geoms are seldom hidden; a test costs CPU by area).
TEST_AREA = 2000
#: `Painter` looks for moving geoms hidden in the first layer every this many pictures.
SEEN_EVERY = 6
#: `Painter` bounds each moving geom by `frame_cull.DIRECTIONS`' 13 slabs (False: its box).
SLABS = True


def plain_floor(model: Any, scene: Any) -> None:
    """Draw an infinite textured floor as 4x4 quads instead of MuJoCo's 200x200 (in place).

    MuJoCo tessellates an infinite plane into 200x200 quads so that per-vertex lighting can
    vary over it: 160 000 vertices, about 8 ms of a 400x300 frame on the CPU (llvmpipe).
    Under directional lights only (no fog, no reflection) the light on a flat floor is the
    same at every vertex, so the model's plain 4x4 plane of the same extent draws the same
    floor; its texture is anchored at its corner, so it is centred on a whole number of
    texture repeats, half a repeat off MuJoCo's (measured: tests/test_recording.py). Pixels
    differ by at most 2 of 255 (about 1 % of a frame's). Other floors are left alone.
    """
    import math

    import mujoco
    import numpy as np

    if scene.flags[mujoco.mjtRndFlag.mjRND_FOG] or scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION]:
        return
    if any(
        int(scene.lights[i].type) != int(mujoco.mjtLightType.mjLIGHT_DIRECTIONAL)
        for i in range(scene.nlight)
    ):
        return
    plane, geom_obj = int(mujoco.mjtGeom.mjGEOM_PLANE), int(mujoco.mjtObj.mjOBJ_GEOM)
    zfar = float(model.vis.map.zfar * model.stat.extent)
    for k in range(scene.ngeom):
        g = scene.geoms[k]
        if int(g.type) != plane or int(g.objtype) != geom_obj or g.dataid < 0:
            continue
        if (model.geom_size[g.objid, :2] > 0).any() or g.matid < 0:
            continue
        rep = model.mat_texrepeat[g.matid]
        tex = int(model.mat_texid[g.matid, int(mujoco.mjtTextureRole.mjTEXROLE_RGB)])
        if tex < 0 or int(model.tex_type[tex]) != int(mujoco.mjtTexture.mjTEXTURE_2D):
            continue
        if not model.mat_texuniform[g.matid] or (rep <= 0).any():
            continue
        period = 2.0 / rep  # [m] one texture repeat
        half = (2.1 * zfar + 2.0 * float(period.max())) / 2.0  # MuJoCo's grid reaches this far
        axes = np.array(g.mat).reshape(3, 3)  # columns: the plane's x, y, normal
        shift = -axes[:, 0] / rep[0] + axes[:, 1] / rep[1]
        g.pos[:] = np.array(g.pos) + shift
        g.size[0] = math.ceil(half / period[0]) * period[0]
        g.size[1] = math.ceil(half / period[1]) * period[1]
        g.dataid = -1  # the model's plain plane list


def layered(model: Any, camera: str) -> bool:
    """Whether `Painter` may draw what is welded to the world once (see `Painter`).

    True when nothing but the moving bodies changes between pictures: the camera and every
    light fixed in the world, no multisampling (its edges blend with what is behind them),
    every visible geom opaque.
    """
    import mujoco

    fixed = int(mujoco.mjtCamLight.mjCAMLIGHT_FIXED)
    cam = model.camera(camera)
    if model.body_weldid[cam.bodyid[0]] != 0 or int(model.cam_mode[cam.id]) != fixed:
        return False
    for i in range(model.nlight):
        if model.body_weldid[model.light_bodyid[i]] != 0 or int(model.light_mode[i]) != fixed:
            return False
    shown = model.geom_group < 3  # MuJoCo's default visible groups 0, 1, 2
    if (model.geom_rgba[shown, 3] < 1).any() or (model.mat_rgba[:, 3] < 1).any():
        return False
    return int(model.vis.quality.offsamples) == 0


class Painter:
    """Draws recorded states (``[time, *qpos]``) from a named camera: `draw`'s pictures.

    When `layered` holds, what is welded to the world (walls, frame, floor, sky) looks the
    same in every picture, so it is drawn once with its depth; each picture then draws only
    the moving geoms (MuJoCo's `mjCAT_DYNAMIC`) and keeps, pixel by pixel, the nearer of the
    two, which is what the depth test of one full drawing keeps: the same pixels (measured:
    tests/test_video_layers.py; benchmarks/video.py checks every frame of the README's
    episode), without rasterising the textured floor and the sky every frame (about 2.5 of
    7.3 ms a 400x300 frame on the CPU). Otherwise every picture is drawn whole.

    The moving geoms are drawn in up to two layers: first those seen in the last picture
    (looked for every `SEEN_EVERY` pictures), then, of the others, those that
    `frame_cull.Occlusion` cannot prove hidden behind the first layer or out of view (the
    PR2's casters under its base, the far arm behind the torso, the sensor frames inside the
    head, the robot behind the wall; each geom bounded by its slabs, `slabs` False: by its
    box): about 40 us and 0.1 us a triangle of CPU each geom skipped (llvmpipe). `drawn`
    counts the pictures each geom was drawn in.

    Args:
        model: The compiled scene (its `vis.quality.offsamples` multisamples).
        camera: Camera name.
        width: Image width [px].
        height: Image height [px].

    Raises:
        ValueError: The picture is larger than the model's offscreen buffer.
        RuntimeError: No GL context (from MuJoCo's `GLContext`).
    """

    def __init__(self, model: Any, camera: str, width: int, height: int) -> None:
        import mujoco
        import numpy as np

        buffer = (int(model.vis.global_.offwidth), int(model.vis.global_.offheight))
        if width > buffer[0] or height > buffer[1]:
            raise ValueError(
                f"a {width}x{height} picture needs an offscreen buffer at least as large; "
                f"the model's is {buffer[0]}x{buffer[1]} (<visual><global offwidth=... "
                "offheight=.../>)"
            )
        self.model, self.camera, self.width, self.height = model, camera, width, height
        self.layered = layered(model, camera)
        self._data = mujoco.MjData(model)
        self._gl = mujoco.GLContext(width, height)
        self._gl.make_current()
        self._con = mujoco.MjrContext(model, mujoco.mjtFontScale.mjFONTSCALE_150)
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._con)
        self._con.readDepthMap = mujoco.mjtDepthMap.mjDEPTH_ZEROFAR  # as `mujoco.Renderer`
        self._scene = mujoco.MjvScene(model, maxgeom=10000)
        self._option = mujoco.MjvOption()
        self._cam = mujoco.MjvCamera()
        self._cam.type = mujoco.mjtCamera.mjCAMERA_FIXED
        self._cam.fixedcamid = model.camera(camera).id
        self._rect = mujoco.MjrRect(0, 0, width, height)
        self._rgb = np.empty((height, width, 3), np.uint8)
        self._depth = np.empty((height, width), np.float32)
        self._rgb_flat = np.empty(height * width * 3, np.uint8)  # (`_layer`'s rectangles)
        self._depth_flat = np.empty(height * width, np.float32)
        self._near_flat = np.empty(height * width, bool)
        self._lookup = np.zeros(model.ngeom, bool)  # (`_bounded`'s)
        moving = model.body_weldid[model.geom_bodyid] != 0
        self._moving_planes = bool((model.geom_type[moving] == mujoco.mjtGeom.mjGEOM_PLANE).any())
        self._back: tuple[Any, Any] | None = None
        self._canvas: tuple[Any, Any] | None = None  # (`_fresh`'s)
        self._dirty: list[tuple[int, int, int, int]] = []  # what `_layer` drew over it
        self._updated = False
        self._occlusion: Any = None  # frame_cull.Occlusion, once drawn layered
        self._seen: Any = None  # the moving geoms seen in the last picture (a mask)
        self.drawn: Any = None  # how many pictures drew each moving geom (`_view().ids`)
        self.pictures = 0  # layered pictures drawn
        self.test_area = TEST_AREA
        self.cull = True  # skip what `frame_cull.Occlusion` proves unseen (False: draw all)
        self.slabs = SLABS  # (read at the first layered picture)

    def _place(self, state: Any, categories: int, sky: bool, forward: bool = True) -> None:
        import mujoco

        data, scene = self._data, self._scene
        if forward:
            data.time = float(state[0])
            data.qpos[:] = state[1:]
            mujoco.mj_forward(self.model, data)  # bodies, cameras, lights, tendons
        for _ in range(1 if self._updated else 2):  # an infinite plane is placed by the
            mujoco.mjv_updateScene(  # camera of the update before: the first one misplaces it
                self.model, data, self._option, None, self._cam, categories, scene
            )
        self._updated = True
        flags = mujoco.mjtRndFlag
        scene.flags[flags.mjRND_SHADOW] = False  # as `SceneViewer.render`
        scene.flags[flags.mjRND_REFLECTION] = False
        scene.flags[flags.mjRND_SKYBOX] = sky
        if categories & int(mujoco.mjtCatBit.mjCAT_STATIC) or self._moving_planes:
            plain_floor(self.model, scene)  # (a layer of moving geoms has no floor)

    def _draw(self, depth: Any) -> None:
        import mujoco

        mujoco.mjr_render(self._rect, self._scene, self._con)
        mujoco.mjr_readPixels(self._rgb, depth, self._rect, self._con)

    def __call__(self, state: Any) -> Any:
        """The RGB image (height, width, 3) uint8 of `state`, top row first (a new array)."""
        import mujoco
        import numpy as np

        self._gl.make_current()
        cats = mujoco.mjtCatBit
        if not self.layered:
            self._place(state, int(cats.mjCAT_ALL), True)
            self._draw(None)
            return self._rgb[::-1].copy()
        rgb, depth = self._fresh()
        data = self._data
        data.time = float(state[0])
        data.qpos[:] = state[1:]
        mujoco.mj_forward(self.model, data)
        view = self._view()
        if not self.cull:  # (every moving geom in one layer: for comparison)
            every = np.ones(len(view.ids), bool)
            cats_all = int(cats.mjCAT_DYNAMIC | cats.mjCAT_DECOR)
            rgb, _ = self._layer(every, cats_all, rgb, depth, spans=False)
            return rgb[::-1].copy()
        view.place(data)
        first = view.in_view & self._seen  # what was seen last time: likely seen again
        rest = view.in_view & ~self._seen
        rgb, depth = self._layer(first, int(cats.mjCAT_DYNAMIC | cats.mjCAT_DECOR), rgb, depth)
        rest &= ~view.hidden(depth, rest, self.test_area)
        if rest.any():
            rgb, depth = self._layer(rest, int(cats.mjCAT_DYNAMIC), rgb, depth)
        drawn = first | rest
        if self.pictures % SEEN_EVERY == 0:  # (else: the same first layer as before)
            self._seen = drawn & ~view.hidden(depth, drawn, self.test_area)
        else:
            self._seen = self._seen | rest
        self.drawn += drawn
        self.pictures += 1
        return rgb[::-1].copy()

    def _view(self) -> Any:
        """The moving geoms' `frame_cull.Occlusion` (made once: the camera is fixed)."""
        import mujoco
        import numpy as np

        if self._occlusion is None:
            m = self.model
            groups = np.flatnonzero(np.asarray(self._option.geomgroup) != 0)
            ids = np.flatnonzero(
                (m.body_weldid[m.geom_bodyid] != 0) & np.isin(m.geom_group, groups)
            )
            self._place(None, int(mujoco.mjtCatBit.mjCAT_DYNAMIC), False, forward=False)
            extent = float(m.stat.extent)
            self._occlusion = Occlusion(
                m,
                ids,
                mujoco.mjv_averageCamera(self._scene.camera[0], self._scene.camera[1]),  # mono
                float(m.vis.map.znear) * extent,
                float(m.vis.map.zfar) * extent,
                self.width,
                self.height,
                kdop=self.slabs,
            )
            self._seen = np.ones(len(ids), bool)
            self.drawn = np.zeros(len(ids), int)
        return self._occlusion

    def _fresh(self) -> tuple[Any, Any]:
        """The canvas (`rgb`, `depth`, GL's rows) as the still layer: the picture before
        made over only where `_layer` drew on it (about a third of it), not copied whole."""
        back_rgb, back_depth = self.background()
        if self._canvas is None:
            self._canvas, self._dirty = (back_rgb.copy(), back_depth.copy()), []
        rgb, depth = self._canvas
        for x0, x1, y0, y1 in self._dirty:
            rgb[y0:y1, x0:x1] = back_rgb[y0:y1, x0:x1]
            depth[y0:y1, x0:x1] = back_depth[y0:y1, x0:x1]
        self._dirty = []
        return rgb, depth

    def _layer(
        self, which: Any, categories: int, rgb: Any, depth: Any, spans: bool = True
    ) -> tuple[Any, Any]:
        """`rgb`, `depth` (GL's rows; the canvas, `_fresh`) with the geoms of `which` (a
        mask of the moving geoms) drawn over them in place, each pixel the nearer (the same
        pair). With `spans` (the geoms placed by `frame_cull.Occlusion.place`), only the
        rectangle round their spans is read back and compared: outside it no fragment of
        them falls (the spans bound every triangle), so the layer is the cleared far depth
        there and the pixels below stay."""
        import mujoco
        import numpy as np

        m, view = self.model, self._occlusion
        ids = view.ids
        groups = m.geom_group[ids].copy()
        try:  # the others in a group MuJoCo does not show (put back at once: a live model)
            m.geom_group[ids[~which]] = HIDDEN_GROUP
            self._place(None, categories, False, forward=False)
        finally:
            m.geom_group[ids] = groups
        scene = self._scene
        if scene.ngeom == 0:
            return rgb, depth
        x0, x1, y0, y1 = 0, self.width, 0, self.height
        if spans and self._bounded(which):
            r = view.rects[which]
            r = r[(r[:, 0] < r[:, 1]) & (r[:, 2] < r[:, 3])]
            if not len(r):
                return rgb, depth
            x0, x1 = int(r[:, 0].min()), int(r[:, 1].max())
            y0, y1 = int(r[:, 2].min()), int(r[:, 3].max())
        w, h = x1 - x0, y1 - y0
        got_rgb = self._rgb_flat[: w * h * 3].reshape(h, w, 3)
        got_depth = self._depth_flat[: w * h].reshape(h, w)
        mujoco.mjr_render(self._rect, scene, self._con)
        mujoco.mjr_readPixels(got_rgb, got_depth, mujoco.MjrRect(x0, y0, w, h), self._con)
        below = depth[y0:y1, x0:x1]
        near = np.greater(got_depth, below, out=self._near_flat[: w * h].reshape(h, w))
        pixel = np.dtype((np.void, 3))  # a pixel's 3 bytes at once: 3x faster than per byte
        np.copyto(rgb[y0:y1, x0:x1].view(pixel)[..., 0], got_rgb.view(pixel)[..., 0], where=near)
        np.maximum(below, got_depth, out=below)
        self._dirty.append((x0, x1, y0, y1))
        return rgb, depth

    def _bounded(self, which: Any) -> bool:
        """Whether every geom of the scene is one of the moving geoms of `which` (whose
        spans `frame_cull.Occlusion.place` has bounded): nothing else (a decor, a tendon, a
        mocap body's geom) is drawn."""
        import mujoco

        ids = self._occlusion.ids[which]
        lookup = self._lookup
        lookup[ids] = True
        try:
            geom, scene = int(mujoco.mjtObj.mjOBJ_GEOM), self._scene
            for k in range(scene.ngeom):
                g = scene.geoms[k]
                if int(g.objtype) != geom or not lookup[g.objid]:
                    return False
            return True
        finally:
            lookup[ids] = False

    def background(self) -> tuple[Any, Any]:
        """The still layer, drawn the first time it is asked for (`layered` only): RGB
        (height, width, 3) uint8 and depth (height, width) float32 (0: far), bottom row
        first (GL's order)."""
        import mujoco
        import numpy as np

        if self._back is None:
            self._gl.make_current()
            qpos0 = np.concatenate([[0.0], self.model.qpos0])  # the still part is anywhere
            self._place(qpos0, int(mujoco.mjtCatBit.mjCAT_STATIC), True)
            self._draw(self._depth)
            self._back = (self._rgb.copy(), self._depth.copy())
        return self._back

    def set_background(self, rgb: Any, depth: Any) -> None:
        """Take the still layer another `Painter` of the same model, camera and size drew
        (`background`), instead of drawing it."""
        self._back, self._canvas = (rgb, depth), None

    def close(self) -> None:
        """Release the GL context."""
        if self._gl is not None:
            with self._gl.as_current():
                self._con.free()
            self._gl.free()
            self._gl = None
