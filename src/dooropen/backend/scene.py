"""MJCF builder: the PR2 scene (`assets/pr2/scene.xml`) plus a door built from a `DoorSpec`.

Collision bits (a pair collides when `contype_a & conaffinity_b` or the reverse is non-zero):

=================  =======  ===========  ==========================================
geom               contype  conaffinity  touches
=================  =======  ===========  ==========================================
robot primitives   2        1            environment only (no self-contacts)
wall, frame, leaf  1        0            the robot
handle lever       1        0            the robot
strike lip         1        4            the robot and the bolt
latch bolt         4        0            the strike lip only
floor, visuals     0        0            nothing
=================  =======  ===========  ==========================================
"""

from __future__ import annotations

import os

# Headless rendering on the CPU unless the user chose a GL backend (must precede the import).
os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np

from dooropen.door import KNOB_LENGTH, KNOB_RADIUS, DoorGeometry, DoorSpec
from dooropen.resources import assets_dir

import mujoco  # isort: skip  (only this layer imports mujoco)

__all__ = [
    "ENV_PREFIXES",
    "FRAME_SENSORS",
    "HANDLE_SENSOR",
    "HANDLE_WRENCH",
    "JUDGE_SENSOR_PREFIX",
    "LEAF_BODY",
    "LEAF_PARTS",
    "LEAF_SENSORS",
    "LEAF_SENSOR_PREFIX",
    "add_door",
    "add_frame_sensors",
    "add_judge_sensors",
    "add_leaf_sensors",
    "build_door_spec",
    "build_scene_spec",
    "look_at_xyaxes",
]

BOX = mujoco.mjtGeom.mjGEOM_BOX
ENV_PREFIXES = {"wall": "wall_", "frame": "frame_", "leaf": "door_leaf", "handle": "door_lever"}
WALL_HEIGHT = 2.6
#: The wall rises at least this far above the frame's header [m] (a 2.6 m doorway's header
#: reaches 2.66 m: the wall above it had a negative height and MuJoCo refused the scene; the
#: planning world raises its wall the same way, `collision.door_scene`).
WALL_ABOVE_HEADER = 0.1
#: Name prefix of the contact sensors that tell the judge when the robot touches the wall/frame.
JUDGE_SENSOR_PREFIX = "judge_touch_"
#: Name prefix of the contact sensors of the robot's parts against the door's leaf (`LEAF_BODY`).
LEAF_SENSOR_PREFIX = "judge_leaf_"
#: The body whose own geoms are the leaf (the plate and the rose; the lever or knob and the
#: bolt are bodies of their own).
LEAF_BODY = "door_leaf"
#: The robot's contacts with the door's lever: their count and net wrench (`HANDLE_WRENCH`).
HANDLE_SENSOR = "judge_handle_contacts"
#: The fields of `HANDLE_SENSOR`'s data, in order, and their sizes.
HANDLE_WRENCH = (("found", 1), ("force", 3), ("torque", 3), ("pos", 3))
_CONDATA_FOUND_FORCE_TORQUE_POS = sum(
    1 << int(f)
    for f in (
        mujoco.mjtConDataField.mjCONDATA_FOUND,
        mujoco.mjtConDataField.mjCONDATA_FORCE,
        mujoco.mjtConDataField.mjCONDATA_TORQUE,
        mujoco.mjtConDataField.mjCONDATA_POS,
    )
)
_REDUCE_NETFORCE = 3  # the contact sensor's reduce="netforce"
_CONDATA_FORCE = 1 << int(mujoco.mjtConDataField.mjCONDATA_FORCE)


def _box(body: mujoco.MjsBody, name: str, lo, hi, rgba, contype=1, conaffinity=0, **kw):
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    return body.add_geom(
        name=name,
        type=BOX,
        pos=(lo + hi) / 2,
        size=(hi - lo) / 2,
        rgba=rgba,
        contype=contype,
        conaffinity=conaffinity,
        **kw,
    )


def look_at_xyaxes(eye, target, up=(0.0, 0.0, 1.0)) -> list[float]:
    """MJCF `xyaxes` of a camera at `eye` looking at `target` (camera looks along -z)."""
    eye, target, up = (np.asarray(v, float) for v in (eye, target, up))
    fwd = target - eye
    fwd /= np.linalg.norm(fwd)
    x = np.cross(fwd, up)
    x /= np.linalg.norm(x)
    y = np.cross(x, fwd)
    return [*x, *y]


