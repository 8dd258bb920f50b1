"""Statistics of replicated results: means and paired ratios with bootstrap intervals, and
proportions with binomial intervals."""

from hsrwalk.stats.intervals import (
    MARGIN,
    MIN_SPREAD,
    Interval,
    Verdict,
    mean_interval,
    ratio_interval,
    verdict,
)
from hsrwalk.stats.proportions import Proportion, proportion_interval

__all__ = [
    "MARGIN",
    "MIN_SPREAD",
    "Interval",
    "Proportion",
    "Verdict",
    "mean_interval",
    "proportion_interval",
    "ratio_interval",
    "verdict",
]
