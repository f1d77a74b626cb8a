"""Values of the opener: its states, its configuration and what it reports.

`State` names every state any door strategy uses (the thesis' Figure 4.2 plus the protocol's
ends); each strategy's transition table uses a subset. `OpenerConfig` holds the parameters of
the sequence, validated on construction; `OpenerResult` is what a run reports.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

from dooropen.driving import FAST, THESIS, DriveProfile
from dooropen.exceptions import DoorOpenError, InvalidSpecError
from dooropen.messages import Progress, ProgressStatus

__all__ = ["CheckError", "OpenerConfig", "OpenerResult", "State", "StateRecord"]


class State(enum.Enum):
    """States of the door-opening machines (the thesis' Figure 4.2, plus the protocol's ends)."""

    IDLE = "idle"
    VALIDATING = "validating"
    PREPARING = "preparing"
    APPROACHING = "approaching"
    PREGRASPING = "pregrasping"
    GRASPING = "grasping"
    TURNING_HANDLE = "turning_handle"
    PUSHING_DOOR = "pushing_door"
    PUSHING_LEAF = "pushing_leaf"  # no strategy since `push_ajar` meets the leaf coming forward
    PULLING_DOOR = "pulling_door"
    HOOKING_EDGE = "hooking_edge"
    SWINGING_DOOR = "swinging_door"
    LETTING_GO = "letting_go"
    HANDING_OVER = "handing_over"
    ENTERING_GAP = "entering_gap"
    DRIVING_HOLDING = "driving_holding"
    CLOSING_BEHIND = "closing_behind"
    RELEASING = "releasing"
    ARM_FORWARD = "arm_forward"
    DRIVING_THROUGH = "driving_through"
    SUCCEEDED = "succeeded"
    FAILED = "failed"
    REJECTED = "rejected"


S = State
TERMINAL = (S.SUCCEEDED, S.FAILED, S.REJECTED)

#: Longest simulation time per state [s] (the default of `OpenerConfig.deadlines`).
DEFAULT_DEADLINES: dict[State, float] = {
    S.PREPARING: 15.0,
    S.APPROACHING: 90.0,
    S.PREGRASPING: 10.0,
    S.GRASPING: 14.0,
    S.TURNING_HANDLE: 6.0,
    S.PUSHING_DOOR: 6.0,
    S.PUSHING_LEAF: 12.0,
    S.PULLING_DOOR: 6.0,
    S.HOOKING_EDGE: 12.0,
    S.SWINGING_DOOR: 30.0,
    S.LETTING_GO: 10.0,
    S.HANDING_OVER: 20.0,
    S.ENTERING_GAP: 30.0,
    S.DRIVING_HOLDING: 20.0,
    S.CLOSING_BEHIND: 60.0,
    S.RELEASING: 8.0,
    S.ARM_FORWARD: 10.0,
    S.DRIVING_THROUGH: 40.0,
}


@dataclass(frozen=True)
class OpenerConfig:
    """Parameters of the opening sequence.

    Attributes:
        drive: Base driving profile (`THESIS`: 0.15 m/s, 0.75 rad/s; `FAST`: 0.5 m/s).
        arm_speed: Share of the URDF joint velocity limits used by free arm motions.
        arm_acc: Joint acceleration limit of arm motions [rad/s²].
        contact_time: Duration of each contact motion (approach, turn, push) [s].
        settle: Time given to the servos after each arm motion [s].
        reach: Distance along the door normal from the base to the handle's grip at the
            optimal pose [m].
        staging: The base faces the door this far behind the optimal pose, then drives
            straight to it [m] (below the driver's 0.5 m omnidirectional radius).
        pregrasp_distance: Pre-grasp stand-off before the handle [m] (thesis: about 0.2).
        push_angle: Door angle the hand pushes it open to before letting go [rad]; the arm in
            front and the base push it the rest of the way.
        min_push_fraction: Shortest feasible share of that push accepted (the door only has
            to be clear of the latch).
        hold_handle: Latched push doors keep the hand on the handle while the base drives
            forward (`push_hold`, the default, `--push hold`: faster, and as reliable as
            releasing first on the matrix' latched push doors and under the perception error
            of `benchmarks/robustness.py`) wherever that is safe, decided from the geometry
            before anything moves (`kinds.select_strategy`): doorways narrower than
            `kinds.HOLD_MIN_WIDTH` (the arm holding the handle meets the wall) and handles the
            held hand would swing within the frame guard's clearance of the latch-side jamb
            (`hold_reach.hold_problem`: a knob with a small backset, a lever turned far)
            release first. False (`--push release`): every latched push door releases the
            handle before driving (`push_lever`, the thesis' sequence).
        hold_angle: Door angle the hand pushes it open to while the base drives [rad].
        pull_prop: Pull doors are never let go of (`pull_spring`, the default: two arms and
            the base take turns holding the leaf, so a closer cannot shut it); False: the
            hand changes from the handle to the edge and lets go before passing
            (`pull_lever`, which a closer defeats). See `dooropen.opener.spring`.
        close_behind: Once through a push door, close it behind (`CLOSING_BEHIND`).
        drive_past: How far past the `doors` frame the base drives [m].
        drive_overlap: Share of the arm's move to the front during which the base already
            drives through (0: one after the other, as the thesis). `fast` drives 0.5 of it
            (the base covers about 0.25 m before the arm is in front); the thesis' slower
            base 0.8 of the longer move covers about as much.
        arm_while_driving: The working arm comes to its ready pose while the base drives to
            the staging pose, when the wall stays out of the arm's reach (False: one after
            the other, as the thesis).
        omni_approach: Drive to the staging and optimal poses straight, turning on the way
            (the base is holonomic; the turn ends at the staging pose at the latest), instead
            of facing the goal, driving, then turning as the thesis.
        through_past: Driving through ends well once the base (in odometry, from the door
            frames) is at least this far past the doorway's far face [m], inside the corridor
            (the protocol needs 0.5 m; the rest covers perception and odometry error).
        through_corridor: ... and its centre at most this far from the doorway's centre line,
            as a share of half the doorway's width.
        gripper_effort: Squeeze on the handle per fingertip [N].
        max_retries: Grasp attempts after the first.
        deadlines: Longest simulation time per state [s].
    """

    drive: DriveProfile = THESIS
    arm_speed: float = 0.8
    arm_acc: float = 5.0
    contact_time: float = 1.0
    settle: float = 0.08
    reach: float = 0.68
    staging: float = 0.45
    pregrasp_distance: float = 0.2
    push_angle: float = 0.12
    min_push_fraction: float = 0.5
    hold_handle: bool = True
    hold_angle: float = 0.5
    pull_prop: bool = True
    close_behind: bool = False
    drive_past: float = 0.62
    through_past: float = 0.5
    through_corridor: float = 0.5
    drive_overlap: float = 0.8
    arm_while_driving: bool = True
    omni_approach: bool = True
    gripper_effort: float = 60.0
    max_retries: int = 3
    deadlines: dict[State, float] = field(default_factory=lambda: dict(DEFAULT_DEADLINES))

    def __post_init__(self) -> None:
        problems = []
        for name in (
            "arm_acc",
            "contact_time",
            "reach",
            "pregrasp_distance",
            "push_angle",
            "hold_angle",
            "drive_past",
            "through_past",
            "gripper_effort",
        ):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                problems.append(f"{name} must be a finite number > 0, got {v!r}")
        for name in ("arm_speed", "min_push_fraction", "through_corridor"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and 0 < v <= 1):
                problems.append(f"{name} must be in (0, 1], got {v!r}")
        for name in ("settle", "staging"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                problems.append(f"{name} must be a finite number >= 0, got {v!r}")
        if not 0 <= self.drive_overlap < 1:
            problems.append(f"drive_overlap must be in [0, 1), got {self.drive_overlap!r}")
        if not (isinstance(self.max_retries, int) and 0 <= self.max_retries <= 5):
            problems.append(f"max_retries must be an int in [0, 5], got {self.max_retries!r}")
        missing = [st.value for st in DEFAULT_DEADLINES if st not in self.deadlines]
        if missing:
            problems.append(f"deadlines missing for {missing}")
        bad = [k.value for k, v in self.deadlines.items() if not (math.isfinite(v) and v > 0)]
        if bad:
            problems.append(f"deadlines must be finite and > 0 s: {bad}")
        if problems:
            raise InvalidSpecError(problems)

    @classmethod
    def for_profile(cls, name: str) -> OpenerConfig:
        """The configuration of a named profile, `thesis` or `fast`."""
        if name == "thesis":
            return cls()
        if name == "fast":
            return cls(drive=FAST, arm_speed=1.0, arm_acc=6.0, contact_time=0.7, drive_overlap=0.5)
        raise InvalidSpecError([f"unknown profile {name!r}; available: ['fast', 'thesis']"])


@dataclass(frozen=True)
class StateRecord:
    """When a state was entered and left [s, simulation time]."""

    name: str
    t_start: float
    t_end: float


@dataclass(frozen=True)
class OpenerResult:
    """What the machine reported.

    Attributes:
        status: The last protocol message's status.
        reason: Why it failed or was rejected ("" on success).
        failed_state: The state in which it failed ("" otherwise).
        progress: Every protocol message with its simulation time.
        states: Every state passed, with its times.
        retries: Retries used.
        t_optimal_pose: Simulation time at which the base stood at the optimal pose [s].
        strategy: Name of the door strategy that ran ("" if none was chosen).
        hand_on_handle_s: How long the hand held the handle while the base moved [s].
    """

    status: ProgressStatus
    reason: str
    failed_state: str
    progress: tuple[Progress, ...]
    states: tuple[StateRecord, ...]
    retries: int
    t_optimal_pose: float | None
    strategy: str = ""
    hand_on_handle_s: float = 0.0


class CheckError(DoorOpenError):
    """A state's check failed: ends the episode in FAILURE with this reason."""
