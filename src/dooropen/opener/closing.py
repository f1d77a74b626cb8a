"""Close the door behind: once through a push door, go round the leaf's edge, and swing it shut
with the hand on its far face while the base circles the hinge (the thesis' circle method),
until the spring latch snaps into the strike.

After driving through, the leaf stands wide open beside the base, its robot-side face toward
it: pushing that face would open it further. Its far face, toward the hinge-side wall, closes
it. The arm in front (as it came through) draws its hand back `RETRACT` and the base drives
round the leaf's edge (`closing_route`: away from the leaf without turning, on an arc beyond
its reach, in along it) to where the hand, reached out again, is on the far face of a leaf open
by `START_ANGLE`, as far as the wall lets the base stand, at least as far as a door opens.
Reaching out stops where the hand feels the leaf. From there the base follows a circle about
the hinge: the door angle that the hand would touch falls smoothly to `END_ANGLE`, the hand's
heading and position fixed in the base, so the hand sweeps along the far face's arc,
`CONTACT_S` from the hinge: well in from the edge, so nothing of the hand reaches over the
latch-side jamb when the leaf shuts. It meets the real leaf wherever the leaf is (no need to
know its angle) and pushes it shut; the latch's bevel cams the bolt in and it snaps out. The
base stops early if the hand pushes harder than `MAX_PUSH` (the leaf is against its stop),
then backs off.

Everything is in the `doors` frame (on the hinge axis, x through the doorway, upright),
planar: the hinge at the origin, the closed leaf along ±y toward the doorway's centre.
"""

from __future__ import annotations

import logging
import math

import numpy as np
import pinocchio as pin

from dooropen.control import HandForce
from dooropen.kinematics import Configuration
from dooropen.opener.closing_route import AROUND, come_to_rest, follow_route, route_round, timed
from dooropen.opener.config import CheckError, State
from dooropen.opener.context import ODOM, OpenerContext
from dooropen.opener.leaf import CONTACT_MARGIN, CONTACT_SPEED
from dooropen.opener.strategy import Strategy
from dooropen.planning import JointPath, Trajectory, time_parameterize

__all__ = ["END_ANGLE", "START_ANGLE", "close_behind", "sweep_pose", "with_close_behind"]

log = logging.getLogger(__name__)

START_ANGLE = 2.0  # the widest a door opens: the hand starts beyond the leaf [rad]
MIN_START_ANGLE = 1.5  # below this the leaf may be in the way of the start pose [rad]
#: The hand sweeps to this past closed [rad]: 3.6 cm at `CONTACT_S`, more than the door frames'
#: error (perception σ 1 cm / 0.02 rad) so that it meets a leaf that is already shut (a closer
#: swung it while the base went round) and feels it (`MAX_PUSH` stops it on the leaf's stop).
END_ANGLE = -0.06
CONTACT_S = 0.6  # the hand pushes this far from the hinge along the leaf [m]
HALF = 0.335  # half the PR2 base's side [m]
WALL_CLEAR = 0.06  # the base's corners stay this far off the wall's far face [m]
MAX_PUSH = 35.0  # the hand pushing harder than this: the leaf is shut [N]
#: Below this swept angle the leaf may be shut already (the frames' error, a closer) [rad] ...
SHUT_FROM = 0.1
#: ... and the hand comes on at most this fast [m/s]: a leaf stopped by the frame, pushed at
#: full speed (0.25 m/s, the arm nearly straight along the push), pushed back 605 N within
#: one control period.
SHUT_RATE = 0.06
DOOR_RATE = 0.5  # largest rate of the swept door angle [rad/s]
#: On the way beyond the leaf, the base moves this far away from it [m]: a closer swings the
#: leaf back onto the base's side as it comes through, a knob then catches on the torso, and
#: straight ahead the torso pushes it along the leaf (no torque about the hinge: the base
#: stalls). Away from the leaf, the knob comes free and the closer swings the leaf on.
LEAN = 0.1
#: Leaving, the base turns toward the leaf by this [rad] within `TILT_ALONG` [m]: a closer
#: swings the leaf back onto the base's side, its knob ahead of the torso; straight ahead the
#: torso ran into the knob (2 kN, the base stalled), turning away the torso pushed it along.
#: Turned toward it, the base's front corner pushes the leaf open and the knob clears.
TILT = 0.3
TILT_ALONG = 0.05
BACK_OFF = 0.15  # the hand backs off the shut leaf this far [m]
#: On the way round the leaf the hand is drawn back this far along its pointing direction [m]
#: and reaches out again only at the sweep's start: the leaf may stand wider than the start
#: angle (its stop, the frames' error), and a hand at full reach passing its edge caught the
#: fingers on it and was dragged along to the edge, where it ended over the jamb (172 N).
RETRACT = 0.3
#: Reaching out onto the leaf stops when the hand feels more than this [N] (the leaf there).
REACH_STOP = 40.0
#: The reach's last stretch, from this far before its end [m] (the far face of a leaf open by
#: the sweep's start angle) plus `CONTACT_S` times the start angle's shortfall from
#: `START_ANGLE` (the wall in the way: the leaf may stand wider, up to its stop), is timed
#: for the hand at `REACH_SPEED` at most, so that it meets a leaf there as gently as the
#: arm meets it coming forward (`leaf.CONTACT_MARGIN`, `leaf.CONTACT_SPEED`). At the arm's
#: speed a 1.16 m leaf on its 1.90 rad stop, the start 1.88 rad (the wall), was met 2.2 cm
#: before the reach's end at 0.23 m/s: the fingertips struck it with 650 N in one 2 ms
#: physics step, the wrist read 759 N (matrix seed 6007); slowed, the reach stopped on it at
#: 81 N. The matrix' 80 closings behind (episodes 0-9 of the push `fast` cells): 0.44-0.78 s
#: longer (median +0.54 s), none later than 18.8 s after passing.
REACH_MARGIN = CONTACT_MARGIN
REACH_SPEED = CONTACT_SPEED
_EVERY = 10


