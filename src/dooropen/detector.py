r"""The door detector: a marker detector on the PR2's head camera (the thesis' detection node).

It "sees" the AR marker on the leaf from the head's wide stereo camera, adds perception noise,
and publishes the thesis' frames into a `FrameTree` over the robot's own odometry:

    odom_combined -> ar_code -> doors -> handle_axis -> handle_grip

It is simulated perception: it reads the backend's ground truth (the camera's and the marker's
true poses) and the door's known geometry (marker placement, handle position, which a real
detector knows from its marker database). The controllers only see what it publishes.

**What it can see** (`HeadCamera`): the marker's centre inside the camera's field of view
(90° × 74°, the PR2's wide stereo), within its range (0.3–4 m), on the side of the leaf the
camera is on (never through the leaf) and seen at most 70° off its normal.

**Noise grows with distance**: each look draws, in the camera frame, a position error of
σ_pos(d) on each axis and a rotation error of σ_ang(d) about each axis, with

.. math:: \sigma(d) = \sigma_{2m} \left(f + (1 - f) \frac{d}{2\,\text{m}}\right)

so `DetectorNoise(sigma_pos, sigma_ang)` (and the CLI's `--noise-pos/--noise-ang`) are the
σ at 2 m; `f = floor` (0.25) is the share left at the camera (σ₀ = f·σ_2m, k = (1−f)·σ_2m/2 m).

**Looks**: `detect` publishes the first description from an earlier look (as the thesis'
detector kept its frames: no visibility test, noise at the current distance); `look` is a
new look through the camera now, fused with the earlier ones by inverse-variance weights, and
returns whether the marker was seen. The published `doors` frame is projected onto gravity's
upright (doors are vertical; a leaning detection is noise, not a reason to refuse the door).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, replace

import numpy as np
import pinocchio as pin

from dooropen.backend.base import Backend
from dooropen.door import DoorSpec
from dooropen.estimation.upright import project_upright
from dooropen.exceptions import InvalidSpecError, range_problems
from dooropen.frames import FrameTree
from dooropen.messages import DoorDescription, LatchState

__all__ = [
    "BASE",
    "DOOR_FRAMES",
    "ODOM",
    "DetectorNoise",
    "DoorDetector",
    "HeadCamera",
    "Visibility",
]

log = logging.getLogger(__name__)

ODOM = "odom_combined"
BASE = "base_footprint"
DOOR_FRAMES = ("ar_code", "doors", "handle_axis", "handle_grip")


@dataclass(frozen=True)
class DetectorNoise:
    """Perception noise of the marker pose, drawn once per look, growing with distance.

    Attributes:
        sigma_pos: 1 σ of the position error on each axis at `reference_distance` [m].
        sigma_ang: 1 σ of the rotation error about each axis at `reference_distance` [rad].
        seed: Seed of the noise's random generator.
        floor: Share of the σ left at zero distance (σ₀ = floor · σ).
        reference_distance: Distance at which `sigma_pos`/`sigma_ang` hold [m].
    """

    sigma_pos: float = 0.0
    sigma_ang: float = 0.0
    seed: int = 0
    floor: float = 0.25
    reference_distance: float = 2.0

    def __post_init__(self) -> None:
        problems = range_problems(
            ("sigma_pos", self.sigma_pos, 0.0, 0.2),
            ("sigma_ang", self.sigma_ang, 0.0, 0.5),
            ("floor", self.floor, 0.0, 1.0),
            ("reference_distance", self.reference_distance, 0.1, 10.0),
        )
        if problems:
            raise InvalidSpecError(problems)

    def scale(self, distance: float) -> float:
        """σ(d) / σ at the reference distance, for a distance [m]."""
        return self.floor + (1.0 - self.floor) * distance / self.reference_distance


#: A look further than this many σ (and `STALE_FLOOR_M`) from the fused estimate restarts it.
STALE_SIGMAS = 4.0
STALE_FLOOR_M = 0.02


@dataclass(frozen=True)
class HeadCamera:
    """The camera the detector looks through.

    Attributes:
        frame: Body of the camera's optical frame (z forward, x right, y down).
        hfov: Horizontal field of view [rad]. vfov: Vertical field of view [rad].
        min_range: Closest detectable marker [m]. max_range: Farthest [m].
        max_view_angle: Largest angle between the marker's normal and the line of sight [rad].
    """

    frame: str = "wide_stereo_gazebo_l_stereo_camera_optical_frame"
    hfov: float = math.radians(90.0)
    vfov: float = math.radians(73.7)
    min_range: float = 0.3
    max_range: float = 4.0
    max_view_angle: float = math.radians(70.0)


@dataclass(frozen=True)
class Visibility:
    """Whether the marker can be seen now.

    Attributes:
        visible: It can. reason: Why not ("" when visible).
        distance: Camera to marker [m].
    """

    visible: bool
    reason: str
    distance: float


class DoorDetector:
    """Publishes the door's frames and description for a backend's door.

    Args:
        backend: The simulated robot and door.
        door_spec: The door the backend was built from.
        noise: Perception noise (default none).
        handle_bias: A systematic error of the reported handle position in `doors` [m]
            (x, y, z), e.g. to test what happens when perception is wrong.
        handle_rot_angle: The handle angle the description asks for [rad]; default from the
            door spec (`DoorSpec.description`).
        camera: The camera model.
        latch_state: What the description says about the latch (default the door's own), to
            describe a locked door as latched, for example.
    """

    def __init__(
        self,
        backend: Backend,
        door_spec: DoorSpec,
        noise: DetectorNoise | None = None,
        handle_bias: tuple[float, float, float] = (0.0, 0.0, 0.0),
        handle_rot_angle: float | None = None,
        camera: HeadCamera | None = None,
        latch_state: str | None = None,
    ) -> None:
        self.backend = backend
        self.door_spec = door_spec
        self.noise = noise or DetectorNoise()
        self.camera = camera or HeadCamera()
        self.handle_bias = np.asarray(handle_bias, float)
        if self.handle_bias.shape != (3,) or not np.all(np.isfinite(self.handle_bias)):
            raise InvalidSpecError([f"handle_bias must be 3 finite numbers, got {handle_bias!r}"])
        if latch_state not in (None, "latched", "unlatched", "locked"):
            raise InvalidSpecError(
                [f"latch_state must be one of latched, unlatched, locked, got {latch_state!r}"]
            )
        self.handle_rot_angle = handle_rot_angle
        self.latch_state = latch_state
        self._rng = np.random.default_rng(self.noise.seed)
        self.observations = 0  # looks that saw the marker (the first description included)
        self._fused: tuple[np.ndarray, np.ndarray, float] | None = None  # (p, R, weight)

    # -- what the camera sees ---------------------------------------------------------------
    def _true_poses(self) -> tuple[pin.SE3, pin.SE3, pin.SE3]:
        """True poses of the base, the camera and the marker in the world."""
        gt = self.backend.ground_truth
        x, y, yaw = gt.base_pose()
        c, s = math.cos(yaw), math.sin(yaw)
        T_wb = pin.SE3(np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]]), np.array([x, y, 0.0]))
        T_wc = gt.T_world_frame(self.camera.frame)
        T_wm = gt.T_world_frame("door_leaf") * self.door_spec.geometry.T_hinge_marker
        return T_wb, T_wc, T_wm

    def visibility(self) -> Visibility:
        """Whether the marker is in the camera's view and range now, and not behind the leaf."""
        _, T_wc, T_wm = self._true_poses()
        p_cm = T_wc.actInv(T_wm.translation)  # marker centre in the camera frame
        d = float(np.linalg.norm(p_cm))
        cam = self.camera
        to_camera = T_wc.translation - T_wm.translation
        # Out of the marker's printed face: it is on the leaf's robot-side face, so it faces
        # the robot's side for either opening (its frame's z does so for a push door only,
        # `DoorGeometry.T_hinge_marker`: a pull door's points away, doorway +x).
        normal = T_wm.rotation[:, 2] * self.door_spec.geometry.sx
        cos_view = float(normal @ to_camera) / max(d, 1e-9)
        if cos_view <= 0.0:
            return Visibility(False, "behind the leaf (the marker faces away)", d)
        if p_cm[2] <= 0.0:
            return Visibility(False, "out of view (behind the camera)", d)
        h = math.atan2(abs(p_cm[0]), p_cm[2])
        v = math.atan2(abs(p_cm[1]), p_cm[2])
        if h > cam.hfov / 2 or v > cam.vfov / 2:
            return Visibility(
                False, f"out of view ({math.degrees(h):.0f}°, {math.degrees(v):.0f}° off axis)", d
            )
        if not cam.min_range <= d <= cam.max_range:
            return Visibility(
                False, f"out of range ({d:.2f} m, {cam.min_range}-{cam.max_range} m)", d
            )
        if math.acos(min(1.0, cos_view)) > cam.max_view_angle:
            return Visibility(False, "seen too obliquely", d)
        return Visibility(True, "", d)

    def _measure(self) -> tuple[pin.SE3, float]:
        """One noisy measurement of the marker in `base_footprint`, and its σ scale."""
        T_wb, T_wc, T_wm = self._true_poses()
        T_cm = T_wc.actInv(T_wm)
        d = float(np.linalg.norm(T_cm.translation))
        n = self.noise
        k = n.scale(d)
        if n.sigma_pos > 0 or n.sigma_ang > 0:
            dp = self._rng.normal(0.0, n.sigma_pos * k, 3) if n.sigma_pos > 0 else np.zeros(3)
            dw = self._rng.normal(0.0, n.sigma_ang * k, 3) if n.sigma_ang > 0 else np.zeros(3)
            T_cm = pin.SE3(T_cm.rotation @ pin.exp3(dw), T_cm.translation + dp)
        return T_wb.actInv(T_wc) * T_cm, k

    # -- publishing -------------------------------------------------------------------------
    def _fuse(self, T_om: pin.SE3, k: float) -> pin.SE3:
        """Inverse-variance fusion of this look with the earlier ones (in `odom_combined`)."""
        w = 1.0 / (k * k)
        if self._fused is None:
            self._fused = (T_om.translation.copy(), T_om.rotation.copy(), w)
            return T_om
        p0, R0, w0 = self._fused
        # A look that disagrees with the fused estimate far beyond both their σ means the
        # estimate is stale in odom (odometry jumped or slipped since): trust the new look.
        sigma = self.noise.sigma_pos * math.sqrt(1.0 / w0 + 1.0 / w)
        jump = float(np.linalg.norm(T_om.translation - p0))
        if jump > max(STALE_SIGMAS * sigma, STALE_FLOOR_M):
            log.info("look %.3f m from the fused estimate: odometry moved; restarting", jump)
            self._fused = (T_om.translation.copy(), T_om.rotation.copy(), w)
            return T_om
        a = w / (w0 + w)
        p = (1 - a) * p0 + a * T_om.translation
        R = R0 @ pin.exp3(a * pin.log3(R0.T @ T_om.rotation))
        self._fused = (p, R, w0 + w)
        return pin.SE3(R, p)

    def _publish(self, tree: FrameTree, T_odom_marker: pin.SE3) -> None:
        g = self.door_spec.geometry
        stamp = self.backend.time
        # Upright about the marker (the point actually seen), not about the far hinge: a tilt
        # of the detection must not swing the door's origin 1.3 m below it.
        # The marker is published as seen; `ar_code -> doors` carries the projection.
        R_up = project_upright(T_odom_marker * g.T_hinge_marker.inverse()).T.rotation
        T_odom_doors = pin.SE3(
            R_up, T_odom_marker.translation - R_up @ g.T_hinge_marker.translation
        )
        T_doors_handle = g.T_hinge_handle_rest  # the lever as seen: a weak spring's sags
        T_doors_handle = pin.SE3(
            T_doors_handle.rotation, T_doors_handle.translation + self.handle_bias
        )
        tree.set_transform(ODOM, "ar_code", T_odom_marker, stamp, static=True)
        tree.set_transform(
            "ar_code", "doors", T_odom_marker.actInv(T_odom_doors), stamp, static=True
        )
        tree.set_transform("doors", "handle_axis", T_doors_handle, stamp, static=True)
        tree.set_transform("handle_axis", "handle_grip", g.T_handle_axis_grip, stamp, static=True)

    def detect(self, tree: FrameTree, odom_to_base: pin.SE3 | None = None) -> DoorDescription:
        """The first description, from an earlier look: publish the frames into `tree`.

        Args:
            tree: The frame tree to publish into.
            odom_to_base: The robot's belief `T_odom_base` at this instant; default the
                backend's odometry.

        Returns:
            The door description (the thesis' `Doors` message).
        """
        if odom_to_base is None:
            odom_to_base = self.backend.odometry().T_odom_base
        T_bm, k = self._measure()
        self._fused = None
        self._publish(tree, self._fuse(odom_to_base * T_bm, k))
        self.observations += 1
        log.debug("door detected at t=%.3f s", self.backend.time)
        desc = self.door_spec.description(self.handle_rot_angle)
        if self.latch_state is not None:
            desc = replace(desc, latch_state=LatchState[self.latch_state.upper()])
        return desc

    def look(self, tree: FrameTree, odom_to_base: pin.SE3 | None = None) -> Visibility:
        """Look through the camera now; if the marker is seen, update the frames in `tree`.

        Args:
            tree: The frame tree to publish into.
            odom_to_base: The robot's belief `T_odom_base` now; default the odometry.

        Returns:
            Whether the marker was seen (and why not).
        """
        vis = self.visibility()
        if not vis.visible:
            log.info("look at t=%.2f s: marker not seen (%s)", self.backend.time, vis.reason)
            return vis
        if odom_to_base is None:
            odom_to_base = self.backend.odometry().T_odom_base
        T_bm, k = self._measure()
        self._publish(tree, self._fuse(odom_to_base * T_bm, k))
        self.observations += 1
        log.info("look at t=%.2f s: marker seen at %.2f m", self.backend.time, vis.distance)
        return vis
