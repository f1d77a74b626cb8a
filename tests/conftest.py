"""Shared fixtures. MuJoCo renders offscreen through EGL (set before mujoco is imported)."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")
