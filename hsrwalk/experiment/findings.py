"""What a replicated experiment says: means with intervals, and the paper's findings as verdicts.

``summary`` gives, per protocol, condition and metric, the mean over the walks (every named
perturbation and replicate) with its seeded 95 % bootstrap interval. ``findings`` tests the paper's
claims as paired ratios of means between two conditions (pairs: the same perturbation and
replicate), with a paired bootstrap interval and the verdict it gives (see
:func:`hsrwalk.stats.verdict`). ``sensitivity`` says, for model replicates, which drawn factor the
spread of each finding comes from.
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple

import numpy as np
import pandas as pd

from hsrwalk.paper import PAPER
from hsrwalk.spec.experiment import FindingsSpec
from hsrwalk.stats import mean_interval, ratio_interval, verdict

#: Metrics summarised per condition (the maximum step is the replicates' own, from the search).
METRICS = ("f_N", "zmp_var_x_cm2", "zmp_var_y_cm2", "replicate_max_step_cm")
SUMMARY_COLUMNS = ("protocol", "condition", "metric", "n", "mean", "std", "ci_low", "ci_high")
FINDING_COLUMNS = (
    "finding", "protocol", "paper_ratio", "ratio", "ci_low", "ci_high", "verdict", "n",
)  # fmt: skip


#: The verdict rule of a call given none (the spec's defaults).
DEFAULT_RULE = FindingsSpec()


class Finding(NamedTuple):
    """A paper's claim: ratio ``metric(num) / metric(den)`` lies on ``side`` of 1."""

    name: str
    metric: str
    num: str
    den: str
    side: Literal[">", "<"]
    paper: float


def _paper_ratio(metric: str, num: str, den: str) -> float:
    try:
        return PAPER[num][metric] / PAPER[den][metric]
    except KeyError:
        return math.nan


def _finding(name: str, metric: str, num: str, den: str, side: Literal[">", "<"]) -> Finding:
    key = "max_step_cm" if metric == "replicate_max_step_cm" else metric
    return Finding(name, metric, num, den, side, _paper_ratio(key, num, den))


#: The paper's findings (sec. 3): the vertical COM motion raises f, the ZMP variation and the
#: maximum step; the GRF feedback lowers f and the ZMP variation, below the constant-height f.
FINDINGS = (
    _finding("f cpg/constant > 1", "f_N", "cpg", "constant", ">"),
    _finding("f cpg-feedback/cpg < 1", "f_N", "cpg-feedback", "cpg", "<"),
    _finding("f cpg-feedback/constant < 1", "f_N", "cpg-feedback", "constant", "<"),
    _finding("ZMP var x cpg/constant > 1", "zmp_var_x_cm2", "cpg", "constant", ">"),
    _finding("ZMP var y cpg/constant > 1", "zmp_var_y_cm2", "cpg", "constant", ">"),
    _finding("ZMP var x cpg-feedback/cpg < 1", "zmp_var_x_cm2", "cpg-feedback", "cpg", "<"),
    _finding("ZMP var y cpg-feedback/cpg < 1", "zmp_var_y_cm2", "cpg-feedback", "cpg", "<"),
    _finding("max step cpg/constant > 1", "replicate_max_step_cm", "cpg", "constant", ">"),
)


#: What the CPG's advantage comes from [hsrwalk's, not the paper's]: *cpg* against the
#: height-matched controls (constant height at the cpg walk's mean and lowest COM height), and the
#: ablations (the CPG's COM alone, its foot alone) against *constant*; each metric of the paper's
#: cpg / constant claims, the same side. Reported when the run has both conditions.
CONTROL_PAIRS = (
    ("cpg", "constant-mean"), ("cpg", "constant-low"), ("cpg-com", "constant"),
    ("cpg-foot", "constant"),
)  # fmt: skip
_CONTROL_METRICS = (
    ("f", "f_N"), ("ZMP var x", "zmp_var_x_cm2"), ("ZMP var y", "zmp_var_y_cm2"),
    ("max step", "replicate_max_step_cm"),
)  # fmt: skip
CONTROLS = tuple(
    _finding(f"{label} {num}/{den} > 1", metric, num, den, ">")
    for num, den in CONTROL_PAIRS
    for label, metric in _CONTROL_METRICS
)


_BALANCE_SIDES: tuple[Literal[">", "<"], ...] = ("<", "<", "<", ">")
#: What the DCM stabilizer does [hsrwalk's, not the paper's]: dcm / open loop for each vertical
#: motion (the claims: it lowers f and the ZMP variances, and lengthens the maximum step); and
#: the paper's claims under dcm (the CPG's effect, the feedback's), on the paper's sides.
BALANCE_FINDINGS = tuple(
    _finding(f"{label} {v}+dcm/{v} {side} 1", metric, f"{v}+dcm", v, side)
    for v in ("constant", "cpg", "cpg-feedback")
    for (label, metric), side in zip(_CONTROL_METRICS, _BALANCE_SIDES, strict=True)
) + tuple(
    _finding(f.name.replace(f"{f.num}/{f.den}", f"{f.num}+dcm/{f.den}+dcm"), f.metric,
             f"{f.num}+dcm", f"{f.den}+dcm", f.side)
    for f in FINDINGS
)  # fmt: skip