def _wall(world: mujoco.MjsBody, door: DoorSpec) -> None:
    t = door.wall_thickness / 2
    hw, f, L, h = door.width / 2, DoorGeometry.FRAME_WIDTH, door.wall_half_length, door.height
    top = max(WALL_HEIGHT, h + f + WALL_ABOVE_HEADER)
    wall = [0.82, 0.80, 0.74, 1]
    frame = [0.45, 0.42, 0.40, 1]
    _box(world, "wall_left", [-t, hw + f, 0], [t, L, top], wall)
    _box(world, "wall_right", [-t, -L, 0], [t, -hw - f, top], wall)
    _box(world, "wall_top", [-t, -hw - f, h + f], [t, hw + f, top], wall)
    _box(world, "frame_jamb_left", [-t - 0.005, hw, 0], [t + 0.005, hw + f, h + f], frame)
    _box(world, "frame_jamb_right", [-t - 0.005, -hw - f, 0], [t + 0.005, -hw, h + f], frame)
    _box(world, "frame_header", [-t - 0.005, -hw, h], [t + 0.005, hw, h + f], frame)


#: The bolt against the strike is steel on steel: the stiffest contact MuJoCo integrates stably
#: at the 2 ms step (time constant 2 steps, impedance 0.99-0.999 over 1 mm). With the default
#: soft contact (0.02 s, 0.9-0.95) and the light leaf behind it, the bolt sank 27 mm into the
#: lip at ~370 N and slipped past it: the base drove a latched door open with ~100 N. Now
#: the bolt holds several kN with under 1 mm of give; only the handle's turn retracts it.
_LATCH_CONTACT = {"solref": [0.004, 1.0], "solimp": [0.99, 0.999, 0.001, 0.5, 2.0]}


def _bolt_vertices(g: DoorGeometry) -> np.ndarray:
    """A convex bolt: flat on the opening side (it holds), bevelled on the closing side.

    The bevel starts inside the gap between leaf and jamb, so a closing door meets the strike
    lip with the slope only: the lip cams the sprung bolt in and it snaps out into the pocket.
    """
    hx, hz, inner = 0.006, 0.012, 0.02
    t = g.BOLT_THROW
    nose = g.GAP - 0.001  # the closing side's flat face ends before the jamb's face
    profile = [(-inner, -hx), (-inner, hx), (t, hx), (nose, -hx)]  # (s, x_open)
    verts = [(g.sx * xo, g.sy * s, z) for s, xo in profile for z in (-hz, hz)]
    return np.array(verts, float)


def _latch(
    spec: mujoco.MjSpec, world: mujoco.MjsBody, leaf: mujoco.MjsBody, g: DoorGeometry
) -> None:
    door = g.spec
    bolt = leaf.add_body(name="door_bolt", pos=g.bolt_pos)
    if door.latch == "locked":
        brange = [-0.0003, 0.0]
    elif door.latch == "unlatched":
        brange = [-0.022, -(g.BOLT_THROW - g.GAP + 0.002)]
    else:
        brange = [-0.022, 0.0]
    bolt.add_joint(
        name="door_bolt",
        type=mujoco.mjtJoint.mjJNT_SLIDE,
        axis=g.bolt_axis,
        range=brange,
        stiffness=[g.BOLT_SPRING, 0, 0],
        springref=g.BOLT_PRELOAD,
        damping=[2.0, 0, 0],
        armature=0.01,
    )
    spec.add_mesh(name="door_bolt_mesh", uservert=_bolt_vertices(g).flatten())
    bolt.add_geom(
        name="door_bolt",
        type=mujoco.mjtGeom.mjGEOM_MESH,
        meshname="door_bolt_mesh",
        contype=4,
        conaffinity=0,
        condim=1,
        mass=0.05,
        rgba=[0.75, 0.75, 0.78, 1],
        **_LATCH_CONTACT,
    )
    # Strike lip in the latch-side jamb, on the opening side of the extended bolt.
    hx, c, lip_t = 0.006, g.BOLT_CLEARANCE, 0.01
    xo0 = g.sx * g.bolt_pos[0] + hx + c
    x_a, x_b = sorted((g.sx * xo0, g.sx * (xo0 + lip_t)))
    s_a, s_b = door.width, door.width + g.STRIKE_DEPTH
    y_a, y_b = sorted((g.sy * s_a, g.sy * s_b))
    z = g.bolt_pos[2]
    lo = np.array([x_a, y_a, z - 0.02]) + g.hinge_pos
    hi = np.array([x_b, y_b, z + 0.02]) + g.hinge_pos
    _box(
        world,
        "frame_strike",
        lo,
        hi,
        [0.7, 0.7, 0.72, 1],
        contype=1,
        conaffinity=4,
        condim=1,
        **_LATCH_CONTACT,
    )
    # One-sided coupling: bolt + k * (handle - play) <= 0, so turning the handle pulls the bolt back
    # while the bevel can still push the bolt in on its own when the door closes.
    tendon = spec.add_tendon(
        name="door_latch",
        limited=mujoco.mjtLimited.mjLIMITED_TRUE,
        range=[-1.0, g.bolt_per_rad * g.handle_play],
        solref_limit=[0.004, 1.0],
    )
    tendon.wrap_joint("door_bolt", 1.0)
    tendon.wrap_joint("door_handle", g.bolt_per_rad)


