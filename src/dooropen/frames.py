r"""A tf2-like tree of timestamped rigid transforms, without ROS.

Every frame has at most one parent; an edge ``parent -> child`` holds ``T_parent_child`` (the pose
of ``child`` expressed in ``parent``, see ``docs/conventions.md``), either static (valid for all
time) or as a bounded, time-sorted history of stamped samples. A lookup walks both frames up to
their common ancestor and composes

.. math:: T_{target,source} = T_{ancestor,target}^{-1} \, T_{ancestor,source},

interpolating every dynamic edge at the requested time: translation linearly, rotation by SLERP
(computed as :math:`R_0 \exp(\alpha \log(R_0^\top R_1))` with ``pin.exp3``/``pin.log3``).

Quaternions at this module's boundary are ordered **x y z w** (ROS/tf2, scipy's default).
Times are in seconds, lengths in metres, angles in radians. Not thread-safe.
"""

from __future__ import annotations

import bisect
import logging
import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
import pinocchio as pin
from scipy.spatial.transform import Rotation

from dooropen.exceptions import DoorOpenError, InvalidSpecError

__all__ = [
    "ConnectivityError",
    "ExtrapolationError",
    "FrameTree",
    "InvalidTransformError",
    "ReparentError",
    "TransformError",
    "UnknownFrameError",
    "planar_se3",
    "se3_from_xyz_quat_xyzw",
    "se3_from_xyz_rpy",
    "se3_to_xyz_quat_xyzw",
    "yaw_of",
]

logger = logging.getLogger(__name__)

_ORTHONORMAL_ATOL = 1e-6


class TransformError(DoorOpenError, LookupError):
    """A transform lookup failed (base of the tf2-style lookup errors)."""


class UnknownFrameError(TransformError):
    """A frame name is not in the tree; the message lists the known frames, sorted."""

    def __init__(self, frame: str, known: list[str]) -> None:
        self.frame = frame
        self.known = tuple(sorted(known))
        super().__init__(f"unknown frame {frame!r}; known frames: {list(self.known)}")


class ConnectivityError(TransformError):
    """Both frames exist but lie in different trees (no common ancestor)."""

    def __init__(self, target: str, source: str, target_root: str, source_root: str) -> None:
        self.target, self.source = target, source
        self.target_root, self.source_root = target_root, source_root
        super().__init__(
            f"frames {target!r} and {source!r} are not connected: {target!r} is in the tree "
            f"rooted at {target_root!r}, {source!r} in the tree rooted at {source_root!r}"
        )


class ExtrapolationError(TransformError):
    """The requested time lies outside the buffered interval of an edge of the chain."""

    def __init__(self, parent: str, child: str, time: float, interval: tuple[float, float]) -> None:
        self.parent, self.child, self.time, self.interval = parent, child, time, interval
        side = "before" if time < interval[0] else "after"
        super().__init__(
            f"lookup would extrapolate {side} the buffer of edge {parent!r} -> {child!r}: "
            f"requested time {time:.9g} s, available interval "
            f"[{interval[0]:.9g}, {interval[1]:.9g}] s"
        )


class InvalidTransformError(DoorOpenError, ValueError):
    """A transform, stamp or point given to the tree is invalid (non-finite, not SE3, cycle)."""


class ReparentError(InvalidTransformError):
    """A child frame was given a second parent; every child has exactly one parent."""

    def __init__(self, child: str, parent: str, new_parent: str) -> None:
        self.child, self.parent, self.new_parent = child, parent, new_parent
        super().__init__(
            f"frame {child!r} already has parent {parent!r}; cannot re-parent it to {new_parent!r}"
        )


@dataclass
class _Edge:
    """``T_parent_child`` samples of one edge, sorted by stamp (one sample if static)."""

    parent: str
    static: bool
    stamps: list[float] = field(default_factory=list)
    poses: list[pin.SE3] = field(default_factory=list)
    rev: int = 0  # counts the changes of the samples (the lookups' cache key)

    def at(self, child: str, time: float | None) -> pin.SE3:
        """Return ``T_parent_child`` at ``time`` [s] (the latest sample if None)."""
        if self.static or time is None:
            return self.poses[-1]
        stamps = self.stamps
        i = bisect.bisect_left(stamps, time)
        if i < len(stamps) and stamps[i] == time:
            return self.poses[i]
        if i == 0 or i == len(stamps):
            raise ExtrapolationError(self.parent, child, time, (stamps[0], stamps[-1]))
        t0, t1 = stamps[i - 1], stamps[i]
        a0, a1 = self.poses[i - 1], self.poses[i]
        alpha = (time - t0) / (t1 - t0)
        r0 = a0.rotation
        rotation = r0 @ pin.exp3(alpha * pin.log3(r0.T @ a1.rotation))
        translation = (1.0 - alpha) * a0.translation + alpha * a1.translation
        return pin.SE3(rotation, translation)


