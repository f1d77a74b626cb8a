"""Pinocchio (from the upstream URDF) and MuJoCo (assets/pr2) agree on the tool frames."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from dooropen.backend import MuJoCoBackend, arm_joint_names
from dooropen.resources import pr2_urdf_path


@pytest.mark.parametrize("side", ["left", "right"])
def test_tool_frames_agree_within_1mm_over_100_configurations(side: str) -> None:
    pmodel = pin.buildModelFromUrdf(str(pr2_urdf_path()))
    pdata = pmodel.createData()
    frame = pmodel.getFrameId(f"{side[0]}_gripper_tool_frame")
    b = MuJoCoBackend(start=(0.7, -0.4, 0.9), pose="home")  # any base pose: compare in base
    m, d = b.model, b.data
    base = m.body("base_footprint").id
    tool = m.body(f"{side[0]}_gripper_tool_frame").id
    rng = np.random.default_rng(7)
    names = (*arm_joint_names(side), "torso_lift_joint")
    worst_pos, worst_rot = 0.0, 0.0
    for _ in range(100):
        q = pin.neutral(pmodel)
        for name in names:
            jid = pmodel.getJointId(name)
            lo, hi = pmodel.lowerPositionLimit, pmodel.upperPositionLimit
            jm = pmodel.joints[jid]
            if jm.nq == 2:  # continuous joint stored as (cos, sin)
                v = rng.uniform(-np.pi, np.pi)
                q[jm.idx_q : jm.idx_q + 2] = (np.cos(v), np.sin(v))
            else:
                v = rng.uniform(lo[jm.idx_q], hi[jm.idx_q])
                q[jm.idx_q] = v
            d.qpos[m.joint(name).qposadr[0]] = v
        mujoco.mj_kinematics(m, d)
        pin.framesForwardKinematics(pmodel, pdata, q)
        T_pin = pdata.oMf[frame]
        R_wb = d.xmat[base].reshape(3, 3)
        p_mj = R_wb.T @ (d.xpos[tool] - d.xpos[base])
        R_mj = R_wb.T @ d.xmat[tool].reshape(3, 3)
        worst_pos = max(worst_pos, float(np.linalg.norm(p_mj - T_pin.translation)))
        worst_rot = max(worst_rot, float(np.linalg.norm(pin.log3(R_mj.T @ T_pin.rotation))))
    assert worst_pos < 1e-3
    assert worst_rot < 1e-3
