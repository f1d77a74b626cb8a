"""A Rerun recording of an episode (``.rrd``, the `rerun` extra), to look into why it went so.

One timeline, ``sim_time``, carries:

* ``world/bodies/<body>``: every body of the robot and the door moving, with its visible geoms
  (boxes, cylinders, meshes) as static children; ``world/paths/base`` and
  ``world/paths/<side>_gripper``: the executed paths (true);
* ``tf/<frame>``: the robot's frame tree (`FrameTree`, in ``odom_combined``) as it was published;
* ``joints/<joint>/planned`` and ``joints/<joint>/executed``: each arm trajectory sent to the
  servos against the encoders;
* ``forces/contact/<kind>`` (largest robot contact with the wall, frame, leaf, handle at the
  sample) and ``forces/wrist/<side>`` (the wrist force sensor's magnitude) [N];
* ``log/states`` and ``log/progress``: the state machine's states and protocol messages.

States are sampled at `rate_hz` of simulation time during the run (a copy of the positions,
the senses and the contacts); bodies are placed from the saved positions when the recording
is closed, so the physics is not slowed by logging.
"""

from __future__ import annotations

import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from dooropen.frames import FrameTree

__all__ = ["RerunRecorder"]

log = logging.getLogger(__name__)

KINDS = ("wall", "frame", "leaf", "handle")
SIDES = ("left", "right")
_PATH_BODIES = {"base": "base_footprint", "right_gripper": "r_gripper_tool_frame"}
_PATH_BODIES["left_gripper"] = "l_gripper_tool_frame"


def _xyzw(q_wxyz: Sequence[float] | np.ndarray) -> np.ndarray:
    q = np.asarray(q_wxyz, float)
    return q[..., [1, 2, 3, 0]]


