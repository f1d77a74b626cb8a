"""When the base may set off into a pull door's gap while the edge arm still folds.

After the take-over (`spring.hand_over_edge`) the edge arm lets go of the leaf and folds
while the hinge-side hand holds the edge. The base then slides onto the doorway's centre line
and into the gap (`gap.land_leaf`), the hand on the edge carried along (the leaf stays where
it is in the room, so it and the hand move relative to the base). The base used to wait until
the rest of the fold kept the folding arm on its own side of the base (`spring.own_side_after`:
0.9-1.2 s standing on the coverage matrix's pull doors).

Here the base sets off at the earliest time for which every later sample of the fold is
clear, by `CLEARANCE`, of the leaf and its lever where the move has carried them relative to
the base at that sample's time (and `LAG` earlier), of the wall and frame likewise, and of the
hand-holding arm where a dry run of the move's own servo (`carry.carry_leaf`'s
`PostureServo`, on the kinematic model: nothing moves) puts it then, and the folded arm
likewise for the rest of the move. Never later than the own-side wait: that stays the bound
(the dry run's elbow came within 1.8 cm of the real arm's: the rest of a 7-joint arm's
posture is the servo's null space; wrist and tool where the hand holds the leaf).

The clearance asked of a sample grows with how far the move has carried the world by then
(`clearance_at`: the planner's own 1 cm where the base has not moved, the fold running as
planned, up to `CLEARANCE`): the whole 3 cm from the first millimetre of the move kept the
base standing 0.2-0.6 s longer while the edge hand's first fold samples passed 1-3 cm from
the leaf where it stands.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pinocchio as pin

from dooropen.collision.checker import GroupChecker
from dooropen.collision.door_scene import carried
from dooropen.collision.obstacles import Obstacle
from dooropen.opener.carry import profile, rotation_about
from dooropen.opener.context import OpenerContext
from dooropen.opener.posture import PostureServo
from dooropen.opener.swing import DryArm, track_at
from dooropen.planning import Trajectory

__all__ = [
    "CLEARANCE",
    "EDGE_LET_GO",
    "FoldUnderway",
    "GapMove",
    "clearance_at",
    "earliest_start",
]

log = logging.getLogger(__name__)

#: The folding arm keeps this far from the leaf, its lever, the wall and frame and the other
#: arm as predicted [m] (`takeover.AHEAD_CLEARANCE`: the base tracks its reference to ~2 mm,
#: the hand's compliance moves it by a few mm).
CLEARANCE = 0.03
#: The base may set off up to this much later than planned [s] (`carry.carry_leaf` waits
#: 0.06 s for its servo before the move starts): each sample is also checked this much
#: earlier in the move.
LAG = 0.1
#: Later starts are tried in these steps [s] ...
START_STEP = 0.02
#: ... and the fold is checked at samples this far apart [s].
SAMPLE_DT = 0.05
#: The folded arm is checked against every this many ticks of the rest of the move.
TRACK_STEP = 5
#: The edge hand, let go of the leaf after the take-over, slides this far off the edge along
#: its fingers before it folds [m] (`spring.hand_over_edge`, `swing.release_edge`): 0.1 m
#: left the fold's first ~0.5 s within `CLEARANCE` of the leaf, the base standing for it;
#: 0.18 m ended the hand within the planner's clearance of the other arm on the default pull
#: door (`spring.FREE_MOVE` first: 0.44 s).
EDGE_LET_GO = 0.14
#: The fold was planned this far clear of the world as it stands (the planner's own
#: clearance, half `ArmPlanner`'s 0.02 m resolution) [m]: a sample of it passed before the
#: base has moved needs no more (the fold runs as planned with the base standing) ...
PLAN_CLEARANCE = 0.01
#: ... and the clearance asked of a sample grows from there by as much as the move has
#: carried the world relative to the base by then, in steps of this [m], up to `CLEARANCE`.
CLEAR_STEP = 0.005


@dataclass(frozen=True)
class FoldUnderway:
    """An arm folding while the base is about to move.

    Attributes:
        traj: Its trajectory. sent: When it was sent [s, sim].
        latest: Trajectory time [s] from which the rest keeps the arm on its own side of the
            base (the base may set off then in any case).
    """

    traj: Trajectory
    sent: float
    latest: float


@dataclass(frozen=True)
class GapMove:
    """The base's move with the hand on the leaf's edge, as `carry.carry_leaf` runs it.

    Attributes:
        path: The base's positions (n, 2) along it, in the base frame at its start [m].
        hinge: A point and the direction of the hinge axis in that frame.
        sweep: Angle the hand turns the leaf on the way [rad].
        duration: Duration [s]. ramp: The profile's ramp share (`carry.profile`).
    """

    path: np.ndarray
    hinge: tuple[np.ndarray, np.ndarray]
    sweep: float
    duration: float
    ramp: float

    @cached_property
    def _cum(self) -> np.ndarray:
        """The path's length from its start at each position [m]."""
        seg = np.linalg.norm(np.diff(self.path, axis=0), axis=1)
        return np.concatenate([[0.0], np.cumsum(seg)])

    def base_at(self, u: float) -> np.ndarray:
        """The base's position (x, y) at share `u` of the move (by path length) [m]."""
        cum = self._cum
        d = min(max(u, 0.0), 1.0) * float(cum[-1])
        return np.array([np.interp(d, cum, self.path[:, 0]), np.interp(d, cum, self.path[:, 1])])

    def T_rel(self, u: float, leaf: bool) -> pin.SE3:
        """Base frame at the start -> base frame at share `u` (the leaf turned, if `leaf`)."""
        xy = self.base_at(u)
        shift = pin.SE3(np.eye(3), np.array([-xy[0], -xy[1], 0.0]))
        return shift * rotation_about(*self.hinge, u * self.sweep) if leaf else shift


