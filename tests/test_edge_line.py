"""The line onto a pull door's leaf edge (`edge_grip.onto_edge`): at the arm's speed, to rest."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from _at_door import context_at
from dooropen import DoorSpec, FrameTree, RobotModel
from dooropen.backend import MuJoCoBackend
from dooropen.detector import DoorDetector
from dooropen.opener import OpenerConfig, pull
from dooropen.opener.context import OpenerContext
from dooropen.planning import Trajectory, time_parameterize


def _context(profile: str) -> OpenerContext:
    """`_at_door.context_at`'s pull door and optimal pose with `profile`'s configuration."""
    door = DoorSpec(opening="pull")
    here = context_at(door)
    odo = here.backend.odometry().T_odom_base
    yaw = float(np.arctan2(odo.rotation[1, 0], odo.rotation[0, 0]))
    start = (float(odo.translation[0]), float(odo.translation[1]), yaw)
    sim = MuJoCoBackend(door, start=start)
    tree = FrameTree()
    ctx = OpenerContext(sim, tree, OpenerConfig.for_profile(profile), RobotModel())
    ctx.desc, ctx.side = DoorDetector(sim, door).detect(tree), "left"
    ctx.refresh_world()
    return ctx


def _speeds(ctx: OpenerContext, traj: Trajectory) -> tuple[np.ndarray, np.ndarray]:
    """The tool's speed on each sample interval [m/s] and its distance then from the end [m]."""
    q = ctx.q_full()
    pts = np.array(
        [
            ctx.configuration(ctx.robot.with_group(q, ctx.group, r))
            .T_base_frame(ctx.tool)
            .translation
            for r in traj.positions
        ]
    )
    speed = np.linalg.norm(np.diff(pts, axis=0), axis=1) / np.diff(traj.times)
    return speed, np.linalg.norm(pts - pts[-1], axis=1)[1:]


@pytest.mark.parametrize("profile", ["fast", "thesis"])
def test_the_line_onto_the_edge_runs_at_the_arms_speed_to_rest(profile: str) -> None:
    """A 12 cm line along the fingers (`pull.HOOK_OUT`, from the pre-hook pose): quicker than
    stretched to `contact_time` (0.57 / 0.62 s for 0.7 / 1.0 s, `fast` / `thesis`),
    decelerating over its last 2.7 cm (where the fingertips pass the edge) to rest, the tool
    there at 0.30 / 0.28 m/s (0.25 / 0.17 stretched)."""
    ctx = _context(profile)
    T = ctx.tool_pose_measured()
    T_to = pin.SE3(T.rotation, T.translation + pull.HOOK_OUT * T.rotation[:, 0])
    line = ctx.planner().cartesian_line(ctx.q_full(), T_to, check_collisions=False)
    assert line.fraction > 0.999
    cfg = ctx.config
    own = time_parameterize(line.path, ctx.robot, vel_scale=cfg.arm_speed, acc_limit=cfg.arm_acc)
    stretched = time_parameterize(
        line.path,
        ctx.robot,
        vel_scale=cfg.arm_speed,
        acc_limit=cfg.arm_acc,
        min_duration=cfg.contact_time,
    )
    assert own.duration < stretched.duration
    v, left = _speeds(ctx, own)
    v0, left0 = _speeds(ctx, stretched)
    tips = left < 0.027
    assert np.all(np.diff(v[tips]) <= 1e-6)  # slowing down all the way in
    at = float(v[np.argmin(np.abs(left - 0.027))])
    at0 = float(v0[np.argmin(np.abs(left0 - 0.027))])
    assert at0 < at <= 0.32
    np.testing.assert_allclose(own.velocities[-1], 0.0, atol=1e-9)
