"""The values an episode produces: its ground-truth time series (`Trace`) and its strict
outcome (`EpisodeResult`).

They sit below both `dooropen.episode` (which fills them) and `dooropen.recording` (which draws
them), so neither face imports the other.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

__all__ = ["EpisodeResult", "Trace"]


@dataclass
class Trace:
    """Ground-truth time series of an episode (for plots), sampled every `every` steps."""

    t: list[float] = field(default_factory=list)
    base: list[tuple[float, float, float]] = field(default_factory=list)
    speed: list[float] = field(default_factory=list)
    yaw_rate: list[float] = field(default_factory=list)
    door: list[float] = field(default_factory=list)
    handle: list[float] = field(default_factory=list)
    states: list[tuple[str, float]] = field(default_factory=list)


@dataclass(frozen=True)
class EpisodeResult:
    """The outcome of an episode, measured from the ground truth.

    Attributes:
        status: SUCCESS, FAILURE or BAD_INFO (strict: see the module docstring).
        reason: Why not SUCCESS ("" otherwise).
        machine_status: What the state machine itself reported.
        sim_time_s: Simulation time of the whole episode [s].
        wall_time_s: Wall time of the whole episode, planning included [s].
        time_from_optimal_s: From standing at the optimal pose to 0.5 m past the doorway [s],
            None if it never got there.
        base_past_doorway_m: Final distance of base_footprint past the doorway plane [m].
        inside_corridor: The final base position is within the doorway's width.
        door_angle_max_rad: Largest door angle [rad].
        handle_angle_max_rad: Largest handle angle [rad].
        latch_released: The bolt cleared the strike (its true position) before the door moved.
        max_frame_contact_N: Largest per-body, per-step sum of robot↔wall/frame forces [N].
        max_leaf_contact_N: Largest per-part, per-step robot↔leaf contact force [N]: in each
            physics step, for each part of the robot (the base, the torso, each arm's upper
            arm, forearm and hand: `backend.scene.LEAF_PARTS`), the magnitude of the net force
            of its contacts with the leaf's own geoms (the plate and the rose; the lever or
            knob, which the hand grasps, and the bolt excluded); the largest over the parts
            and the steps. A hand pushing the leaf open reads tens of N; a part striking the
            leaf is a spike of hundreds in a step or two (a single step's peak: not averaged).
        max_leaf_contact_part: The robot part of that largest force (`base`, `l_upper_arm`,
            …; "" if none).
        max_leaf_contact_t_s: Simulation time of it [s] (None if the robot never touched the
            leaf).
        max_base_speed_mps: Largest true planar base speed [m/s].
        max_base_yaw_rate_radps: Largest true yaw rate [rad/s].
        max_base_command_mps: Largest planar speed commanded to the base [m/s] (the thesis'
            cap limits this; the true speed adds the servo's tracking error).
        max_base_command_yaw_radps: Largest yaw rate commanded to the base [rad/s].
        time_to_past_s: From the start pose to 0.5 m past the doorway inside its corridor
            (true pose) [s], None if it never got there.
        states: Each state with its start and end [s].
        progress: The protocol messages with their simulation time.
        retries: Retries the machine used.
        start: Start pose (x, y, yaw) in the doorway frame.
        profile: `thesis` or `fast`.
        door_kind: The kind of door (`DoorSpec.kind`, e.g. `push/right/lever/latched`).
        strategy: The opener's strategy for it (`push_lever`, …; "" if none ran).
        hand_on_handle_s: How long the hand held the handle while the base moved [s]
            (`push_hold`; 0 for the strategies that let go first).
        max_hand_force_N: Largest wrist force beyond the hand's weight while turning the
            handle and pushing the door [N].
        max_handle_torque_Nm: Largest torque of the robot on the lever about its axis [N·m].
        observations: How often the door's marker was seen (the first description included).
        closed_behind: Asked to close the door behind: whether it ended shut (hinge below
            0.02 rad) with the bolt in the strike (ground truth; a door whose bolt is held back,
            `latch="unlatched"`, only shut); None if not asked.
        closing_behind_s: How long closing it behind took, from the end of driving through
            [s] (None if it did not run).
    """

    status: str
    reason: str
    machine_status: str
    sim_time_s: float
    wall_time_s: float
    time_from_optimal_s: float | None
    base_past_doorway_m: float
    inside_corridor: bool
    door_angle_max_rad: float
    handle_angle_max_rad: float
    latch_released: bool
    max_frame_contact_N: float
    max_base_speed_mps: float
    max_base_yaw_rate_radps: float
    states: tuple[dict[str, Any], ...]
    progress: tuple[dict[str, Any], ...]
    retries: int
    start: tuple[float, float, float]
    profile: str
    door_kind: str = ""
    strategy: str = ""
    hand_on_handle_s: float = 0.0
    max_hand_force_N: float = 0.0
    max_handle_torque_Nm: float = 0.0
    observations: int = 0
    max_base_command_mps: float = 0.0
    max_base_command_yaw_radps: float = 0.0
    closed_behind: bool | None = None
    closing_behind_s: float | None = None
    time_to_past_s: float | None = None
    max_leaf_contact_N: float = 0.0
    max_leaf_contact_part: str = ""
    max_leaf_contact_t_s: float | None = None

    @property
    def realtime_factor(self) -> float:
        """Simulation time per wall time."""
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else math.inf

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict."""
        d = asdict(self)
        d["realtime_factor"] = self.realtime_factor
        return d