def _handle(leaf: mujoco.MjsBody, g: DoorGeometry) -> None:
    door = g.spec
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, g.R_leaf_handle.flatten())
    handle = leaf.add_body(name="door_handle", pos=g.handle_pos, quat=quat)
    stop = 0.01 if door.latch == "locked" else door.handle_stop
    handle.add_joint(
        name="door_handle",
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=[1, 0, 0],
        range=[0.0, stop],
        stiffness=[door.handle_spring, 0, 0],
        springref=-0.3,
        damping=[0.05, 0, 0],
        armature=0.002,
        solref_limit=[0.004, 1.0],
    )
    metal = [0.78, 0.78, 0.80, 1]
    to_face = g.sy * door.handle_standoff  # the leaf's face along the handle's x axis
    handle.add_geom(
        name="door_lever_spindle",
        type=mujoco.mjtGeom.mjGEOM_CAPSULE,
        fromto=[0, 0, 0, to_face, 0, 0],
        size=[0.009, 0, 0],
        rgba=metal,
        mass=0.1,
    )
    if door.handle_type == "knob":
        # A round knob on the spindle (the neck), turned by friction: torsional friction too.
        handle.add_geom(
            name="door_lever_knob",
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            pos=[-g.sy * KNOB_LENGTH / 4, 0, 0],
            quat=[np.sqrt(0.5), 0, np.sqrt(0.5), 0],
            size=[KNOB_RADIUS, KNOB_LENGTH / 2, 0],
            rgba=metal,
            mass=0.2,
            condim=6,
            friction=[1.2, 0.02, 0.0001],
        )
    else:
        handle.add_geom(
            name="door_lever",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=[0, 0, 0, 0, door.lever_length, 0],
            size=[0.011, 0, 0],
            rgba=metal,
            mass=g.LEVER_MASS,
            friction=[1.0, 0.005, 0.0001],
        )
    leaf.add_geom(
        name="door_rose",
        type=mujoco.mjtGeom.mjGEOM_CYLINDER,
        pos=[g.robot_face_x - 0.004, g.handle_pos[1], g.handle_pos[2]],
        quat=[np.sqrt(0.5), 0, np.sqrt(0.5), 0],
        size=[0.03, 0.004, 0],
        rgba=metal,
        contype=1,
        conaffinity=0,
        mass=0.01,
    )


