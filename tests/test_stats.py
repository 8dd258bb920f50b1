"""Bootstrap intervals and verdicts: exact in the degenerate and proportional cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.stats import Interval, mean_interval, ratio_interval, verdict


def test_constant_sample_has_a_point_interval():
    """All values equal: the mean is the value and the interval is that point."""
    iv = mean_interval([3.0] * 8)
    assert (iv.value, iv.low, iv.high, iv.n, iv.std) == (3.0, 3.0, 3.0, 8, 0.0)


def test_proportional_pairs_give_an_exact_ratio():
    """Pairs with b = 0.8 a exactly: every paired resample has the ratio 0.8, so the interval is
    0.8 to rounding, however spread the values are."""
    a = np.random.default_rng(0).normal(100, 30, 10)
    iv = ratio_interval(0.8 * a, a)
    assert iv.value == pytest.approx(0.8, rel=1e-12)
    assert iv.low == pytest.approx(0.8, rel=1e-9) and iv.high == pytest.approx(0.8, rel=1e-9)


def test_pairing_narrows_the_interval():
    """A paired ratio of correlated samples is far narrower than the spread of the samples."""
    rng = np.random.default_rng(1)
    a = rng.normal(100, 20, 12)
    b = 1.1 * a + rng.normal(0, 0.5, 12)
    iv = ratio_interval(b, a)
    assert iv.value == pytest.approx(1.1, abs=0.01)
    assert iv.high - iv.low < 0.02  # the samples themselves spread by +-20 %


def test_seeded_and_nan_robust():
    """The same seed gives the same interval; NaN values (failed walks) are left out."""
    x = [1.0, 2.0, 4.0, 3.0, 5.0, math.nan]
    assert mean_interval(x, seed=5) == mean_interval(x, seed=5)
    assert mean_interval(x).n == 5
    assert ratio_interval([1.0, math.nan, 2.0], [1.0, 1.0, math.nan]).n == 1


@given(st.lists(st.floats(1.0, 1e4), min_size=4, max_size=30), st.integers(0, 100))
def test_interval_brackets_the_mean(values, seed):
    """The interval lies within the sample's range and contains the sample mean."""
    iv = mean_interval(values, seed)
    assert min(values) - 1e-9 <= iv.low <= iv.value + 1e-9
    assert iv.value - 1e-9 <= iv.high <= max(values) + 1e-9


@pytest.mark.parametrize(
    ("low", "high", "side", "expected"),
    [
        (1.1, 1.3, ">", "reproduced"),
        (1.1, 1.3, "<", "contradicted"),
        (0.7, 0.9, "<", "reproduced"),
        (0.7, 0.9, ">", "contradicted"),
        (0.9, 1.1, "<", "inconclusive"),
        (0.9, 1.1, ">", "inconclusive"),
    ],
)
def test_verdicts(low, high, side, expected):
    """The verdict follows where the interval lies against 1 and the paper's side."""
    assert verdict(Interval((low + high) / 2, low, high, 8, math.nan), side) == expected


def test_no_data():
    """No pairs: no verdict."""
    assert verdict(ratio_interval([], []), ">") == "no data"
