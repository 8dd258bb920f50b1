"""The feedback gain map: f of the cpg-feedback walk at each (k_com, k_foot), relative to the same
walk without feedback, from a sweep's walks (``experiments/sweep-feedback.yaml``).

With both gains zero the feedback walk is the no-feedback walk bit for bit (every feed is 0), so
each point is paired, replicate by replicate, with the grid's zero-gain point of the same law (and
of any other swept field). The ratio is one of means over the replicates whose walks both
completed, with :func:`~hsrwalk.stats.intervals.ratio_interval`'s paired bootstrap interval; a
point whose walks did not all complete is marked (its ratio covers the completed ones only).
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from hsrwalk.errors import SpecError
from hsrwalk.stats.intervals import ratio_interval

#: The two gains a map is drawn over (dotted sweep fields) [1/N].
GAINS = ("cpg.k_com", "cpg.k_foot")


def is_gain_map(fields: list[str]) -> bool:
    """Whether a sweep's fields make a gain map (both gains swept)."""
    return all(g in fields for g in GAINS)


def map_groups(table: pd.DataFrame, fields: list[str]) -> list[str]:
    """The swept fields besides the gains and the walk axes (a map per combination)."""
    return [f for f in fields if f not in (*GAINS, "condition", "step_length", "case")]


def maps(table: pd.DataFrame, groups: list[str]) -> list[tuple[tuple[object, ...], pd.DataFrame]]:
    """The table's rows per combination of ``groups`` (one map each), keys as tuples."""
    if not groups:
        return [((), table)]
    return [
        (key if isinstance(key, tuple) else (key,), g)
        for key, g in table.groupby(groups, sort=False)
    ]


def gain_map(table: pd.DataFrame, fields: list[str], seed: int = 0) -> pd.DataFrame:
    """Per map (combination of the other swept fields) and grid point: the paired ratio of f to
    the zero-gain point's, its 95 % interval, whether the interval excludes 1, and the completed
    walks.

    Args:
        table: The sweep's walks (``sweep.csv``), cpg-feedback rows.
        fields: The swept fields (:func:`~hsrwalk.experiment.sweep.swept`).
        seed: Seed of the bootstrap intervals.

    Raises:
        SpecError: The grid has no zero-gain point to pair with.
    """
    walks = table[table["condition"] == "cpg-feedback"]
    groups, rows = map_groups(walks, fields), []
    for key, g in maps(walks, groups):
        zero = g[(g[GAINS[0]] == 0.0) & (g[GAINS[1]] == 0.0)]
        if zero.empty:
            raise SpecError(f"sweep.grid: {GAINS[0]} and {GAINS[1]} need the point (0, 0)")
        base = _f_by_replicate(zero)
        for (kc, kf), p in g.groupby(list(GAINS), sort=False):
            f = _f_by_replicate(p)
            reps = sorted(set(f) & set(base))
            iv = ratio_interval([f[r] for r in reps], [base[r] for r in reps], seed)
            keys = dict(zip(groups, key, strict=True))
            rows.append({**keys, GAINS[0]: kc, GAINS[1]: kf, "ratio": iv.value, "ci_low": iv.low,
                         "ci_high": iv.high, "n": iv.n, "walks": len(p),
                         "completed": int((p["outcome"] == "completed").sum()),
                         "excludes_1": bool(iv.low > 1.0 or iv.high < 1.0)})  # fmt: skip
    return pd.DataFrame(rows)


def _f_by_replicate(walks: pd.DataFrame) -> dict[int, float]:
    """f [N] of each replicate's completed walk."""
    done = walks[walks["outcome"] == "completed"]
    return {int(r): float(f) for r, f in zip(done["replicate"], done["f_N"], strict=True)}


def best_points(gmap: pd.DataFrame, fields: list[str]) -> pd.DataFrame:
    """Per map, the point of lowest ratio among those whose walks all completed."""
    full = gmap[(gmap["completed"] == gmap["walks"]) & gmap["ratio"].map(math.isfinite)]
    best = [g.nsmallest(1, "ratio") for _, g in maps(full, map_groups(gmap, fields))]
    return pd.concat(best) if best else full


def write_gain_map(
    out: Path, table: pd.DataFrame, fields: list[str], seed: int = 0
) -> pd.DataFrame:
    """:func:`gain_map` of a sweep's walks, written to ``out/gain-map.csv``."""
    from hsrwalk.io import atomic_write

    gmap = gain_map(table, fields, seed)
    atomic_write(out / "gain-map.csv", lambda tmp: gmap.to_csv(tmp, index=False))
    return gmap
