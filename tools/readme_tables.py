"""Markdown tables for the README and the docs, made from run directories' files (nothing typed by
hand).

Every generated table in README.md and docs/**/*.md sits in a marked region that names the command
that makes it, paths relative to the repository's root::

    <!-- table: robustness data/runs/robustness-mujoco -->
    | test | constant | ... |
    <!-- /table -->

python tools/readme_tables.py --write [--root DIR] [FILE ...]  # rebuild every region in place
python tools/readme_tables.py --check [--root DIR] [FILE ...]  # exit 1, naming each stale region

Without FILE: README.md and every docs/**/*.md under the root. One table to stdout (paths relative
to the working directory):

python tools/readme_tables.py experiment RUN_DIR     # means and findings (summary/findings.csv)
python tools/readme_tables.py means RUN_DIR          # the means alone
python tools/readme_tables.py findings RUN_DIR       # the findings alone
python tools/readme_tables.py fidelity SWEEP_DIR     # one row per case of a sweep with cases
python tools/readme_tables.py feedback SWEEP_DIR     # paired cpg-feedback / cpg per case
python tools/readme_tables.py engines [LABEL=]RUN ...  # the findings of several runs side by side
python tools/readme_tables.py gainmap SWEEP_DIR|CSV  # the best point of each gain map, and Table 3's
python tools/readme_tables.py phases RUN_DIR         # f by gait phase and the CPG's lag, per condition
python tools/readme_tables.py shares [LABEL=]RUN ...   # model runs: each finding's main factors
python tools/readme_tables.py holds UM_RUN [LABEL=]MODEL_RUN ...  # um verdicts against model ones
python tools/readme_tables.py robustness RUN_DIR     # each condition's mean first failure per test
python tools/readme_tables.py robustness-findings RUN_DIR  # the main robustness comparisons per test
python tools/readme_tables.py robustness-engines [LABEL=]RUN ...  # robustness findings side by side
python tools/readme_tables.py controls RUN_DIR       # cpg / constant beside the height-matched controls
python tools/readme_tables.py layers tests/test_architecture.py  # the package's layers (LAYERS)
"""

from __future__ import annotations

import argparse
import ast
import re
import shlex
import sys
from collections.abc import Callable
from pathlib import Path

import pandas as pd

from hsrwalk.experiment.findings import FINDINGS
from hsrwalk.experiment.survival import read_units
from hsrwalk.paper import PAPER
from hsrwalk.report.report import main_factors, sensitivity_wide
from hsrwalk.stats import ratio_interval


def _md(rows: list[list[str]], head: list[str]) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    return "\n".join(lines + ["| " + " | ".join(r) + " |" for r in rows])


def _pm(mean: float, low: float, high: float, nd: int) -> str:
    return f"{mean:.{nd}f} ± {(high - low) / 2:.{nd}f}"


def means(run: Path) -> str:
    """Per protocol and condition: the means (± half the 95 % interval) beside the paper's."""
    s = pd.read_csv(run / "summary.csv")
    rows = []
    for (protocol, cond), g in s.groupby(["protocol", "condition"], sort=False):
        m = g.set_index("metric")
        cells = [_pm(*m.loc[k, ["mean", "ci_low", "ci_high"]], nd) for k, nd in
                 (("f_N", 1), ("zmp_var_x_cm2", 3), ("zmp_var_y_cm2", 3))]  # fmt: skip
        ms = m.loc["replicate_max_step_cm"]
        rows.append([protocol, cond, str(int(m.loc["f_N", "n"])), cells[0],
                     f"{PAPER[cond]['f_N']:.1f}", cells[1], cells[2], f"{ms['mean']:.1f}",
                     f"{PAPER[cond]['max_step_cm']:.1f}"])  # fmt: skip
    head = ["protocol", "condition", "n", "f [N]", "paper f [N]", "ZMP var x [cm²]",
            "ZMP var y [cm²]", "max step [cm]", "paper [cm]"]  # fmt: skip
    return _md(rows, head)


def findings(run: Path) -> str:
    """The paper's findings: paired ratio, 95 % interval, verdict and pairs."""
    f = pd.read_csv(run / "findings.csv")
    frows = [[r.finding, r.protocol, "-" if pd.isna(r.paper_ratio) else f"{r.paper_ratio:.2f}",
              f"{r.ratio:.3f}", f"{r.ci_low:.3f} to {r.ci_high:.3f}", f"**{r.verdict}**", str(r.n)]
             for r in f.itertuples()]  # fmt: skip
    fhead = ["finding", "protocol", "paper", "ours", "95 % interval", "verdict", "pairs"]
    return _md(frows, fhead)


