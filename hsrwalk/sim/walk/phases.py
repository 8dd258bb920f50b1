"""Where a walk's f comes from, by gait phase, and how far the CPG drifts from the gait.

**f by gait phase.** Paper eq. 8's f sums |F_l + F_r - m g| over the scored samples. Each scored
sample falls in exactly one window:

- ``touchdown``: the first ``metrics.transition_window`` seconds of each double support (and of
  the closing phase when it is scored): the swing sole lands at the end of the single support
  before it;
- ``liftoff``: the first ``transition_window`` seconds of each single support: the swing sole
  leaves the ground;
- ``single``: the rest of each single support;
- ``double``: the rest of each double support;
- ``other``: the rest of the weight shift and the closing phase (scored with ``metrics.window:
  walk`` only).

f is the sum of the five parts, added in that order, so the split sums to f exactly.

**The CPG against the gait.** Nothing resets the CPG's phase: it starts at o1's upward zero
crossing at the first lift-off and runs at its own period. Its positive half is meant to span a
single support, so o1's downward zero crossing should meet that step's touchdown. The lag of step
i is the time of the downward crossing nearest the touchdown minus the touchdown's time [ms]
(positive: the CPG is late), over the touchdowns while the CPG runs (the last one, at the start of
the closing phase where the CPG stops, has no crossing to meet); :func:`cpg_lag` gives its mean,
its largest magnitude and its drift (the least-squares slope over the steps) [ms per step].
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from hsrwalk.gait.kernels import DOUBLE_SUPPORT, FINAL, INIT, SINGLE_SUPPORT

Vec = NDArray[np.float64]
#: The windows of f, in the order they are added up.
F_PARTS = ("touchdown", "liftoff", "single", "double", "other")


def samples_into_phase(phases: NDArray[np.int64]) -> NDArray[np.int64]:
    """Per sample, how many samples of the same phase run precede it (0 at a phase's start)."""
    n = len(phases)
    start = np.ones(n, dtype=bool)
    start[1:] = phases[1:] != phases[:-1]
    first = np.maximum.accumulate(np.where(start, np.arange(n), 0))
    return np.arange(n) - first


def part_masks(
    phases: NDArray[np.int64], scored: NDArray[np.bool_], window: int
) -> dict[str, NDArray[np.bool_]]:
    """The scored samples of each window of :data:`F_PARTS` (``window``: its length in samples)."""
    early = samples_into_phase(phases) < window
    landing = (phases == DOUBLE_SUPPORT) | (phases == FINAL)
    single, double = phases == SINGLE_SUPPORT, phases == DOUBLE_SUPPORT
    touchdown = scored & landing & early
    return {
        "touchdown": touchdown,
        "liftoff": scored & single & early,
        "single": scored & single & ~early,
        "double": scored & double & ~early,
        "other": scored & ((phases == INIT) | (phases == FINAL)) & ~touchdown,
    }


def f_parts(
    grf: Vec, phases: NDArray[np.int64], scored: NDArray[np.bool_], window: int
) -> dict[str, float]:
    """f's part in each window [N]: the sum of |F_l + F_r - m g| over its scored samples."""
    err = np.abs(grf)
    return {k: float(np.sum(err[m])) for k, m in part_masks(phases, scored, window).items()}


def f_total(parts: dict[str, float]) -> float:
    """f [N]: the parts added in the order of :data:`F_PARTS`."""
    total = 0.0
    for k in F_PARTS:
        total += parts[k]
    return total


def touchdowns(phases: NDArray[np.int64], dt: float) -> Vec:
    """The time of each touchdown [s]: the first sample after a single support (sample k is at
    (k + 1) dt, as the MWPG's clock has it)."""
    single = phases == SINGLE_SUPPORT
    ends = np.flatnonzero(single[:-1] & ~single[1:]) + 1
    return np.asarray((ends + 1) * dt, dtype=np.float64)


def downward_crossings(rows: Vec) -> Vec:
    """Times [s] where o1 crosses zero going down, interpolated linearly between CPG rows
    (t [s], o1, o2)."""
    if len(rows) < 2:
        return np.zeros(0)
    t, o1 = rows[:, 0], rows[:, 1]
    k = np.flatnonzero((o1[:-1] > 0) & (o1[1:] <= 0))
    out: Vec = t[k] + (t[k + 1] - t[k]) * o1[k] / (o1[k] - o1[k + 1])
    return out


def cpg_lag(rows: Vec, phases: NDArray[np.int64], dt: float) -> tuple[float, float, float]:
    """(mean lag [ms], largest |lag| [ms], drift [ms per step]) of o1's downward zero crossings
    behind the touchdowns; NaN without a CPG or without a touchdown and a crossing."""
    td, cross = touchdowns(phases, dt), downward_crossings(rows)
    td = td[td < rows[-1, 0] - dt / 2] if len(rows) else td[:0]  # while the CPG runs
    if not len(td) or not len(cross):
        return math.nan, math.nan, math.nan
    nearest = cross[np.argmin(np.abs(cross[None, :] - td[:, None]), axis=1)]
    lag = 1000.0 * (nearest - td)
    drift = float(np.polyfit(np.arange(len(lag)), lag, 1)[0]) if len(lag) > 1 else math.nan
    return float(np.mean(lag)), float(np.max(np.abs(lag))), drift
