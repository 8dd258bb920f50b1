"""Bootstrap intervals of means and of paired ratios of means (scipy.stats.bootstrap, seeded).

The interval is a 95 % BCa bootstrap by default. Degenerate samples (one value, or all values equal)
get the point itself as the interval, where the bootstrap is undefined.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from typing import Any, Literal, NamedTuple

import numpy as np
from scipy import stats

#: Bootstrap resamples of every interval.
N_RESAMPLES = 4999


class Interval(NamedTuple):
    """A statistic with its bootstrap interval.

    Attributes:
        value: The statistic (a mean, or a ratio of means).
        low: Lower end of the interval.
        high: Upper end of the interval.
        n: Number of values (pairs, for a ratio).
        std: Sample standard deviation of the values (NaN for a ratio).
    """

    value: float
    low: float
    high: float
    n: int
    std: float

    @property
    def half_width(self) -> float:
        """Half the interval's width over the statistic's magnitude (NaN at a zero statistic)."""
        return (self.high - self.low) / 2 / abs(self.value) if self.value else math.nan


def _finite(*columns: Sequence[float]) -> list[np.ndarray]:
    arrays = [np.asarray(c, dtype=float) for c in columns]
    keep = np.all([np.isfinite(a) for a in arrays], axis=0)
    return [a[keep] for a in arrays]


def _bootstrap(
    data: tuple[np.ndarray, ...], statistic: Callable[..., Any], seed: int, level: float
) -> tuple[float, float]:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a degenerate BCa warns and returns NaN: handled below
        res = stats.bootstrap(
            data,
            statistic,
            paired=len(data) > 1,
            vectorized=True,
            confidence_level=level,
            n_resamples=N_RESAMPLES,
            method="BCa",
            rng=np.random.default_rng(seed),
        )
    lo, hi = float(res.confidence_interval.low), float(res.confidence_interval.high)
    return lo, hi


def mean_interval(values: Sequence[float], seed: int = 0, level: float = 0.95) -> Interval:
    """The mean of the finite ``values`` with its bootstrap interval."""
    (x,) = _finite(values)
    n = len(x)
    if n == 0:
        return Interval(math.nan, math.nan, math.nan, 0, math.nan)
    mean = float(np.mean(x))
    std = float(np.std(x, ddof=1)) if n > 1 else math.nan
    if n < 2 or np.all(x == x[0]):
        return Interval(mean, mean, mean, n, std)
    lo, hi = _bootstrap((x,), lambda a, axis: np.mean(a, axis=axis), seed, level)
    if not (math.isfinite(lo) and math.isfinite(hi)):
        lo = hi = mean
    return Interval(mean, lo, hi, n, std)


def ratio_interval(
    num: Sequence[float], den: Sequence[float], seed: int = 0, level: float = 0.95
) -> Interval:
    """The ratio of means mean(num) / mean(den) over pairs, with a paired bootstrap interval.

    Pairs where either value is not finite are dropped.
    """
    a, b = _finite(num, den)
    n = len(a)
    if n == 0 or float(np.mean(b)) == 0.0:
        return Interval(math.nan, math.nan, math.nan, n, math.nan)
    ratio = float(np.mean(a) / np.mean(b))
    if n < 2 or (np.all(a == a[0]) and np.all(b == b[0])):
        return Interval(ratio, ratio, ratio, n, math.nan)

    def stat(x: np.ndarray, y: np.ndarray, axis: int) -> np.ndarray:
        return np.mean(x, axis=axis) / np.mean(y, axis=axis)

    lo, hi = _bootstrap((a, b), stat, seed, level)
    if not (math.isfinite(lo) and math.isfinite(hi)):
        lo = hi = ratio
    return Interval(ratio, lo, hi, n, math.nan)


Verdict = Literal[
    "reproduced", "contradicted", "small effect", "no material effect", "inconclusive",
    "no spread", "no data",
]  # fmt: skip
#: A finding's default margin: a ratio within [1/(1 + m), 1 + m] is no material effect.
MARGIN = 0.02
#: The default relative half-width below which an interval counts as having no spread.
MIN_SPREAD = 1e-4


def verdict(
    interval: Interval,
    paper_side: Literal[">", "<"],
    margin: float = MARGIN,
    min_spread: float = MIN_SPREAD,
) -> Verdict:
    """What a ratio's interval says of a paper's claim that the ratio is above (">") or below 1.

    The margin band is [1/(1 + margin), 1 + margin]: a change smaller than the margin is no effect
    that anyone would call one. In order:

    - ``no data``: no pairs, or no finite interval;
    - ``no spread``: fewer than two pairs, or an interval narrower than ``min_spread`` of the ratio
      (its relative half-width): the replicates could not vary the outcome (micro-perturbations
      of 1 um in a walk that is not chaotic move a ratio by about 1e-6), so the interval measures
      the perturbation, not the finding's uncertainty, and gives no verdict;
    - ``no material effect``: the whole interval lies inside the band;
    - ``inconclusive``: the interval contains 1 (and leaves the band);
    - ``small effect``: the interval excludes 1 but reaches into the band;
    - ``reproduced`` / ``contradicted``: the interval excludes 1 and lies beyond the band, on the
      paper's side of 1 or on the other.

    With ``margin = 0`` and ``min_spread = 0`` this is the plain test of 1 (no band).
    """
    if interval.n == 0 or not (math.isfinite(interval.low) and math.isfinite(interval.high)):
        return "no data"
    if interval.n < 2 or not interval.half_width >= min_spread:
        return "no spread"
    band_low, band_high = 1.0 / (1.0 + margin), 1.0 + margin
    if margin > 0 and band_low <= interval.low and interval.high <= band_high:
        return "no material effect"
    above, below = interval.low > 1.0, interval.high < 1.0
    if not (above or below):
        return "inconclusive"
    if not (interval.low > band_high if above else interval.high < band_low):
        return "small effect"
    return "reproduced" if above == (paper_side == ">") else "contradicted"