def experiment(run: Path) -> str:
    """The means, then the findings."""
    return means(run) + "\n\n" + findings(run)


def fidelity(sweep: Path) -> str:
    s = pd.read_csv(sweep / "sweep-summary.csv")
    rows = []
    for case, g in s.groupby("case", sort=False):
        by = {m: g[g["metric"] == m].set_index("condition") for m in set(g["metric"])}
        f = by["f_N"]
        cv_var = max(by["zmp_var_x_cm2"]["cv"].max(), by["zmp_var_y_cm2"]["cv"].max())
        rows.append([case, *[f"{f.loc[c, 'mean']:.0f}" for c in ("constant", "cpg", "cpg-feedback")],
                     f"{100 * f['cv'].max():.1f}", f"{100 * cv_var:.1f}",
                     f"{by['zmp_var_x_cm2'].loc['constant', 'mean']:.3f}",
                     f"{int(f['n'].sum())}/{int(f['walks'].sum())}", f"{f['s_per_walk'].mean():.1f}"])  # fmt: skip
    head = ["case", "f const [N]", "f cpg [N]", "f cpg-fb [N]", "worst CV f [%]",
            "worst CV ZMP var [%]", "ZMP var x const [cm²]", "completed", "s / walk"]  # fmt: skip
    return _md(rows, head)


def feedback(sweep: Path) -> str:
    t = pd.read_csv(sweep / "sweep.csv")
    t = t[t["outcome"] == "completed"]
    rows = []
    for case, g in t.groupby("case", sort=False):
        by = {c: g[g["condition"] == c].set_index("replicate")["f_N"] for c in set(g["condition"])}
        pairs = by["cpg-feedback"].index.intersection(by["cpg"].index)
        iv = ratio_interval(by["cpg-feedback"].loc[pairs].tolist(), by["cpg"].loc[pairs].tolist())
        const = by["constant"].mean()
        rows.append([case, f"{const:.0f}", f"{by['cpg'].mean():.0f}", f"{by['cpg-feedback'].mean():.0f}",
                     f"{iv.value:.3f} ({iv.low:.3f} to {iv.high:.3f})", str(iv.n)])  # fmt: skip
    head = ["case", "f const [N]", "f cpg [N]", "f cpg-fb [N]", "cpg-fb / cpg (95 %)", "pairs"]
    return _md(rows, head)


def _labelled(runs: tuple[str, ...]) -> list[list[str]]:
    return [r.split("=", 1) if "=" in r else [Path(r).name, r] for r in runs]


def engines(*runs: str) -> str:
    """One row per paper's finding and protocol of the first run, a column per run (``LABEL=DIR``
    or ``DIR``): ratio (95 % interval), verdict; '-' where a run lacks that finding."""
    labelled = _labelled(runs)
    tables = [pd.read_csv(Path(d) / "findings.csv").set_index(["finding", "protocol"])
              for _, d in labelled]  # fmt: skip
    rows = []
    claims = {f.name for f in FINDINGS}
    for (finding, protocol), r0 in tables[0].iterrows():
        if finding not in claims:  # the controls' findings have their own table (controls)
            continue
        cells = []
        for t in tables:
            if (finding, protocol) not in t.index:  # a run without that finding's conditions
                cells.append("-")
                continue
            r = t.loc[(finding, protocol)]
            cells.append(f"{r.ratio:.3f} ({r.ci_low:.3f} to {r.ci_high:.3f}) **{r.verdict}**")
        paper = "-" if pd.isna(r0.paper_ratio) else f"{r0.paper_ratio:.2f}"
        rows.append([str(finding), str(protocol), paper, *cells])
    return _md(rows, ["finding", "protocol", "paper", *(label for label, _ in labelled)])


#: The controls' comparisons (numerator/denominator) and their column heads.
_CONTROL_HEADS = {"cpg/constant": "CPG / constant", "cpg/constant-mean": "at its mean height",
                  "cpg/constant-low": "at its lowest height", "cpg-foot/constant": "CPG foot alone",
                  "cpg-com/constant": "CPG COM alone"}  # fmt: skip


