"""Base driving on odometry (dooropen.driving) on the MuJoCo backend.

Every motion test checks the caps twice: every command the driver sends (wrapping the
backend's `set_base_velocity`: speed, yaw rate and their rate of change) and the base's
measured velocity after every physics step (a step hook). Final poses are checked against the
backend's ground truth, which only the tests read.
"""

from __future__ import annotations

import ast
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend, OdometryNoise
from dooropen.detector import DoorDetector
from dooropen.driving import (
    BASE_FRAME,
    FAST,
    ODOM_FRAME,
    PROFILES,
    REASONS,
    THESIS,
    BaseDriver,
    DriveError,
    DriveProfile,
    DriveResult,
    TimedPath,
    arc_path,
    profile,
    sampled_path,
)
from dooropen.exceptions import InvalidSpecError
from dooropen.frames import FrameTree, planar_se3
from dooropen.kinematics import RobotModel
from dooropen.safety import SafetyLimits, SafetyMonitor

DEG = math.pi / 180
MEASURED_REL_TOL = 0.01  # the velocity servos' response may exceed a command by this share ...
MEASURED_ABS_TOL = 1e-3  # ... plus this [m/s or rad/s]


def _wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


class CapMonitor:
    """Records every base command and the measured base velocity after every physics step."""

    def __init__(self, b: MuJoCoBackend, p: DriveProfile) -> None:
        self.b, self.p = b, p
        self.commands: list[tuple[float, float, float, float]] = []  # (t, vx, vy, wz)
        self.max_meas = [0.0, 0.0]
        self.poses: list[tuple[float, float, float]] = []  # true poses after every step
        send = b.set_base_velocity

        def recording(vx: float, vy: float, wz: float) -> None:
            self.commands.append((b.time, vx, vy, wz))
            send(vx, vy, wz)

        b.set_base_velocity = recording  # type: ignore[method-assign]
        b.add_step_hook(after=self._after)

    def _after(self, b: MuJoCoBackend) -> None:
        # The servo's true response (odometry's reported velocity carries its noise model).
        vx, vy, wz = b.ground_truth.base_velocity()
        self.max_meas[0] = max(self.max_meas[0], math.hypot(vx, vy))
        self.max_meas[1] = max(self.max_meas[1], abs(wz))
        self.poses.append(b.ground_truth.base_pose())

    def check(self) -> None:
        p = self.p
        assert self.commands, "no command was sent"
        c = np.array(self.commands)
        speed = np.hypot(c[:, 1], c[:, 2])
        assert speed.max() <= p.max_lin + 1e-9
        assert np.abs(c[:, 3]).max() <= p.max_ang + 1e-9
        dt = np.diff(c[:, 0])
        dv = np.hypot(np.diff(c[:, 1]), np.diff(c[:, 2]))
        dw = np.abs(np.diff(c[:, 3]))
        assert np.all(dv <= p.max_lin_acc * dt + 1e-9)
        assert np.all(dw <= p.max_ang_acc * dt + 1e-9)
        assert self.max_meas[0] <= p.max_lin * (1 + MEASURED_REL_TOL) + MEASURED_ABS_TOL
        assert self.max_meas[1] <= p.max_ang * (1 + MEASURED_REL_TOL) + MEASURED_ABS_TOL
        assert abs(c[-1, 1]) + abs(c[-1, 2]) + abs(c[-1, 3]) == 0.0, "did not end at rest"


def _setup(
    p: DriveProfile = THESIS, start: tuple[float, float, float] = (-2.0, 0.0, math.pi), **kw: object
) -> tuple[MuJoCoBackend, BaseDriver, CapMonitor]:
    b = MuJoCoBackend(start=start, **kw)  # type: ignore[arg-type]
    d = BaseDriver(b, FrameTree(), p)
    return b, d, CapMonitor(b, p)


def _true_in_start_frame(b: MuJoCoBackend, start: tuple[float, float, float]) -> np.ndarray:
    """The true displacement (dx, dy) in the start base frame and the true yaw change."""
    x, y, yaw = b.ground_truth.base_pose()
    p = planar_se3(*start).actInv(np.array([x, y, 0.0]))
    return np.array([p[0], p[1], _wrap(yaw - start[2])])


