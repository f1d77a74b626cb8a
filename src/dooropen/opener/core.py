"""The protocol core: one machine run from a door description to SUCCESS or FAILURE.

`DoorOpener.run` validates the description and the frames (any problem → BAD_INFO, nothing
moves), claims exclusive control of the backend, answers STARTING, picks the door's strategy
and runs its transition table (`transitions`): each state runs its step under its deadline on
simulation time, and its outcome (`done`, `retry`, `fail`) is the trigger fired next; retries
are bounded and counted. It ends with SUCCESS or FAILURE (the state and a specific reason)
and releases control. The machine reads only the robot side of the backend and the frames.
"""

from __future__ import annotations

import logging
from collections.abc import Callable

from transitions import Machine

from dooropen.backend.base import Backend
from dooropen.exceptions import DoorOpenError
from dooropen.feasibility import Feasibility, feasibility_problems, frame_problems
from dooropen.frames import FrameTree
from dooropen.kinematics import RobotModel
from dooropen.messages import DoorDescription, Progress, ProgressLog, ProgressStatus
from dooropen.opener.config import (
    TERMINAL,
    CheckError,
    OpenerConfig,
    OpenerResult,
    State,
    StateRecord,
)
from dooropen.opener.context import ODOM, OpenerContext, Perception
from dooropen.opener.hold_reach import HandleSeen
from dooropen.opener.kinds import DEFAULT_STRATEGY, select_strategy, unsupported
from dooropen.opener.strategy import Strategy

__all__ = ["REQUIRED_FRAMES", "DoorOpener"]

log = logging.getLogger(__name__)

S = State
REQUIRED_FRAMES = ("ar_code", "doors", "handle_axis", "handle_grip")


