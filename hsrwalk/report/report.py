"""`hsrwalk report RUN_DIR` as a library call: means with intervals beside the paper's numbers, the
paper's findings as verdicts, and figures (the paper's, and the spread across replicates)."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from hsrwalk.errors import RunDirError
from hsrwalk.experiment.findings import findings, max_step_bounds, sensitivity, summary
from hsrwalk.experiment.run import PHASE_COLUMNS
from hsrwalk.experiment.survival import read_units, robustness_findings, robustness_summary
from hsrwalk.io import atomic_write, atomic_write_text
from hsrwalk.paper import PAPER
from hsrwalk.record.trace import read_trace
from hsrwalk.report import figures
from hsrwalk.report.tables import main_factors, sensitivity_wide
from hsrwalk.robot.inputs import robot_spec
from hsrwalk.spec.base import load_yaml, validate
from hsrwalk.spec.experiment import ExperimentSpec, FindingsSpec

REQUIRED = (
    "perturbation", "replicate", "condition", "protocol", "step_length_cm", "f_N",
    "zmp_var_x_cm2", "zmp_var_y_cm2", "max_step_cm", "replicate_max_step_cm", "fell", "outcome",
)  # fmt: skip


def load_results(run_dir: Path) -> pd.DataFrame:
    """The results table of an experiment run directory (one row per walk).

    Raises:
        RunDirError: Not a run directory, or its results are missing or corrupt.
    """
    if not run_dir.is_dir():
        raise RunDirError(f"{run_dir}: not a directory")
    f = run_dir / "results.csv"
    if not f.exists():
        raise RunDirError(f"{run_dir}: not an experiment run directory (no results.csv)")
    try:
        table = pd.read_csv(f)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise RunDirError(f"{f}: corrupt results file ({type(exc).__name__})") from None
    missing = [c for c in REQUIRED if c not in table.columns]
    if missing:
        raise RunDirError(f"{f}: corrupt results file (missing columns: {', '.join(missing)})")
    return table


def means(table: pd.DataFrame, seed: int = 0) -> pd.DataFrame:
    """Per protocol and condition: each metric's mean and 95 % interval (wide), the step length,
    the completed walks and the paper's f and maximum step."""
    s = summary(table, seed)
    rows = []
    for (protocol, cond), g in s.groupby(["protocol", "condition"], sort=False):
        walks = table[(table["protocol"] == protocol) & (table["condition"] == cond)]
        row: dict[str, object] = {
            "protocol": protocol, "condition": cond,
            "step_length_cm": float(walks["step_length_cm"].mean()),
            "walks": len(walks), "completed": int((walks["outcome"] == "completed").sum()),
        }  # fmt: skip
        for _, m in g.iterrows():
            key = "max_step_cm" if m["metric"] == "replicate_max_step_cm" else m["metric"]
            row |= {key: m["mean"], f"{key}_low": m["ci_low"], f"{key}_high": m["ci_high"]}
        row["paper_f_N"] = PAPER.get(str(cond), {}).get("f_N", math.nan)
        row["paper_max_step_cm"] = PAPER.get(str(cond), {}).get("max_step_cm", math.nan)
        rows.append(row)
    return pd.DataFrame(rows)


def phase_means(table: pd.DataFrame) -> pd.DataFrame:
    """Per protocol and condition, over the completed walks: the mean f, its mean parts by gait
    phase (:mod:`hsrwalk.sim.walk.phases`) [N] and the CPG's mean lag behind the gait [ms]."""
    cols = ["f_N", *(c for c in PHASE_COLUMNS if c in table.columns)]
    done = table[table["outcome"] == "completed"]
    out = done.groupby(["protocol", "condition"], sort=False)[cols].mean().reset_index()
    return out


def markdown_table(df: pd.DataFrame, floatfmt: str = ".3f") -> str:
    """A Markdown table of ``df`` (floats with ``floatfmt``, NaN as "-")."""
    cols = list(df.columns)
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    for _, row in df.iterrows():
        cells = []
        for c in cols:
            v = row[c]
            if isinstance(v, float):
                cells.append("-" if math.isnan(v) else format(v, floatfmt))
            else:
                cells.append(str(v))
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def run_rule(run_dir: Path) -> FindingsSpec:
    """The verdict rule of a run (its spec's ``findings``; the defaults without a resolved spec)."""
    spec = run_spec(run_dir)
    return spec.findings if spec is not None else FindingsSpec()


