"""Statistics of replicated results: means and paired ratios with bootstrap intervals."""

from hsrwalk.stats.intervals import (
    MARGIN,
    MIN_SPREAD,
    Interval,
    Verdict,
    mean_interval,
    ratio_interval,
    verdict,
)

__all__ = [
    "MARGIN",
    "MIN_SPREAD",
    "Interval",
    "Verdict",
    "mean_interval",
    "ratio_interval",
    "verdict",
]