def sweep_pose(
    theta: float, sigma: float, pusher: np.ndarray, alpha: float, s: float = CONTACT_S
) -> np.ndarray:
    """The base's pose (x, y, yaw) in `doors` that puts the pusher on the far face of a leaf
    open by `theta` [rad], `s` [m] from the hinge.

    Args:
        theta: Door angle [rad].
        sigma: +1 if the doorway's centre is at +y of the hinge, else -1.
        pusher: The pusher point (x, y) in base_footprint [m].
        alpha: Heading of the pusher's push direction in base_footprint [rad].
        s: Distance of the touched point from the hinge along the leaf [m].
    """
    p = s * np.array([math.sin(theta), sigma * math.cos(theta)])
    yaw_push = math.atan2(sigma * math.sin(theta), -math.cos(theta))  # along -(far normal)
    yaw = yaw_push - alpha
    c, sn = math.cos(yaw), math.sin(yaw)
    b = p - np.array([c * pusher[0] - sn * pusher[1], sn * pusher[0] + c * pusher[1]])
    return np.array([b[0], b[1], yaw])


def _corners_x(pose: np.ndarray) -> float:
    """Smallest x of the base's corners at `pose` (doors)."""
    ext = HALF * (abs(math.cos(pose[2])) + abs(math.sin(pose[2])))
    return float(pose[0] - ext)


def _pusher(ctx: OpenerContext) -> tuple[np.ndarray, float]:
    """The pusher (the working hand's fingertips, (x, y) in base_footprint [m]) and the
    heading of its push direction in base_footprint [rad], from the measured joints."""
    T = Configuration(ctx.robot, ctx.q_full()).T_base_frame(ctx.tool)
    x_dir = np.asarray(T.rotation[:, 0])
    return (T.translation + 0.03 * x_dir)[:2], math.atan2(x_dir[1], x_dir[0])