def controls(run: Path) -> str:
    """What the CPG's advantage comes from: per metric and protocol, *cpg / constant* beside the
    height-matched controls and the ablations (ratio, 95 % interval, verdict; claim: above 1)."""
    f = pd.read_csv(run / "findings.csv")
    split = f["finding"].str.extract(r"^(?P<metric>.+) (?P<pair>\S+/\S+) > 1$")
    f = pd.concat([f, split], axis=1).dropna(subset=["pair"])
    f = f[f["pair"].isin(_CONTROL_HEADS)]
    cols = [c for c in _CONTROL_HEADS if c in set(f["pair"])]
    rows = []
    for (metric, protocol), g in f.groupby(["metric", "protocol"], sort=False):
        by = g.set_index("pair")
        rows.append([str(metric), str(protocol),
                     *(_ratio(by.loc[c]) if c in by.index else "-" for c in cols)])  # fmt: skip
    return _md(rows, ["metric", "protocol", *(_CONTROL_HEADS[c] for c in cols)])


def gainmap(sweep: Path) -> str:
    """Per map (law, engine): the best point whose walks all completed, Table 3's point and the
    largest ratio, each f with feedback / f without (95 % interval). ``sweep`` is a sweep's
    directory (its ``gain-map.csv``) or such a CSV file (``data/feedback/gain-map-*.csv``)."""
    g = pd.read_csv(sweep if sweep.is_file() else sweep / "gain-map.csv")
    keys = [c for c in ("sim.engine", "cpg.feedback.law") if c in g.columns]
    rows = []
    for key, m in g.groupby(keys, sort=False):
        full = m[m["completed"] == m["walks"]]
        best = full.loc[full["ratio"].idxmin()]
        t3 = m[(m["cpg.k_com"] == -0.001959) & (m["cpg.k_foot"] == -0.000165)].iloc[0]
        cell = lambda r: f"{r.ratio:.3f} ({r.ci_low:.3f} to {r.ci_high:.3f})"  # noqa: E731
        rows.append([*(key if isinstance(key, tuple) else (key,)), f"{best['cpg.k_com']:g}",
                     f"{best['cpg.k_foot']:g}", cell(best), cell(t3),
                     f"{int((m['completed'] < m['walks']).sum())}/{len(m)}"])  # fmt: skip
    head = [*keys, "best k_com [1/N]", "best k_foot [1/N]", "best ratio (95 %)",
            "Table 3's point (95 %)", "points with a failed walk"]  # fmt: skip
    return _md(rows, head)


def phases(run: Path) -> str:
    """f by gait phase (means over the completed walks) and the CPG's lag, per protocol and
    condition."""
    t = pd.read_csv(run / "results.csv")
    t = t[t["outcome"] == "completed"]
    cols = ["f_N", "f_touchdown_N", "f_liftoff_N", "f_single_N", "f_double_N", "cpg_lag_mean_ms",
            "cpg_lag_max_ms", "cpg_lag_drift_ms"]  # fmt: skip
    rows = []
    for (protocol, cond), g in t.groupby(["protocol", "condition"], sort=False):
        m = g[cols].mean()
        rows.append([protocol, cond, *(f"{m[c]:.0f}" for c in cols[:5]),
                     *(f"{m[c]:.1f}" for c in cols[5:])])  # fmt: skip
    head = ["protocol", "condition", "f [N]", "touchdown", "lift-off", "single", "double",
            "lag [ms]", "max lag [ms]", "drift [ms/step]"]  # fmt: skip
    return _md(rows, head)


def holds(um: str, *runs: str) -> str:
    """Per finding: the verdict of the micro-perturbed run ``um``, each model run's ratio (95 %
    interval), verdict and pairs, and whether the finding holds across model error: the same
    decisive verdict (reproduced, contradicted, no material effect) in every model run; the um
    run's verdict is shown beside it, not compared (its intervals may have no spread)."""
    base = pd.read_csv(Path(um) / "findings.csv").set_index(["finding", "protocol"])
    labelled = _labelled(runs)
    tables = [pd.read_csv(Path(d) / "findings.csv").set_index(["finding", "protocol"])
              for _, d in labelled]  # fmt: skip
    rows = []
    for key, r0 in base.iterrows():
        cells, verdicts = [], []
        for t in tables:
            r = t.loc[key]
            cells.append(f"{r.ratio:.3f} ({r.ci_low:.3f} to {r.ci_high:.3f}) **{r.verdict}**, "
                         f"{r.n}")  # fmt: skip
            verdicts.append(str(r.verdict))
        paper = "-" if pd.isna(r0.paper_ratio) else f"{r0.paper_ratio:.2f}"
        rows.append([*map(str, key), paper, str(r0.verdict), *cells, held(verdicts)])
    head = ["finding", "protocol", "paper", "um verdict", *(label for label, _ in labelled),
            "holds across model error"]  # fmt: skip
    return _md(rows, head)


