"""Which moving geoms a picture can skip: out of view, or hidden behind what is drawn already.

Most of a video frame's CPU time on llvmpipe goes into the geoms' triangles (transforming and
setting up every one of them, seen or not), and most of the PR2's triangles are never seen
from the video's camera: its twelve caster and wheel meshes (12 000 of its 27 600 triangles)
sit under the base's skirt, the far arm behind the torso, the whole robot behind the wall
once it has driven through. `Occlusion` bounds each moving geom by its bounding box
(`geom_aabb`) in the picture: the pixels its corners' projections span (a convex hull holds
every triangle of the geom, so a pixel outside the span never gets a fragment of it), and
the depth of its nearest corner. A geom is skipped only when that span misses the picture,
or when no pixel's ray can reach the geom before what that pixel already holds (by
`MARGIN`): then no fragment of the geom would pass the depth test of one full drawing either,
and the picture is the same pixel for pixel. For those rays a geom is bounded tighter than
by its box: by 13 slabs (`DIRECTIONS`: its box's 3 and 10 diagonal ones, each as thin as its
mesh's vertices allow), which cut off the empty corners of a wheel's or a rounded link's
box (the README episode: 14 200 instead of 18 100 triangles drawn a frame, the same pixels).

Imports only numpy (and mujoco's enums): `frame_worker` runs as a script without the
`dooropen` package.
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["DIRECTIONS", "GROW", "MARGIN", "PAD", "REFINE", "TILE", "Occlusion", "slabs"]

#: [m] what a geom's nearest corner must be behind the depth already drawn, along the view,
#: to count as hidden (the depth buffer resolves about 0.03 mm at 5 m: far finer).
MARGIN = 0.005
#: [px] what a geom's span is widened by on every side (rounding of the projection).
PAD = 2
#: [m] what a geom's box is widened by on every side for `Occlusion.hidden`'s rays (about
#: 0.2 px at 4 m: the rasteriser's rounding at the box's edge).
GROW = 0.002
#: [px] `Occlusion.hidden` tests tiles of this many pixels a side.
TILE = 4
#: `Occlusion.hidden` looks pixel by pixel at a geom's tiles only when at most this many
#: of them may show it (more: it counts as seen).
REFINE = 8
_SIGNS = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
#: Unit directions (in a geom's frame) of the slabs `Occlusion.hidden` bounds a geom by: its
#: box's 3 axes, then the 6 face and 4 corner diagonals, which cut off the box's corners
#: and edges (a wheel's, a rounded link's: where most of its box is empty).
DIRECTIONS = np.array(
    [
        *([1, 0, 0], [0, 1, 0], [0, 0, 1]),
        *([1, 1, 0], [1, -1, 0], [1, 0, 1], [1, 0, -1], [0, 1, 1], [0, 1, -1]),
        *([1, 1, 1], [1, 1, -1], [1, -1, 1], [-1, 1, 1]),
    ],
    float,
)
DIRECTIONS /= np.linalg.norm(DIRECTIONS, axis=1, keepdims=True)


def slabs(model: Any, ids: Any, directions: Any = DIRECTIONS) -> tuple[Any, Any]:
    """Each geom's extent along `directions` (geom frame), from its box's centre [m]: the
    least and the most (len(ids), len(directions)) of its mesh's vertices (a mesh's
    triangles lie in their convex hull, inside every slab), or of its box's corners
    (other shapes: the slabs bound the box)."""
    import mujoco

    ids = np.asarray(ids, int)
    lo, hi = np.zeros((len(ids), len(directions))), np.zeros((len(ids), len(directions)))
    mesh = int(mujoco.mjtGeom.mjGEOM_MESH)
    for k, g in enumerate(ids):
        aabb = np.asarray(model.geom_aabb[g])
        if int(model.geom_type[g]) == mesh and model.geom_dataid[g] >= 0:
            i = int(model.geom_dataid[g])
            adr, n = int(model.mesh_vertadr[i]), int(model.mesh_vertnum[i])
            points = np.asarray(model.mesh_vert[adr : adr + n], float)
        else:
            points = aabb[3:] * _SIGNS
            points = points + aabb[:3]
        along = (points - aabb[:3]) @ directions.T
        lo[k], hi[k] = along.min(axis=0), along.max(axis=0)
    return lo, hi


class Occlusion:
    """A fixed camera's view of the moving geoms `ids` of `model` (see the module).

    Args:
        model: The compiled scene.
        ids: The geoms to test (world-welded ones are drawn in the still layer).
        camera: The scene's `mjvGLCamera` after `mjv_updateScene` (fixed in the world).
        znear: Near clipping distance [m] (`vis.map.znear * stat.extent`).
        zfar: Far clipping distance [m].
        width: Picture width [px].
        height: Picture height [px].
        kdop: Bound each geom by all of `DIRECTIONS`' slabs (False: by its box's 3 alone).
    """

    def __init__(
        self,
        model: Any,
        ids: Any,
        camera: Any,
        znear: float,
        zfar: float,
        width: int,
        height: int,
        kdop: bool = True,
    ) -> None:
        self.ids = np.asarray(ids, int)
        aabb = np.asarray(model.geom_aabb)[self.ids]  # (center, half size) in the geom frame
        self._corners = aabb[:, None, :3] + _SIGNS[None] * aabb[:, None, 3:]  # (G, 8, 3)
        self._center = aabb[:, :3]
        self._dirs = DIRECTIONS if kdop else DIRECTIONS[:3]
        lo, hi = slabs(model, self.ids, self._dirs)
        self._lo, self._hi = lo - GROW, hi + GROW
        self._rot = np.zeros((len(self.ids), 3, 3))
        self._origin = np.zeros((len(self.ids), 3))
        self._pos = np.array(camera.pos, float)
        forward, up = np.array(camera.forward, float), np.array(camera.up, float)
        self._axes = np.stack([np.cross(forward, up), up, forward])  # eye x (right), y, z
        top, bottom = float(camera.frustum_top), float(camera.frustum_bottom)
        half = float(camera.frustum_width) or 0.5 * width / height * (top - bottom)  # as MuJoCo
        left = float(camera.frustum_center) - half
        self._near = float(camera.frustum_near)
        self._screen = (left, 2.0 * half, bottom, top - bottom)
        # each pixel centre's ray is forward + xn * right + yn * up (1 along the view)
        near = float(camera.frustum_near)
        tx, ty = np.arange(-(-width // TILE)), np.arange(-(-height // TILE))
        self._xt = (left + (tx + 0.5) * TILE / width * 2.0 * half) / near  # tile centres
        self._yt = (bottom + (ty + 0.5) * TILE / height * (top - bottom)) / near
        self._xn = (left + (np.arange(width) + 0.5) / width * 2.0 * half) / near  # pixels'
        self._yn = (bottom + (np.arange(height) + 0.5) / height * (top - bottom)) / near
        self._pixel = max(2.0 * half / width, (top - bottom) / height) / near  # [m/m]
        self._zfar = np.zeros(len(self.ids))  # [m] each box's farthest corner along the view
        self.width, self.height = width, height
        self._depth = (znear * zfar / (zfar - znear), znear / (zfar - znear))
        self.orthographic = bool(camera.orthographic)
        self.rects = np.zeros((len(self.ids), 4), int)  # x0, x1, y0, y1 (GL's rows: bottom 0)
        self.near_depth = np.full(len(self.ids), np.inf)  # depth-buffer value (1 near, 0 far)
        self.in_view = np.ones(len(self.ids), bool)

    def place(self, data: Any) -> None:
        """Each geom's span, nearest depth and whether it is in view, at `data`'s poses."""
        if self.orthographic:  # (not projected here: every geom drawn)
            self.rects[:] = (0, self.width, 0, self.height)
            return
        g = self.ids
        rot = self._rot = np.asarray(data.geom_xmat)[g].reshape(-1, 3, 3)
        xpos = np.asarray(data.geom_xpos)[g]
        world = np.einsum("gij,gkj->gki", rot, self._corners) + xpos[:, None]
        # the camera in each box's frame (centred): for `hidden`'s rays
        self._origin = np.einsum("gji,gj->gi", rot, self._pos - xpos) - self._center
        eye = np.einsum("ij,gkj->gki", self._axes, world - self._pos)  # (G, 8, 3)
        z = eye[..., 2]
        zmin = z.min(axis=1)
        self._zfar = z.max(axis=1)
        front = zmin > 1.01 * self._near  # all 8 in front of the near plane: a safe projection
        scale = np.where(front[:, None], self._near / np.where(z > 0, z, 1.0), 0.0)
        left, w, bottom, h = self._screen
        px = (eye[..., 0] * scale - left) / w * self.width
        py = (eye[..., 1] * scale - bottom) / h * self.height
        rects = np.stack(
            [
                np.floor(px.min(1)) - PAD,
                np.ceil(px.max(1)) + PAD,
                np.floor(py.min(1)) - PAD,
                np.ceil(py.max(1)) + PAD,
            ],
            axis=1,
        )
        rects[:, :2] = np.clip(rects[:, :2], 0, self.width)
        rects[:, 2:] = np.clip(rects[:, 2:], 0, self.height)
        full = np.array([0, self.width, 0, self.height], float)
        rects = np.where(front[:, None], rects, full)  # (never culled: near the camera)
        self.rects = rects.astype(int)
        self.in_view = (self.rects[:, 0] < self.rects[:, 1]) & (self.rects[:, 2] < self.rects[:, 3])
        self.in_view |= ~front
        behind = np.maximum(zmin - MARGIN, 1e-9)
        a, b = self._depth
        self.near_depth = np.where(front, a / behind - b, np.inf)  # reversed: larger is nearer

    def farthest(self, depth: Any) -> Any:
        """`depth`'s farthest value in each `TILE` x `TILE` tile (for `hidden`)."""
        h, w = depth.shape
        t = TILE
        pad = np.ones((-(-h // t) * t, -(-w // t) * t), np.float32)  # (outside: never shown)
        pad[:h, :w] = depth
        cols = pad[:, ::t].copy()
        for i in range(1, t):  # (elementwise: a strided reduction is 30x slower)
            np.minimum(cols, pad[:, i::t], out=cols)
        out = cols[::t].copy()
        for i in range(1, t):
            np.minimum(out, cols[i::t], out=out)
        return out

    def hidden(self, depth: Any, which: Any, most: int | None = None) -> Any:
        """Which geoms of the mask `which` no pixel of a picture can show (a bool mask).

        A geom's fragment at a pixel lies on the ray through the pixel's centre, inside the
        geom's slabs (`slabs`, widened by `GROW`): no nearer along the view than where that
        ray enters all of them. A pixel can show the geom only if its ray meets the slabs'
        intersection and what is drawn there is not nearer than that entry (by `MARGIN`);
        the geom is hidden when no pixel can. Tested by `TILE` x `TILE` tiles first: every
        pixel centre of a tile is within half its diagonal of the tile centre's ray (at the
        box's farthest corner and nearer), so a tile whose centre's ray misses the slabs
        widened by that much, or enters them behind the tile's farthest drawn depth, shows
        nothing of it; then pixel by pixel in the other tiles, for the geoms with at most
        `REFINE` of them.

        Args:
            depth: The depth drawn so far ((height, width) float32, GL's rows, MuJoCo's
                reversed depth: 1 near, 0 far or nothing drawn).
            which: Bool mask of the geoms to test.
            most: Test only the geoms whose span holds at most this many pixels (the
                others count as seen; None: all).
        """
        out = np.zeros(len(self.ids), bool)
        test = np.flatnonzero(which & np.isfinite(self.near_depth))
        x0, x1, y0, y1 = self.rects[test].T
        if most is not None:
            small = (x1 - x0) * (y1 - y0) <= most
            test, x0, x1, y0, y1 = test[small], x0[small], x1[small], y0[small], y1[small]
        t = TILE
        x0, y0, x1, y1 = x0 // t, y0 // t, -(-x1 // t), -(-y1 // t)
        w, n = x1 - x0, np.maximum(x1 - x0, 0) * np.maximum(y1 - y0, 0)
        some = n > 0
        out[test[~some]] = True  # (a span empty in the picture)
        test, x0, y0, w, n = test[some], x0[some], y0[some], w[some], n[some]
        if not len(test):
            return out
        ray = np.repeat(np.arange(len(test)), n)  # each tile's geom (of `test`)
        off = np.arange(len(ray)) - np.repeat(np.cumsum(n) - n, n)
        tx, ty = x0[ray] + off % w[ray], y0[ray] + off // w[ray]
        spread = (t - 1) / np.sqrt(2.0) * self._pixel * self._zfar[test]  # [m]
        bx, by = int(tx.min()), int(ty.min())  # the farthest depths only of the tiles tested
        tiles = self.farthest(depth[by * t : (ty.max() + 1) * t, bx * t : (tx.max() + 1) * t])
        shows = self._shows(test, ray, self._xt[tx], self._yt[ty], spread, tiles[ty - by, tx - bx])
        count = np.bincount(ray, weights=shows, minlength=len(test))
        out[test[count == 0]] = True
        fine = (count > 0) & (count <= REFINE)  # the others: seen
        pick = shows & fine[ray]
        if not pick.any():
            return out
        ray, tx, ty = ray[pick], tx[pick], ty[pick]  # pixel by pixel in these tiles
        ray, px, py = (
            np.repeat(ray, t * t),
            (tx * t)[:, None] + np.tile(np.arange(t), t)[None],
            (ty * t)[:, None] + np.repeat(np.arange(t), t)[None],
        )
        px, py = px.ravel(), py.ravel()
        inside = (px < self.width) & (py < self.height)
        ray, px, py = ray[inside], px[inside], py[inside]
        shows = self._shows(
            test, ray, self._xn[px], self._yn[py], np.zeros(len(test)), depth[py, px]
        )
        seen = np.bincount(ray, weights=shows, minlength=len(test)) > 0
        out[test[fine & ~seen]] = True
        return out

    def _shows(self, test: Any, ray: Any, xs: Any, ys: Any, spread: Any, drawn: Any) -> Any:
        """Whether each ray (``forward + xs * right + ys * up``, of the geom ``test[ray]``)
        can show its geom over the `drawn` depth (reversed) there, the geom's slabs widened
        by ``GROW + spread[ray]`` [m]. Its box's 3 slabs first, then all of them for the
        rays the box alone lets show (the others meet more slabs no sooner)."""
        frame = np.einsum("gji,aj->gai", self._rot[test], self._axes)  # the axes, geom frame
        f = frame[ray]  # (one gather, not three)
        d = f[:, 2] + xs[:, None] * f[:, 0] + ys[:, None] * f[:, 1]
        a, b = self._depth
        z = a / (drawn + np.float32(b))  # [m] along the view (far: nothing drawn)
        widen = (GROW + spread)[:, None]
        lo, hi = self._lo[test] - widen, self._hi[test] + widen  # (len(test), slabs)
        o = self._origin[test] @ self._dirs.T
        box = slice(0, 3)  # (the first 3 directions: the box's axes)
        shows = _enters(d, o[ray, box], lo[ray, box], hi[ray, box], z)
        if len(self._dirs) > 3:
            k = np.flatnonzero(shows)
            r = ray[k]
            shows[k] = _enters(d[k] @ self._dirs.T, o[r], lo[r], hi[r], z[k])
        return shows


def _enters(d: Any, o: Any, lo: Any, hi: Any, z: Any) -> Any:
    """Whether rays of rates `d` along the slabs from `o` meet the slabs' intersection
    [`lo`, `hi`] (per ray and slab) no farther along the view than `z` [m] (+ `MARGIN`)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t1, t2 = np.subtract(lo, o), np.subtract(hi, o)
        t1 /= d
        t2 /= d
    near, far = np.minimum(t1, t2), np.maximum(t1, t2, out=t1)
    enter = np.maximum(_row_max(near), 0.0)  # [m] along the view
    meets = ~(_row_min(far) < enter)  # (NaN: counted as meeting)
    enter -= MARGIN
    return meets & ~(z < enter)


def _row_reduce(x: Any, ufunc: Any) -> Any:
    """Each row of `x` reduced by `ufunc` (`np.maximum` or `np.minimum`; NaN if the row holds
    one), as ``ufunc.reduce(x, axis=1)``: column by column when the rows are many (numpy
    reduces a few columns row by row, 5x slower)."""
    if len(x) <= 8 * x.shape[1]:
        return ufunc.reduce(x, axis=1)
    out = x[:, 0].copy()
    for j in range(1, x.shape[1]):
        ufunc(out, x[:, j], out=out)
    return out


def _row_max(x: Any) -> Any:
    """Each row's largest value (NaN if it holds one), as ``x.max(axis=1)``."""
    return _row_reduce(x, np.maximum)


def _row_min(x: Any) -> Any:
    """Each row's least value (NaN if it holds one), as ``x.min(axis=1)``."""
    return _row_reduce(x, np.minimum)
