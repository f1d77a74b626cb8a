#!/usr/bin/env python
"""Write door-only MJCF models (wall, frame, leaf, handle, latch) to `assets/doors/`.

The runtime builds doors from a `DoorSpec` in code (`dooropen.backend.scene.add_door`); these
files are snapshots of a few variants for viewing (`python -m mujoco.viewer --mjcf FILE`).

Usage:
    python scripts/build_door_mjcf.py [--out assets/doors] [--check]
"""

from __future__ import annotations

import argparse
import itertools
import sys
from pathlib import Path

from dooropen import DoorSpec
from dooropen.backend.scene import build_door_spec


def variants() -> dict[str, DoorSpec]:
    """The snapshots: file name -> door."""
    out: dict[str, DoorSpec] = {}
    for hinge, opening in itertools.product(("left", "right"), ("push", "pull")):
        out[f"door_{hinge}_{opening}.xml"] = DoorSpec(hinge=hinge, opening=opening)  # type: ignore[arg-type]
    out["door_right_push_knob.xml"] = DoorSpec(handle_type="knob", handle_backset=0.09)
    out["door_right_push_closer.xml"] = DoorSpec(closing_spring=5.0)
    return out


def render(door: DoorSpec) -> str:
    """The MJCF text of a door's snapshot."""
    spec = build_door_spec(door)
    spec.compile()
    header = f"<!-- written by scripts/build_door_mjcf.py from {door!r} -->\n"
    return header + spec.to_xml()


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default = Path(__file__).resolve().parents[1] / "assets" / "doors"
    parser.add_argument("--out", type=Path, default=default)
    parser.add_argument("--check", action="store_true", help="fail if a snapshot differs")
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    stale = []
    for name, door in variants().items():
        path = args.out / name
        text = render(door)
        if args.check:
            if not path.exists() or path.read_text() != text:
                stale.append(name)
            continue
        path.write_text(text)
        print(f"wrote {path}")
    if stale:
        print(f"out of date: {stale}; run python scripts/build_door_mjcf.py")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
