#!/usr/bin/env python
"""Derive `assets/pr2/pr2.xml` from example-robot-data's PR2 URDF.

Re-run it after upgrading example-robot-data or MuJoCo; it rewrites `assets/pr2/pr2.xml` and
copies the meshes it uses into `assets/pr2/assets/`. The steps are listed in
`assets/pr2/README.md`; each is a function below.

Usage:
    python scripts/build_pr2_mjcf.py [--out assets/pr2]
"""

from __future__ import annotations

import argparse
import re
import shutil
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np

from dooropen.backend.base import ARM_JOINTS  # the one list of arm joints

ERD_MESH_URI = "package://example-robot-data/robots/pr2_description/meshes/"

# Position-servo gains of the arm joints, in ARM_JOINTS order (checked to turn a latched lever
# and push a door with tool errors of a few mm; see shared notes).
ARM_KP = (2000.0, 2000.0, 1000.0, 1000.0, 300.0, 300.0, 300.0)
ARM_KV = (100.0, 100.0, 50.0, 50.0, 10.0, 10.0, 10.0)
ARM_ARMATURE = (0.1, 0.1, 0.05, 0.05, 0.01, 0.01, 0.01)

# The robot collides with the environment only: robot geoms are contype 2 / conaffinity 1;
# environment geoms use contype 1 (see dooropen.scene). Self-collision is the planner's job.
ROBOT_CONTYPE, ROBOT_CONAFFINITY = 2, 1

# Links that get a primitive collision box fitted to their URDF collision mesh.
SKIP_COLLISION = re.compile(r"(caster|wheel|laser|stereo|head|imu)")


def erd_pr2_dir() -> Path:
    import importlib.metadata

    dist = importlib.metadata.distribution("example-robot-data")
    return Path(
        str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots/pr2_description"))
    )


def load_urdf(pr2_dir: Path) -> mujoco.MjSpec:
    """Step 1: resolve mesh URIs, add the `<mujoco><compiler .../></mujoco>` tag, import."""
    txt = (pr2_dir / "urdf" / "pr2.urdf").read_text()
    txt = txt.replace(ERD_MESH_URI, str(pr2_dir / "meshes") + "/")
    txt = re.sub(
        r"(<robot[^>]*>)",
        r'\1<mujoco><compiler balanceinertia="true" discardvisual="false" '
        r'fusestatic="false"/></mujoco>',
        txt,
        count=1,
    )
    spec = mujoco.MjSpec.from_string(txt)
    spec.compiler.degree = False  # everything added below is in radians
    spec.modelname = "pr2"
    return spec


def fix_grippers(spec: mujoco.MjSpec) -> None:
    """Step 2: remove the jamming parallel-root joints, stiffen the finger mimic equalities."""
    for side in "lr":
        for name in (
            f"{side}_gripper_l_parallel_root_joint",
            f"{side}_gripper_r_parallel_root_joint",
        ):
            for eq in list(spec.equalities):
                if name in (eq.name1, eq.name2):
                    spec.delete(eq)
            spec.delete(spec.joint(name))
    for eq in spec.equalities:
        eq.solref = [0.004, 1.0]
        eq.solimp = [0.95, 0.99, 0.001, 0.5, 2.0]
    for side in "lr":
        for f in "lr":
            spec.joint(f"{side}_gripper_{f}_finger_joint").armature = 0.002
            spec.joint(f"{side}_gripper_{f}_finger_tip_joint").armature = 0.001
            spec.joint(f"{side}_gripper_{f}_finger_joint").damping = [0.02, 0, 0]
            spec.joint(f"{side}_gripper_{f}_finger_tip_joint").damping = [0.01, 0, 0]


def _name_geoms(spec: mujoco.MjSpec) -> None:
    counts: dict[str, int] = {}
    for g in spec.geoms:
        body = g.parent.name
        k = counts.get(body, 0)
        counts[body] = k + 1
        if not g.name:
            g.name = f"{body}_urdf{k}"