#: What the verdicts mean (the report's and the CLI's legend).
VERDICTS = (
    "Verdicts (margin m, `findings.margin`): `reproduced` when the interval lies beyond "
    "[1/(1+m), 1+m] on the paper's side of 1, `contradicted` beyond it on the other side, "
    "`small effect` when it excludes 1 but reaches into that band, `no material effect` when it "
    "lies inside the band, `inconclusive` when it contains 1; `no spread`: the replicates did not "
    "vary the outcome (an interval narrower than `findings.min_spread` of the ratio), no verdict."
)


def spread_note(verdicts: pd.Series, kind: str | None) -> str:
    """Which replicate kind would give the "no spread" findings an interval ("" if none)."""
    if not (verdicts == "no spread").any():
        return ""
    if kind == "model":
        return ("`no spread` here: the drawn robots do not vary these outcomes; more replicates or "
                "wider model ranges (`replicates.model`) would show whether anything does.")  # fmt: skip
    return (f"`no spread` here: the {kind or 'micro-perturbed'} replicates do not vary these "
            "outcomes (a walk that is not chaotic moves by about 1e-6 under 1 um perturbations); "
            "model replicates (`replicates.kind: model`) would give an interval.")  # fmt: skip


def run_seed(run_dir: Path) -> int:
    """The seed of a run's intervals (its replicates' seed; 0 without a resolved spec)."""
    spec = run_spec(run_dir)
    return spec.replicates.seed if spec is not None else 0


def run_spec(run_dir: Path) -> ExperimentSpec | None:
    """A run directory's resolved experiment spec, or None when it has none."""
    f = run_dir / "spec.resolved.yaml"
    return validate(ExperimentSpec, load_yaml(f)) if f.exists() else None


def model_sensitivity(run_dir: Path, table: pd.DataFrame) -> pd.DataFrame | None:
    """The first-order sensitivity of a model-replicate run (see
    :func:`~hsrwalk.experiment.findings.sensitivity`), or None for the other kinds."""
    spec = run_spec(run_dir)
    draws = run_dir / "replicates.csv"
    if spec is None or spec.replicates.kind != "model" or not draws.exists():
        return None
    return sensitivity(table, pd.read_csv(draws))


def rewrite_findings(
    run_dir: Path, table: pd.DataFrame | None = None
) -> tuple[pd.DataFrame, pd.DataFrame | None]:
    """Recompute a run's verdicts from its files, no walk: ``findings.csv`` (under the run's
    :class:`~hsrwalk.spec.experiment.FindingsSpec`), ``max_step_bounds.csv`` (when the results
    say what ended each search), for model replicates ``sensitivity.csv``, and with a
    ``robustness.csv`` its ``robustness_findings.csv``; returns the findings and the
    sensitivity."""
    table = load_results(run_dir) if table is None else table
    seed, rule = run_seed(run_dir), run_rule(run_dir)
    f = findings(table, seed, rule)
    atomic_write(run_dir / "findings.csv", lambda tmp: f.to_csv(tmp, index=False))
    bounds = max_step_bounds(table)
    if not bounds.empty:
        atomic_write(run_dir / "max_step_bounds.csv", lambda tmp: bounds.to_csv(tmp, index=False))
    sens = model_sensitivity(run_dir, table)
    if sens is not None:
        atomic_write(run_dir / "sensitivity.csv", lambda tmp: sens.to_csv(tmp, index=False))
    rewrite_robustness_findings(run_dir)
    return f, sens


def rewrite_robustness_findings(run_dir: Path) -> None:
    """Recompute ``robustness_findings.csv`` from ``robustness.csv`` (if any), no walk."""
    path = run_dir / "robustness.csv"
    if path.exists():
        found = robustness_findings(read_units(path), run_seed(run_dir), run_rule(run_dir))
        atomic_write(
            run_dir / "robustness_findings.csv", lambda tmp: found.to_csv(tmp, index=False)
        )