#: Verdicts that decide a finding (the others leave it open).
DECISIVE = ("reproduced", "contradicted", "no material effect")


def held(verdicts: list[str]) -> str:
    """Whether one decisive verdict holds in every run: ``yes: <verdict>``, else ``no``."""
    first = verdicts[0]
    if first in DECISIVE and all(v == first for v in verdicts):
        return f"yes: {first}"
    return "no"


def shares(*runs: str) -> str:
    """One row per finding and protocol, a column per model run: the sd of the pairs' ratio and
    the factors that explain at least 20 % of its variance (from sensitivity.csv)."""
    labelled = _labelled(runs)
    tables = [sensitivity_wide(pd.read_csv(Path(d) / "sensitivity.csv")) for _, d in labelled]
    rows = [[str(r0.finding), str(r0.protocol), *(main_factors(t.iloc[i]) for t in tables)]
            for i, r0 in enumerate(tables[0].itertuples())]  # fmt: skip
    return _md(rows, ["finding", "protocol", *(label for label, _ in labelled)])


#: Row labels of the robustness tests of experiments/paper-robustness.yaml, and their display scale.
_TESTS = {"lateral-push": ("lateral push (torso COM) [N s]", 1.0, 3),
          "inward-push": ("inward push [N s]", 1.0, 3), "outward-push": ("outward push [N s]", 1.0, 3),
          "forward-push": ("forward push [N s]", 1.0, 3), "backward-push": ("backward push [N s]", 1.0, 3),
          "rough": ("rough ground [mm]", 1e3, 1), "step-up": ("step up [mm]", 1e3, 1)}  # fmt: skip
#: The conditions of the robustness tables, in order, when the run has them.
_ROBUST_CONDITIONS = ("constant", "constant-mean", "constant-low", "cpg-foot", "cpg-com", "cpg",
                      "cpg-feedback", "constant+dcm", "cpg+dcm", "cpg-feedback+dcm")  # fmt: skip
#: The comparisons of the robustness findings table, and their column heads.
_ROBUST_COMPARISONS = {"cpg/constant": "CPG / constant", "cpg/constant-mean": "CPG / constant at its mean height",
                       "cpg/constant-low": "CPG / constant at its lowest height",
                       "cpg-foot/constant": "CPG foot alone / constant",
                       "cpg-com/constant": "CPG COM alone / constant",
                       "cpg-feedback/cpg": "feedback / no feedback",
                       "constant+dcm/constant": "constant: dcm / open loop",
                       "cpg+dcm/cpg": "cpg: dcm / open loop",
                       "cpg-feedback+dcm/cpg-feedback": "cpg-feedback: dcm / open loop",
                       "cpg+dcm/constant+dcm": "under dcm: CPG / constant",
                       "cpg-feedback+dcm/cpg+dcm": "under dcm: feedback / no feedback"}  # fmt: skip


def _ratio(r: pd.Series) -> str:
    return f"{r.ratio:.3f} ({r.ci_low:.3f} to {r.ci_high:.3f}) **{r.verdict}**"


def robustness(run: Path) -> str:
    """Per test: each condition's mean first failure (95 % interval) over the units, or for a
    bisection run its mean largest survived; a mean with a capped unit (surviving the whole grid)
    is marked ≥."""
    s = pd.read_csv(run / "robustness_summary.csv")
    if "measure" not in s.columns:  # a run before whole grids: the bisected largest survived
        s = s.assign(measure="max_survived")
    units = read_units(run / "robustness.csv")
    measure = "first_failure" if (s["measure"] == "first_failure").any() else "max_survived"
    s = s[s["measure"] == measure].set_index(["test", "condition"])
    capped = units.groupby(["test", "condition"])["capped"].any()
    conds = [c for c in _ROBUST_CONDITIONS if c in set(units["condition"])]
    rows = []
    for test in dict.fromkeys(units["test"]):
        label, scale, nd = _TESTS.get(str(test), (str(test), 1.0, 3))
        cells = []
        for cond in conds:
            m = s.loc[(test, cond), ["mean", "ci_low", "ci_high"]].astype(float) * scale
            bound = "≥ " if capped.loc[(test, cond)] else ""
            cells.append(f"{bound}{m['mean']:.{nd}f} ({m.ci_low:.{nd}f} to {m.ci_high:.{nd}f})")
        rows.append([label, *cells])
    head = "first failure" if measure == "first_failure" else "largest survived (bisection)"
    return _md(rows, [head, *conds])


