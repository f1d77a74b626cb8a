"""Fast validity checks of one joint group against the world (what the planner calls).

The pairs are checked by ``pin.computeCollisions`` through a naive broadphase (axis-aligned
boxes first, coal's GJK only on overlapping candidates), on pre-pruned pair lists. A
:class:`GroupChecker` checks only the pairs that a joint group moves (its links and the links
they carry, against the environment and the rest of the robot): about 20 µs per check for an
arm in the door scene (``benchmarks/planning.py``), the naive broadphase's 1800 box tests of
61 objects (28 robot boxes, 25 shrunk copies, 8 obstacles) being most of it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import pinocchio as pin

from dooropen.collision.allowed import AllowedCollisions
from dooropen.collision.errors import CollisionError
from dooropen.collision.geometry import CompiledGeometry
from dooropen.exceptions import InvalidSpecError
from dooropen.kinematics import BASE_JOINTS, RobotModel

__all__ = ["CheckedWorld", "GroupChecker"]

_LEVER_CACHE: dict[tuple[str, str, int], dict[Any, np.ndarray]] = {}
_LEVER_SAFETY = 1.05  # margin on the sampled lever arms


def _joint_axis(shortname: str) -> np.ndarray:
    """The local axis of a one-dof revolute or prismatic Pinocchio joint."""
    for letter, axis in (("X", (1.0, 0.0, 0.0)), ("Y", (0.0, 1.0, 0.0)), ("Z", (0.0, 0.0, 1.0))):
        if shortname.endswith(letter):
            return np.array(axis)
    raise CollisionError(f"joint type {shortname} has no single axis")


#: Data of this many geometries a checker left is kept for when the world returns to one.
_KEPT_STATES = 4


@dataclass
class _State:
    """A checker's data of one compiled geometry (kept while the world uses another)."""

    compiled: CompiledGeometry
    gd: pin.GeometryData
    relevant: np.ndarray
    index: dict[tuple[str, str], list[int]]
    active: np.ndarray | None
    manager: Any
    allow_version: int


class CheckedWorld(Protocol):
    """What a checker reads of its world (:class:`~dooropen.collision.world.CollisionWorld`)."""

    @property
    def robot(self) -> RobotModel:
        """The kinematic model."""
        ...

    @property
    def compiled(self) -> CompiledGeometry:
        """The geometry model and its pairs; another object after every change of shapes (one
        the world had before may come back: a checker keeps the data of a few)."""
        ...

    @property
    def allowed_collisions(self) -> AllowedCollisions:
        """The allowed pairs, with the version that counts their changes."""
        ...


