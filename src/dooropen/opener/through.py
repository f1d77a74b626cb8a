"""Shared steps after the door is open: the arm to the front, and driving through.

Driving through ends well when the base is past the doorway by the required distance inside
the corridor (what the protocol needs), not when it reaches an exact point: the base aims at
`drive_past` and may stop short of it on the swinging leaf.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from dooropen.backend.base import Backend
from dooropen.opener.config import CheckError, OpenerConfig
from dooropen.opener.context import OpenerContext
from dooropen.planning import time_parameterize

__all__ = ["arm_blocked", "arm_forward", "drive_through", "through_problem"]

#: An arm joint pushing at this share of its effort limit ...
BLOCKED_EFFORT = 0.9
#: ... while this far behind the trajectory sent to it [rad] is held by something: nominal
#: moves to the front lag at most 0.12 rad (fast profile, the wrist rolls) without pushing hard.
BLOCKED_LAG = 0.15
#: The joints watched: shoulder and elbow, 30 N·m motors that the freely swinging leaf cannot
#: hold (the wrist's 10 N·m ones saturate on it when the base pushes the leaf by the hand).
WATCHED = ("shoulder_pan_joint", "shoulder_lift_joint", "upper_arm_roll_joint", "elbow_flex_joint")
#: Physics steps between two looks at the arm while the base drives through.
WATCH_STEPS = 10


def arm_forward(ctx: OpenerContext, deadline: float) -> str:
    """Arm straight in front (a joint goal within the base's width); the base starts driving
    once `drive_overlap` of the move is done (the next state drives while the arm moves)."""
    # A joint goal that keeps the whole arm inside the base's width, the hand about 0.85 m
    # in front at 0.9 m: it pushes the leaf as the base drives (an IK pose goal let the
    # elbow stick out sideways into the jamb).
    s = 1.0 if ctx.side == "left" else -1.0
    goal = np.array([-0.05 * s, 0.25, 0.0, -0.5, 0.0, -0.5, 0.0])
    ctx.refresh_world()
    with ctx.world.allowed(ctx.arm_links(), ["door_leaf", "door_lever"]):
        path = ctx.planner().plan_to_joints(ctx.q_full(), goal)
    cfg = ctx.config
    traj = time_parameterize(path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
    # The arm's servos follow the trajectory while the driver steps the simulation.
    ctx.backend.set_joint_trajectory(list(traj.names), traj.times.tolist(), traj.positions)
    t0 = ctx.backend.time
    lead = t0 + (1.0 - cfg.drive_overlap) * traj.duration
    blocked = arm_blocked(ctx, traj.names, traj.times, traj.positions, t0)
    while ctx.backend.time < min(lead, deadline):
        ctx.backend.step(WATCH_STEPS)
        if (problem := blocked(ctx.backend)) is not None:
            _hold(ctx.backend, traj.names)
            raise CheckError(f"the arm is blocked coming forward ({problem})")
    ctx.arm_goal = (traj.names, traj.positions[-1])
    ctx.arm_watch = blocked
    return "done"


def arm_blocked(
    ctx: OpenerContext,
    names: Sequence[str],
    times: np.ndarray,
    positions: np.ndarray,
    t0: float,
) -> Callable[[Backend], str | None]:
    """A look at the arm following a trajectory sent at `t0` [s]: why it is held by something
    (a `WATCHED` joint at `BLOCKED_EFFORT` of its effort limit and `BLOCKED_LAG` behind), or
    None.

    Only the robot's senses: the encoders against the trajectory, the motors' efforts.
    """
    keep = [k for k, n in enumerate(names) if n[2:] in WATCHED]
    names = [names[k] for k in keep]
    positions = positions[:, keep]
    model = ctx.robot.model
    idx_v = [model.joints[model.getJointId(n)].idx_v for n in names]
    lim = np.array([float(model.effortLimit[i]) for i in idx_v])
    cols = [positions[:, k] for k in range(len(names))]

    def look(backend: Backend) -> str | None:
        js = backend.joint_state()
        idx = [js.names.index(n) for n in names]
        t = backend.time - t0
        want = np.array([np.interp(t, times, c) for c in cols])
        lag = np.abs(js.position[idx] - want)
        share = np.abs(js.effort[idx]) / np.where(lim > 0, lim, np.inf)
        bad = (lag > BLOCKED_LAG) & (share >= BLOCKED_EFFORT)
        if not bad.any():
            return None
        k = int(np.argmax(np.where(bad, lag, -1.0)))
        return f"{names[k]} {lag[k]:.2f} rad behind at {share[k]:.0%} of its effort limit"

    return look


def _hold(backend: Backend, names: Sequence[str]) -> None:
    """Stop the base and hold the arm where it is (it was pressing against something)."""
    backend.set_base_velocity(0.0, 0.0, 0.0)
    q = backend.joint_state().positions(names)
    backend.set_joint_trajectory(list(names), [0.0], q[None, :])


def through_problem(
    x_past: float, y_offset: float, half_width: float, config: OpenerConfig
) -> str | None:
    """Why the base is not through the doorway yet, or None if it is.

    Args:
        x_past: Distance of base_footprint past the doorway's far face [m].
        y_offset: Distance of base_footprint from the doorway's centre line [m].
        half_width: Half the doorway's width [m].
        config: `through_past` and `through_corridor` are the bounds.
    """
    if x_past < config.through_past:
        return f"{config.through_past - x_past:.2f} m short of {config.through_past:.2f} m past"
    if abs(y_offset) > config.through_corridor * half_width:
        return f"{abs(y_offset):.2f} m off the doorway's centre line"
    return None


def base_past_doorway(ctx: OpenerContext) -> tuple[float, float]:
    """The base's position past the doorway's far face and off its centre line [m]
    (in the door frames, from odometry).

    The `doors` frame sits on the hinge axis, on the wall face toward which the door opens:
    for a push door that is the far face, for a pull door the near one (the described wall
    thickness is added).
    """
    p = ctx.T_base("doors").inverse().translation  # base in doors
    wall = 0.0 if ctx.description.push_pull.value == "PUSH" else ctx.description.wall_thickness
    return float(p[0]) - wall, float(p[1]) - ctx.doorway_centre_y()


def drive_through(ctx: OpenerContext, deadline: float) -> str:
    """Drive to `drive_past` beyond the `doors` frame on the doorway's centre line while the
    arm finishes coming forward; the arm and base push the leaf open."""
    # Position only: the base already faces the doorway; a final heading fight against the
    # swinging leaf would only cost time.
    wall = 0.0 if ctx.description.push_pull.value == "PUSH" else ctx.description.wall_thickness
    names, goal = ctx.arm_goal
    watch, count, caught = ctx.arm_watch, [0], [""]

    def look(b: Backend) -> None:
        # The base must not drive on with the arm caught on the jamb: it would wedge it in.
        count[0] += 1
        if watch is None or caught[0] or count[0] % WATCH_STEPS:
            return
        if (why := watch(b)) is not None:
            caught[0] = why
            _hold(b, names)
            raise CheckError(f"the arm is blocked while driving through ({why})")

    ctx.backend.add_step_hook(after=look)
    try:
        res = ctx.driver.drive_to_target(
            (ctx.config.drive_past + wall, ctx.doorway_centre_y()),
            frame="doors",
            deadline=deadline - ctx.backend.time,
        )
    finally:
        ctx.backend.remove_step_hook(look)
        ctx.arm_watch = None
    if names:
        err = float(np.max(np.abs(ctx.backend.joint_state().positions(names) - goal)))
        if not ctx.backend.trajectory_done(list(names)) or err > 0.3:
            raise CheckError(f"the arm did not come forward (joint error {err:.2f} rad)")
    if not res.reached:
        x_past, y_off = base_past_doorway(ctx)
        problem = through_problem(x_past, y_off, ctx.description.width / 2, ctx.config)
        if problem is not None:
            raise CheckError(f"blocked while driving through ({res.reason}, {problem})")
    return "done"