def robustness_findings(run: Path) -> str:
    """Per test and measure (first failure, survival area): the paired ratios of the main
    comparisons with their intervals and verdicts."""
    f = pd.read_csv(run / "robustness_findings.csv")
    f["pair"] = f["finding"].str.extract(r" (\S+/\S+) > 1$")[0]
    cols = [c for c in _ROBUST_COMPARISONS if c in set(f["pair"])]
    rows = []
    for (test, measure), g in f.groupby(["test", "measure"], sort=False):
        label = _TESTS.get(str(test), (str(test),))[0].split(" [")[0]
        by = g.set_index("pair")
        rows.append([f"{label}, {str(measure).replace('_', ' ')}",
                     *(_ratio(by.loc[c]) if c in by.index else "" for c in cols)])  # fmt: skip
    return _md(rows, ["test, measure", *(_ROBUST_COMPARISONS[c] for c in cols)])


def robustness_engines(*runs: str) -> str:
    """Per robustness finding: each run's ratio (95 % interval) and verdict, and whether the
    verdicts agree and the intervals overlap."""
    labelled = _labelled(runs)
    tables = [pd.read_csv(Path(d) / "robustness_findings.csv").set_index("finding")
              for _, d in labelled]  # fmt: skip
    rows = []
    for finding in tables[0].index:
        rs = [t.loc[finding] for t in tables]
        same = len({r.verdict for r in rs}) == 1
        overlap = max(r.ci_low for r in rs) <= min(r.ci_high for r in rs)
        rows.append([str(finding), *(_ratio(r) for r in rs), "yes" if same else "no",
                     "yes" if overlap else "no"])  # fmt: skip
    head = ["finding", *(label for label, _ in labelled), "same verdict", "intervals overlap"]
    return _md(rows, head)


def balance(run: Path, protocols: tuple[str, ...] = ("paper", "common")) -> str:
    """Per protocol and condition (each vertical motion open loop and under the DCM stabilizer):
    f, the ZMP's deviation from the plan (√ of its mean variance) in x and y, and the maximum
    step, each the mean with its 95 % interval over the walks."""
    s = pd.read_csv(run / "summary.csv")
    s = s[s["protocol"].isin(protocols)]
    rows = []
    for (protocol, cond), g in s.groupby(["protocol", "condition"], sort=False):
        m = g.set_index("metric")
        cells = [_interval(m.loc["f_N"], 1.0, 0)]
        cells += [_interval(m.loc[k], 0.5, 2) for k in ("zmp_var_x_cm2", "zmp_var_y_cm2")]
        cells.append(_interval(m.loc["replicate_max_step_cm"], 1.0, 1))
        rows.append([str(protocol), str(cond), str(int(m.loc["f_N", "n"])), *cells])
    head = ["protocol", "condition", "n", "f [N]", "√ZMP var x [cm]", "√ZMP var y [cm]",
            "max step [cm]"]  # fmt: skip
    return _md(rows, head)


def _interval(r: pd.Series, power: float, nd: int) -> str:
    """A mean and its interval, each raised to ``power`` (0.5: a variance as a deviation)."""
    mean, low, high = (float(r[k]) ** power for k in ("mean", "ci_low", "ci_high"))
    return f"{mean:.{nd}f} ({low:.{nd}f} to {high:.{nd}f})"


def balance_findings(run: Path) -> str:
    """The findings that involve the DCM stabilizer: dcm / open loop per vertical motion, and
    the paper's claims under dcm (ratio, 95 % interval, verdict, pairs)."""
    f = pd.read_csv(run / "findings.csv")
    f = f[f["finding"].str.contains("+dcm", regex=False)]
    rows = [[r.finding, r.protocol, f"{r.ratio:.3f}", f"{r.ci_low:.3f} to {r.ci_high:.3f}",
             f"**{r.verdict}**", str(r.n)] for r in f.itertuples()]  # fmt: skip
    return _md(rows, ["finding", "protocol", "ratio", "95 % interval", "verdict", "pairs"])


