"""The carry's motion profile (`opener.carry.profile`): cosine ramps, a constant rate between."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from dooropen.opener.carry import PEAK, RAMP, RAMP_S, profile, ramp_time, timing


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


@settings(max_examples=40, deadline=None)  # a pure function, but the 2 cores are shared
@given(st.floats(0.01, 3.0), st.floats(0.05, 1.0), st.floats(0.1, 2.0), st.floats(0.0, 2.0))
def test_timing_keeps_every_rate_under_its_cap(
    amount: float, cap: float, ramp_s: float, least: float
) -> None:
    duration, ramp = timing(((amount, cap), (0.5 * amount, cap)), ramp_s, least)
    assert duration >= least and 0.0 < ramp <= RAMP
    s = np.linspace(0.0, 1.0, 2001)
    u = np.array([profile(v, ramp) for v in s])
    assert abs(u[-1] - 1.0) < 1e-12
    peak = float(np.max(np.diff(u) / np.diff(s))) * amount / duration
    assert peak <= cap * (1 + 1e-3)
    assert duration <= max(least, PEAK * amount / cap) + 1e-9  # never slower than before


def test_timing_ramps_a_long_motion_for_ramp_s_only() -> None:
    # 1.24 m at 0.1275 m/s (the `thesis` swing's base path): ~10.3 s, not PEAK times 9.7 s.
    duration, ramp = timing(((1.24, 0.1275),), 0.6, 1.0)
    assert abs(duration - (1.24 / 0.1275 + 0.6)) < 1e-9
    assert abs(ramp * duration - 0.6) < 1e-9
    assert ramp_time(0.1275, 1.0) == RAMP_S  # the thesis' base speeds up within the floor
    assert ramp_time(0.425, 0.8) > RAMP_S  # the fast one's acceleration cap sets it