# -- profiles and values --------------------------------------------------------------------
def test_profiles_are_the_thesis_and_the_pr2_limits() -> None:
    assert (THESIS.max_lin, THESIS.max_ang) == (0.15, 0.75)
    assert (FAST.max_lin, FAST.max_ang, FAST.max_lin_acc, FAST.max_ang_acc) == (0.5, 1.0, 0.8, 1.5)
    assert profile("thesis") is THESIS and profile("fast") is FAST
    assert set(PROFILES) == {"thesis", "fast"}
    with pytest.raises(InvalidSpecError, match=r"available: \['fast', 'thesis'\]"):
        profile("turbo")
    b = MuJoCoBackend()
    assert BaseDriver(b, profile="fast").profile is FAST
    assert BaseDriver(b).profile is THESIS
    assert BaseDriver(b).steps_per_tick == 10


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("max_lin", -0.1),
        ("max_ang", 0.0),
        ("max_lin_acc", math.nan),
        ("pos_tol", math.inf),
        ("control_period", True),
        ("min_lin", 0.2),
        ("path_speed_fraction", 1.5),
    ],
)
def test_profile_validation_rejects_bad_values(field: str, value: object) -> None:
    with pytest.raises(InvalidSpecError, match=field):
        dataclasses.replace(THESIS, **{field: value})


def test_stall_detection_can_be_turned_off() -> None:
    assert dataclasses.replace(THESIS, stall_time=math.inf).stall_time == math.inf


def test_bad_inputs_raise_at_once() -> None:
    b, d, _ = _setup()
    with pytest.raises(InvalidSpecError, match="angle"):
        d.turn(math.nan)
    with pytest.raises(InvalidSpecError, match="deadline"):
        d.drive(0.1, 0.0, deadline=-1.0)
    with pytest.raises(InvalidSpecError, match="point"):
        d.drive_to_target((1.0,), ODOM_FRAME)
    with pytest.raises(InvalidSpecError, match="at the base"):
        d.face_target((0.0, 0.0), BASE_FRAME)
    with pytest.raises(InvalidSpecError, match="heading"):
        arc_path((0, 0), 1.0, 0.0, 1.0, 0.0, THESIS, heading="sideways")  # type: ignore[arg-type]
    with pytest.raises(InvalidSpecError, match="increasing"):
        sampled_path([0.0, 0.0], [[0, 0, 0], [1, 0, 0]])
    assert b.commands_sent == 0


def test_result_check_raises_with_the_reason() -> None:
    ok = DriveResult("drive", True, "reached", 0.001, 0.0, 1.0, 0.15, 0.0)
    assert ok.check() is ok
    bad = dataclasses.replace(ok, reached=False, reason="stalled")
    with pytest.raises(DriveError, match=r"drive stopped \(stalled\)") as exc:
        bad.check()
    assert exc.value.result is bad
    assert set(REASONS) == {"reached", "deadline", "stalled", "diverged"}


def test_driving_imports_no_mujoco_and_reads_no_ground_truth() -> None:
    import dooropen.driving as mod

    sources = sorted(Path(mod.__file__).parent.rglob("*.py"))  # every module of the package
    assert len(sources) > 1
    for path in sources:
        source = path.read_text()
        imported = set()
        for node in ast.walk(ast.parse(source)):
            if isinstance(node, ast.Import):
                imported |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                imported.add(node.module or "")
        assert not any(m.split(".")[0] == "mujoco" for m in imported), path
        assert "ground_truth" not in source, path


# -- turn and drive ---------------------------------------------------------------------------
@pytest.mark.parametrize("angle_deg", [90, -90, 180, -180])
def test_turn_ends_within_1_degree(angle_deg: float) -> None:
    start = (-2.0, 0.0, 0.3)
    b, d, mon = _setup(start=start)
    r = d.turn(angle_deg * DEG)
    assert r.reached and r.reason == "reached", r
    true = _true_in_start_frame(b, start)
    assert abs(_wrap(true[2] - angle_deg * DEG)) < 1 * DEG
    assert math.hypot(true[0], true[1]) < 0.005  # turns in place
    assert r.max_yaw_rate == pytest.approx(THESIS.max_ang)
    mon.check()