def add_door(spec: mujoco.MjSpec, door: DoorSpec) -> None:
    """Add the wall, door frame, leaf, handle and latch of `door` to `spec`'s world."""
    g = door.geometry
    world = spec.worldbody
    _wall(world, door)
    leaf = world.add_body(name="door_leaf", pos=g.hinge_pos)
    leaf.add_joint(
        name="door_hinge",
        type=mujoco.mjtJoint.mjJNT_HINGE,
        axis=g.hinge_axis,
        range=[0.0, door.max_open_angle],
        damping=[door.hinge_damping, 0, 0],
        frictionloss=door.hinge_friction,
        stiffness=[door.closing_spring, 0, 0],
        springref=-0.05 if door.closing_spring > 0 else 0.0,
        armature=0.05,
        solref_limit=[0.004, 1.0],
    )
    lo = np.array([g.leaf_x[0], g.leaf_y[0], g.leaf_z[0]])
    hi = np.array([g.leaf_x[1], g.leaf_y[1], g.leaf_z[1]])
    _box(leaf, "door_leaf", lo, hi, [0.62, 0.45, 0.30, 1], mass=door.leaf_mass)
    # The marker the detector "sees" (visual only).
    mk = g.marker_pos.copy()
    mk[0] = g.robot_face_x - 0.0005
    half = np.array([0.0005, 0.06, 0.06])
    _box(leaf, "door_marker", mk - half, mk + half, [0.05, 0.05, 0.05, 1], contype=0, conaffinity=0)
    _handle(leaf, g)
    _latch(spec, world, leaf, g)


def add_judge_sensors(spec: mujoco.MjSpec, robot_root: str = "base_footprint") -> None:
    """One `<contact data="found">` sensor per wall/frame geom against the robot's subtree.

    MuJoCo counts inside `mj_step` how many contacts each wall/frame geom has with any robot
    body; the judge sums the contact forces per body (in Python) only at the steps where a
    count is non-zero, so it still sees every step's peak.
    """
    for g in spec.geoms:
        if g.name.startswith((ENV_PREFIXES["wall"], ENV_PREFIXES["frame"])):
            spec.add_sensor(
                name=JUDGE_SENSOR_PREFIX + g.name,
                type=mujoco.mjtSensor.mjSENS_CONTACT,
                objtype=mujoco.mjtObj.mjOBJ_XBODY,
                objname=robot_root,
                reftype=mujoco.mjtObj.mjOBJ_GEOM,
                refname=g.name,
                intprm=[1, 0, 1],  # data="found", reduce="none", num="1"
            )


#: The robot's parts the judge measures the leaf's contacts of (`add_leaf_sensors`): name ->
#: the sensors (below) whose net forces, added (+1) or taken away (-1), are that part's.
LEAF_PARTS: dict[str, tuple[tuple[str, int], ...]] = {
    "base": (("base", 1),),
    "torso": (("torso", 1),),
    **{
        f"{s}_{part}": terms
        for s in "lr"
        for part, terms in (
            ("upper_arm", ((f"{s}_arm", 1), (f"{s}_elbow", -1))),
            ("forearm", ((f"{s}_elbow", 1), (f"{s}_wrist", -1))),
            ("hand", ((f"{s}_wrist", 1),)),
        )
    },
}
#: The leaf sensors, in order: name -> (matching: a body's own geoms or its subtree's, body).
LEAF_SENSORS: dict[str, tuple[mujoco.mjtObj, str]] = {
    "base": (mujoco.mjtObj.mjOBJ_BODY, "base_link"),
    "torso": (mujoco.mjtObj.mjOBJ_BODY, "torso_lift_link"),
    **{
        f"{s}_{name}": (mujoco.mjtObj.mjOBJ_XBODY, f"{s}_{body}")
        for s in "lr"
        for name, body in (
            ("arm", "shoulder_pan_link"),
            ("elbow", "elbow_flex_link"),
            ("wrist", "wrist_flex_link"),
        )
    },
}


def add_leaf_sensors(spec: mujoco.MjSpec) -> None:
    """`<contact data="force" reduce="netforce">` sensors of the robot's parts against the
    leaf's own geoms (`LEAF_BODY`: not the lever or knob, not the bolt), `LEAF_SENSORS`.

    MuJoCo sums inside `mj_step` the force of all the contacts of each sensor's bodies with the
    leaf (a 3-vector in the world frame; zero without a contact): the base's and the torso's
    own geoms, and each arm's subtrees from the shoulder, the elbow and the wrist, whose
    differences are the upper arm's and the forearm's (`LEAF_PARTS`). So the judge reads every
    step's robot↔leaf force per part from the sensor rows, with no Python per step or contact,
    and MuJoCo loops over the step's contacts 8 times (a sensor per body: 28).
    """
    for name, (match, body) in LEAF_SENSORS.items():
        spec.add_sensor(
            name=LEAF_SENSOR_PREFIX + name,
            type=mujoco.mjtSensor.mjSENS_CONTACT,
            objtype=match,
            objname=body,
            reftype=mujoco.mjtObj.mjOBJ_BODY,
            refname=LEAF_BODY,
            intprm=[_CONDATA_FORCE, _REDUCE_NETFORCE, 1],
        )


