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


Verdict = Literal["reproduced", "contradicted", "inconclusive", "no data"]


def verdict(interval: Interval, paper_side: Literal[">", "<"]) -> Verdict:
    """What a ratio's interval says of a paper's claim that the ratio is above (">") or below 1.

    ``reproduced`` when the whole interval lies on the paper's side of 1, ``contradicted`` when it
    lies on the other side, ``inconclusive`` when it contains 1.
    """
    if interval.n == 0 or not math.isfinite(interval.low):
        return "no data"
    above, below = interval.low > 1.0, interval.high < 1.0
    if not (above or below):
        return "inconclusive"
    return "reproduced" if above == (paper_side == ">") else "contradicted"