def reported(table: pd.DataFrame) -> tuple[Finding, ...]:
    """The findings a results table is tested on: the paper's, and the controls and balance
    findings whose two conditions it has."""
    here = set(table["condition"])
    more = CONTROLS + BALANCE_FINDINGS
    return FINDINGS + tuple(f for f in more if {f.num, f.den} <= here)


def _scored(table: pd.DataFrame) -> pd.DataFrame:
    """The walks that count: completed ones (a fall's f and variances are not comparable)."""
    return table[table["outcome"] == "completed"]


def summary(table: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """Per protocol, condition and metric: n, mean, std and the 95 % bootstrap interval of the
    completed walks."""
    rows = []
    done = _scored(table)
    for (protocol, cond), g in table.groupby(["protocol", "condition"], sort=False):
        walked = done[(done["protocol"] == protocol) & (done["condition"] == cond)]
        for metric in METRICS:
            src = g if metric == "replicate_max_step_cm" else walked
            iv = mean_interval(src[metric].astype(float).tolist(), seed)
            rows.append(
                {"protocol": protocol, "condition": cond, "metric": metric, "n": iv.n,
                 "mean": iv.value, "std": iv.std, "ci_low": iv.low, "ci_high": iv.high}
            )  # fmt: skip
    return pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))


def _paired(table: pd.DataFrame, protocol: str, f: Finding) -> tuple[pd.Series, pd.Series]:
    """The paired values of ``f``'s two conditions, indexed by (perturbation, replicate)."""
    t = table[table["protocol"] == protocol]
    if f.metric != "replicate_max_step_cm":
        t = _scored(t)
    keyed = t.set_index(["perturbation", "replicate", "condition"])[f.metric]
    if not {f.num, f.den} <= set(t["condition"]):
        keyed = keyed.iloc[:0]
        return keyed.droplevel("condition"), keyed.droplevel("condition")
    a, b = keyed.xs(f.num, level="condition"), keyed.xs(f.den, level="condition")
    both = a.index.intersection(b.index)
    return a.loc[both].astype(float), b.loc[both].astype(float)


def _pairs(table: pd.DataFrame, protocol: str, f: Finding) -> tuple[list[float], list[float]]:
    """The paired values (same perturbation and replicate) of ``f``'s two conditions."""
    a, b = _paired(table, protocol, f)
    return a.tolist(), b.tolist()


def _protocols(table: pd.DataFrame, f: Finding) -> list[tuple[str, str]]:
    """(protocol in the table, protocol as reported) of finding ``f`` that ``table`` has."""
    search = f.metric == "replicate_max_step_cm"
    here = set(table["protocol"])
    return [(p, "search" if search else p) for p in (["paper"] if search else ["paper", "common"])
            if p in here]  # fmt: skip


def findings(table: pd.DataFrame, seed: int = 0, rule: FindingsSpec = DEFAULT_RULE) -> pd.DataFrame:
    """Every finding of :func:`reported` per protocol: the paired ratio of means, its interval and
    verdict under ``rule`` (margin and spread; the maximum step once, as protocol ``search``)."""
    rows = []
    for f in reported(table):
        for protocol, shown in _protocols(table, f):
            iv = ratio_interval(*_pairs(table, protocol, f), seed=seed)
            rows.append(
                {"finding": f.name, "protocol": shown,
                 "paper_ratio": f.paper, "ratio": iv.value, "ci_low": iv.low, "ci_high": iv.high,
                 "verdict": verdict(iv, f.side, rule.margin, rule.min_spread), "n": iv.n}
            )  # fmt: skip
    return pd.DataFrame(rows, columns=list(FINDING_COLUMNS))


#: What ended the replicates' maximum-step searches (:meth:`ReplicatedSearch.bound_by`).
BOUND_COLUMNS = ("perturbation", "condition", "n", "singularity", "fall", "capped", "other")


def max_step_bounds(table: pd.DataFrame) -> pd.DataFrame:
    """Per perturbation and condition, how many replicates' maximum step was ended by the
    knee-stretch singularity (then the maximum step is a property of the planned motion's
    kinematics, not of balance), by a fall, by the grid's end (capped), or otherwise (an error,
    a blow-up); empty for a results table without ``max_step_bound_by``."""
    if "max_step_bound_by" not in table.columns:
        return pd.DataFrame(columns=list(BOUND_COLUMNS))
    rows = []
    once = table[table["protocol"] == "paper"].drop_duplicates(
        ["perturbation", "condition", "replicate"]
    )
    for (pert, cond), g in once.groupby(["perturbation", "condition"], sort=False):
        why = g["max_step_bound_by"].fillna("").astype(str)
        named = {k: int((why == k).sum()) for k in ("singularity", "fall", "capped")}
        rows.append({"perturbation": pert, "condition": cond, "n": len(g), **named,
                     "other": len(g) - sum(named.values())})  # fmt: skip
    return pd.DataFrame(rows, columns=list(BOUND_COLUMNS))