def estimator(*runs: str) -> str:
    """Per robot run (``LABEL=DIR``) and stabilized condition: the kinematic estimator's rms
    errors against the engine along the paper protocol's walks (COM, its velocity, the DCM) and
    the stabilizer's rms DCM error, each the mean and the largest over the completed walks."""
    rows = []
    for label, d in _labelled(runs):
        t = pd.read_csv(Path(d) / "results.csv")
        t = t[(t["protocol"] == "paper") & (t["outcome"] == "completed")]
        for cond, g in t[t["condition"].str.endswith("+dcm")].groupby("condition", sort=False):
            cells = [f"{g[c].mean():.{nd}f} / {g[c].max():.{nd}f}" for c, nd in
                     (("est_com_rms_mm", 2), ("est_vel_rms_mps", 3), ("est_dcm_rms_mm", 2),
                      ("dcm_error_rms_mm", 2))]  # fmt: skip
            rows.append([label, str(cond), str(len(g)), *cells])
    head = ["robot", "condition", "walks", "COM [mm]", "COM velocity [m/s]", "DCM [mm]",
            "DCM error ξ - ξ_ref [mm]"]  # fmt: skip
    return _md(rows, head)


def capture(run: Path) -> str:
    """Per push test and condition: the mean first failure [N s] and η = first failure / J₀ (the
    LIPM's capture-point bound at the push), each with its 95 % interval; ≥ where a unit
    survived the whole grid."""
    s = pd.read_csv(run / "robustness_summary.csv").set_index(["test", "condition", "measure"])
    units = read_units(run / "robustness.csv")
    units = units[units["kind"] == "push"]
    capped = units.groupby(["test", "condition"])["capped"].any()
    rows = []
    for (test, cond), _ in units.groupby(["test", "condition"], sort=False):
        bound = "≥ " if capped.loc[(test, cond)] else ""
        j = s.loc[(test, cond, "first_failure")]
        eta = s.loc[(test, cond, "eta_first_failure")]
        j0 = units[(units["test"] == test) & (units["condition"] == cond)]["capture_bound_ns"]
        rows.append([_TESTS.get(str(test), (str(test),))[0].split(" [")[0], str(cond),
                     bound + _interval(j, 1.0, 2), f"{j0.mean():.2f}",
                     bound + _interval(eta, 1.0, 2)])  # fmt: skip
    return _md(rows, ["push", "condition", "first failure [N s]", "J₀ [N s]", "η = J / J₀"])


def capture_grid(run: Path) -> str:
    """Per push test (rows) and condition (columns): the mean first failure [N s] and η = first
    failure / J₀ with its 95 % interval; ≥ where a unit survived the whole grid."""
    s = pd.read_csv(run / "robustness_summary.csv").set_index(["test", "condition", "measure"])
    units = read_units(run / "robustness.csv")
    units = units[units["kind"] == "push"]
    capped = units.groupby(["test", "condition"])["capped"].any()
    conds = [c for c in _ROBUST_CONDITIONS if c in set(units["condition"])]
    rows = []
    for test in dict.fromkeys(units["test"]):
        cells = []
        for cond in conds:
            j, eta = s.loc[(test, cond, "first_failure")], s.loc[(test, cond, "eta_first_failure")]
            bound = "≥ " if capped.loc[(test, cond)] else ""
            cells.append(f"{bound}{j['mean']:.2f} / {bound}{eta['mean']:.2f} "
                         f"({eta.ci_low:.2f} to {eta.ci_high:.2f})")  # fmt: skip
        rows.append([_TESTS.get(str(test), (str(test),))[0].split(" [")[0], *cells])
    return _md(rows, ["first failure [N s] / η", *conds])


def layers(test: Path) -> str:
    """The package's layers, lowest first, as ``LAYERS`` of ``test`` (tests/test_architecture.py,
    read without importing it) orders them: a module imports only its own layer or a lower one."""
    tree = ast.parse(test.read_text(encoding="utf-8"))
    found = [n.value for n in ast.walk(tree) if isinstance(n, ast.AnnAssign | ast.Assign)
             and any(isinstance(t, ast.Name) and t.id == "LAYERS"
                     for t in (n.targets if isinstance(n, ast.Assign) else [n.target]))]  # fmt: skip
    if not found or found[0] is None:
        raise ValueError(f"{test}: no LAYERS")
    table: list[set[str]] = ast.literal_eval(found[0])
    last = len(table) - 1
    rows = []
    for i, names in enumerate(table):
        may = "its own" if i == 0 else "everything" if i == last else f"layers 0 to {i}"
        rows.append([str(i), ", ".join(f"`{n}`" for n in sorted(names)), may])
    return _md(rows, ["layer", "sub-packages and modules", "may import"])