def make_report(run_dir: Path, history: Path | None = None) -> dict[str, object]:
    """Write ``report.md``, ``report.csv`` (means), ``findings.csv``, ``figures/*.png`` and, for
    model replicates, ``sensitivity.csv``; returns them and the results table."""
    table = load_results(run_dir)
    m = means(table, run_seed(run_dir))
    atomic_write(run_dir / "report.csv", lambda tmp: m.to_csv(tmp, index=False))
    f, sens = rewrite_findings(run_dir, table)
    figs = _figures(run_dir, table, history)
    text = _markdown(run_dir, table, m, f, figs, sens)
    robust = robustness_section(run_dir)
    if robust:
        figs += [robust[1]] if robust[1] is not None else []
        text += robust[0]
    atomic_write_text(run_dir / "report.md", text)
    return {"means": m, "findings": f, "figures": figs, "sensitivity": sens, "table": table}


def robustness_section(run_dir: Path) -> tuple[str, Path | None] | None:
    """The report's robustness section (markdown) and its survival figure, when the run has a
    ``robustness.csv``."""
    path = run_dir / "robustness.csv"
    if not path.exists():
        return None
    units, seed = read_units(path), run_seed(run_dir)
    curves = run_dir / "robustness_survival.csv"
    fig = None
    if curves.exists():  # a run before whole grids has none
        fig = figures.survival_figure(
            pd.read_csv(curves), units, run_dir / "figures" / "survival.png"
        )
    text = "\n".join(
        [
            "## Stability under disturbance",
            "",
            "Per test and condition, over the units (replicate and ground), the first failure "
            "(the smallest magnitude that fails), the largest survived with every smaller one "
            "surviving, the largest survived and the area under the survival curve; means with "
            "95 % intervals. Then the paired ratios between conditions (`precise` when the "
            "interval's half-width is within 10 % of the ratio, else the `reason`; `monotone`: "
            "the share of the pairs' units whose outcomes never survive above a failure).",
            "",
            markdown_table(robustness_summary(units, seed), ".4f"),
            "",
            markdown_table(robustness_findings(units, seed, run_rule(run_dir))),
            "",
            f"![{fig.stem}](figures/{fig.name})" if fig is not None else "",
            "",
        ]
    )
    return text, fig


def _kind(run_dir: Path) -> str | None:
    spec = run_spec(run_dir)
    return spec.replicates.kind if spec is not None else None


def _sensitivity_markdown(sens: pd.DataFrame | None) -> list[str]:
    """The report's section on which drawn factor each finding's spread comes from."""
    if sens is None:
        return []
    return [
        "## Which uncertainty matters",
        "",
        "Per finding, the standard deviation of the pairs' ratios over the model replicates and "
        "the share of its variance each drawn factor explains alone (R^2 of the ratio regressed "
        "on the factor: a first-order sensitivity; about 1 / (n - 1) by chance alone); "
        "`p <factor>` is its permutation test's p-value: a share with p >= 0.05 is exploratory.",
        "",
        markdown_table(sensitivity_wide(sens), ".3f"),
        "",
    ]


def _bounds_markdown(table: pd.DataFrame) -> list[str]:
    """The report's section on what ended each maximum-step search (none without the column)."""
    bounds = max_step_bounds(table)
    if bounds.empty:
        return []
    singular = bool((bounds["singularity"] == bounds["n"]).all())
    return [
        "## What ends the maximum step",
        "",
        "Per condition, how many replicates' maximum step was ended by the knee-stretch "
        "singularity, by a fall, or by the grid's end (capped). "
        + (
            "Every search ends at the singularity: the maximum step is a property of the "
            "planned motion's kinematics (the leg's reach at the pattern's COM height), not of "
            "balance."
            if singular
            else "Where a fall ends it, balance binds the step."
        ),
        "",
        markdown_table(bounds),
        "",
    ]