#: The drawn factors a finding's spread is regressed on (columns of the draws table, see
#: :func:`hsrwalk.experiment.replicates.draws_table`; the 13 link masses enter as their total
#: change and their left-right difference, since 16 replicates cannot resolve 13 factors; the 12
#: joints' damping and friction factors as their means, the two soles' FSR gains as theirs).
FACTORS = (
    "com_dx_m", "com_dy_m", "mass_total_kg", "mass_left_minus_right_kg", "pad_stiffness",
    "pad_damping", "servo_gain", "friction", "fsr_noise_N", "thigh_length_dm", "shank_length_dm",
    "hip_spacing_dm", "ankle_height_dm", "foot_length_dm", "foot_width_dm",
    "joint_offset_rms_rad", "joint_damping_mean", "joint_friction_mean", "fsr_gain_mean",
)  # fmt: skip
SENSITIVITY_COLUMNS = (
    "finding", "protocol", "factor", "r", "share", "p", "exploratory", "ratio_sd", "n",
)  # fmt: skip
#: Permutations of the test of each share, and the level below which a share is not exploratory.
PERMUTATIONS, LEVEL = 4999, 0.05


def sensitivity(table: pd.DataFrame, draws: pd.DataFrame) -> pd.DataFrame:
    """Which drawn factor each finding's spread comes from: a first-order sensitivity.

    Per finding and protocol, each pair's ratio (num / den of one perturbation and replicate) is
    regressed on each factor of :data:`FACTORS` alone; ``share`` is that regression's R^2 (the
    squared correlation ``r``), the fraction of the ratio's variance the factor explains to first
    order; ``p`` is a permutation test's p-value of that share (the ratios shuffled over the
    replicates, :data:`PERMUTATIONS` times, seeded), and a share is ``exploratory`` unless
    ``p < 0.05`` (at 16 pairs a share of 1 / 15 arises by chance alone). The factors are drawn independently, so the shares estimate first-order (linear) Sobol
    indices; with n pairs an irrelevant factor's share is about 1 / (n - 1) by chance alone. A
    factor that was not drawn (no spread), or a ratio without spread, has share NaN.

    Args:
        table: The results table (see :func:`hsrwalk.experiment.run.result_table`).
        draws: The replicates' draws, one row per replicate (``replicates.csv``).

    Returns:
        One row per finding, protocol and factor (:data:`SENSITIVITY_COLUMNS`).
    """
    by_rep = draws.set_index("replicate")
    rows = []
    for f in FINDINGS:
        for protocol, shown in _protocols(table, f):
            a, b = _paired(table, protocol, f)
            ratio = (a / b).replace([math.inf, -math.inf], math.nan).dropna()
            x = by_rep.reindex(ratio.index.get_level_values("replicate"))
            for factor in (c for c in FACTORS if c in x.columns):
                xs, ys = x[factor].to_numpy(float), ratio.to_numpy(float)
                r, pv = _correlation(xs, ys), permutation_p(xs, ys)
                rows.append(
                    {"finding": f.name, "protocol": shown, "factor": factor, "r": r,
                     "share": r * r, "p": pv, "exploratory": not pv < LEVEL,
                     "ratio_sd": float(ratio.std(ddof=1)), "n": len(ratio)}
                )  # fmt: skip
    return pd.DataFrame(rows, columns=list(SENSITIVITY_COLUMNS))


def _correlation(x: np.ndarray, y: np.ndarray) -> float:
    """Pearson's r of ``x`` and ``y``; NaN when either has no spread or there are < 3 pairs."""
    if len(x) < 3 or np.ptp(x) == 0 or np.ptp(y) == 0:
        return math.nan
    return float(np.corrcoef(x, y)[0, 1])


def permutation_p(x: np.ndarray, y: np.ndarray, seed: int = 0) -> float:
    """The permutation test's p-value of |r(x, y)|: the share of :data:`PERMUTATIONS` shuffles
    of ``y`` whose |r| is at least the observed one, counting the observed (so p > 0); NaN when
    the correlation is undefined."""
    r = _correlation(x, y)
    if math.isnan(r):
        return math.nan
    rng = np.random.default_rng(seed)
    xc = (x - x.mean()) / np.linalg.norm(x - x.mean())
    perms = np.array([rng.permutation(y) for _ in range(PERMUTATIONS)])
    yc = perms - perms.mean(axis=1, keepdims=True)
    rs = np.abs(yc @ xc) / np.linalg.norm(yc, axis=1)
    return float((1 + np.sum(rs >= abs(r) - 1e-12)) / (PERMUTATIONS + 1))
