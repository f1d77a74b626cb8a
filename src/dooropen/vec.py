"""Small-vector arithmetic for the control loops, the same numbers as numpy's generic calls.

The control loops take a few norms of 2- and 3-vectors every control period; numpy's
`np.linalg.norm` spends about 5 µs of dispatch on each, this about 1 µs.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

__all__ = ["norm"]


def norm(v: npt.NDArray[np.float64]) -> float:
    """The 2-norm of a float vector: `np.linalg.norm(v)` to the bit (numpy computes it as
    `sqrt(v.ravel(order="K").dot(...))`, and both square roots are correctly rounded)."""
    x = v.ravel(order="K")
    return math.sqrt(x.dot(x))
