"""Command line: `python -m dooropen open [options]` opens a simulated door and reports;
`python -m dooropen sweep [options]` runs many (see `dooropen.sweeps.cli`)."""

from __future__ import annotations

import argparse
import json
import logging
import math
import sys
from collections.abc import Sequence
from typing import NoReturn

from dooropen.detector import DetectorNoise
from dooropen.door import HANDLE_TYPES, HINGE_SIDES, LATCH_STATES, OPENINGS, DoorSpec
from dooropen.exceptions import DoorOpenError, InvalidSpecError

__all__ = ["main"]


def _triple(text: str) -> tuple[float, float, float]:
    parts = text.split(",")
    try:
        vals = tuple(float(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected X,Y,YAW (three numbers), got {text!r}"
        ) from None
    if len(vals) != 3 or not all(math.isfinite(v) for v in vals):
        raise argparse.ArgumentTypeError(f"expected X,Y,YAW (three finite numbers), got {text!r}")
    return vals  # type: ignore[return-value]


def _bias(text: str) -> tuple[float, float, float]:
    try:
        vals = tuple(float(p) for p in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected DX,DY,DZ (three numbers), got {text!r}"
        ) from None
    if len(vals) != 3 or not all(math.isfinite(v) and abs(v) <= 0.2 for v in vals):
        raise argparse.ArgumentTypeError(
            f"expected DX,DY,DZ (three finite numbers within ±0.2 m), got {text!r}"
        )
    return vals  # type: ignore[return-value]


def _nonneg(text: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(v) and v >= 0):
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0, got {text!r}")
    return v


def _seed(text: str) -> int:
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer seed, got {text!r}") from None
    if not 0 <= v < 2**32:
        raise argparse.ArgumentTypeError(f"the seed must be in [0, 2**32 - 1], got {v}")
    return v


class _Parser(argparse.ArgumentParser):
    """Errors are one line on stderr (with `--json` one JSON object on stdout), exit status 2."""

    json_errors = False  # set by `main` for the whole parse (subcommand parsers included)

    def error(self, message: str) -> NoReturn:
        _fail(f"{self.prog}: error: {message}", 2)


def _fail(message: str, status: int) -> NoReturn:
    line = " ".join(message.split())  # one line, whatever the message held
    if _Parser.json_errors:
        kind = "BAD_INFO" if status == 2 else "ERROR"
        print(json.dumps({"status": kind, "error": line}), flush=True)
    else:
        print(line, file=sys.stderr, flush=True)
    raise SystemExit(status)


def _parser() -> argparse.ArgumentParser:
    p = _Parser(prog="python -m dooropen", description="Open a simulated door with a PR2.")
    sub = p.add_subparsers(dest="command", required=True)
    o = sub.add_parser(
        "open",
        help="open a door and drive through it",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    d = DoorSpec()
    o.add_argument(
        "--width",
        type=float,
        default=d.width,
        help="clear width of the doorway [m] (the leaf is 6 mm narrower)",
    )
    o.add_argument("--height", type=float, default=d.height, help="doorway height [m]")
    o.add_argument(
        "--hinge",
        choices=HINGE_SIDES,
        default=d.hinge,
        help="side of the hinge seen from the robot looking through the doorway; the handle is "
        "on the other side: the default right puts it on the left",
    )
    o.add_argument("--opens", choices=OPENINGS, default=d.opening, help="push or pull")
    o.add_argument("--latch", choices=LATCH_STATES, default=d.latch, help="the real latch")
    o.add_argument(
        "--handle-height",
        type=float,
        default=d.handle_height,
        help="height of the handle's axis [m]",
    )
    o.add_argument(
        "--unlatch-angle",
        type=float,
        default=d.unlatch_angle,
        help="handle angle past which the bolt clears the strike [rad]",
    )
    o.add_argument("--handle", choices=HANDLE_TYPES, default=d.handle_type, help="lever or knob")
    o.add_argument(
        "--handle-backset",
        type=float,
        default=d.handle_backset,
        help="handle axis from the leaf's latch edge [m] (knobs need >= 0.08)",
    )
    o.add_argument(
        "--closer", type=float, default=d.closing_spring, metavar="K", help="door closer [N·m/rad]"
    )
    o.add_argument(
        "--push",
        choices=("hold", "release"),
        default=None,
        help="latched push doors: keep the hand on the handle while the base drives (hold, the "
        "default where the held hand clears the latch-side jamb and the doorway is >= 0.8 m; "
        "else release) or always let go first (release)",
    )
    o.add_argument(
        "--close-behind",
        action="store_true",
        help="once through a push door, close it behind (JSON closed_behind: shut and latched)",
    )
    o.add_argument(
        "--start",
        type=_triple,
        default=(-1.8, 0.3, 0.0),
        help="start pose X,Y,YAW in the doorway frame [m,m,rad], x < -0.45 "
        "(write --start=-1.8,0.3,0)",
    )
    o.add_argument(
        "--profile",
        choices=("thesis", "fast"),
        default="thesis",
        help="speeds: thesis (base 0.15 m/s, 0.75 rad/s) or fast (0.5 m/s, 1 rad/s, faster arm)",
    )
    o.add_argument(
        "--noise-pos", type=_nonneg, default=0.0, help="perception σ position at 2 m [m]"
    )
    o.add_argument("--noise-ang", type=_nonneg, default=0.0, help="perception σ angle at 2 m [rad]")
    o.add_argument(
        "--handle-bias",
        type=_bias,
        default=(0.0, 0.0, 0.0),
        metavar="DX,DY,DZ",
        help="systematic error of the perceived handle in `doors` [m]",
    )
    o.add_argument(
        "--described-latch",
        choices=LATCH_STATES,
        default=None,
        help="what the description says about the latch, when it differs from --latch",
    )
    o.add_argument("--seed", type=_seed, default=0, help="seed of every noise, in [0, 2**32)")
    o.add_argument("--video", metavar="PATH", help="write an MP4/GIF of the episode")
    o.add_argument("--plot", metavar="PATH", help="write a PNG plot of the episode")
    o.add_argument("--record", metavar="PATH", help="write a Rerun recording (.rrd)")
    o.add_argument("--viewer", action="store_true", help="show the MuJoCo viewer (needs a display)")
    o.add_argument("--json", action="store_true", help="print one JSON object")
    o.add_argument("-v", "--verbose", action="store_true", help="log the library's messages")
    from dooropen.sweeps.cli import add_parser as add_sweep

    add_sweep(sub).add_argument(
        "-v", "--verbose", action="store_true", help="log the library's messages"
    )
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Run the CLI; returns the exit status (0 success, 1 failure, 2 bad options or BAD_INFO).

    Bad options and refused descriptions end in one line (with `--json`, one JSON object),
    never a traceback (`-v` shows it for internal errors).
    """
    argv = list(sys.argv[1:] if argv is None else argv)
    _Parser.json_errors = "--json" in argv
    parser = _parser()
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING,
        format="%(levelname)s %(name)s: %(message)s",
    )
    if args.command == "sweep":
        from dooropen.sweeps.cli import run as run_sweep

        return run_sweep(args, parser)
    try:
        door = DoorSpec(
            width=args.width,
            height=args.height,
            hinge=args.hinge,
            opening=args.opens,
            latch=args.latch,
            handle_height=args.handle_height,
            unlatch_angle=args.unlatch_angle,
            closing_spring=args.closer,
            handle_type=args.handle,
            handle_backset=args.handle_backset,
        )
        DetectorNoise(args.noise_pos, args.noise_ang, args.seed)
    except InvalidSpecError as exc:
        parser.error("; ".join(exc.problems))
    from dooropen.episode import open_door  # imports MuJoCo: after the options are checked

    def on_state(state, t: float) -> None:  # type: ignore[no-untyped-def]
        if not args.json and state.value not in ("validating", "rejected"):
            print(f"[{t:7.2f} s] {state.value}", flush=True)

    def on_progress(p) -> None:  # type: ignore[no-untyped-def]
        if not args.json and p.status.value != "BAD_INFO":  # the summary line says it
            extra = f": {p.reason}" if p.reason else ""
            print(f"[{p.stamp:7.2f} s] >> {p.status.value}{extra}", flush=True)

    try:
        res = open_door(
            door,
            start=args.start,
            profile=args.profile,
            noise=(args.noise_pos, args.noise_ang),
            handle_bias=args.handle_bias,
            described_latch=args.described_latch,
            seed=args.seed,
            video=args.video,
            plot=args.plot,
            record=args.record,
            viewer=args.viewer,
            on_state=on_state,
            on_progress=on_progress,
            hold_handle=None if args.push is None else args.push == "hold",
            close_behind=args.close_behind,
        )
    except InvalidSpecError as exc:
        parser.error("; ".join(exc.problems))
    except DoorOpenError as exc:
        _fail(f"error: {type(exc).__name__}: {exc}", 1)
    except Exception as exc:  # a bug: one line, the traceback with -v
        if args.verbose:
            raise
        _fail(f"internal error: {type(exc).__name__}: {exc} (run with -v for the traceback)", 1)
    if args.json:
        print(json.dumps(res.to_dict()))
    else:
        print(
            f"{res.status}{(': ' + res.reason) if res.reason else ''} | "
            f"sim {res.sim_time_s:.1f} s, wall {res.wall_time_s:.1f} s, "
            f"base {res.base_past_doorway_m:.2f} m past the doorway, "
            f"door max {res.door_angle_max_rad:.2f} rad, "
            f"frame contact max {res.max_frame_contact_N:.0f} N, "
            f"leaf contact max {res.max_leaf_contact_N:.0f} N"
        )
    return {"SUCCESS": 0, "BAD_INFO": 2}.get(res.status, 1)


if __name__ == "__main__":
    sys.exit(main())