def _markdown(
    run_dir: Path,
    table: pd.DataFrame,
    m: pd.DataFrame,
    f: pd.DataFrame,
    figs: list[Path],
    sens: pd.DataFrame | None = None,
) -> str:
    n = table["replicate"].nunique()
    cols = ["protocol", "condition", "step_length_cm", "completed", "f_N", "f_N_low", "f_N_high",
            "paper_f_N", "zmp_var_x_cm2", "zmp_var_y_cm2", "max_step_cm", "paper_max_step_cm"]  # fmt: skip
    return "\n".join(
        [
            f"# hsrwalk report: {run_dir.name}",
            "",
            f"Means over {n} paired replicates per named perturbation "
            f"({table['perturbation'].nunique()}), with 95 % bootstrap intervals (_low, _high). "
            "f = sum over the seven walking steps (5 ms samples) of |F_l + F_r - m g| [N]; ZMP "
            "variance of the measured minus the planned ZMP [cm^2]; maximum step before the "
            "knee-stretch singularity or a fall [cm]. The paper's values are from the real HSR-IX.",
            "",
            markdown_table(m[[c for c in cols if c in m.columns]]),
            "",
            "## The paper's findings",
            "",
            "Paired ratios of means with 95 % bootstrap intervals. " + VERDICTS,
            "",
            markdown_table(f),
            "",
            spread_note(f["verdict"], _kind(run_dir)),
            "",
            *_bounds_markdown(table),
            "## f by gait phase",
            "",
            "Means over the completed walks: f's parts in the touchdown and lift-off windows, the "
            "rest of the single and double supports and the rest of the walk [N], which add up to "
            "f; the lag of o1's downward zero crossing behind each touchdown (mean, largest, drift "
            "per step) [ms].",
            "",
            markdown_table(phase_means(table), ".1f"),
            "",
            *_sensitivity_markdown(sens),
            "## Figures",
            "",
            *[f"![{p.stem}](figures/{p.name})" for p in figs],
            "",
        ]
    )


def _traces(run_dir: Path, rows: pd.DataFrame) -> dict[str, list[pd.DataFrame]]:
    """Per condition, the traces of the given result rows that have one."""
    out: dict[str, list[pd.DataFrame]] = {}
    for _, row in rows.iterrows():
        d = row.get("walk_dir")
        f = run_dir / str(d) / "trace.parquet"
        if isinstance(d, str) and d and f.exists():
            out.setdefault(str(row["condition"]), []).append(read_trace(f))
    return out


def _figures(run_dir: Path, table: pd.DataFrame, history: Path | None) -> list[Path]:
    out = run_dir / "figures"
    made: list[Path] = []
    spec = run_spec(run_dir)
    first = table["perturbation"].iloc[0]
    paper = table[(table["protocol"] == "paper") & (table["perturbation"] == first)]
    every = _traces(run_dir, paper)
    nominal = {c: trs[0] for c, trs in _traces(run_dir, paper[paper["replicate"] == 0]).items()}
    if nominal and spec is not None:
        robot = robot_spec(spec.robot)
        foot = (robot.legs.foot.length, robot.legs.foot.width)
        mg = robot.mass * spec.sim.gravity
        made.append(figures.zmp_figure(nominal, foot, out / "fig07_10_12_zmp.png"))
        made.append(figures.grf_figure(nominal, mg, out / "fig08_11_13_grf.png"))
        made.append(figures.grf_band_figure(every, out / "grf_band.png"))
    made.append(figures.f_box_figure(table, out / "f_box.png"))
    if set(PHASE_COLUMNS) <= set(table.columns):
        made.append(figures.f_phases_figure(table, out / "f_phases.png"))
    if "cpg" in nominal:
        made.append(figures.cpg_figure(nominal["cpg"], out / "fig09_cpg.png"))
    if "cpg-feedback" in nominal:
        made.append(figures.feedback_figure(nominal["cpg-feedback"], out / "fig14_feedback.png"))
    hist = history if history is not None else (run_dir / "history.parquet")
    if hist.exists():
        made.append(figures.convergence_figure(pd.read_parquet(hist), out / "tpep_convergence.png"))
    return made


__all__ = [
    "load_results", "main_factors", "make_report", "markdown_table", "means", "model_sensitivity",
    "phase_means", "run_seed", "run_spec", "sensitivity_wide",
]  # fmt: skip