def add_handle_sensor(spec: mujoco.MjSpec, robot_root: str = "base_footprint") -> None:
    """A `<contact data="found force torque pos" reduce="netforce">` sensor of the robot's
    subtree against the lever's body (`HANDLE_SENSOR`).

    MuJoCo sums inside `mj_step` the robot's contact wrenches on the lever (`HANDLE_WRENCH`:
    how many contacts, the net force and torque in the world frame about their force-weighted
    centroid, that centroid), so the judge's handle torque needs no Python per contact.
    """
    spec.add_sensor(
        name=HANDLE_SENSOR,
        type=mujoco.mjtSensor.mjSENS_CONTACT,
        objtype=mujoco.mjtObj.mjOBJ_XBODY,
        objname=robot_root,
        reftype=mujoco.mjtObj.mjOBJ_BODY,
        refname="door_handle",
        intprm=[_CONDATA_FOUND_FORCE_TORQUE_POS, _REDUCE_NETFORCE, 1],
    )


#: Frame sensors the judge reads with every step's rows (`FRAME_SENSORS`): name -> (type, body).
FRAME_SENSORS: dict[str, tuple[mujoco.mjtSensor, str]] = {
    "judge_handle_pos": (mujoco.mjtSensor.mjSENS_FRAMEPOS, "door_handle"),
    "judge_handle_axis": (mujoco.mjtSensor.mjSENS_FRAMEXAXIS, "door_handle"),
    **{
        f"judge_{s}_palm_{a}": (
            getattr(mujoco.mjtSensor, f"mjSENS_FRAME{a.upper()}AXIS"),
            f"{s}_gripper_palm_link",
        )
        for s in "lr"
        for a in "xyz"
    },
}


def add_frame_sensors(spec: mujoco.MjSpec) -> None:
    """Frame sensors of the lever's body and the palms (`FRAME_SENSORS`).

    The lever's joint sits at its body's origin along the body's x axis, so its anchor and
    axis are the body's position and x axis; a palm's axes give the hand's weight in the wrist
    sensor's frame. MuJoCo copies them into `sensordata` every step, so the judge reads the
    handle torque and the hands' loads of every step from `mujoco.rollout`'s sensor rows
    (the same numbers as `xanchor`, `xaxis` and `xmat`).
    """
    for name, (kind, body) in FRAME_SENSORS.items():
        spec.add_sensor(name=name, type=kind, objtype=mujoco.mjtObj.mjOBJ_XBODY, objname=body)


def build_door_spec(door: DoorSpec) -> mujoco.MjSpec:
    """A model of the door and its wall alone (no robot)."""
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    spec.modelname = f"door_{door.hinge}_{door.opening}_{door.latch}"
    spec.worldbody.add_light(pos=[-2.0, 0.0, 3.0], dir=[0.5, 0.0, -1.0])
    add_door(spec, door)
    return spec


def build_scene_spec(door: DoorSpec) -> mujoco.MjSpec:
    """The PR2 scene (floor, lights) with `door` added: the world a `MuJoCoBackend` runs."""
    spec = mujoco.MjSpec.from_file(str(assets_dir() / "pr2" / "scene.xml"))
    spec.compiler.degree = False
    spec.modelname = f"pr2_door_{door.hinge}_{door.opening}_{door.latch}"
    add_door(spec, door)
    add_judge_sensors(spec)
    add_handle_sensor(spec)
    add_frame_sensors(spec)
    add_leaf_sensors(spec)
    world = spec.worldbody
    for name, eye, target in (
        ("overview", [-2.3, 1.9, 2.2], [0.1, -0.1, 0.8]),
        ("rear", [-2.6, -1.9, 2.3], [0.1, 0.0, 0.8]),
        ("side", [-1.0, -3.2, 1.6], [-0.2, 0.0, 0.9]),
        ("top", [-0.6, 0.0, 5.0], [-0.6, 0.0, 0.0]),
    ):
        up = (1.0, 0.0, 0.0) if name == "top" else (0.0, 0.0, 1.0)
        world.add_camera(name=name, pos=eye, xyaxes=look_at_xyaxes(eye, target, up), fovy=55)
    return spec