class FrameTree:
    """A tree of stamped ``T_parent_child`` transforms with tf2 lookup semantics.

    Args:
        history_s: How long [s] each dynamic edge keeps its samples, counted back from the edge's
            latest stamp; older samples are dropped.

    Raises:
        InvalidSpecError: ``history_s`` is not finite and positive.
    """

    def __init__(self, history_s: float = 10.0) -> None:
        if not (math.isfinite(history_s) and history_s > 0.0):
            raise InvalidSpecError([f"history_s must be finite and > 0, got {history_s!r}"])
        self.history_s = float(history_s)
        self._edges: dict[str, _Edge] = {}  # keyed by child
        self._frames: set[str] = set()
        # The last lookup of each (target, source): the edges' revisions it was composed
        # from, its time and result. A lookup of an unchanged chain at the same time is the
        # same product, so it is returned (a copy) without composing again: the driver looks
        # its goals up in `doors` every tick while only `odom -> base_footprint` moves.
        self._chains: dict[tuple[str, str], tuple[list[str], list[str], list[_Edge]]] = {}
        self._last: dict[tuple[str, str], tuple[tuple[int, ...], float | None, pin.SE3]] = {}

    def set_transform(
        self, parent: str, child: str, T: pin.SE3, stamp: float, static: bool = False
    ) -> None:
        """Add the sample ``T_parent_child`` (pose of ``child`` in ``parent``) at ``stamp``.

        Samples arriving out of order are inserted sorted; a sample at an existing stamp replaces
        it. A static edge holds one value for all time (a new static value replaces it).

        Args:
            parent: Parent frame name.
            child: Child frame name.
            T: The transform ``T_parent_child``.
            stamp: Time of the sample [s]; ignored (but checked) for a static edge.
            static: Whether the edge is static.

        Raises:
            InvalidTransformError: Non-finite stamp, invalid SE3, self-loop or cycle, or a switch
                between static and dynamic on an existing edge.
            ReparentError: ``child`` already has a different parent.
        """
        if not math.isfinite(stamp):
            raise InvalidTransformError(f"stamp of {parent!r} -> {child!r} must be finite: {stamp}")
        T = _checked_se3(T, f"{parent!r} -> {child!r}")
        if parent == child:
            raise InvalidTransformError(f"frame {child!r} cannot be its own parent")
        edge = self._edges.get(child)
        if edge is None:
            if parent in self._frames and child in self._path_to_root(parent):
                raise InvalidTransformError(
                    f"edge {parent!r} -> {child!r} would create a cycle: {child!r} is an "
                    f"ancestor of {parent!r}"
                )
            edge = self._edges[child] = _Edge(parent, static)
            self._frames.update((parent, child))
            self._chains.clear()
            self._last.clear()
        elif edge.parent != parent:
            raise ReparentError(child, edge.parent, parent)
        elif edge.static != static:
            kind = "static" if edge.static else "dynamic"
            raise InvalidTransformError(f"edge {parent!r} -> {child!r} is {kind}; cannot switch")
        edge.rev += 1
        if static:
            edge.stamps, edge.poses = [float(stamp)], [T]
            return
        i = bisect.bisect_left(edge.stamps, stamp)
        if i < len(edge.stamps) and edge.stamps[i] == stamp:
            edge.poses[i] = T
        else:
            edge.stamps.insert(i, float(stamp))
            edge.poses.insert(i, T)
        n_old = bisect.bisect_left(edge.stamps, edge.stamps[-1] - self.history_s)
        if n_old:
            logger.debug("edge %r -> %r: dropping %d old samples", parent, child, n_old)
            del edge.stamps[:n_old], edge.poses[:n_old]

    def lookup_transform(self, target: str, source: str, time: float | None = None) -> pin.SE3:
        """Return ``T_target_source``, the pose of ``source`` expressed in ``target``.

        Args:
            target: Frame to express the pose in.
            source: Frame whose pose is returned.
            time: Time [s] of the lookup; None for the latest common time of the chain (the
                latest time at which every dynamic edge of the chain is buffered, like tf2's
                time 0).

        Raises:
            UnknownFrameError: ``target`` or ``source`` is not in the tree.
            ConnectivityError: They are in different trees.
            ExtrapolationError: ``time`` lies outside the buffer of some edge of the chain.
        """
        return pin.SE3(self._lookup(target, source, time))

    def _lookup(self, target: str, source: str, time: float | None) -> pin.SE3:
        """`lookup_transform` without the copy: the cached product itself (not to be changed
        or handed out)."""
        key = (target, source)
        chain = self._chains.get(key)
        if chain is None:
            up_source, up_target = self._chain(target, source)
            edges = [self._edges[c] for c in up_source + up_target]
            chain = self._chains[key] = (up_source, up_target, edges)
        up_source, up_target, edges = chain
        if time is not None and not math.isfinite(time):
            raise InvalidTransformError(f"lookup time must be finite: {time}")
        revs = tuple([e.rev for e in edges])
        last = self._last.get(key)
        if last is not None and last[0] == revs and last[1] == time:
            return last[2]
        at = time
        if at is None:
            at = self._latest_common_time(up_source + up_target)
        T = self._compose(up_target, at).inverse() * self._compose(up_source, at)
        self._last[key] = (revs, time, T)
        return T

    def latest_common_time(self, target: str, source: str) -> float | None:
        """Return the latest time [s] at which the chain can be looked up; None if all static.

        Raises:
            UnknownFrameError: ``target`` or ``source`` is not in the tree.
            ConnectivityError: They are in different trees.
        """
        up_source, up_target = self._chain(target, source)
        return self._latest_common_time(up_source + up_target)

    def can_transform(self, target: str, source: str, time: float | None = None) -> bool:
        """Return whether :meth:`lookup_transform` would succeed with these arguments."""
        try:
            self.lookup_transform(target, source, time)
        except (TransformError, InvalidTransformError):
            return False
        return True

    def transform_point(
        self, target: str, source: str, p: npt.ArrayLike, time: float | None = None
    ) -> npt.NDArray[np.float64]:
        """Return the point ``p`` [m] given in ``source`` expressed in ``target`` (shape (3,)).

        Raises:
            InvalidTransformError: ``p`` is not a finite 3-vector.
            TransformError: As :meth:`lookup_transform`.
        """
        point = np.asarray(p, dtype=float)
        if point.shape != (3,) or not all(map(math.isfinite, point.tolist())):
            raise InvalidTransformError(f"point must be a finite 3-vector, got {p!r}")
        return np.asarray(self._lookup(target, source, time).act(point), dtype=float)

    def frames(self) -> list[str]:
        """Return every known frame name, sorted."""
        return sorted(self._frames)

    def parent_of(self, child: str) -> str | None:
        """Return the parent of ``child``, or None if it is a root.

        Raises:
            UnknownFrameError: ``child`` is not in the tree.
        """
        self._check_known(child)
        edge = self._edges.get(child)
        return None if edge is None else edge.parent

    def _check_known(self, frame: str) -> None:
        if frame not in self._frames:
            raise UnknownFrameError(frame, list(self._frames))

    def _path_to_root(self, frame: str) -> list[str]:
        path = [frame]
        while (edge := self._edges.get(path[-1])) is not None:
            path.append(edge.parent)
        return path

    def _chain(self, target: str, source: str) -> tuple[list[str], list[str]]:
        """Return the frames from ``source`` and ``target`` up to (excluding) their ancestor."""
        self._check_known(target)
        self._check_known(source)
        path_s, path_t = self._path_to_root(source), self._path_to_root(target)
        index_s = {frame: i for i, frame in enumerate(path_s)}
        for j, frame in enumerate(path_t):
            if frame in index_s:
                return path_s[: index_s[frame]], path_t[:j]
        raise ConnectivityError(target, source, path_t[-1], path_s[-1])

    def _latest_common_time(self, children: list[str]) -> float | None:
        latest = [self._edges[c].stamps[-1] for c in children if not self._edges[c].static]
        return min(latest) if latest else None

    def _compose(self, children: list[str], time: float | None) -> pin.SE3:
        """Return ``T_ancestor_child`` for the first of ``children`` (listed bottom-up)."""
        T = pin.SE3.Identity()
        for child in children:
            T = self._edges[child].at(child, time) * T
        return T