def clearance_at(move: GapMove, u: float) -> float:
    """The clearance [m] asked of a fold sample against the world carried to share `u` of
    `move`: `PLAN_CLEARANCE`, plus how far the move has carried any of it relative to the
    base by then (the base's way, and the leaf's turn at the hinge's distance from the base:
    the leaf's parts beside the base and the hand on it are no further out), rounded up to
    `CLEAR_STEP`, at most `CLEARANCE`.

    What `CLEARANCE` guards against (the base's tracking error, the hand's compliance, the
    dry run's elbow off the real one's) comes with the move: a base that has moved a few
    millimetres is off its prediction by no more than that. Asking the whole 3 cm from the
    first millimetre kept the base standing 0.2-0.6 s after the take-over while the edge
    hand's first fold samples passed 1-3 cm from the leaf where it stands (planned so).
    """
    way = float(np.linalg.norm(move.base_at(u) - move.base_at(0.0)))
    moved = way + abs(u * move.sweep) * float(np.linalg.norm(move.hinge[0][:2]))
    c = CLEAR_STEP * math.ceil((PLAN_CLEARANCE + moved) / CLEAR_STEP - 1e-9)
    return min(CLEARANCE, c)


def hand_track(ctx: OpenerContext, move: GapMove, side: str) -> list[tuple[float, np.ndarray]]:
    """The hand-holding arm `side`'s joints at (move time [s], joints) over the move: a dry
    run of `carry.carry_leaf`'s servo on the kinematic model from the arm as it is, one
    command per control period as there, its goal the hand's pose carried with the leaf,
    seen from the base where the move has it."""
    js = ctx.backend.joint_state()
    dry = DryArm(js.names, js.position)
    servo = PostureServo(dry, ctx.robot, side)  # type: ignore[arg-type]
    servo.sync()
    T_bh0 = servo.measured_pose()
    group = f"{side}_arm"
    idx = [js.names.index(n) for n in ctx.robot.groups[group]]
    track = [(0.0, dry.position[idx].copy())]
    ticks = max(1, round(move.duration / ctx.config.drive.control_period))
    for i in range(1, ticks + 1):
        t = move.duration * i / ticks
        u = profile(t / move.duration, move.ramp)
        servo.command(move.T_rel(u, True) * T_bh0)
        track.append((t, dry.position[idx].copy()))
    return track


def earliest_start(
    ctx: OpenerContext, fold: FoldUnderway, move: GapMove, fold_side: str, hold_side: str
) -> float:
    """The fold's trajectory time [s] at which the base may set off on `move` (at most
    `fold.latest`; see the module docstring), arm `fold_side` folding, arm `hold_side` on the
    leaf's edge. The planning world is restored."""
    world = ctx.world
    ctx.refresh_world()
    nominal = world.obstacles
    traj = fold.traj
    fold_group, hold_group = f"{fold_side}_arm", f"{hold_side}_arm"
    cols = [list(traj.names).index(n) for n in ctx.robot.groups[fold_group]]
    k_all = np.unique(np.searchsorted(traj.times, np.arange(0.0, float(traj.duration), SAMPLE_DT)))
    k_all = np.append(k_all, len(traj.times) - 1)
    track = hand_track(ctx, move, hold_side)
    q0 = ctx.q_full()

    def world_at(u: float) -> list[Obstacle]:
        return carried(nominal, move.T_rel(u, True), move.T_rel(u, False))

    def clear(start: float) -> bool:
        for i in k_all:
            tau = float(traj.times[i])
            if tau < start:
                continue
            for t in {
                min(tau - start, move.duration),
                max(0.0, min(tau - start - LAG, move.duration)),
            }:
                u = profile(t / move.duration, move.ramp)
                world.set_obstacles(world_at(u))
                ck = checker_at(u)
                ck.set_fixed(ctx.robot.with_group(q0, hold_group, track_at(track, t)))
                if not ck.is_valid(traj.positions[i, cols]):
                    return False
        # The folded arm where it ends, for the rest of the move.
        rest = [t for t, _ in track[::TRACK_STEP] if t > float(traj.duration) - start]
        for t in [*rest, move.duration]:
            world.set_obstacles(world_at(profile(t / move.duration, move.ramp)))
            checker.set_fixed(ctx.robot.with_group(q0, hold_group, track_at(track, t)))
            if not checker.is_valid(traj.positions[-1, cols]):
                return False
        return True

    now = max(0.0, ctx.backend.time - fold.sent)
    checker = world.group_checker(fold_group, CLEARANCE)

    def checker_at(u: float) -> GroupChecker:
        return world.group_checker(fold_group, clearance_at(move, u))

    try:
        start = now
        while start < fold.latest:
            if clear(start):
                break
            start += START_STEP
        start = min(start, fold.latest)
    finally:
        world.set_obstacles(nominal)
    log.info(
        "into the gap: the base sets off %.2f s into the fold (the own-side wait %.2f s)",
        start,
        fold.latest,
    )
    return start