@pytest.mark.parametrize("p", [THESIS, FAST], ids=lambda p: p.name)
@pytest.mark.parametrize(
    ("dx", "dy"),
    [(1.0, 0.0), (0.0, 0.5), (0.7 / math.sqrt(2), -0.7 / math.sqrt(2))],
    ids=["forward_1m", "sideways_0.5m", "diagonal_0.7m"],
)
def test_drive_ends_within_1_cm(p: DriveProfile, dx: float, dy: float) -> None:
    start = (-2.0, 0.0, math.pi)  # facing away from the wall
    b, d, mon = _setup(p, start=start)
    r = d.drive(dx, dy)
    assert r.reached, r
    true = _true_in_start_frame(b, start)
    assert math.hypot(true[0] - dx, true[1] - dy) < 0.01
    assert abs(true[2]) < 0.5 * DEG  # holds the heading
    assert r.max_speed == pytest.approx(p.max_lin)
    assert r.duration < math.hypot(dx, dy) / p.max_lin + 2.5
    mon.check()


def test_driver_publishes_odometry_into_the_tree() -> None:
    b, d, _ = _setup()
    d.drive(0.2, 0.0)
    T = d.tree.lookup_transform(ODOM_FRAME, BASE_FRAME)
    assert np.allclose(T.homogeneous, b.odometry().T_odom_base.homogeneous, atol=1e-6)
    assert d.tree.latest_common_time(ODOM_FRAME, BASE_FRAME) == pytest.approx(b.time)


# -- targets in other frames -----------------------------------------------------------------
def _detected(start: tuple[float, float, float]) -> tuple[MuJoCoBackend, BaseDriver, CapMonitor]:
    b, d, mon = _setup(start=start)
    DoorDetector(b, b.door_spec).detect(d.tree)
    return b, d, mon


def test_face_target_in_a_frame_of_the_detector() -> None:
    b, d, mon = _detected((-2.0, 0.8, -0.3))
    r = d.face_target((0.0, 0.0, 0.0), "handle_grip")  # z of handle_grip points down: any frame
    assert r.reached, r
    grip = DoorSpec().geometry.T_doorway_grip().translation
    x, y, yaw = b.ground_truth.base_pose()
    assert abs(_wrap(math.atan2(grip[1] - y, grip[0] - x) - yaw)) < 1 * DEG
    assert math.hypot(x + 2.0, y - 0.8) < 0.005
    mon.check()


@pytest.mark.parametrize(
    ("target", "branch"), [((-2.3, 0.25), "near"), ((-3.0, 1.0), "far")], ids=["near", "far"]
)
def test_drive_to_target_in_the_doors_frame(target: tuple[float, float], branch: str) -> None:
    start = (-2.0, 0.0, 0.0)
    b, d, mon = _detected(start)
    hinge = DoorSpec().geometry.hinge_pos  # the doors frame: doorway-aligned, at the hinge
    point = (target[0] - hinge[0], target[1] - hinge[1], 0.0)
    r = d.drive_to_target(point, "doors")
    assert r.reached, r
    x, y, yaw = b.ground_truth.base_pose()
    assert math.hypot(x - target[0], y - target[1]) < 0.01
    c = np.array(mon.commands)
    if branch == "near":  # omnidirectional, no turn
        assert abs(_wrap(yaw - start[2])) < 1 * DEG
        assert np.abs(c[:, 3]).max() < 0.05
    else:  # face it, then drive forward
        bearing = math.atan2(target[1] - start[1], target[0] - start[0])
        assert abs(_wrap(yaw - bearing)) < 1 * DEG
        moving = np.hypot(c[:, 1], c[:, 2]) > 0.02
        assert np.all(np.abs(c[moving, 2]) < 0.1 * np.abs(c[moving, 1]))  # forward, not sideways
    mon.check()


