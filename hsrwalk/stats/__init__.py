"""Statistics of replicated results: means and paired ratios with bootstrap intervals."""

from hsrwalk.stats.intervals import Interval, mean_interval, ratio_interval, verdict

__all__ = ["Interval", "mean_interval", "ratio_interval", "verdict"]
