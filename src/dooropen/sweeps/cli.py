"""`python -m dooropen sweep`: the sweep runner's options (wired into `dooropen.cli`)."""

from __future__ import annotations

import argparse
import json
from typing import Any

from dooropen.exceptions import InvalidSpecError

__all__ = ["add_parser", "parse_param", "run"]

EXAMPLE = """examples:
  python -m dooropen sweep -p hinge=left,right -p width=0.8,0.9 -p profile=fast --workers 2
  python -m dooropen sweep --random 100 -p width=0.75:1.1 -p "start=-1.8,0.3,0;-2.2,-0.8,1.2"
  python -m dooropen sweep --config sweep.toml --engine ray --address auto"""


def _scalar(text: str) -> Any:
    t = text.strip()
    if t.lower() in ("true", "false"):
        return t.lower() == "true"
    for conv in (int, float):
        try:
            return conv(t)
        except ValueError:
            pass
    return t


def parse_param(text: str) -> tuple[str, Any]:
    """``NAME=V1,V2`` (a list), ``NAME=A:B`` (a range, random sampler), ``start=X,Y,YAW;...``."""
    name, sep, values = text.partition("=")
    name = name.strip()
    if not sep or not name or not values.strip():
        raise argparse.ArgumentTypeError(f"expected NAME=VALUES, got {text!r}")
    if name == "start":
        try:
            triples = [[float(v) for v in t.split(",")] for t in values.split(";") if t.strip()]
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"start expects X,Y,YAW triples separated by ';', got {values!r}"
            ) from None
        return name, triples
    if ":" in values and "," not in values:
        lo, _, hi = values.partition(":")
        a, b = _scalar(lo), _scalar(hi)
        if not all(isinstance(v, (int, float)) for v in (a, b)):
            raise argparse.ArgumentTypeError(f"a range is MIN:MAX (numbers), got {values!r}")
        return name, {"min": a, "max": b}
    return name, [_scalar(v) for v in values.split(",")]


def add_parser(sub: Any) -> argparse.ArgumentParser:
    """Add the `sweep` command to the CLI's subparsers."""
    s = sub.add_parser(
        "sweep",
        help="run many episodes (grid or random) on a pool or Ray",
        epilog=EXAMPLE,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    s.add_argument("--config", metavar="TOML", help="sweep file (mode, n, seed, [params])")
    s.add_argument(
        "-p",
        "--param",
        action="append",
        type=parse_param,
        default=[],
        metavar="NAME=VALUES",
        help="a parameter's values (DoorSpec fields, start, start_x/y/yaw, profile, "
        "noise_pos, noise_ang, odometry_noise, seed); overrides the file's",
    )
    s.add_argument("--random", type=int, metavar="N", help="draw N episodes instead of a grid")
    s.add_argument("--sampler-seed", type=int, default=None, help="seed of the random sampler")
    s.add_argument("--workers", type=int, default=None, help="episodes at a time (default: CPUs)")
    s.add_argument("--engine", choices=("pool", "ray"), default="pool")
    s.add_argument("--address", help="Ray cluster address (auto, ray://host:10001)")
    s.add_argument("--out", default="out/sweep", help="output directory (default %(default)s)")
    s.add_argument(
        "--record-failures", action="store_true", help="keep a Rerun recording of each failure"
    )
    s.add_argument("--no-progress", action="store_true", help="no progress bar")
    s.add_argument("--no-plots", action="store_true", help="no plots")
    s.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    return s


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    """Run the `sweep` command; 0 if every episode succeeded, 1 otherwise, 2 for bad options."""
    from dooropen.sweeps import SweepSpec, sweep

    try:
        base = SweepSpec.from_toml(args.config) if args.config else SweepSpec()
        params = dict(base.params)
        params.update(dict(args.param))
        mode, n, seed = base.mode, base.n, base.seed
        if args.random is not None:
            mode, n = "random", args.random
        if args.sampler_seed is not None:
            seed = args.sampler_seed
        spec = SweepSpec(params=params, mode=mode, n=n, seed=seed)
        report = sweep(
            spec,
            args.out,
            workers=args.workers,
            engine=args.engine,
            address=args.address,
            progress=not args.no_progress,
            record_failures=args.record_failures,
            plots=not args.no_plots,
        )
    except InvalidSpecError as exc:
        parser.error("; ".join(exc.problems))
    s = report.summary
    if args.json:
        print(json.dumps(s))
    else:
        print(
            f"{s['successes']}/{s['n']} succeeded in {s['wall_time_s']:.1f} s "
            f"({s['episodes_per_min']:.1f} episodes/min); results in {args.out}/"
        )
        for f in s["failures"][:10]:
            rec = f" (recording {f['recording']})" if f["recording"] else ""
            print(f"  episode {f['index']}: {f['reason']}{rec}")
    return 0 if s["successes"] == s["n"] else 1