@pytest.mark.parametrize("face", [True, False])
def test_a_far_target_without_facing_it_first_is_driven_to_without_a_stop(face: bool) -> None:
    start = (-2.0, 0.0, 0.0)
    b, d, mon = _setup(start=start)
    target = (1.2, 0.03)  # in the start's base frame: far, 1.4 degrees off the heading
    r = d.drive_to_target(target, BASE_FRAME, face_within=0.0 if face else 0.1)
    assert r.reached, r
    moved = _true_in_start_frame(b, start)
    assert math.hypot(moved[0] - target[0], moved[1] - target[1]) < 0.01
    assert abs(_wrap(moved[2] - math.atan2(target[1], target[0]))) < 1 * DEG
    c = np.array(mon.commands)
    speed = np.hypot(c[:, 1], c[:, 2])
    under_way = float(c[int(np.argmax(speed > 0.015)), 0] - c[0, 0])  # [s] after the start
    top = int(np.argmax(speed))
    if face:  # turned in place first (0.72 s): nothing linear until the turn is done
        assert under_way > 0.3
    else:  # under way from the first commands, and never slower again until at speed
        assert under_way < 0.1
        assert np.all(np.diff(speed[: top + 1]) >= -1e-9)
    mon.check()


def test_go_to_pose_in_front_of_the_door_facing_it() -> None:
    b, d, mon = _detected((-2.2, -0.6, 0.8))
    g = DoorSpec().geometry
    r = d.go_to_pose(-0.9, 0.45, 0.0, "doors")  # 0.9 m before the leaf's middle, facing +x
    assert r.reached, r
    x, y, yaw = b.ground_truth.base_pose()
    assert math.hypot(x - (g.hinge_pos[0] - 0.9), y - (g.hinge_pos[1] + 0.45)) < 0.01
    assert abs(yaw) < 1 * DEG
    mon.check()
    with pytest.raises(InvalidSpecError, match="'ar_code' is not upright"):
        d.go_to_pose(0.0, 0.0, 0.0, "ar_code")


def test_targets_relative_to_the_base_are_resolved_once() -> None:
    start = (-2.0, 0.0, math.pi)
    b, d, _ = _setup(start=start)
    assert d.drive_to_target((0.3, 0.2), BASE_FRAME).reached  # the start's base frame
    assert np.allclose(_true_in_start_frame(b, start)[:2], (0.3, 0.2), atol=0.01)
    with pytest.raises(InvalidSpecError, match="cannot track"):
        d.drive_to_target((0.3, 0.0), BASE_FRAME, track=True)


def test_a_tracked_target_follows_its_frame() -> None:
    start = (-2.0, 0.0, math.pi)
    b, d, _ = _setup(start=start)
    d.tree.set_transform(ODOM_FRAME, "goal", planar_se3(0.3, 0.0, 0.0), 0.0, static=True)
    moved = []

    def move(bk: MuJoCoBackend) -> None:  # a "re-detection" 1 s into the motion
        if not moved and bk.time > 1.0:
            d.tree.set_transform(ODOM_FRAME, "goal", planar_se3(0.3, 0.2, 0.0), bk.time, True)
            moved.append(bk.time)

    b.add_step_hook(after=move)
    assert d.drive_to_target((0.0, 0.0), "goal", track=True).reached
    assert moved
    assert np.allclose(_true_in_start_frame(b, start)[:2], (0.3, 0.2), atol=0.01)


# -- noise and obstacles ---------------------------------------------------------------------
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_with_odometry_noise_the_true_error_stays_within_3_sigma(seed: int) -> None:
    noise = OdometryNoise(scale_sigma=0.01, slip_sigma=0.05, seed=seed)
    start = (-2.0, 0.0, math.pi)
    b, d, mon = _setup(start=start, odometry_noise=noise)
    dist, angle = 1.0, math.pi / 2
    assert d.drive(dist, 0.0).reached
    true = _true_in_start_frame(b, start)
    # Bound: 3 σ of the scale bias times the distance, plus the tolerance, plus 3 mm of slip.
    assert (
        math.hypot(true[0] - dist, true[1]) <= 3 * noise.scale_sigma * dist + THESIS.pos_tol + 0.003
    )
    yaw0 = b.ground_truth.base_pose()[2]
    assert d.turn(angle).reached
    turned = _wrap(b.ground_truth.base_pose()[2] - yaw0)
    assert abs(turned - angle) <= 3 * noise.scale_sigma * angle + THESIS.yaw_tol + 0.003
    mon.check()


