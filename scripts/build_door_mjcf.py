#!/usr/bin/env python
"""Write door-only MJCF models (wall, frame, leaf, handle, latch) to `assets/doors/`.

The runtime builds doors from a `DoorSpec` in code (`dooropen.backend.scene.add_door`); these
files are snapshots of a few variants for viewing (`python -m mujoco.viewer --mjcf FILE`).

Usage:
    python scripts/build_door_mjcf.py [--out assets/doors]
"""

from __future__ import annotations

import argparse
import itertools
from pathlib import Path

from dooropen import DoorSpec
from dooropen.backend.scene import build_door_spec


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default = Path(__file__).resolve().parents[1] / "assets" / "doors"
    parser.add_argument("--out", type=Path, default=default)
    args = parser.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    for hinge, opening in itertools.product(("left", "right"), ("push", "pull")):
        door = DoorSpec(hinge=hinge, opening=opening)  # type: ignore[arg-type]
        spec = build_door_spec(door)
        spec.compile()
        path = args.out / f"door_{hinge}_{opening}.xml"
        header = f"<!-- written by scripts/build_door_mjcf.py from {door!r} -->\n"
        path.write_text(header + spec.to_xml())
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