def _draw_back(ctx: OpenerContext) -> JointPath | None:
    """Start drawing the hand back `RETRACT` along its pointing direction (the arm's servos
    follow while the base drives); the path, to reach out again, or None if IK found none."""
    T = Configuration(ctx.robot, ctx.q_full()).T_base_frame(ctx.tool)
    goal = pin.SE3(T.rotation, T.translation - RETRACT * np.asarray(T.rotation[:, 0]))
    line = ctx.planner().cartesian_line(ctx.q_full(), goal, check_collisions=False)
    if line.fraction < 0.5:
        log.debug("closing behind: the hand cannot draw back (%s)", line.reason)
        return None
    cfg = ctx.config
    traj = time_parameterize(line.path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
    ctx.backend.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
    return line.path


def _reach_timing(ctx: OpenerContext, path: JointPath, slow_for: float) -> Trajectory:
    """Time the reach `path` at the configuration's arm speed, the hand (its tool frame: the
    reach is a straight line without turning, so all of the hand moves alike) capped at
    `REACH_SPEED` on the segments that start within `slow_for` [m] of the path's end."""
    cfg = ctx.config
    rows = np.asarray(path.positions)
    q = ctx.q_full()
    pts = np.array(
        [
            ctx.configuration(ctx.robot.with_group(q, ctx.group, row))
            .T_base_frame(ctx.tool)
            .translation
            for row in rows
        ]
    )
    moved = np.linalg.norm(np.diff(pts, axis=0), axis=1)  # [m] per segment
    length = np.maximum(np.linalg.norm(np.diff(rows, axis=0), axis=1), 1e-12)  # [rad]
    left = np.linalg.norm(pts[:-1] - pts[-1], axis=1)
    cap = np.full(len(rows) - 1, np.inf)
    near = (left < slow_for) & (moved > 1e-9)
    cap[near] = REACH_SPEED * length[near] / moved[near]
    return time_parameterize(
        path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc, seg_speed=cap
    )


def _reach_out(
    ctx: OpenerContext, back: JointPath, hand: HandForce, deadline: float, theta0: float
) -> float:
    """Reach the hand out again along `back` reversed (the last stretch slowed: `REACH_MARGIN`
    for a leaf opened `theta0` [rad]), stopping where it feels the leaf (`REACH_STOP`); the
    largest force felt [N]."""
    b, cfg = ctx.backend, ctx.config
    path = JointPath(back.names, back.positions[::-1].copy())
    slow_for = REACH_MARGIN + CONTACT_S * max(START_ANGLE - theta0, 0.0)
    traj = _reach_timing(ctx, path, slow_for)
    b.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
    end = b.time + traj.duration + cfg.settle
    felt = 0.0
    while b.time < min(end, deadline):
        b.step(_EVERY)
        felt = max(felt, float(np.linalg.norm(hand.force())))
        if felt > REACH_STOP:
            q = b.joint_state().positions(list(traj.names))
            b.set_joint_trajectory(list(traj.names), [0.0], q[None, :])
            log.info("closing behind: the hand met the leaf reaching out (%.0f N)", felt)
            break
    return felt


def close_behind(ctx: OpenerContext, deadline: float) -> str:
    """Go round the leaf, sweep its far face shut with the hand, back off."""
    b = ctx.backend
    d = ctx.description
    sigma = 1.0 if ctx.doorway_centre_y() > 0 else -1.0
    # The pusher at full reach (the arm held in front, as it came through).
    pusher, alpha = _pusher(ctx)
    theta0 = START_ANGLE
    while _corners_x(sweep_pose(theta0, sigma, pusher, alpha)) < WALL_CLEAR:
        theta0 -= 0.02
        if theta0 < MIN_START_ANGLE:
            raise CheckError("closing behind: no room between the wall and the leaf")
    start = sweep_pose(theta0, sigma, pusher, alpha)
    log.debug("closing behind: the sweep starts at %.2f rad", theta0)
    hand = HandForce(b, ctx.robot, ctx.side)
    hand.zero()  # touching nothing: the arm is in front, the leaf (if at all) on the base
    back = _draw_back(ctx)
    # Round the leaf's edge (`closing_route`): away from the leaf without turning, round its
    # widest reach, onto the circle's start along the leaf at its widest (`theta0`), so the
    # hand stays beyond its far face; omnidirectional, so the arm never swings round near the
    # leaf or the wall; then settle on the start.
    here = ctx.T_base("doors").inverse()
    yaw_here = math.atan2(here.rotation[1, 0], here.rotation[0, 0])
    leave = np.array([d.width + AROUND, ctx.doorway_centre_y() + sigma * LEAN])
    pts, turn_from, turn_to = route_round(
        here.translation[:2], leave, start[:2], theta0, sigma, d.width + AROUND
    )
    # Turned toward the leaf at once (`TILT`), the base's front corner pushes a leaf that a
    # closer swung back onto it open, so that its knob clears the torso; turned to the sweep's
    # heading on the arc.
    tilt = yaw_here - sigma * TILT
    headings = [(0.0, yaw_here), (TILT_ALONG, tilt), (turn_from, tilt), (turn_to, float(start[2]))]
    follow_route(ctx, pts, headings, deadline)
    log.debug("closing behind: round at %.2f s", b.time)
    res = ctx.driver.go_to_pose(
        float(start[0]),
        float(start[1]),
        float(start[2]),
        frame="doors",
        deadline=deadline - b.time,
        omni=True,
    )
    if not res.reached:
        raise CheckError(f"closing behind: did not get round the leaf ({res.reason})")
    log.debug("closing behind: at the sweep's start at %.2f s", b.time)
    if back is not None:
        _reach_out(ctx, back, hand, deadline, theta0)
    # The sweep from where the hand is (short of full reach if it met the leaf reaching out:
    # the circle whose start is nearest the base's pose): the door angle the hand would touch
    # falls from theta0 to END_ANGLE.
    pusher, alpha = _pusher(ctx)
    here = ctx.T_base("doors").inverse()
    grid = np.arange(theta0 - 0.2, theta0 + 1.0, 0.005)
    gaps = [
        np.hypot(*(sweep_pose(t, sigma, pusher, alpha)[:2] - here.translation[:2])) for t in grid
    ]
    theta0 = float(grid[int(np.argmin(gaps))])
    follower = ctx.driver.path_follower()
    radius = float(np.hypot(start[0], start[1]))
    rate = min(DOOR_RATE, 0.9 * ctx.config.drive.max_lin / max(radius, 0.3))
    acc = 0.9 * ctx.config.drive.max_lin_acc / max(radius, 0.3)
    ctx.publish_odometry()
    T_od = ctx.tree.lookup_transform(ODOM, "doors")  # the doors poses into odometry
    # The swept angle: as fast as the base may, slowing to `SHUT_RATE` by `SHUT_FROM` (the leaf
    # may be met shut from there on: the frames' error), so that the leaf meeting its stop
    # (or the hand a shut leaf) pushes back gently enough to be felt before it pushes hard.
    span = theta0 - END_ANGLE
    grid = np.linspace(0.0, span, max(2, math.ceil(span / 0.002) + 1))
    w_max = np.where(theta0 - grid > SHUT_FROM, rate, min(rate, SHUT_RATE / CONTACT_S))
    times, rates = timed(grid, w_max, acc)
    dur = float(times[-1])
    t0 = b.time
    pushed = 0.0
    while True:
        t = b.time - t0
        a, w = float(np.interp(t, times, grid)), float(np.interp(t, times, rates))
        th = theta0 - a
        pose = sweep_pose(th, sigma, pusher, alpha)
        nxt = sweep_pose(th - 1e-3, sigma, pusher, alpha)
        vel = (nxt - pose) / 1e-3 * w
        p_odom = T_od.act(np.array([pose[0], pose[1], 0.0]))
        v_odom = T_od.rotation @ np.array([vel[0], vel[1], 0.0])
        yaw_od = math.atan2(T_od.rotation[1, 0], T_od.rotation[0, 0])
        follower.step_toward(
            float(p_odom[0]), float(p_odom[1]), pose[2] + yaw_od, v_odom[0], v_odom[1], vel[2]
        )
        b.step(_EVERY)
        f = float(np.linalg.norm(hand.force()))
        pushed = max(pushed, f)
        if f > MAX_PUSH and th < 0.3:
            log.info("closing behind: the leaf is shut (%.0f N at %.2f rad)", f, th)
            break
        if t > dur + 0.3:
            break
        if b.time >= deadline:
            raise CheckError(f"closing behind: deadline at {th:.2f} rad of the sweep")
    come_to_rest(b, follower, _EVERY)
    log.debug("closing behind: swept at %.2f s", b.time)
    if pushed < 3.0:
        raise CheckError("closing behind: the hand never met the leaf")
    # Back off from the leaf and into the doorway's corridor (where the protocol wants the base
    # once through) in one omnidirectional move: the hand leaves the leaf at once.
    here = ctx.T_base("doors").inverse()
    yaw = math.atan2(here.rotation[1, 0], here.rotation[0, 0])
    heading = yaw + alpha  # the push direction in doors
    back = here.translation[:2] - BACK_OFF * np.array([math.cos(heading), math.sin(heading)])
    c = ctx.doorway_centre_y()
    lane = 0.7 * ctx.config.through_corridor * d.width / 2  # well inside the corridor
    goal = np.array(
        [max(float(back[0]), ctx.config.drive_past), min(max(float(back[1]), c - lane), c + lane)]
    )
    route = np.stack([here.translation[:2], goal])
    follow_route(ctx, route, [(0.0, yaw)], deadline, "backing off the leaf")
    log.info("closed behind: the hand pushed at most %.0f N", pushed)
    return "done"


def with_close_behind(strategy: Strategy) -> Strategy:
    """`strategy` followed by closing the door behind (`CLOSING_BEHIND` after its last state)."""
    last = strategy.sequence[-1]
    return Strategy(
        name=f"{strategy.name}+close",
        sequence=(*strategy.sequence, State.CLOSING_BEHIND),
        table=(*strategy.table, ("done", last, State.CLOSING_BEHIND)),
        steps={**strategy.steps, State.CLOSING_BEHIND: close_behind},
        summary=strategy.summary + "; then close the door behind",
    )