def test_a_blocked_base_stalls_with_a_clear_reason() -> None:
    start = (-1.0, 1.5, 0.0)  # facing the wall, which the base touches at x = -0.38
    b, d, mon = _setup(start=start)
    r = d.drive(1.5, 0.0, deadline=20.0)
    assert not r.reached and r.reason == "stalled", r
    assert r.duration < 20.0
    assert any(c.kind == "wall" for c in b.ground_truth.robot_contacts())
    assert r.position_error == pytest.approx(1.5 - 0.62, abs=0.02)
    with pytest.raises(DriveError, match="stalled"):
        r.check()
    mon.check()


@pytest.mark.parametrize("p", [THESIS, FAST], ids=["thesis", "fast"])
def test_the_driver_gives_up_on_a_blocked_base_before_the_safety_monitor(
    p: DriveProfile,
) -> None:
    """Blocked, the driver's named `stalled` ends the drive; the monitor's stall stop (2 s of
    the base below a tenth of its command) never trips."""
    assert p.stall_time + p.max_lin / p.max_lin_acc < SafetyLimits().stall_time
    sim = MuJoCoBackend(start=(-1.0, 1.5, 0.0))  # facing the wall, 0.62 m away
    mon = SafetyMonitor(sim, SafetyLimits(), RobotModel())
    r = BaseDriver(mon, FrameTree(), p).drive(1.5, 0.0, deadline=20.0)
    assert not r.reached and r.reason == "stalled", r
    assert mon.t_tripped is None
    assert any(c.kind == "wall" for c in sim.ground_truth.robot_contacts())
    mon.step(250)  # half a second on: the base is stopped and nothing trips
    assert mon.t_tripped is None and sim.odometry().speed < 0.01


def test_a_blocked_base_without_stall_detection_stops_at_its_deadline() -> None:
    p = dataclasses.replace(THESIS, stall_time=math.inf)
    b, d, mon = _setup(p, start=(-1.0, 1.5, 0.0))
    t0 = b.time
    r = d.drive(1.5, 0.0, deadline=8.0)
    assert (r.reached, r.reason) == (False, "deadline")
    braking = THESIS.max_lin / THESIS.max_lin_acc + 2 * d.period
    assert 8.0 <= r.duration <= 8.0 + braking + 1e-9
    assert b.time - t0 == pytest.approx(r.duration)
    mon.check()


# -- paths -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("p", "heading", "side"),
    [(THESIS, "rotate", 1), (FAST, "rotate", 1), (FAST, "rotate", -1), (FAST, "fixed", 1)],
    ids=["thesis-rotate-left", "fast-rotate-left", "fast-rotate-right", "fast-fixed-left"],
)
def test_a_90_degree_arc_of_radius_0_8_stays_within_2_cm(
    p: DriveProfile, heading: str, side: int
) -> None:
    start = (-2.0, 0.0, math.pi)  # facing away from the wall; odom = the start pose
    _, d, mon = _setup(p, start=start)
    r0, sweep = 0.8, side * math.pi / 2
    center = (0.0, side * r0)  # to the robot's left (side 1) or right: it drives forward
    r = d.follow_arc(center, r0, -side * math.pi / 2, sweep, heading=heading)  # type: ignore[arg-type]
    assert r.reached and r.operation == "follow_arc", r
    assert r.path_error is not None and r.path_error < 0.02
    c_world = planar_se3(*start).act(np.array([*center, 0.0]))
    poses = np.array(mon.poses)
    radial = np.hypot(poses[:, 0] - c_world[0], poses[:, 1] - c_world[1]) - r0
    assert np.abs(radial).max() < 0.02
    end = c_world[:2] + r0 * np.array(
        [
            math.cos(start[2] + sweep - side * math.pi / 2),
            math.sin(start[2] + sweep - side * math.pi / 2),
        ]
    )
    assert np.hypot(*(poses[-1, :2] - end)) < 0.01
    yaw_change = _wrap(poses[-1, 2] - start[2])
    assert yaw_change == pytest.approx(sweep if heading == "rotate" else 0.0, abs=1 * DEG)
    mon.check()


def test_a_path_into_the_wall_ends_diverged() -> None:
    b, d, mon = _setup(start=(-1.0, 1.5, 0.0))  # the wall is 0.62 m ahead
    r = d.follow_path(TimedPath(lambda t: (0.12 * t, 0.0, 0.0), 10.0))
    assert (r.reached, r.reason) == (False, "diverged")
    assert r.path_error is not None and r.path_error > THESIS.max_path_error
    assert b.ground_truth.base_pose()[0] == pytest.approx(-0.384, abs=0.01)
    assert r.duration < 10.0
    mon.check()