def _obb(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Oriented bounding box (PCA axes): centre, half sizes, rotation (columns = axes)."""
    c = points.mean(axis=0)
    _, _, vt = np.linalg.svd(points - c, full_matrices=False)
    R = vt.T
    if np.linalg.det(R) < 0:
        R[:, 2] *= -1
    local = (points - c) @ R
    lo, hi = local.min(axis=0), local.max(axis=0)
    centre = c + R @ ((lo + hi) / 2)
    return centre, (hi - lo) / 2, R


def _aabb(points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    lo, hi = points.min(axis=0), points.max(axis=0)
    return (lo + hi) / 2, (hi - lo) / 2, np.eye(3)


PAD_THICKNESS = 0.012  # depth of the fingertip pad box behind its contact face [m]


def _fingertip_pad(model, data, body: str, pts: np.ndarray):
    """A box over the inner (contact) face of a fingertip, `PAD_THICKNESS` deep.

    The inner side is the one facing the tool frame between the fingers.
    """
    side = body[0]
    bid = model.body(body).id
    tool = model.body(f"{side}_gripper_tool_frame").id
    R = data.xmat[bid].reshape(3, 3)
    tool_in_tip = R.T @ (data.xpos[tool] - data.xpos[bid])
    if tool_in_tip[1] < pts[:, 1].mean():
        face = pts[:, 1].min()
        band = pts[pts[:, 1] < face + PAD_THICKNESS]
        lo = np.array([band[:, 0].min(), face, band[:, 2].min()])
        hi = np.array([band[:, 0].max(), face + PAD_THICKNESS, band[:, 2].max()])
    else:
        face = pts[:, 1].max()
        band = pts[pts[:, 1] > face - PAD_THICKNESS]
        lo = np.array([band[:, 0].min(), face - PAD_THICKNESS, band[:, 2].min()])
        hi = np.array([band[:, 0].max(), face, band[:, 2].max()])
    return (lo + hi) / 2, (hi - lo) / 2, np.eye(3)


def collision_primitives(spec: mujoco.MjSpec) -> None:
    """Step 3: fit a box to each URDF collision mesh; meshes become visual only.

    Each link gets the tighter (smaller volume) of its axis-aligned and its PCA-oriented box;
    a fingertip gets a box over its contact pad (see `_fingertip_pad`).
    """
    _name_geoms(spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)  # qpos0: fingers closed, tips touching
    new: list[tuple[str, str, np.ndarray, np.ndarray, np.ndarray]] = []
    for g in list(spec.geoms):
        gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g.name)
        is_collision = model.geom_group[gid] == 0 and model.geom_contype[gid] != 0
        if not is_collision:
            continue
        body = g.parent.name
        if model.geom_type[gid] == mujoco.mjtGeom.mjGEOM_MESH and not SKIP_COLLISION.search(body):
            mid = model.geom_dataid[gid]
            adr, n = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
            verts = model.mesh_vert[adr : adr + n].astype(float)
            R_bg = np.zeros(9)
            mujoco.mju_quat2Mat(R_bg, model.geom_quat[gid])
            pts = verts @ R_bg.reshape(3, 3).T + model.geom_pos[gid]
            if "finger_tip" in body:
                centre, half, R = _fingertip_pad(model, data, body, pts)
            else:
                # The tighter of the axis-aligned and the PCA-oriented box.
                centre, half, R = min(_aabb(pts), _obb(pts), key=lambda f: float(np.prod(f[1])))
            new.append((body, f"{body}_collision", centre, half, R))
        spec.delete(g)
    for body_name, name, centre, half, R in new:
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, R.flatten())
        # Fingertip pads: stiff contacts that win over the other geom's parameters, so a light
        # handle does not sink into the pad when squeezed (priority 1).
        pad = "finger_tip" in body_name
        spec.body(body_name).add_geom(
            priority=1 if pad else 0,
            solref=[0.004, 1.0] if pad else [0.02, 1.0],
            solimp=[0.95, 0.99, 0.001, 0.5, 2.0] if pad else [0.9, 0.95, 0.001, 0.5, 2.0],
            name=name,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=np.maximum(half, 0.002),
            pos=centre,
            quat=quat,
            contype=ROBOT_CONTYPE,
            conaffinity=ROBOT_CONAFFINITY,
            group=3,
            friction=[1.0, 0.005, 0.0001],
            rgba=[0.9, 0.4, 0.2, 0.5],
        )
    for g in spec.geoms:
        if not g.name.endswith("_collision"):
            g.contype = 0
            g.conaffinity = 0
            g.group = 2
            g.density = 0
    used = {g.meshname for g in spec.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH}
    for mesh in list(spec.meshes):
        if mesh.name not in used:
            spec.delete(mesh)


def planar_base(spec: mujoco.MjSpec) -> None:
    """Step 4: a holonomic planar base (slide x, slide y, hinge yaw) on `base_footprint`."""
    base = spec.body("base_footprint")
    base.add_joint(name="base_x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
    base.add_joint(name="base_y", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 1, 0])
    base.add_joint(name="base_yaw", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1])
    # Velocity servos in the world frame (the backend rotates base_footprint commands by yaw).
    for jname, kv, force in (
        ("base_x", 30000.0, 1000.0),
        ("base_y", 30000.0, 1000.0),
        ("base_yaw", 2000.0, 500.0),
    ):
        a = spec.add_actuator(name=jname, target=jname, trntype=mujoco.mjtTrn.mjTRN_JOINT)
        a.set_to_velocity(kv=kv)
        a.ctrlrange = [-2.0, 2.0]
        a.forcerange = [-force, force]


def actuators(spec: mujoco.MjSpec) -> None:
    """Step 5: position servos for torso, head, laser tilt and arms; gripper tendon servos."""

    def position(jname: str, kp: float, kv: float, force: float, ctrlrange=None) -> None:
        a = spec.add_actuator(
            name=jname.removesuffix("_joint"), target=jname, trntype=mujoco.mjtTrn.mjTRN_JOINT
        )
        a.set_to_position(kp=kp, kv=kv)
        a.forcerange = [-force, force]
        j = spec.joint(jname)
        if ctrlrange is not None:
            a.ctrlrange = ctrlrange
        elif j.limited == mujoco.mjtLimited.mjLIMITED_TRUE or j.range[1] > j.range[0]:
            a.ctrlrange = list(j.range)
        else:
            a.ctrllimited = mujoco.mjtLimited.mjLIMITED_FALSE

    spec.joint("torso_lift_joint").armature = 1.0
    position("torso_lift_joint", 30000.0, 3000.0, 10000.0)
    for j in ("head_pan_joint", "head_tilt_joint"):
        spec.joint(j).armature = 0.01
        position(j, 50.0, 5.0, 10.0)
    spec.joint("laser_tilt_mount_joint").armature = 0.01
    position("laser_tilt_mount_joint", 5.0, 0.5, 1.0)
    for side in "lr":
        for name, kp, kv, arm in zip(ARM_JOINTS, ARM_KP, ARM_KV, ARM_ARMATURE, strict=True):
            j = spec.joint(f"{side}_{name}")
            j.armature = arm
            j.damping = [max(j.damping[0], 0.1), 0, 0]
            effort = 30.0 if "wrist" not in name else 10.0
            position(f"{side}_{name}", kp, kv, effort)
        t = spec.add_tendon(name=f"{side}_gripper")
        t.wrap_joint(f"{side}_gripper_l_finger_joint", 0.5)
        t.wrap_joint(f"{side}_gripper_r_finger_joint", 0.5)
        a = spec.add_actuator(
            name=f"{side}_gripper", target=f"{side}_gripper", trntype=mujoco.mjtTrn.mjTRN_TENDON
        )
        a.set_to_position(kp=200.0, kv=2.0)
        a.ctrlrange = [-0.1, 0.548]
        a.forcerange = [-10.0, 10.0]


def wrist_sensors(spec: mujoco.MjSpec) -> None:
    """Step 6: a force/torque sensor between each wrist and palm, as on the PR2's F/T option."""
    for side in "lr":
        palm = spec.body(f"{side}_gripper_palm_link")
        palm.add_site(name=f"{side}_wrist_ft", size=[0.01, 0.01, 0.01], group=4)
        spec.add_sensor(
            name=f"{side}_wrist_force",
            type=mujoco.mjtSensor.mjSENS_FORCE,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=f"{side}_wrist_ft",
        )
        spec.add_sensor(
            name=f"{side}_wrist_torque",
            type=mujoco.mjtSensor.mjSENS_TORQUE,
            objtype=mujoco.mjtObj.mjOBJ_SITE,
            objname=f"{side}_wrist_ft",
        )


#: Margin of a fingertip's touch zone around its pad box [m] (contact points lie on the face).
TOUCH_MARGIN = 0.003


def fingertip_sensors(spec: mujoco.MjSpec) -> None:
    """Step 6b: a touch sensor over each fingertip pad (the PR2's fingertip pressure arrays).

    The sensing zone is a box site over the pad's collision box, `TOUCH_MARGIN` larger on every
    side; MuJoCo sums the normal forces of the pad's contacts whose point lies inside it.
    """
    for side in "lr":
        for f in "lr":
            name = f"{side}_gripper_{f}_finger_tip"
            geom = spec.geom(f"{name}_link_collision")
            body = spec.body(f"{name}_link")
            body.add_site(
                name=f"{name}_pad",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                pos=list(geom.pos),
                quat=list(geom.quat),
                size=[float(v) + TOUCH_MARGIN for v in geom.size],
                group=4,
            )
            spec.add_sensor(
                name=f"{name}_touch",
                type=mujoco.mjtSensor.mjSENS_TOUCH,
                objtype=mujoco.mjtObj.mjOBJ_SITE,
                objname=f"{name}_pad",
            )


def gravity_compensation(spec: mujoco.MjSpec) -> None:
    """Step 7: gravcomp on every robot body (the real arms are spring counterbalanced)."""
    for b in spec.bodies:
        if b.name != "world":
            b.gravcomp = 1.0


def srdf_tuck(pr2_dir: Path) -> dict[str, float]:
    root = ET.parse(pr2_dir / "srdf" / "pr2.srdf").getroot()
    out: dict[str, float] = {}
    for gs in root.iter("group_state"):
        if gs.get("name") in ("tuck_left_arm", "tuck_right_arm"):
            for j in gs.iter("joint"):
                out[str(j.get("name"))] = float(str(j.get("value")))
    return out


GRIPPER_OPEN = 0.33  # finger angle of the keyframes [rad]

HOME = {
    "torso_lift_joint": 0.15,
    "l_shoulder_pan_joint": 0.3,
    "l_shoulder_lift_joint": 0.0,
    "l_upper_arm_roll_joint": 0.0,
    "l_elbow_flex_joint": -1.2,
    "l_forearm_roll_joint": 0.0,
    "l_wrist_flex_joint": -0.6,
    "l_wrist_roll_joint": 0.0,
    "r_shoulder_pan_joint": -0.3,
    "r_shoulder_lift_joint": 0.0,
    "r_upper_arm_roll_joint": 0.0,
    "r_elbow_flex_joint": -1.2,
    "r_forearm_roll_joint": 0.0,
    "r_wrist_flex_joint": -0.6,
    "r_wrist_roll_joint": 0.0,
}


def keyframes(spec: mujoco.MjSpec, pr2_dir: Path) -> None:
    """Step 8: keyframes `home` (arms forward) and `tucked` (the SRDF's tuck states)."""
    model = spec.compile()
    for name, pose in (("home", HOME), ("tucked", srdf_tuck(pr2_dir))):
        qpos = model.qpos0.copy()
        ctrl = np.zeros(model.nu)
        for jname, v in pose.items():
            qpos[model.joint(jname).qposadr[0]] = v
        for side in "lr":  # grippers open (about 55 mm)
            for f in ("l_finger", "r_finger", "l_finger_tip", "r_finger_tip"):
                qpos[model.joint(f"{side}_gripper_{f}_joint").qposadr[0]] = GRIPPER_OPEN
        for i in range(model.nu):
            if (
                model.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_JOINT
                and model.actuator_gaintype[i] == mujoco.mjtGain.mjGAIN_FIXED
                and model.actuator_biastype[i] == mujoco.mjtBias.mjBIAS_AFFINE
            ):
                jid = model.actuator_trnid[i, 0]
                if model.actuator_biasprm[i, 1] != 0:  # position servo
                    ctrl[i] = qpos[model.jnt_qposadr[jid]]
            elif model.actuator_trntype[i] == mujoco.mjtTrn.mjTRN_TENDON:
                ctrl[i] = GRIPPER_OPEN
        spec.add_key(name=name, qpos=qpos, ctrl=ctrl)


def relocate_meshes(spec: mujoco.MjSpec, out: Path) -> dict[str, str]:
    """Step 9: copy the used meshes to `assets/`; return absolute -> relative path renames."""
    mesh_out = out / "assets"
    if mesh_out.exists():
        shutil.rmtree(mesh_out)
    renames: dict[str, str] = {}
    for mesh in spec.meshes:
        src = Path(mesh.file)
        rel = Path(src.parent.name) / src.name
        (mesh_out / rel.parent).mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, mesh_out / rel)
        renames[str(src)] = str(rel)
    return renames


