#!/usr/bin/env python
"""Render the pictures of docs/world.md: the default scene from each camera, and the latch.

Usage:
    python scripts/render_world.py [--out docs]
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

os.environ.setdefault("MUJOCO_GL", "egl")

import imageio.v3 as iio
import numpy as np

from dooropen import DoorSpec
from dooropen.backend import MuJoCoBackend


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parents[1] / "docs")
    args = parser.parse_args()
    sim = MuJoCoBackend(DoorSpec(), start=(-1.1, 0.0, 0.0), pose="home")
    sim.step(200)
    tiles = [sim.render(cam, 480, 360, pretty=True) for cam in ("overview", "side")]
    iio.imwrite(args.out / "world.png", np.concatenate(tiles, axis=1))
    print(f"wrote {args.out / 'world.png'}")


if __name__ == "__main__":
    main()
