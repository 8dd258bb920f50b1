"""Binomial intervals of a survival probability (scipy.stats.binomtest, Wilson's score)."""

from __future__ import annotations

import math
from typing import NamedTuple

from scipy import stats


class Proportion(NamedTuple):
    """A proportion ``k / n`` with its interval.

    Attributes:
        value: ``k / n`` (NaN for n = 0).
        low: Lower end of the interval.
        high: Upper end of the interval.
        k: Successes.
        n: Trials.
    """

    value: float
    low: float
    high: float
    k: int
    n: int


def proportion_interval(k: int, n: int, level: float = 0.95) -> Proportion:
    """``k`` successes of ``n`` trials with Wilson's score interval at ``level``.

    Wilson's interval (not the normal approximation) keeps its coverage near 0 and 1, where
    survival probabilities of a grid's ends lie, and is never degenerate: 8 of 8 gives
    [0.68, 1.0], not [1, 1].
    """
    if n == 0:
        return Proportion(math.nan, math.nan, math.nan, 0, 0)
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=level, method="wilson")
    return Proportion(k / n, float(ci.low), float(ci.high), k, n)