class RerunRecorder:
    """A step hook (and state/progress/trajectory observer) that writes a Rerun recording.

    Args:
        backend: The MuJoCo backend (`picture_state`, `body_poses`, `visual_geoms`).
        tree: The robot's frame tree.
        path: Output ``.rrd`` file.
        rate_hz: Samples per second of simulation time.

    Raises:
        InvalidSpecError: If rerun-sdk is not installed (the message says how to get it).
    """

    def __init__(self, backend: Any, tree: FrameTree, path: Path, rate_hz: float = 25.0) -> None:
        try:
            import rerun as rr
        except ImportError:
            from dooropen.exceptions import InvalidSpecError

            raise InvalidSpecError(
                ['recordings need rerun-sdk: pip install "dooropen[rerun]"']
            ) from None
        self._rr = rr
        self.backend, self.tree, self.path = backend, tree, Path(path)
        self.period = 1.0 / rate_hz
        self._next = backend.time
        self.rec = rr.RecordingStream("dooropen")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.rec.save(str(self.path))
        self._t: list[float] = []
        self._states: list[np.ndarray] = []
        self._contacts: list[list[float]] = []
        self._wrist: list[list[float]] = []
        self._joints: list[np.ndarray] = []
        self._names = tuple(backend.joint_names)
        self._log_static()
        self(backend)  # the first sample: the scene as the episode starts

    def _log_static(self) -> None:
        rr, rec = self._rr, self.rec
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        for k, g in enumerate(self.backend.visual_geoms()):
            ent = f"world/bodies/{g.body}/geom_{k}"
            rgba = np.clip(np.array(g.rgba) * 255, 0, 255).astype(np.uint8)
            pos = np.array(g.pos)
            if g.kind == "capsule":  # Rerun's capsule starts at its origin, along +z
                R = _rot(g.quat_wxyz)
                pos = pos - R @ np.array([0.0, 0.0, g.size[1]])
            T = rr.Transform3D(translation=pos, quaternion=_xyzw(g.quat_wxyz))
            rec.log(ent, T, static=True)
            if g.kind == "box":
                shape: Any = rr.Boxes3D(half_sizes=[g.size], colors=[rgba], fill_mode="solid")
            elif g.kind in ("sphere", "ellipsoid"):
                half = [g.size[0]] * 3 if g.kind == "sphere" else list(g.size)
                shape = rr.Ellipsoids3D(half_sizes=[half], colors=[rgba], fill_mode="solid")
            elif g.kind == "capsule":
                shape = rr.Capsules3D(lengths=[2 * g.size[1]], radii=[g.size[0]], colors=[rgba])
            elif g.kind == "cylinder":
                shape = rr.Cylinders3D(lengths=[2 * g.size[1]], radii=[g.size[0]], colors=[rgba])
            else:
                shape = rr.Mesh3D(
                    vertex_positions=g.vertices, triangle_indices=g.faces, albedo_factor=rgba
                )
            rec.log(ent, shape, static=True)

    # -- during the run --------------------------------------------------------------------
    def __call__(self, backend: Any) -> None:
        t = self.backend.time
        if t + 1e-9 < self._next:
            return
        self._next += self.period
        self._t.append(t)
        self._states.append(self.backend.picture_state())
        peak = dict.fromkeys(KINDS, 0.0)
        for c in self.backend.ground_truth.robot_contacts():
            if c.kind in peak:
                peak[c.kind] = max(peak[c.kind], c.force)
        self._contacts.append([peak[k] for k in KINDS])
        self._wrist.append(
            [float(np.linalg.norm(self.backend.wrist_wrench(s).force)) for s in SIDES]
        )
        self._joints.append(self.backend.joint_state().positions(self._names))

    def on_state(self, name: str, t: float) -> None:
        """Log a state the machine entered."""
        self.rec.set_time("sim_time", duration=t)
        self.rec.log("log/states", self._rr.TextLog(name, level="INFO"))

    def on_progress(self, status: str, reason: str, t: float) -> None:
        """Log a protocol message."""
        self.rec.set_time("sim_time", duration=t)
        level = "ERROR" if status == "FAILURE" else "INFO"
        text = f"{status}: {reason}" if reason else status
        self.rec.log("log/progress", self._rr.TextLog(text, level=level))

    def on_trajectory(self, names: Sequence[str], times: Sequence[float], positions: Any) -> None:
        """Log an arm trajectory sent to the servos (times from now [s])."""
        rr = self._rr
        t0 = self.backend.time
        ts = t0 + np.asarray(times, float)
        q = np.asarray(positions, float)
        for j, name in enumerate(names):
            rr.send_columns(
                f"joints/{name}/planned",
                indexes=[rr.TimeColumn("sim_time", duration=ts)],
                columns=rr.Scalars.columns(scalars=q[:, j]),
                recording=self.rec,
            )

    def watch_trajectories(self) -> None:
        """Log every arm trajectory the backend is sent (wraps its `set_joint_trajectory`)."""
        send = self.backend.set_joint_trajectory

        def logged(names: Sequence[str], times: Sequence[float], positions: Any) -> None:
            self.on_trajectory(names, times, positions)
            send(names, times, positions)

        self.backend.set_joint_trajectory = logged

    # -- at the end ------------------------------------------------------------------------
    def on_result(self, status: str, reason: str) -> None:
        """Log the strict, ground-truth outcome of the episode."""
        self.rec.set_time("sim_time", duration=self.backend.time)
        text = f"{status}: {reason}" if reason else status
        level = "INFO" if status == "SUCCESS" else "ERROR"
        self.rec.log("log/result", self._rr.TextLog(text, level=level))

    def close(self) -> None:
        """Place the bodies from the saved states, log the series and the frame tree, finish."""
        rr, rec = self._rr, self.rec
        if self._t:
            t = np.array(self._t)
            idx = [rr.TimeColumn("sim_time", duration=t)]
            names, pos, quat = self.backend.body_poses(np.array(self._states))
            for b, name in enumerate(names):
                rr.send_columns(
                    f"world/bodies/{name}",
                    indexes=idx,
                    columns=rr.Transform3D.columns(
                        translation=pos[:, b], quaternion=_xyzw(quat[:, b])
                    ),
                    recording=rec,
                )
            for label, body in _PATH_BODIES.items():
                if body in names:
                    rec.set_time("sim_time", duration=float(t[-1]))
                    rec.log(f"world/paths/{label}", rr.LineStrips3D([pos[:, names.index(body)]]))
            series = (
                ("forces/contact", KINDS, np.array(self._contacts)),
                ("forces/wrist", SIDES, np.array(self._wrist)),
            )
            for root, labels, data in series:
                for k, label in enumerate(labels):
                    rr.send_columns(
                        f"{root}/{label}",
                        indexes=idx,
                        columns=rr.Scalars.columns(scalars=data[:, k]),
                        recording=rec,
                    )
            q = np.array(self._joints)
            for j, name in enumerate(self._names):
                if np.ptp(q[:, j]) > 1e-4:  # the joints that moved
                    rr.send_columns(
                        f"joints/{name}/executed",
                        indexes=idx,
                        columns=rr.Scalars.columns(scalars=q[:, j]),
                        recording=rec,
                    )
            self._log_tree(t)
        rec.flush()
        rec.disconnect()

    def _log_tree(self, t: np.ndarray) -> None:
        rr, rec = self._rr, self.rec
        root = "odom_combined"
        for frame in self.tree.frames():
            if frame == root:
                continue
            ts, trans, quats = [], [], []
            for tk in t:
                try:
                    T = self.tree.lookup_transform(root, frame, float(tk))
                except Exception:  # not published yet at tk, or out of its history
                    continue
                ts.append(tk)
                trans.append(np.array(T.translation))
                quats.append(_rot_to_xyzw(np.array(T.rotation)))
            if ts:
                rr.send_columns(
                    f"tf/{frame}",
                    indexes=[rr.TimeColumn("sim_time", duration=np.array(ts))],
                    columns=rr.Transform3D.columns(translation=trans, quaternion=quats),
                    recording=rec,
                )
                rec.log(f"tf/{frame}", rr.TransformAxes3D(axis_length=0.1), static=True)


def _rot(q_wxyz: Sequence[float]) -> np.ndarray:
    w, x, y, z = q_wxyz
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _rot_to_xyzw(R: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    return Rotation.from_matrix(R).as_quat()  # scipy: x, y, z, w