#: The tables of one run or sweep (one path argument).
ONE: dict[str, Callable[[Path], str]] = {
    "experiment": experiment, "means": means, "findings": findings, "fidelity": fidelity,
    "feedback": feedback, "gainmap": gainmap, "phases": phases, "robustness": robustness,
    "robustness-findings": robustness_findings, "controls": controls, "layers": layers,
    "balance": balance, "balance-paper": lambda run: balance(run, ("paper",)),
    "balance-common": lambda run: balance(run, ("common",)),
    "balance-findings": balance_findings, "capture": capture, "capture-grid": capture_grid,
}  # fmt: skip
#: The tables of several runs (``[LABEL=]DIR`` arguments).
MANY: dict[str, Callable[..., str]] = {
    "engines": engines, "shares": shares, "holds": holds, "robustness-engines": robustness_engines,
    "estimator": estimator,
}  # fmt: skip


def render(kind: str, args: list[str], root: Path | None = None) -> str:
    """The table ``kind`` of ``args``; with ``root``, each path (after any ``LABEL=``) is taken
    relative to it."""
    if root is not None:
        args = [
            f"{label}{eq}{root / path}" for label, eq, path in (a.rpartition("=") for a in args)
        ]
    if kind in MANY:
        return MANY[kind](*args)
    if kind in ONE:
        if len(args) != 1:
            raise ValueError(f"{kind} takes one run directory, got {len(args)} arguments")
        return ONE[kind](Path(args[0]))
    raise ValueError(f"unknown table {kind!r} (one of {', '.join([*ONE, *MANY])})")


#: A marked region: the opening comment names the table, the closing one ends it.
REGION = re.compile(
    r"^<!-- table: (?P<command>.+?) -->\n(?P<body>.*?)^<!-- /table -->$", re.M | re.S
)


def rebuild(text: str, root: Path) -> tuple[str, list[tuple[int, str]]]:
    """``text`` with every region rebuilt, and the (line, command) of each region that changed."""
    out, stale, at = [], [], 0
    for m in REGION.finditer(text):
        parts = shlex.split(m["command"])
        table = render(parts[0], parts[1:], root)
        if m["body"].strip() != table.strip():
            stale.append((text.count("\n", 0, m.start()) + 1, m["command"]))
        out += [text[at : m.start("body")], f"\n{table}\n\n"]
        at = m.end("body")
    return "".join([*out, text[at:]]), stale


def pages(root: Path) -> list[Path]:
    """README.md and every Markdown page under docs/."""
    return [p for p in [root / "README.md", *sorted((root / "docs").rglob("*.md"))] if p.is_file()]


def main(argv: list[str]) -> int:
    if argv and argv[0] in (*ONE, *MANY):
        print(render(argv[0], argv[1:]))
        return 0
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--write", action="store_true", help="rebuild every region in place")
    mode.add_argument("--check", action="store_true", help="exit 1 if a region is not rebuilt")
    ap.add_argument("--root", type=Path, default=Path(__file__).resolve().parent.parent,
                    help="the repository (region paths are relative to it; default: this one)")  # fmt: skip
    ap.add_argument("files", nargs="*", type=Path, help="pages (default: README.md, docs/**/*.md)")
    args = ap.parse_args(argv)
    root = args.root.resolve()
    failed = 0
    for page in args.files or pages(root):
        text = page.read_text(encoding="utf-8")
        try:
            new, stale = rebuild(text, root)
        except (ValueError, OSError, KeyError) as e:
            print(f"{page}: {e}", file=sys.stderr)
            return 2
        name = page.relative_to(root) if page.resolve().is_relative_to(root) else page
        if args.write and new != text:
            page.write_text(new, encoding="utf-8")
            print(f"{name}: rewrote {len(stale)} table(s)")
        elif args.check:
            for line, command in stale:
                print(f"{name}:{line}: table `{command}` differs from what its sources make "
                      "(python tools/readme_tables.py --write)", file=sys.stderr)  # fmt: skip
                failed += 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
