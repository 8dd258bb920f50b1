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


@pytest.mark.parametrize(
    ("low", "high", "side", "expected"),
    [
        (1.005, 1.015, ">", "no material effect"),  # inside [1/1.02, 1.02], though it excludes 1
        (0.985, 1.015, "<", "no material effect"),
        (0.99, 1.05, ">", "inconclusive"),  # contains 1, leaves the band
        (1.01, 1.05, ">", "small effect"),  # excludes 1, reaches into the band
        (0.95, 0.99, "<", "small effect"),
        (1.021, 1.05, ">", "reproduced"),  # beyond the band on the paper's side
        (1.021, 1.05, "<", "contradicted"),
        (0.95, 0.97, "<", "reproduced"),  # 0.97 < 1/1.02 = 0.98039
        (0.95, 0.981, "<", "small effect"),  # 0.981 > 1/1.02
    ],
)
def test_margin_verdicts(low, high, side, expected):
    """With the default margin m = 0.02: no material effect inside the band [1/(1+m), 1+m],
    small effect when 1 is excluded but not the band, reproduced or contradicted beyond it."""
    assert verdict(Interval((low + high) / 2, low, high, 16, math.nan), side) == expected


def test_a_zero_width_interval_gives_no_verdict():
    """Identical replicates (an interval that is a point), an interval narrower than min_spread
    (1e-4 of the ratio: MuJoCo's micro-perturbed walks differ by ~1e-6) and a single pair are
    "no spread", however far from 1; with min_spread 0 and margin 0 the plain test of 1 returns."""
    point = ratio_interval([2.0] * 8, [1.0] * 8)
    assert (point.low, point.high) == (2.0, 2.0) and verdict(point, ">") == "no spread"
    narrow = Interval(1.5, 1.5 - 1e-5, 1.5 + 1e-5, 8, math.nan)
    assert (
        verdict(narrow, ">") == "no spread"
        and verdict(narrow, ">", min_spread=1e-6) == "reproduced"
    )
    assert verdict(ratio_interval([3.0], [1.0]), ">") == "no spread"
    assert verdict(point, ">", margin=0.0, min_spread=0.0) == "reproduced"
    assert verdict(Interval(1.01, 1.005, 1.015, 8, math.nan), ">", margin=0.0) == "reproduced"


@given(st.floats(0.2, 5.0), st.floats(1e-3, 0.5), st.sampled_from([">", "<"]), st.floats(0.0, 0.2))
def test_verdicts_partition_by_the_band(centre, rel, side, margin):
    """Every interval with spread gets exactly one verdict, and a claimed effect (reproduced or
    contradicted) always lies wholly beyond the band: a verdict can come out either way."""
    iv = Interval(centre, centre * (1 - rel), centre * (1 + rel), 8, math.nan)
    v = verdict(iv, side, margin=margin)
    if v in ("reproduced", "contradicted"):
        assert iv.low > 1 + margin or iv.high < 1 / (1 + margin)
    if v == "no material effect":
        assert 1 / (1 + margin) <= iv.low and iv.high <= 1 + margin
    assert v != "no spread" and v != "no data"


def test_no_data():
    """No pairs: no verdict."""
    assert verdict(ratio_interval([], []), ">") == "no data"
