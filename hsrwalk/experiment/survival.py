"""Survival over a grid of disturbances: from one row per walk to units, curves and findings.

Everything here is computed from ``robustness_walks.csv``'s table (:data:`WALK_COLUMNS`, one row
per walk: perturbation, condition, test, replicate, ground, magnitude, survived, why it failed), so
that every figure and finding can be recomputed from the shipped file.

A **unit** is one (perturbation, condition, test, replicate, ground) walked at several magnitudes
of its test's grid (``ground`` numbers a replicate's rough grounds; 0 for the other tests). Per
unit (``robustness.csv``, :data:`UNIT_COLUMNS`):

- ``first_failure``: the smallest magnitude walked that fails (NaN when none fails: ``capped``);
- ``last_survived``: the largest magnitude walked below it, where every smaller one survives (NaN
  when the smallest walked fails);
- ``max_survived``: the largest magnitude walked that survives (above ``first_failure`` when the
  outcomes are not ``monotone``);
- ``area``: the area under the unit's survival indicator over the grid, ``resolution`` times the
  magnitudes survived (N*s or m; a ``grid`` search only): its mean over the units is the area
  under the survival-probability curve.

Per condition and magnitude (``robustness_survival.csv``): the share of the units that survive,
with Wilson's 95 % interval. The findings (``robustness_findings.csv``) pair the units of two
conditions (the same perturbation, replicate and ground) and compare them on the first failure
(primary) and on the area, by paired ratios of means with bootstrap intervals and verdicts; a
``bisect`` search compares the largest survived, and says that it assumes monotone outcomes.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hsrwalk.spec.experiment import FindingsSpec
from hsrwalk.stats import mean_interval, proportion_interval, ratio_interval, verdict

#: One row per walk. ``why``: '' when it survived, else its outcome (fall, singular, blowup,
#: error) or ``blocked`` (it completed without advancing).
WALK_COLUMNS = (
    "perturbation", "condition", "test", "kind", "unit", "search", "replicate", "ground",
    "terrain_seed", "magnitude", "survived", "why", "advance_m",
)  # fmt: skip
#: Walk metrics copied into the walks table when the walk has them (where a push acted, when,
#: on which support; the terrain under the planned soles).
CONTEXT_COLUMNS = (
    "push_start_s", "push_support", "push_point_x_m", "push_point_y_m", "push_point_z_m",
    "push_capture_x_m", "push_capture_y_m", "push_capture_margin_m", "push_capture_bound_ns",
    "foothold_max_abs_m", "foothold_rms_m",
)  # fmt: skip
UNIT_KEY = ("perturbation", "condition", "test", "replicate", "ground")
UNIT_COLUMNS = (
    "perturbation", "condition", "test", "kind", "unit", "search", "replicate", "ground",
    "terrain_seed", "first_failure", "why_first", "last_survived", "max_survived", "area",
    "capped", "monotone", "walks", "low", "high", "resolution", "capture_bound_ns",
    "eta_first_failure", "eta_max_survived", *CONTEXT_COLUMNS,
)  # fmt: skip
SURVIVAL_COLUMNS = (
    "perturbation", "test", "condition", "unit", "magnitude", "n", "survived", "p", "ci_low",
    "ci_high",
)  # fmt: skip
SUMMARY_COLUMNS = ("test", "condition", "measure", "unit", "n", "mean", "std", "ci_low", "ci_high")
FINDING_COLUMNS = (
    "finding", "test", "measure", "ratio", "ci_low", "ci_high", "half_width", "verdict",
    "precise", "reason", "monotone", "n",
)  # fmt: skip
#: A finding is precise when its interval's half-width is at most this fraction of its ratio.
PRECISION = 0.10
#: The paired comparisons (numerator, denominator): feedback / no feedback, CPG / constant
#: height, CPG / constant height at the CPG's mean and lowest COM height, the ablations, and
#: the balance law's (dcm / open loop per vertical motion; CPG / constant and feedback / no
#: feedback under dcm).
COMPARISONS = (
    ("cpg-feedback", "cpg"), ("cpg", "constant"), ("cpg", "constant-mean"),
    ("cpg", "constant-low"), ("cpg-com", "constant"), ("cpg-foot", "constant"),
    # under the DCM stabilizer: does it help each vertical motion, and does the CPG still help
    ("constant+dcm", "constant"), ("cpg+dcm", "cpg"), ("cpg-feedback+dcm", "cpg-feedback"),
    ("cpg+dcm", "constant+dcm"), ("cpg-feedback+dcm", "cpg+dcm"),
)  # fmt: skip
#: The measures compared, by search: the grid's first failure (primary) and area; bisection's
#: largest survived (monotone outcomes assumed).
MEASURES = {"grid": ("first_failure", "area"), "bisect": ("max_survived",)}
#: The measures summarised per condition, by search.
SUMMARY_MEASURES = {
    "grid": ("first_failure", "last_survived", "max_survived", "area", "eta_first_failure"),
    "bisect": ("max_survived",),
}
#: How each measure is named in the findings.
MEASURE_NAMES = {
    "first_failure": "first failure", "area": "survival area",
    "max_survived": "max survived (bisect: assumes monotone outcomes)",
}  # fmt: skip


def why_failed(metrics: dict[str, Any], survived: bool) -> str:
    """'' for a walk that survived, else its outcome, or ``blocked`` for one that completed
    without advancing."""
    if survived:
        return ""
    outcome = str(metrics.get("outcome", "error"))
    return "blocked" if outcome == "completed" else outcome


def read_units(path: Path) -> pd.DataFrame:
    """A run's ``robustness.csv``; one written before whole grids (one row per replicate with its
    bisected largest survived, no ``search`` column) reads as bisection units on one ground."""
    units = pd.read_csv(path)
    if "search" not in units.columns:
        units = units.assign(search="bisect", ground=0)
    return units


def _unit_row(g: pd.DataFrame, grid: dict[str, float]) -> dict[str, Any]:
    """The unit of walks ``g`` (one unit's walks) on a test's grid (low, high, resolution)."""
    g = g.sort_values("magnitude")
    x, ok = g["magnitude"].to_numpy(float), g["survived"].to_numpy(bool)
    fails = np.flatnonzero(~ok)
    first = float(x[fails[0]]) if len(fails) else math.nan
    below = x[: fails[0]] if len(fails) else x
    search = str(g["search"].iloc[0])
    at = g.iloc[fails[0]] if len(fails) else g.iloc[-1]
    bound = capture_bound_of(g)
    return {
        **{k: g[k].iloc[0] for k in (*UNIT_KEY, "kind", "unit", "search", "terrain_seed")},
        "first_failure": first, "why_first": str(at["why"]) if len(fails) else "",
        "last_survived": float(below[-1]) if len(below) else math.nan,
        "max_survived": float(x[ok].max()) if ok.any() else math.nan,
        "area": grid["resolution"] * int(ok.sum()) if search == "grid" else math.nan,
        "capped": not len(fails), "monotone": not (len(fails) and ok[fails[0]:].any()),
        "walks": len(g), **grid, "capture_bound_ns": bound,
        "eta_first_failure": first / bound, "eta_max_survived": float(x[ok].max()) / bound
        if ok.any() else math.nan,
        **{c: at[c] if c in g.columns else math.nan for c in CONTEXT_COLUMNS},
    }  # fmt: skip


def capture_bound_of(g: pd.DataFrame) -> float:
    """A unit's capture-point bound J₀ [N s] (:mod:`hsrwalk.sim.disturb.capture`): the median of
    its walks' (measured before the push acts, so the same in every walk that reaches it), NaN
    for a unit with none (terrain, or walks written before it was measured)."""
    if "push_capture_bound_ns" not in g.columns:
        return math.nan
    v = g["push_capture_bound_ns"].astype(float)
    return float(v.median()) if v.notna().any() else math.nan


def unit_table(walks: pd.DataFrame, grids: dict[str, dict[str, float]]) -> pd.DataFrame:
    """One row per unit (:data:`UNIT_COLUMNS`) of the walks table.

    Args:
        walks: The walks (:data:`WALK_COLUMNS`).
        grids: Each test's grid: ``{"low": ..., "high": ..., "resolution": ...}`` (N*s or m).
    """
    rows = [_unit_row(g, grids[str(k[2])]) for k, g in walks.groupby(list(UNIT_KEY), sort=False)]
    return pd.DataFrame(rows, columns=list(UNIT_COLUMNS))


def survival_table(walks: pd.DataFrame) -> pd.DataFrame:
    """Per perturbation, test, condition and magnitude: the share of units that survive it, with
    Wilson's 95 % interval (:data:`SURVIVAL_COLUMNS`)."""
    rows = []
    keys = ["perturbation", "test", "condition", "magnitude"]
    for (pert, test, cond, x), g in walks.groupby(keys, sort=False):
        p = proportion_interval(int(g["survived"].sum()), len(g))
        rows.append(
            {"perturbation": pert, "test": test, "condition": cond, "unit": g["unit"].iloc[0],
             "magnitude": x, "n": p.n, "survived": p.k, "p": p.value, "ci_low": p.low,
             "ci_high": p.high}
        )  # fmt: skip
    frame = pd.DataFrame(rows, columns=list(SURVIVAL_COLUMNS))
    return frame.sort_values(keys, kind="stable").reset_index(drop=True)


def _measures(units: pd.DataFrame) -> tuple[str, ...]:
    """The measures the units' search compares (:data:`MEASURES`)."""
    return MEASURES[str(units["search"].iloc[0])] if len(units) else ()


def _bounded(units: pd.DataFrame, measure: str) -> pd.Series:
    """``measure`` per unit, a capped unit's first failure put one grid step past ``high`` (a
    lower bound: the reason says so)."""
    if measure == "eta_first_failure":  # a capped unit's too: a bound past the grid
        return _bounded(units, "first_failure") / units["capture_bound_ns"].astype(float)
    v = units[measure].astype(float)
    if measure == "first_failure":
        v = v.where(~units["capped"].astype(bool), units["high"] + units["resolution"])
    return v


def robustness_summary(units: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """Per test, condition and measure: the mean over the units with its 95 % interval."""
    rows = []
    for (test, cond), g in units.groupby(["test", "condition"], sort=False):
        for measure in SUMMARY_MEASURES[str(g["search"].iloc[0])]:
            iv = mean_interval(_bounded(g, measure).tolist(), seed)
            rows.append(
                {"test": test, "condition": cond, "measure": measure,
                 "unit": "1" if measure.startswith("eta") else g["unit"].iloc[0],
                 "n": iv.n, "mean": iv.value, "std": iv.std, "ci_low": iv.low,
                 "ci_high": iv.high}
            )  # fmt: skip
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))


