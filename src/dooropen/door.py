"""The door: `DoorSpec` (what a scene is built from) and `DoorGeometry` (where its parts are).

`DoorGeometry` is the single place that computes the door's geometry; the MJCF builder, the
detector and the planning world all read it. Every position is in the **doorway frame**
(origin on the floor at the centre of the doorway in the wall's mid-plane, x through the
doorway away from the robot, y left, z up); see `docs/conventions.md`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from functools import cached_property
from typing import ClassVar, Literal

import numpy as np
import pinocchio as pin

from dooropen.exceptions import InvalidSpecError
from dooropen.messages import DoorDescription, LatchState, PushPull, RotDir

__all__ = [
    "HANDLE_TYPES",
    "HINGE_SIDES",
    "KNOB_LENGTH",
    "KNOB_RADIUS",
    "LATCH_STATES",
    "OPENINGS",
    "DoorGeometry",
    "DoorSpec",
]

HINGE_SIDES = ("left", "right")
OPENINGS = ("push", "pull")
HANDLE_TYPES = ("lever", "knob")
KNOB_RADIUS = 0.02  # radius of a knob handle [m] (a 40 mm knob on a short neck)
KNOB_LENGTH = 0.03  # depth of the knob along the door normal [m]
LATCH_STATES = ("latched", "unlatched", "locked")


def _overflows(v: object) -> bool:
    """An integer too large for a float (math.isfinite would raise OverflowError)."""
    try:
        float(v)  # type: ignore[arg-type]
    except OverflowError:
        return True
    return False


@dataclass(frozen=True)
class DoorSpec:
    """A hinged door in a wall, validated on construction.

    Attributes:
        width: Clear width of the doorway [m]; the leaf is 6 mm narrower.
        height: Height of the doorway [m].
        thickness: Thickness of the leaf [m].
        hinge: Side of the hinge as seen from the robot's starting side, `left` or `right`
            (the handle is on the other side; the thesis' door is `right`).
        opening: `push` (opens away from the robot) or `pull`.
        handle_type: `lever`, or `knob` (a round knob on a neck `handle_standoff` from the
            leaf, unlatched by turning it about the door normal; `lever_length` is unused).
        handle_height: Height of the handle's rotation axis above the floor [m].
        lever_length: Length of the lever from its rotation axis to its free end [m].
        handle_backset: Distance of the handle axis from the latch edge of the leaf [m].
        handle_standoff: Distance of the lever's bar from the leaf's face [m].
        unlatch_angle: Handle angle past which the bolt clears the strike [rad].
        handle_max_angle: Mechanical stop of the handle [rad]; 0 means `unlatch_angle + 0.3`.
        handle_spring: Return spring of the handle [N·m/rad] (preloaded 0.3 rad).
        hinge_damping: Viscous damping of the hinge [N·m·s/rad].
        hinge_friction: Dry friction of the hinge [N·m].
        closing_spring: Door-closer stiffness [N·m/rad], 0 for none.
        leaf_mass: Mass of the leaf [kg].
        latch: `latched`, `unlatched` (the bolt is held back) or `locked` (handle and bolt do
            not move).
        max_open_angle: Mechanical limit of the swing [rad].
        wall_thickness: Thickness of the wall and door frame [m].
        wall_half_length: Half length of the wall along y [m].
    """

    width: float = 0.9
    height: float = 2.0
    thickness: float = 0.04
    hinge: Literal["left", "right"] = "right"
    opening: Literal["push", "pull"] = "push"
    handle_type: Literal["lever", "knob"] = "lever"
    handle_height: float = 1.0
    lever_length: float = 0.12
    handle_backset: float = 0.065
    handle_standoff: float = 0.06
    unlatch_angle: float = 0.5
    handle_max_angle: float = 0.0
    handle_spring: float = 1.5
    hinge_damping: float = 2.0
    hinge_friction: float = 0.5
    closing_spring: float = 0.0
    leaf_mass: float = 15.0
    latch: Literal["latched", "unlatched", "locked"] = "latched"
    max_open_angle: float = 1.9
    wall_thickness: float = 0.1
    wall_half_length: float = 2.5

    def __post_init__(self) -> None:
        problems = self.problems()
        if problems:
            raise InvalidSpecError(problems)

    # Plausible ranges of the numeric fields: (low, high, unit).
    _RANGES: ClassVar[dict[str, tuple[float, float, str]]] = {
        "width": (0.6, 1.5, "m"),
        "height": (1.8, 2.6, "m"),
        "thickness": (0.02, 0.08, "m"),
        "handle_height": (0.8, 1.2, "m"),
        "lever_length": (0.08, 0.2, "m"),
        "handle_backset": (0.04, 0.12, "m"),
        "handle_standoff": (0.04, 0.09, "m"),
        "unlatch_angle": (0.2, 1.3, "rad"),
        "handle_max_angle": (0.0, 1.6, "rad"),
        "handle_spring": (0.0, 20.0, "N·m/rad"),
        "hinge_damping": (0.0, 50.0, "N·m·s/rad"),
        "hinge_friction": (0.0, 20.0, "N·m"),
        "closing_spring": (0.0, 100.0, "N·m/rad"),
        "leaf_mass": (2.0, 80.0, "kg"),
        "max_open_angle": (0.5, 2.6, "rad"),
        "wall_thickness": (0.06, 0.3, "m"),
        "wall_half_length": (1.5, 6.0, "m"),
    }
    _CHOICES: ClassVar[dict[str, tuple[str, ...]]] = {
        "hinge": HINGE_SIDES,
        "opening": OPENINGS,
        "handle_type": HANDLE_TYPES,
        "latch": LATCH_STATES,
    }

    def problems(self) -> list[str]:
        """Return every problem of this spec, one specific message each (empty if valid)."""
        out: list[str] = []
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name in self._CHOICES:
                valid = self._CHOICES[f.name]
                if v not in valid:
                    out.append(f"{f.name} must be one of {', '.join(valid)}, got {v!r}")
                continue
            lo, hi, unit = self._RANGES[f.name]
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
                out.append(f"{f.name} must be a number, got {v!r}")
            elif _overflows(v):
                out.append(f"{f.name} must be finite, got an integer beyond the float range")
            elif math.isnan(v):
                out.append(f"{f.name} is NaN")
            elif not math.isfinite(v):
                out.append(f"{f.name} must be finite, got {v}")
            elif v < 0 or (v == 0 and lo > 0):
                out.append(f"{f.name} must be {'>' if lo > 0 else '>='} 0 {unit}, got {v}")
            elif not lo <= v <= hi:
                out.append(
                    f"{f.name} {v} {unit} is outside the plausible range [{lo}, {hi}] {unit}"
                )
        if not out:
            if self.handle_max_angle and self.handle_max_angle <= self.unlatch_angle:
                out.append(
                    f"handle_max_angle {self.handle_max_angle} rad must exceed unlatch_angle "
                    f"{self.unlatch_angle} rad"
                )
            if self.handle_height + 0.1 > self.height:
                out.append(
                    f"handle_height {self.handle_height} m leaves no leaf above it (at most "
                    f"height - 0.1 = {self.height - 0.1:.3g} m)"
                )
            reach = self.lever_length if self.handle_type == "lever" else KNOB_RADIUS
            if reach + self.handle_backset + 0.05 > self.width / 2:
                what = "lever_length" if self.handle_type == "lever" else "the knob's radius"
                most = self.width / 2 - 0.05 - self.handle_backset
                alt = f"lever_length at most {most:.3f} m, or " if most >= 0.08 else ""
                out.append(
                    f"{what} {reach} m + handle_backset {self.handle_backset} m reach past the"
                    f" middle of the {self.width} m leaf, 5 cm to spare ({alt}a width of at "
                    f"least {2 * (reach + self.handle_backset + 0.05):.3f} m)"
                )
        return out

    @property
    def kind(self) -> str:
        """The kind of door in words: opening, hinge, handle, latch and closer, e.g.
        `push/right/lever/latched` or `pull/left/knob/unlatched/closer5`."""
        closer = f"/closer{self.closing_spring:g}" if self.closing_spring > 0 else ""
        return f"{self.opening}/{self.hinge}/{self.handle_type}/{self.latch}{closer}"

    @property
    def handle_stop(self) -> float:
        """The handle's mechanical stop [rad]."""
        return self.handle_max_angle or min(self.unlatch_angle + 0.3, 1.6)

    @property
    def rot_dir(self) -> RotDir:
        """The leaf's opening direction seen from above (z up)."""
        cw = (self.hinge == "right") == (self.opening == "push")
        return RotDir.CLOCKWISE if cw else RotDir.COUNTERCLOCKWISE

    def description(self, handle_rot_angle: float | None = None) -> DoorDescription:
        """The thesis' door description of this door (what a perfect detector reports).

        Args:
            handle_rot_angle: Angle to turn the handle [rad]; default the unlatch angle plus
                0.15 rad of margin, capped at the handle's stop.
        """
        if handle_rot_angle is None:
            # Turned from where the lever rests (a sagging lever is part way already).
            turn = min(self.unlatch_angle + 0.15, self.handle_stop - 0.02)
            handle_rot_angle = max(turn - self.geometry.handle_rest_angle, 0.02)
        return DoorDescription(
            width=self.width,
            height=self.height,
            latch_state=LatchState[self.latch.upper()],
            handle_rot_angle=handle_rot_angle,
            rot_dir=self.rot_dir,
            push_pull=PushPull[self.opening.upper()],
            leaf_thickness=self.thickness,
            wall_thickness=self.wall_thickness,
            frame_width=DoorGeometry.FRAME_WIDTH,
            max_open_angle=self.max_open_angle,
        )

    @cached_property
    def geometry(self) -> DoorGeometry:
        """The geometry of this door in the doorway frame."""
        return DoorGeometry(self)


class DoorGeometry:
    """Where the parts of a door are, in the doorway frame (computed once from a `DoorSpec`).

    Sign conventions: `sy` is +1 when the leaf extends from its hinge toward +y (right hinge),
    `sx` is +1 for a push door (the leaf opens toward +x).
    """

    GAP = 0.003  # gap between leaf and jamb on each side [m]
    FRAME_WIDTH = 0.06  # width of the jambs and header [m]
    BOLT_THROW = 0.014  # bolt past the leaf's edge when extended [m]
    STRIKE_DEPTH = 0.02  # depth of the strike pocket [m]
    BOLT_CLEARANCE = 0.0015  # play between bolt and strike lip [m]
    HANDLE_PLAY = 0.3  # share of the unlatch angle the handle turns before it moves the bolt
    LEVER_MASS = 0.2  # mass of a lever's bar [kg] (the model's)
    BOLT_SPRING = 300.0  # stiffness of the latch bolt's spring [N/m] (the model's)
    BOLT_PRELOAD = 0.005  # the bolt spring's compression with the bolt out [m]

    def __init__(self, spec: DoorSpec) -> None:
        self.spec = spec
        s = spec
        self.sy = 1.0 if s.hinge == "right" else -1.0
        self.sx = 1.0 if s.opening == "push" else -1.0
        half_w, t_w = s.width / 2, s.wall_thickness / 2
        # The leaf is flush with the wall face on its opening side; the hinge axis runs along
        # the leaf's outer corner there, on the jamb's edge.
        self.hinge_pos = np.array([self.sx * t_w, -self.sy * half_w, 0.0])
        self.leaf_width = s.width - 2 * self.GAP
        # In the leaf frame (doorway-aligned, at the hinge) the leaf spans these ranges.
        self.leaf_x = (-s.thickness, 0.0) if self.sx > 0 else (0.0, s.thickness)
        y0, y1 = self.GAP, self.GAP + self.leaf_width
        self.leaf_y = (y0, y1) if self.sy > 0 else (-y1, -y0)
        self.leaf_z = (0.01, s.height - 0.005)
        # Robot-side face of the leaf (x in the leaf frame).
        self.robot_face_x = self.leaf_x[0]
        # Hinge joint axis: positive angle opens the door.
        self.hinge_axis = np.array([0.0, 0.0, -self.sx * self.sy])
        # Handle axis (in the leaf frame): at the lever bar's depth in front of the robot face.
        latch_edge_y = self.sy * (self.GAP + self.leaf_width)
        self.handle_pos = np.array(
            [
                self.robot_face_x - s.handle_standoff,
                latch_edge_y - self.sy * s.handle_backset,
                s.handle_height,
            ]
        )
        # handle_axis orientation: x = rotation axis with positive = press down, y along the
        # lever to its free end (toward the hinge), z = x × y = down.
        y_h = np.array([0.0, -self.sy, 0.0])
        z_h = np.array([0.0, 0.0, -1.0])
        x_h = np.cross(y_h, z_h)
        self.R_leaf_handle = np.column_stack([x_h, y_h, z_h])
        # Where the hand grips: on the lever's bar, or on the knob's axis.
        self.grip_offset = s.lever_length - 0.035 if s.handle_type == "lever" else 0.0
        # The latch bolt slides along the leaf toward the latch edge (+sy direction).
        self.bolt_pos = np.array(
            [
                (self.leaf_x[0] + self.leaf_x[1]) / 2,
                latch_edge_y,
                s.handle_height - 0.06,
            ]
        )
        self.bolt_axis = np.array([0.0, self.sy, 0.0])
        # The handle turns freely for its first HANDLE_PLAY share of the unlatch angle, then
        # pulls the bolt back so that it clears the strike 1 mm past the unlatch angle.
        overlap = self.BOLT_THROW - self.GAP
        self.handle_play = self.HANDLE_PLAY * s.unlatch_angle
        self.bolt_per_rad = (overlap + 0.001) / (s.unlatch_angle - self.handle_play)
        # Marker (AR code) centre on the robot-side face, 0.25 m above the handle.
        self.marker_pos = np.array(
            [self.robot_face_x - 0.001, self.handle_pos[1], s.handle_height + 0.25]
        )

    # -- poses in the doorway frame (closed door, handle at rest) --------------------------
    @property
    def T_doorway_hinge(self) -> pin.SE3:
        """The `doors` frame: bottom of the hinge axis, doorway-aligned axes."""
        return pin.SE3(np.eye(3), self.hinge_pos.copy())

    def T_doorway_leaf(self, angle: float = 0.0) -> pin.SE3:
        """The leaf frame (at the hinge, doorway-aligned when closed) at a door angle [rad]."""
        R = pin.AngleAxis(angle, self.hinge_axis).matrix()
        return pin.SE3(R, self.hinge_pos.copy())

    @property
    def T_hinge_handle_axis(self) -> pin.SE3:
        """`handle_axis` in `doors` (closed door, handle at rest)."""
        return pin.SE3(self.R_leaf_handle.copy(), self.handle_pos.copy())

    @cached_property
    def handle_rest_angle(self) -> float:
        """Where the lever rests, turned down from its design angle [rad] (0 for a knob).

        The return spring holds the lever up against its stop (the spring's 0.3 rad preload)
        unless it is weaker than the bar's weight: a lever with little or no spring sags until
        the latch bolt's spring, pulled through the handle past its play, balances the bar's
        weight (or to the handle's stop). The static balance of the model's handle: the bar's
        weight at half its length (`LEVER_MASS`), the spring, and the bolt's spring
        (`BOLT_SPRING`, `BOLT_PRELOAD`) through `bolt_per_rad`.
        """
        s = self.spec
        if s.handle_type != "lever":
            return 0.0
        stop = 0.01 if s.latch == "locked" else s.handle_stop  # (as the model's joint range)
        weight = self.LEVER_MASS * 9.81 * s.lever_length / 2
        # How far the bolt is held back before the handle takes it [m] (an unlatched door's
        # bolt rests against its retracted stop).
        held = self.BOLT_THROW - self.GAP + 0.002 if s.latch == "unlatched" else 0.0

        def torque(theta: float) -> float:
            pulled = max(0.0, self.bolt_per_rad * (theta - self.handle_play) - held)
            bolt = self.bolt_per_rad * self.BOLT_SPRING * (self.BOLT_PRELOAD + held + pulled)
            bolt = bolt if pulled > 0 else 0.0
            return weight * math.cos(theta) - s.handle_spring * (theta + 0.3) - bolt

        if torque(0.0) <= 0.0:
            return 0.0
        if torque(stop) >= 0.0:
            return stop
        lo, hi = 0.0, stop
        for _ in range(50):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if torque(mid) > 0.0 else (lo, mid)
        return (lo + hi) / 2

    @property
    def T_hinge_handle_rest(self) -> pin.SE3:
        """`handle_axis` in `doors` as the lever rests (closed door): `T_hinge_handle_axis`
        turned about its x by `handle_rest_angle` (what a camera sees)."""
        R = pin.AngleAxis(self.handle_rest_angle, np.array([1.0, 0.0, 0.0])).matrix()
        return self.T_hinge_handle_axis * pin.SE3(R, np.zeros(3))

    @property
    def T_handle_axis_grip(self) -> pin.SE3:
        """`handle_grip` in `handle_axis`: along y only."""
        return pin.SE3(np.eye(3), np.array([0.0, self.grip_offset, 0.0]))

    @property
    def T_hinge_marker(self) -> pin.SE3:
        """`ar_code` in `doors`: z out of the marker toward the robot, y up."""
        z = np.array([-self.sx, 0.0, 0.0])
        y = np.array([0.0, 0.0, 1.0])
        R = np.column_stack([np.cross(y, z), y, z])
        return pin.SE3(R, self.marker_pos.copy())

    def T_doorway_grip(self, door_angle: float = 0.0, handle_angle: float = 0.0) -> pin.SE3:
        """Where the grip point is for a door angle and a handle angle [rad]."""
        R_turn = pin.AngleAxis(handle_angle, np.array([1.0, 0.0, 0.0])).matrix()
        T_turn = pin.SE3(R_turn, np.zeros(3))
        return (
            self.T_doorway_leaf(door_angle)
            * self.T_hinge_handle_axis
            * T_turn
            * self.T_handle_axis_grip
        )

    @property
    def doorway_half_width(self) -> float:
        """Half the clear width of the doorway [m]."""
        return self.spec.width / 2
