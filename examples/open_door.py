"""Open the default door (the thesis' door: push, handle on the left, 0.9 m) with the PR2.

Prints the protocol messages and the states as they pass (with simulation time), writes a video
(`out/open_door.mp4`, from a camera that sees robot and door) and a plot (`out/open_door.png`:
base path from above with the door's swing; door, handle and base speed over time, states as
bands).

    python examples/open_door.py [--profile fast] [--opens pull] [--hinge left]
        [--start=-1.8,0.3,0] [--out out] [--no-video]

`--opens pull` opens a pull door (the leaf swings towards the robot: unlatched and pulled ajar
by the handle, taken by its edge, swung wide with arm and base, passed beside its back face).

(A start pose with a leading minus needs `=`: `--start=-1.8,0.3,0`; argparse would take
`--start -1.8,0.3,0` for an option.)
"""

from __future__ import annotations

import argparse
import logging
import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import dooropen
from dooropen.door import HINGE_SIDES, OPENINGS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", choices=("thesis", "fast"), default="thesis")
    parser.add_argument(
        "--start",
        default="-1.8,0.3,0.0",
        help="X,Y,YAW in the doorway frame [m,m,rad], x < -0.45; write --start=-1.8,0.3,0",
    )
    parser.add_argument("--opens", choices=OPENINGS, default="push", help="push or pull door")
    parser.add_argument("--hinge", choices=HINGE_SIDES, default="right", help="seen from the robot")
    parser.add_argument("--out", type=Path, default=Path("out"))
    parser.add_argument("--no-video", action="store_true")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    start = tuple(float(v) for v in args.start.split(","))

    video = None if args.no_video else args.out / "open_door.mp4"
    if video is not None:  # no GL context made here: the render processes fork from this one
        video.unlink(missing_ok=True)

    door = dooropen.DoorSpec(opening=args.opens, hinge=args.hinge)  # 0.9 m, latched, a lever
    print(
        f"door: {door.width} m, hinge {door.hinge} (handle on the "
        f"{'left' if door.hinge == 'right' else 'right'}), {door.opening}, {door.latch}; "
        f"start {start} ({args.profile} profile)"
    )
    result = dooropen.open_door(
        door,
        start=start,  # type: ignore[arg-type]
        profile=args.profile,
        video=video,
        plot=args.out / "open_door.png",
        on_state=lambda s, t: print(f"[{t:6.2f} s] state {s.value}"),
        on_progress=lambda p: print(f"[{p.stamp:6.2f} s] >> {p.status.value} {p.reason}"),
    )
    print(f"\n{result.status} {result.reason}")
    t_opt = result.time_from_optimal_s
    opt = "-" if t_opt is None else f"{t_opt:.1f}"
    print(
        f"  sim time {result.sim_time_s:.1f} s (from the optimal pose to 0.5 m past: "
        f"{opt} s), "
        f"wall {result.wall_time_s:.1f} s, {result.realtime_factor:.1f}x real time"
        + (" (video rendering included)" if video is not None else "")
    )
    print(
        f"  base {result.base_past_doorway_m:.2f} m past the doorway, door opened to "
        f"{result.door_angle_max_rad:.2f} rad, latch released: {result.latch_released}, "
        f"max frame contact {result.max_frame_contact_N:.0f} N"
    )
    if video is not None and not video.exists():  # rendering needs an OpenGL context
        print(  # (EGL on a headless machine); the warning above says what failed
            "  video skipped; to get it: apt-get install -y libegl1 libegl-mesa0 "
            "libgl1-mesa-dri (scripts/install.sh does it), and MUJOCO_GL=egl"
        )
    elif video is not None:
        print(f"  video: {video}")
    print(f"  plot: {args.out / 'open_door.png'}")


if __name__ == "__main__":
    main()