def _paired(t: pd.DataFrame, num: str, den: str) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The two conditions' units of one test, paired (the same perturbation, replicate and
    ground), in the same order."""
    keyed = t.set_index(["perturbation", "replicate", "ground"])
    a, b = keyed[keyed["condition"] == num], keyed[keyed["condition"] == den]
    both = a.index.intersection(b.index)
    return a.loc[both], b.loc[both]


def _reason(pair: pd.DataFrame, measure: str, n: int, half: float) -> str:
    """Why a finding's interval is not a ratio within :data:`PRECISION` ('' when it is)."""
    if n == 0:
        return "no paired units"
    if measure == "first_failure" and bool(pair["capped"].any()):
        return "a unit survives the whole grid (raise high): the ratio is a bound"
    if measure == "max_survived" and bool(pair["capped"].any()):
        return "a unit survives the largest magnitude searched (raise high)"
    if not math.isfinite(half):
        return "the ratio is 0 or undefined"
    if half <= PRECISION:
        return ""
    if not bool(pair["monotone"].all()):
        return "some units' outcomes are not monotone in the magnitude"
    return f"the units' spread gives a half-width of {100 * half:.0f} % (more replicates)"


def robustness_findings(
    units: pd.DataFrame, seed: int = 0, rule: FindingsSpec | None = None
) -> pd.DataFrame:
    """Per test, measure and comparison of :data:`COMPARISONS` whose two conditions the units
    have: the paired ratio of means, its interval, its verdict under ``rule`` (the claim: above
    1), its precision and the share of the pairs' units whose outcomes were monotone."""
    rule = rule or FindingsSpec()
    rows = []
    here = set(units["condition"])
    for test, t in units.groupby("test", sort=False):
        for measure in _measures(t):
            for num, den in (c for c in COMPARISONS if set(c) <= here):
                a, b = _paired(t, num, den)
                iv = ratio_interval(_bounded(a, measure).tolist(), _bounded(b, measure).tolist(),
                                    seed=seed)  # fmt: skip
                pair = pd.concat([a, b])
                why = _reason(pair, measure, iv.n, iv.half_width)
                rows.append(
                    {"finding": f"{MEASURE_NAMES[measure]} {test} {num}/{den} > 1", "test": test,
                     "measure": measure, "ratio": iv.value, "ci_low": iv.low,
                     "ci_high": iv.high, "half_width": iv.half_width,
                     "verdict": verdict(iv, ">", rule.margin, rule.min_spread),
                     "precise": why == "", "reason": why,
                     "monotone": float(pair["monotone"].mean()) if len(pair) else math.nan,
                     "n": iv.n}
                )  # fmt: skip
    return pd.DataFrame(rows, columns=list(FINDING_COLUMNS))
