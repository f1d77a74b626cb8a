"""The carry's motion profile (`opener.carry.profile`): cosine ramps, a constant rate between."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from dooropen.opener.carry import PEAK, RAMP, profile


def test_profile_runs_from_zero_to_one_at_its_peak_rate() -> None:
    s = np.linspace(0.0, 1.0, 2001)
    u = np.array([profile(v) for v in s])
    assert u[0] == 0.0 and abs(u[-1] - 1.0) < 1e-12
    assert abs(profile(0.5) - 0.5) < 1e-12
    rate = np.diff(u) / np.diff(s)
    assert np.all(rate >= -1e-12)  # never backwards
    assert abs(rate.max() - PEAK) < 1e-3  # the constant middle
    assert rate[0] < 0.01 and rate[-1] < 0.01  # starts and ends at rest
    mid = (s[1:] > RAMP + 0.01) & (s[1:] < 1 - RAMP - 0.01)
    assert np.allclose(rate[mid], PEAK, atol=1e-6)
    # The peak is below a plain cosine profile's pi/2: the same caps allow a shorter motion.
    assert np.pi / 2 > PEAK


@given(st.floats(-1.0, 2.0))
def test_profile_is_clamped_and_symmetric(s: float) -> None:
    u = profile(s)
    assert 0.0 <= u <= 1.0
    assert abs(profile(1.0 - s) - (1.0 - u)) < 1e-12