def _checked_se3(T: pin.SE3, what: str) -> pin.SE3:
    """Return a copy of ``T`` after checking it is a finite SE3 with an orthonormal rotation."""
    if not isinstance(T, pin.SE3):
        raise InvalidTransformError(f"transform {what} must be a pin.SE3, got {type(T).__name__}")
    r = T.rotation.tolist()
    (a, b, c), (d, e, f), (g, h, i) = r
    x, y, z = T.translation.tolist()
    if not math.isfinite(a + b + c + d + e + f + g + h + i + x + y + z):  # NaN or ±inf poison it
        raise InvalidTransformError(f"transform {what} is not finite:\n{T}")
    # R^T R = I within np.allclose(R.T @ R, I, atol=_ORTHONORMAL_ATOL)'s element-wise
    # tolerance (rtol 1e-5), column by column (Python floats: a 3x3 in numpy costs
    # more in calls than in arithmetic), and det R > 0.
    diag, off = _ORTHONORMAL_ATOL + 1e-5, _ORTHONORMAL_ATOL
    if (
        abs(a * a + d * d + g * g - 1.0) > diag
        or abs(b * b + e * e + h * h - 1.0) > diag
        or abs(c * c + f * f + i * i - 1.0) > diag
        or abs(a * b + d * e + g * h) > off
        or abs(a * c + d * f + g * i) > off
        or abs(b * c + e * f + h * i) > off
        or _det3(r) < 0.0
    ):
        raise InvalidTransformError(
            f"rotation of {what} is not a proper orthonormal matrix:\n{T.rotation}"
        )
    return pin.SE3(T)


