"""The robustness protocol: the largest disturbance each condition survives, per replicate.

For every named perturbation, condition and test of ``robustness.tests`` (a push's impulse, a rough
ground's amplitude, a height step), the grid of magnitudes is searched as the maximum step is
(:class:`~hsrwalk.experiment.max_step.ReplicatedSearch`: bisection on replicate 0, then the window
every replicate walks; monotone outcomes assumed, and a replicate whose outcomes are not monotone
is flagged). A walk survives when it completes all its steps without a fall and without the
singularity. All searches advance together, one parallel round per proposal.

Outputs: ``robustness.csv`` (one row per perturbation, condition, test and replicate: the largest
survived magnitude), ``robustness_summary.csv`` (means with intervals) and
``robustness_findings.csv``: per test, the paired ratios of the largest survived magnitudes
*cpg-feedback / cpg* (the paper's "feedback enhanced stability") and *cpg / constant*, with their
interval, verdict, whether the interval's half-width is within :data:`PRECISION` of the ratio
(else the reason), and the share of the replicates whose outcomes were monotone.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd

from hsrwalk.experiment.max_step import GridSearch, ReplicatedSearch, worked
from hsrwalk.gait.tape import PatternRecorder
from hsrwalk.io import atomic_write
from hsrwalk.progress import SILENT, Progress
from hsrwalk.sim.walk.setup import make_pattern, max_samples
from hsrwalk.spec.experiment import ExperimentSpec
from hsrwalk.spec.robustness import RobustnessSpec, RobustnessTest
from hsrwalk.spec.walk import WalkSpec
from hsrwalk.stats import mean_interval, ratio_interval, verdict

#: Key of one search: (perturbation name, condition, test name).
Key = tuple[str, str, str]
ROBUSTNESS_COLUMNS = (
    "perturbation", "condition", "test", "kind", "unit", "replicate", "max_survived",
    "pooled_max_survived", "capped", "monotone",
)  # fmt: skip
SUMMARY_COLUMNS = ("test", "condition", "unit", "n", "mean", "std", "ci_low", "ci_high")
FINDING_COLUMNS = (
    "finding", "test", "ratio", "ci_low", "ci_high", "half_width", "verdict", "precise", "reason",
    "monotone", "n",
)  # fmt: skip
#: A finding is precise when its interval's half-width is at most this fraction of its ratio.
PRECISION = 0.10
#: The paired comparisons (numerator, denominator): feedback / no feedback, CPG / constant height.
COMPARISONS = (("cpg-feedback", "cpg"), ("cpg", "constant"))


#: Makes the walk of one search key, magnitude (N*s or m) and replicate index.
DisturbedMaker = Callable[[Key, RobustnessTest, float, int], WalkSpec]
#: Walks specs (no directories) and gives their metrics, in order.
Walks = Callable[[list[WalkSpec]], list[dict[str, Any]]]


#: A walk survives when it completes and its torso advances at least this share of the plan's.
ADVANCE_FRACTION = 0.5


def planned_advance(walk: WalkSpec) -> float:
    """How far the MWPG moves the COM along x over the walk [m] (it does not see the robot)."""
    pattern = make_pattern(walk, lambda s: 0.0)
    tape = PatternRecorder(pattern, max_samples(walk, pattern))
    tape.extend(tape.n_max)
    com = tape.samples["com"][: tape.n, 0]
    return float(com[-1] - com[0])


def survives(metrics: dict[str, Any], planned: float) -> bool:
    """Whether a disturbed walk survived: it completed (no fall, no singularity) and its torso
    advanced at least :data:`ADVANCE_FRACTION` of ``planned`` [m] (a walk blocked by a height
    step completes its pattern marking time)."""
    advance = metrics.get("advance_m", math.nan)
    ok = isinstance(advance, float) and advance >= ADVANCE_FRACTION * planned
    return worked(metrics) and ok


def search_robustness(
    spec: ExperimentSpec,
    walks: Walks,
    make: DisturbedMaker,
    n: int,
    progress: Progress = SILENT,
    survived: Callable[[dict[str, Any]], bool] = worked,
) -> dict[Key, ReplicatedSearch]:
    """Every (perturbation, condition, test)'s search over ``n`` replicates, in lockstep rounds.

    Args:
        spec: The experiment (its ``robustness`` set).
        walks: Runs a round's walks.
        make: The walk of a key, test, magnitude and replicate.
        n: Replicates.
        progress: Called with a status line per round.
        survived: Whether a walk's metrics count as surviving (see :func:`survives`).
    """
    rob = spec.robustness
    assert rob is not None
    tests = {t.name: t for t in rob.tests}
    searches: dict[Key, ReplicatedSearch] = {
        (p.name, str(c), t.name): ReplicatedSearch(
            GridSearch(t.low, t.high, t.resolution, "bisect"), n, rob.fraction
        )
        for p in spec.perturbations
        for c in spec.conditions
        for t in rob.tests
    }
    rounds = 0
    while asks := [(k, v, r) for k, s in searches.items() for v, r in (s.propose() or [])]:
        rounds += 1
        progress.stage(f"robustness search, round {rounds} ({len(asks)} walks)")
        metrics = walks([make(k, tests[k[2]], v, r) for k, v, r in asks])
        for (k, v, r), m in zip(asks, metrics, strict=True):
            searches[k].tell(v, r, survived(m))
    return searches


def robustness_table(rob: RobustnessSpec, searches: dict[Key, ReplicatedSearch]) -> pd.DataFrame:
    """One row per perturbation, condition, test and replicate (:data:`ROBUSTNESS_COLUMNS`)."""
    tests = {t.name: t for t in rob.tests}
    rows = []
    for (pert, cond, name), s in searches.items():
        t, odd = tests[name], set(s.non_monotone())
        for r, value in enumerate(s.per_replicate()):
            top = s.nominal.point(s.nominal.n)
            rows.append(
                {"perturbation": pert, "condition": cond, "test": name, "kind": t.kind,
                 "unit": t.unit, "replicate": r, "max_survived": value,
                 "pooled_max_survived": s.result, "capped": bool(value >= top),
                 "monotone": r not in odd}
            )  # fmt: skip
    return pd.DataFrame(rows, columns=list(ROBUSTNESS_COLUMNS))


def robustness_summary(table: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """Per test and condition: the mean largest survived magnitude with its 95 % interval."""
    rows = []
    for (test, cond), g in table.groupby(["test", "condition"], sort=False):
        iv = mean_interval(g["max_survived"].astype(float).tolist(), seed)
        rows.append(
            {"test": test, "condition": cond, "unit": g["unit"].iloc[0], "n": iv.n,
             "mean": iv.value, "std": iv.std, "ci_low": iv.low, "ci_high": iv.high}
        )  # fmt: skip
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))


def _pairs(t: pd.DataFrame, num: str, den: str) -> tuple[list[float], list[float]]:
    """The paired (same perturbation and replicate) largest survived magnitudes of two conditions."""
    keyed = t.set_index(["perturbation", "replicate", "condition"])["max_survived"]
    conds = set(t["condition"])
    if num not in conds or den not in conds:
        return [], []
    a, b = keyed.xs(num, level="condition"), keyed.xs(den, level="condition")
    both = a.index.intersection(b.index)
    return a.loc[both].astype(float).tolist(), b.loc[both].astype(float).tolist()


def _reason(t: pd.DataFrame, n: int, half: float) -> str:
    """Why a finding's interval is not a ratio within :data:`PRECISION` ('' when it is): a
    replicate that survives the largest magnitude searched bounds the ratio, it does not give it."""
    if n == 0:
        return "no paired replicates survived the smallest magnitude"
    if bool(t["capped"].any()):
        return "a replicate survives the largest magnitude searched (raise high)"
    if not math.isfinite(half):
        return "the ratio is 0 or undefined"
    if half <= PRECISION:
        return ""
    if not bool(t["monotone"].all()):
        return "some replicates' outcomes are not monotone in the magnitude"
    return f"the replicates' spread gives a half-width of {100 * half:.0f} % (more replicates)"


def _monotone_share(t: pd.DataFrame, conditions: tuple[str, str]) -> float:
    """The share of the two conditions' replicates whose outcomes were monotone in the magnitude
    (below 1: their largest survived magnitudes are the largest of a non-monotone set)."""
    rows = t[t["condition"].isin(conditions)]
    return float(rows["monotone"].mean()) if len(rows) else math.nan


def robustness_findings(table: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """Per test, the ratios of :data:`COMPARISONS` with paired intervals, verdicts (the claim:
    the ratio is above 1) and their precision."""
    rows = []
    for test, t in table.groupby("test", sort=False):
        for num, den in COMPARISONS:
            pair = t[t["condition"].isin((num, den))]
            iv = ratio_interval(*_pairs(t, num, den), seed=seed)
            half, why = iv.half_width, _reason(pair, iv.n, iv.half_width)
            rows.append(
                {"finding": f"max {test} {num}/{den} > 1", "test": test, "ratio": iv.value,
                 "ci_low": iv.low, "ci_high": iv.high, "half_width": half,
                 "verdict": verdict(iv, ">"), "precise": why == "",
                 "reason": why,
                 "monotone": _monotone_share(t, (num, den)), "n": iv.n}
            )  # fmt: skip
    return pd.DataFrame(rows, columns=list(FINDING_COLUMNS))


def write_robustness(out: Path, table: pd.DataFrame, seed: int = 0) -> dict[str, Any]:
    """Write robustness.csv, robustness_summary.csv and robustness_findings.csv (atomically).

    Returns:
        The written tables by file stem.
    """
    tables = {
        "robustness": table,
        "robustness_summary": robustness_summary(table, seed),
        "robustness_findings": robustness_findings(table, seed),
    }
    for stem, frame in tables.items():
        _write_csv(out / f"{stem}.csv", frame)
    return tables


def _write_csv(path: Path, frame: pd.DataFrame) -> None:
    """``frame`` as CSV at ``path``, atomically."""
    atomic_write(path, lambda tmp: frame.to_csv(tmp, index=False))