class DoorOpener:
    """The door-opening state machine.

    Args:
        backend: The robot (only its robot side is used).
        tree: The frame tree the detector published the door frames into.
        config: Parameters of the sequence.
        on_progress: Called with each protocol message (`Progress`).
        on_state: Called with each state entered (`State`, simulation time).
        robot: A kinematic model to share (built if None).
        perception: Looks again at the door on the way (e.g. the `DoorDetector`); None to
            live on the first look.
    """

    def __init__(
        self,
        backend: Backend,
        tree: FrameTree,
        config: OpenerConfig | None = None,
        *,
        on_progress: Callable[[Progress], None] | None = None,
        on_state: Callable[[State, float], None] | None = None,
        robot: RobotModel | None = None,
        perception: Perception | None = None,
    ) -> None:
        self.backend = backend
        self.tree = tree
        self.config = config or OpenerConfig()
        self.progress = ProgressLog(callback=on_progress)
        self._on_state = on_state
        self.robot = robot or RobotModel()
        self.ctx = OpenerContext(backend, tree, self.config, self.robot, perception)
        self.state: State = S.IDLE
        self.trigger: Callable[[str], bool]  # added by the Machine
        self.strategy: Strategy = DEFAULT_STRATEGY
        self.machine: Machine | None = None
        self._records: list[StateRecord] = []
        self._retries = 0
        self._unsupported: list[str] = []

    @property
    def description(self) -> DoorDescription:
        return self.ctx.description

    # -- protocol -----------------------------------------------------------------------------
    def _build(self, strategy: Strategy) -> None:
        self.strategy = strategy
        self.machine = Machine(
            model=self,
            states=strategy.states,
            initial=S.IDLE,
            transitions=[list(t) for t in strategy.transitions],
            auto_transitions=False,
            model_attribute="state",
            after_state_change="_entered",
        )

    def _emit(self, status: ProgressStatus, reason: str = "") -> None:
        msg = Progress(status, self.backend.time, reason, self.state.value)
        self.progress.append(msg)
        log.info("%s %s", status.value, reason)

    def _entered(self) -> None:
        if self._on_state is not None:
            self._on_state(self.state, self.backend.time)

    def run(self, description: DoorDescription) -> OpenerResult:
        """Open the door described by `description` (blocking, on simulation time).

        Returns:
            What the machine reported; the last progress message is SUCCESS, FAILURE or
            BAD_INFO.
        """
        if self.machine is not None:
            raise DoorOpenError(
                f"the machine already ran (state {self.state.value}); make a new one"
            )
        problems = self._validate(description)
        strategy = DEFAULT_STRATEGY
        if not problems:
            self._unsupported = unsupported(description, self.config)
            if not self._unsupported:
                strategy = select_strategy(description, self.config, self._handle_seen())
        self._build(strategy)
        self.ctx.desc = description
        self.trigger("receive")
        t0 = self.backend.time
        self._records.append(StateRecord(S.VALIDATING.value, t0, t0))
        if problems:
            self._emit(ProgressStatus.BAD_INFO, "; ".join(problems))
            self.trigger("invalid")
            return self._result("; ".join(problems), S.VALIDATING.value, ProgressStatus.BAD_INFO)
        owner = f"DoorOpener@{id(self):x}"
        self.backend.claim(owner)  # exclusive control from STARTING to SUCCESS/FAILURE
        self._emit(ProgressStatus.STARTING)
        self.trigger("valid")
        reason, failed = "", ""
        try:
            while self.state not in TERMINAL:
                reason, failed = self._step(reason, failed)
        except Exception as exc:  # a bug: still answer the protocol, then let it surface
            self._emit(ProgressStatus.FAILURE, f"{self.state.value}: internal error: {exc!r}")
            raise
        finally:
            self.backend.release(owner)
        if self.state is S.SUCCEEDED:
            self._emit(ProgressStatus.SUCCESS)
            return self._result("", "", ProgressStatus.SUCCESS)
        self._emit(ProgressStatus.FAILURE, f"{failed}: {reason}")
        return self._result(reason, failed, ProgressStatus.FAILURE)

    def _step(self, reason: str, failed: str) -> tuple[str, str]:
        """Run the current state's step under its deadline and fire its outcome."""
        state = self.state
        t_enter = self.backend.time
        limit = self.config.deadlines[state]
        deadline = t_enter + limit
        try:
            if self._unsupported:  # refused before anything moves
                raise CheckError("unsupported: " + ", ".join(self._unsupported))
            outcome = self.strategy.steps[state](self.ctx, deadline)
            if self.backend.time > deadline + 1e-9:
                raise CheckError(f"deadline of {limit:.1f} s passed")
        except CheckError as exc:
            outcome, reason, failed = "fail", str(exc), state.value
        except DoorOpenError as exc:  # planning, IK, frames, driving, backend: a named failure
            outcome, reason, failed = "fail", f"{type(exc).__name__}: {exc}", state.value
        self._records.append(StateRecord(state.value, t_enter, self.backend.time))
        if outcome == "retry":
            if not any(t[0] == "retry" and t[1] is state for t in self.strategy.table):
                outcome, failed = "fail", state.value  # this strategy cannot take it again
                reason = f"{self.ctx.retry_reason} (no retry from {state.value})"
            elif self._retries >= self.config.max_retries:
                outcome, failed = "fail", state.value
                reason = f"{self.ctx.retry_reason} (after {self._retries} retries)"
            else:
                self._retries += 1
                log.info("retry %d: %s", self._retries, self.ctx.retry_reason)
        self.trigger(outcome)
        return reason, failed

    def _result(self, reason: str, failed: str, status: ProgressStatus) -> OpenerResult:
        return OpenerResult(
            status,
            reason,
            failed,
            tuple(self.progress),
            tuple(self._records),
            self._retries,
            self.ctx.t_optimal,
            self.strategy.name if status is not ProgressStatus.BAD_INFO else "",
            self.ctx.hand_on_handle_s,
        )

    def _handle_seen(self) -> HandleSeen:
        """The handle as the detector published it (the frames are there: validated)."""
        T_dh = self.tree.lookup_transform("doors", "handle_axis")
        grip = self.tree.lookup_transform("handle_axis", "handle_grip").translation
        return HandleSeen(T_dh, float(grip[1]))

    def _validate(self, d: DoorDescription) -> list[str]:
        problems = (
            d.validate()
            if isinstance(d, DoorDescription)
            else [f"expected a DoorDescription, got {type(d).__name__}"]
        )
        for f in REQUIRED_FRAMES:
            if not self.tree.can_transform(ODOM, f):
                problems.append(f"frame {f!r} is not in the frame tree (connected to {ODOM!r})")
        if not problems:  # the door is described: can the robot do it? (nothing moves yet)
            odom = self.backend.odometry()
            problems = frame_problems(d, self.tree, odom.stamp) or feasibility_problems(
                d,
                self.tree,
                self.robot,
                odom.T_odom_base,
                self.ctx.q_full(),
                self.config.reach,
                Feasibility(through_past=self.config.through_past),
                drive=(self.config.drive.max_lin, self.config.deadlines[S.APPROACHING]),
            )
        return problems