def test_follow_arc_defaults_to_the_base_position_on_the_circle() -> None:
    start = (-2.0, 0.0, math.pi)
    _, d, mon = _setup(FAST, start=start)
    r = d.follow_arc((0.0, -0.5), None, None, -math.pi / 4, heading="fixed")
    assert r.reached and r.path_error is not None and r.path_error < 0.02
    poses = np.array(mon.poses)
    c_world = planar_se3(*start).act(np.array([0.0, -0.5, 0.0]))
    radial = np.hypot(poses[:, 0] - c_world[0], poses[:, 1] - c_world[1]) - 0.5
    assert np.abs(radial).max() < 0.02
    mon.check()


def test_follow_path_refuses_a_path_that_starts_elsewhere() -> None:
    b, d, _ = _setup()
    far = TimedPath(lambda t: (1.0 + 0.1 * t, 0.0, 0.0), 2.0)
    with pytest.raises(InvalidSpecError, match="from the path's start"):
        d.follow_path(far)
    assert b.commands_sent == 0


def test_follow_a_sampled_path_in_the_doors_frame() -> None:
    start = (-2.0, 0.0, 0.0)
    b, d, mon = _detected(start)
    hinge = DoorSpec().geometry.hinge_pos
    x0, y0 = start[0] - hinge[0], start[1] - hinge[1]
    times = [0.0, 3.0, 6.0]
    poses = [[x0, y0, 0.0], [x0 - 0.3, y0 + 0.2, 0.3], [x0 - 0.5, y0 + 0.1, 0.6]]
    r = d.follow_path(sampled_path(times, poses), "doors")
    assert r.reached, r
    assert r.path_error is not None and r.path_error < 0.02
    x, y, yaw = b.ground_truth.base_pose()
    assert math.hypot(x - (hinge[0] + x0 - 0.5), y - (hinge[1] + y0 + 0.1)) < 0.01
    assert yaw == pytest.approx(0.6, abs=1 * DEG)
    mon.check()


def test_a_caller_stepped_path_follower_tracks_an_arc() -> None:
    start = (-2.0, 0.0, math.pi)
    b, d, mon = _setup(FAST, start=start)
    arc = arc_path((0.0, 0.8), 0.8, -math.pi / 2, math.pi / 2, 0.0, FAST)
    follower = d.path_follower()
    dt = d.period
    n = math.ceil(arc.duration / dt) + 1
    for k in range(n):  # the caller's loop: reference + feed-forward, (arm commands), step
        ref, nxt = arc.pose(k * dt), arc.pose((k + 1) * dt)
        ff = (nxt - ref) / dt
        cmd = follower.step_toward(*ref, *ff)
        assert math.hypot(cmd.vx, cmd.vy) <= FAST.max_lin + 1e-9
        b.step(d.steps_per_tick)
    for _ in range(100):
        if not any(follower.stop()):
            break
        b.step(d.steps_per_tick)
    assert follower.max_position_error < 0.02
    c_world = planar_se3(*start).act(np.array([0.0, 0.8, 0.0]))
    poses = np.array(mon.poses)
    radial = np.hypot(poses[:, 0] - c_world[0], poses[:, 1] - c_world[1]) - 0.8
    assert np.abs(radial).max() < 0.02
    mon.check()


def test_arc_path_timing_respects_the_caps() -> None:
    for p in (THESIS, FAST):
        for heading in ("rotate", "fixed"):
            arc = arc_path((0.0, 0.0), 0.8, 0.0, math.pi / 2, 0.0, p, heading)  # type: ignore[arg-type]
            t = np.linspace(0.0, arc.duration, 2001)
            q = np.array([arc.pose(s) for s in t])
            v = np.hypot(*np.gradient(q[:, :2], t, axis=0).T)
            w = np.abs(np.gradient(q[:, 2], t))
            assert v.max() <= p.path_speed_fraction * p.max_lin + 1e-6
            assert w.max() <= p.path_speed_fraction * p.max_ang + 1e-6
            assert np.allclose(q[-1], [0.0, 0.8, math.pi / 2 if heading == "rotate" else 0.0])
