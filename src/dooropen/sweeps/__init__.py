"""Sweeps: many episodes from a grid or a random sampler, on a local pool or a Ray cluster.

report = dooropen.sweep(dooropen.SweepSpec({"hinge": ["left", "right"]}), "out/sweep")
"""

from dooropen.sweeps.runner import SweepReport, sweep
from dooropen.sweeps.spec import EpisodeSpec, SweepSpec

__all__ = ["EpisodeSpec", "SweepReport", "SweepSpec", "sweep"]