def build(out: Path) -> Path:
    pr2_dir = erd_pr2_dir()
    spec = load_urdf(pr2_dir)
    fix_grippers(spec)
    collision_primitives(spec)
    planar_base(spec)
    actuators(spec)
    wrist_sensors(spec)
    fingertip_sensors(spec)
    gravity_compensation(spec)
    spec.option.timestep = 0.002
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # Stiff friction for holding a handle: elliptic cones with a high impedance ratio.
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.impratio = 10.0
    keyframes(spec, pr2_dir)
    renames = relocate_meshes(spec, out)
    xml = spec.to_xml()
    for src, rel in renames.items():
        xml = xml.replace(f'file="{src}"', f'file="{rel}"')
    xml = xml.replace("<compiler ", '<compiler meshdir="assets" ', 1)
    header = (
        "<!-- PR2 derived from example-robot-data's pr2_description URDF by "
        "scripts/build_pr2_mjcf.py; do not edit by hand. -->\n"
    )
    path = out / "pr2.xml"
    path.write_text(header + xml)
    mujoco.MjModel.from_xml_path(str(path))  # it must load from its own folder
    return path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--out", type=Path, default=Path(__file__).resolve().parents[1] / "assets" / "pr2"
    )
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    path = build(args.out)
    m = mujoco.MjModel.from_xml_path(str(path))
    print(f"wrote {path}: {m.nbody} bodies, {m.njnt} joints, {m.nu} actuators, {m.ngeom} geoms")


if __name__ == "__main__":
    main()