def _det3(r: list[list[float]]) -> float:
    """The determinant of a 3x3 matrix given as rows (cheaper than numpy's for one)."""
    (a, b, c), (d, e, f), (g, h, i) = r
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g)


def _vector(v: npt.ArrayLike, n: int, name: str) -> npt.NDArray[np.float64]:
    out = np.asarray(v, dtype=float)
    if out.shape != (n,) or not np.all(np.isfinite(out)):
        raise InvalidTransformError(f"{name} must be a finite {n}-vector, got {v!r}")
    return out


def se3_from_xyz_quat_xyzw(xyz: npt.ArrayLike, quat_xyzw: npt.ArrayLike) -> pin.SE3:
    """Build an SE3 from a translation [m] and a quaternion ordered **x y z w** (normalised here).

    Raises:
        InvalidTransformError: Non-finite input, wrong shapes, or a zero quaternion.
    """
    q = _vector(quat_xyzw, 4, "quat_xyzw")
    if np.linalg.norm(q) < 1e-12:
        raise InvalidTransformError("quat_xyzw must be non-zero")
    return pin.SE3(Rotation.from_quat(q).as_matrix(), _vector(xyz, 3, "xyz"))


def se3_to_xyz_quat_xyzw(T: pin.SE3) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Return ``(xyz [m], quat_xyzw)`` of ``T``; the quaternion is ordered **x y z w**, w >= 0."""
    quat = Rotation.from_matrix(T.rotation).as_quat(canonical=True)
    return np.array(T.translation, dtype=float), np.asarray(quat, dtype=float)


def se3_from_xyz_rpy(xyz: npt.ArrayLike, rpy: npt.ArrayLike) -> pin.SE3:
    """Build an SE3 from a translation [m] and URDF roll-pitch-yaw [rad].

    The rotation is ``Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (fixed axes x, then y, then z).
    """
    roll, pitch, yaw = _vector(rpy, 3, "rpy")
    return pin.SE3(pin.rpy.rpyToMatrix(roll, pitch, yaw), _vector(xyz, 3, "xyz"))


def planar_se3(x: float, y: float, yaw: float) -> pin.SE3:
    """Return the planar pose at ``(x, y, 0)`` [m] rotated by ``yaw`` [rad] about z."""
    return se3_from_xyz_rpy([x, y, 0.0], [0.0, 0.0, yaw])


def yaw_of(T: pin.SE3) -> float:
    """Return the yaw [rad] in [-pi, pi] of ``T``: the heading of its x axis in the xy-plane."""
    R = T.rotation
    return math.atan2(R[1, 0], R[0, 0])