class GroupChecker:
    """Fast validity checks of one joint group, the rest of the robot held fixed.

    Made by :meth:`CollisionWorld.group_checker`. It checks the pairs with at least one box
    moved by the group's joints (its links and the links they carry), minus the allowed pairs;
    it follows the world's changes (obstacles, allowances) by itself.

    Args:
        world: The world.
        group: Joint group, or None for the whole robot (every pair; values are then full
            joint-space vectors, the base values of a planar model ignored).
        clearance: Extra security margin [m] of every checked pair.
    """

    def __init__(self, world: CheckedWorld, group: str | None, clearance: float = 0.0) -> None:
        self.world = world
        self._acm = world.allowed_collisions  # the list the checks follow (one object per world)
        self.group = group
        self.clearance = float(clearance)
        robot = world.robot
        model = robot.model
        self._model = model
        self._data = model.createData()
        self.idx = robot.group_indices(group)
        self.joint_names = tuple(robot.joint_names[i] for i in self.idx)
        # Where each group value goes in Pinocchio's q (angles as cos, sin).
        direct_q, direct_v, angle_q, angle_v = [], [], [], []
        joint_ids = set()
        for k, name in enumerate(self.joint_names):
            if name in BASE_JOINTS:  # the world is in base_footprint: the base never moves
                if group is None:
                    continue  # the whole robot: base values are ignored (zeroed)
                raise CollisionError("the base joints are not checked; plan for another group")
            jid = model.getJointId(name)
            joint_ids.add(jid)
            joint = model.joints[jid]
            if joint.nq == 2:
                angle_q.append(joint.idx_q)
                angle_v.append(k)
            else:
                direct_q.append(joint.idx_q)
                direct_v.append(k)
        self._direct = tuple(zip(direct_q, direct_v, strict=True))
        self._angles = tuple(zip(angle_q, angle_v, strict=True))
        geoms = world.compiled.robot_geometries()
        self._moving = np.array([self._moves(g.parentJoint, joint_ids) for g in geoms], bool)
        self._base_idx = np.array(
            [robot.joint_index(j) for j in BASE_JOINTS] if robot.base == "planar" else [], int
        )
        self._q = pin.neutral(model)
        self._joint_ids = [model.getJointId(n) for n in self.joint_names]
        self._lever_arms: np.ndarray | None = None
        self._compiled: CompiledGeometry | None = None
        self._allow_version = -1
        self._active: np.ndarray | None = None
        self._gd: Any = None  # (pin.GeometryData)
        self._relevant = np.zeros(0, bool)
        self._pair_index: dict[tuple[str, str], list[int]] = {}
        self._manager: Any = None
        self._states: dict[int, _State] = {}  # of the geometries left, by id (they are held)
        self._sync()

    def lever_arms(self, n_samples: int = 200) -> np.ndarray:
        """Return each group joint's lever arm [m] (cached; deterministic samples).

        The lever arm of a joint is the largest distance from its axis of a corner of the
        robot boxes it carries, over ``n_samples`` uniform random values of the group (the
        other joints at the reference): a joint step of s [rad] moves no box point more than
        about lever * s. The sampled maximum is raised by 5 %.
        """
        if self._lever_arms is not None:
            return self._lever_arms
        if self.group is None:
            raise CollisionError("lever arms are defined for a joint group only")
        robot, model = self.world.robot, self._model
        compiled = self.world.compiled
        box_geoms = compiled.robot_geometries()[: compiled.n_boxes]
        key = (self.group, tuple(g.name for g in box_geoms))
        # Models built alike share their lever arms (a sweep builds one per episode).
        cache = _LEVER_CACHE.setdefault((robot.urdf_path, robot.base, robot.model.nq), {})
        if key in cache:
            self._lever_arms = cache[key]
            return cache[key]
        data = model.createData()
        rng = np.random.default_rng(0)
        signs = np.array(list(itertools.product((-1.0, 1.0), repeat=3)))
        boxes = [g for k, g in enumerate(box_geoms) if self._moving[k]]
        local = [signs * np.asarray(g.geometry.halfSide) for g in boxes]
        axes = [_joint_axis(model.joints[j].shortname()) for j in self._joint_ids]
        carried = [
            np.array([self._carries(jid, g.parentJoint) for g in boxes]).repeat(8)
            for jid in self._joint_ids
        ]
        lever = np.zeros(len(self._joint_ids))
        ref = robot.reference_joints()
        for _ in range(n_samples):
            values = robot.random_configuration(self.group, rng)
            pin.forwardKinematics(
                model, data, robot.to_pin(robot.with_group(ref, self.group, values))
            )
            corners = []
            for g, c in zip(boxes, local, strict=True):
                T = data.oMi[g.parentJoint] * g.placement
                corners.append(T.translation + c @ T.rotation.T)
            pts = np.vstack(corners)
            for k, jid in enumerate(self._joint_ids):
                oMj = data.oMi[jid]
                axis = oMj.rotation @ axes[k]
                d = pts[carried[k]] - oMj.translation
                perp = d - np.outer(d @ axis, axis)
                lever[k] = max(lever[k], float(np.sqrt((perp * perp).sum(axis=1).max())))
        lever *= _LEVER_SAFETY
        cache[key] = lever
        self._lever_arms = lever
        lever.setflags(write=False)
        return lever

    def _carries(self, joint_id: int, geom_joint: int) -> bool:
        while geom_joint > 0:
            if geom_joint == joint_id:
                return True
            geom_joint = self._model.parents[geom_joint]
        return False

    def _moves(self, joint_id: int, group_joints: set[int]) -> bool:
        if self.group is None:
            return True
        while joint_id > 0:
            if joint_id in group_joints:
                return True
            joint_id = self._model.parents[joint_id]
        return False

    def _sync(self) -> None:
        """Follow the world: its data and broadphase after geometry or allowance changes (a
        geometry seen before, as the world keeps a few, gets its data back)."""
        compiled = self.world.compiled
        if self._compiled is not compiled:
            if self._compiled is not None:
                self._states[id(self._compiled)] = _State(
                    self._compiled,
                    self._gd,
                    self._relevant,
                    self._pair_index,
                    self._active,
                    self._manager,
                    self._allow_version,
                )
            state = self._states.pop(id(compiled), None)
            if state is not None and state.compiled is compiled:
                self._gd, self._relevant, self._pair_index = state.gd, state.relevant, state.index
                self._active, self._manager = state.active, state.manager
                self._allow_version = state.allow_version
            else:
                self._fresh(compiled)
            self._compiled = compiled
            while len(self._states) > _KEPT_STATES:  # the oldest first (dicts keep order)
                del self._states[next(iter(self._states))]
        if self._allow_version != self._acm.version:
            active = self._relevant.copy()
            index = self._pair_index
            for pair in self._acm:
                for k in index.get(pair, ()):
                    active[k] = False
            gd = self._gd
            if self._active is None:
                for k, a in enumerate(active.tolist()):
                    if a:
                        gd.activateCollisionPair(k)
                    else:
                        gd.deactivateCollisionPair(k)
            else:
                for k in np.flatnonzero(active != self._active).tolist():
                    if active[k]:
                        gd.activateCollisionPair(k)
                    else:
                        gd.deactivateCollisionPair(k)
            self._active = active
            self._manager = pin.BroadPhaseManager_NaiveCollisionManager(
                self._model, compiled.model, gd
            )
            self._allow_version = self._acm.version

    def _fresh(self, compiled: CompiledGeometry) -> None:
        """New data of a geometry: its pairs' margins, the pairs the group moves."""
        self._gd = compiled.model.createData()
        pg = compiled.pair_geoms
        moving = np.append(self._moving, np.zeros(compiled.n_obstacles, bool))
        self._relevant = moving[pg[:, 0]] | moving[pg[:, 1]] if len(pg) else np.zeros(0, bool)
        for k, margin in enumerate(compiled.pair_margins):
            self._gd.collisionRequests[k].security_margin = float(margin) + self.clearance
        index: dict[tuple[str, str], list[int]] = {}
        for k, pair in enumerate(compiled.pair_names):
            index.setdefault(pair, []).append(k)
        self._pair_index = index
        self._active = None  # (every pair of new data is active: each is set once)
        self._allow_version = -1

    @property
    def n_pairs(self) -> int:
        """Number of pairs this checker tests."""
        self._sync()
        assert self._active is not None
        return int(self._active.sum())

    def _full(self, q_joint: np.ndarray) -> np.ndarray:
        x = np.array(q_joint, dtype=float)
        if x.shape != (self.world.robot.nv,):
            raise InvalidSpecError([f"joint-space vector must have shape ({self.world.robot.nv},)"])
        x[self._base_idx] = 0.0
        return self.world.robot.to_pin(x)

    def set_fixed(self, q_joint: np.ndarray) -> None:
        """Set the values of the joints outside the group from a full joint-space vector."""
        self._q = self._full(q_joint)

    def _fill(self, values: Sequence[float] | np.ndarray) -> np.ndarray:
        if self.group is None:
            return self._full(np.asarray(values, dtype=float))
        q = self._q
        for iq, iv in self._direct:
            q[iq] = values[iv]
        for iq, iv in self._angles:
            a = float(values[iv])
            q[iq] = math.cos(a)
            q[iq + 1] = math.sin(a)
        return q

    def is_valid(self, values: Sequence[float] | np.ndarray) -> bool:
        """Return whether the group's values (a full vector for the whole robot) are free.

        Args:
            values: The group's joint values [rad] / [m] in group order (a sequence or array).
        """
        if self._allow_version != self._acm.version or self._compiled is not self.world.compiled:
            self._sync()
        q = self._fill(values)
        return not pin.computeCollisions(self._model, self._data, self._manager, q, True)

    def valid_rows(self, rows: np.ndarray) -> np.ndarray:
        """Return whether each row of a (k, n) array of the group's values is free (as
        :meth:`is_valid` of each, in one call: the configurations filled at once)."""
        rows = np.asarray(rows, dtype=float)
        if self.group is None:
            return np.array([self.is_valid(row) for row in rows], bool)
        if self._allow_version != self._acm.version or self._compiled is not self.world.compiled:
            self._sync()
        qs = np.repeat(self._q[None, :], len(rows), axis=0)
        if self._direct:
            iq, iv = (list(c) for c in zip(*self._direct, strict=True))
            qs[:, iq] = rows[:, iv]
        for iq_, iv_ in self._angles:  # (math's cos and sin, as `_fill`: the same bits)
            a = rows[:, iv_].tolist()
            qs[:, iq_] = list(map(math.cos, a))
            qs[:, iq_ + 1] = list(map(math.sin, a))
        model, data, manager = self._model, self._data, self._manager
        hit = pin.computeCollisions
        return np.array([not hit(model, data, manager, q, True) for q in qs], bool)

    def first_invalid(self, rows: np.ndarray, order: Sequence[int] | np.ndarray) -> int:
        """Return the first row (in ``order``) of a (k, n) array that collides, or -1."""
        for k in order:
            if not self.is_valid(rows[k]):
                return int(k)
        return -1

    def collisions(self, values: np.ndarray) -> list[tuple[str, str]]:
        """Return the colliding pairs at the group's values (every active pair is tested)."""
        self._sync()
        q = self._fill(values)
        compiled = self.world.compiled
        pin.computeCollisions(self._model, self._data, compiled.model, self._gd, q, False)
        names = compiled.pair_names
        assert self._active is not None
        return [
            names[k]
            for k, res in enumerate(self._gd.collisionResults)
            if self._active[k] and res.isCollision()
        ]
