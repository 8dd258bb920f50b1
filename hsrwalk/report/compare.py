"""Two experiment runs side by side (``hsrwalk report RUN_A RUN_B``), e.g. one per engine.

Each run's means and findings are computed from its own results with its own seed, exactly as
``hsrwalk report`` does for one run; the comparison adds nothing but the alignment: per protocol and
condition both runs' means with their 95 % intervals, and per finding both verdicts and whether they
agree. A run is labelled by its engine (``sim.engine`` of its resolved spec) when the two engines
differ, else by its directory name.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from hsrwalk.experiment.findings import findings
from hsrwalk.io import atomic_write, atomic_write_text
from hsrwalk.report.report import load_results, markdown_table, means, run_seed, run_spec

#: The means compared, with the columns that hold their intervals.
METRICS = ("f_N", "zmp_var_x_cm2", "zmp_var_y_cm2", "max_step_cm")


def run_labels(run_a: Path, run_b: Path) -> tuple[str, str]:
    """The two runs' labels: their engines when those differ, else their directory names."""
    specs = (run_spec(run_a), run_spec(run_b))
    engines = [s.sim.engine if s is not None else "" for s in specs]
    if engines[0] and engines[1] and engines[0] != engines[1]:
        return engines[0], engines[1]
    return run_a.name, run_b.name


def compare_means(m_a: pd.DataFrame, m_b: pd.DataFrame, labels: tuple[str, str]) -> pd.DataFrame:
    """Per protocol and condition, each metric's mean and interval in both runs (long format:
    one row per protocol, condition, metric)."""
    rows = []
    for m, label in zip((m_a, m_b), labels, strict=True):
        for _, r in m.iterrows():
            for key in METRICS:
                if key in m.columns:
                    rows.append({"protocol": r["protocol"], "condition": r["condition"],
                                 "metric": key, "run": label, "mean": r[key],
                                 "ci_low": r[f"{key}_low"], "ci_high": r[f"{key}_high"]})  # fmt: skip
    long = pd.DataFrame(rows)
    wide = long.pivot_table(
        index=["protocol", "condition", "metric"], columns="run",
        values=["mean", "ci_low", "ci_high"], sort=False,
    )  # fmt: skip
    wide.columns = [f"{stat}_{run}" for stat, run in wide.columns]
    return wide.reset_index()


def compare_findings(f_a: pd.DataFrame, f_b: pd.DataFrame, labels: tuple[str, str]) -> pd.DataFrame:
    """Per finding and protocol: the paper's ratio, both runs' ratios, intervals and verdicts, and
    ``agree`` (the same verdict in both)."""
    keys = ["finding", "protocol", "paper_ratio"]
    cols = ["ratio", "ci_low", "ci_high", "verdict", "n"]
    a = f_a[keys + cols].rename(columns={c: f"{c}_{labels[0]}" for c in cols})
    b = f_b[keys[:2] + cols].rename(columns={c: f"{c}_{labels[1]}" for c in cols})
    out = a.merge(b, on=keys[:2], how="left", sort=False)
    out["agree"] = out[f"verdict_{labels[0]}"] == out[f"verdict_{labels[1]}"]
    return out


def make_comparison(run_a: Path, run_b: Path) -> dict[str, object]:
    """Compare two experiment runs; writes ``compare-<B>.csv`` (findings), ``compare-<B>-means.csv``
    and ``compare-<B>.md`` into ``run_a``.

    Raises:
        RunDirError: Either is not an experiment run directory.
    """
    t_a, t_b = load_results(run_a), load_results(run_b)
    labels = run_labels(run_a, run_b)
    m = compare_means(means(t_a, run_seed(run_a)), means(t_b, run_seed(run_b)), labels)
    f = compare_findings(findings(t_a, run_seed(run_a)), findings(t_b, run_seed(run_b)), labels)
    stem = f"compare-{run_b.name}"
    atomic_write(run_a / f"{stem}.csv", lambda tmp: f.to_csv(tmp, index=False))
    atomic_write(run_a / f"{stem}-means.csv", lambda tmp: m.to_csv(tmp, index=False))
    text = "\n".join(
        [
            f"# {run_a.name} ({labels[0]}) against {run_b.name} ({labels[1]})",
            "",
            "## Findings (paired ratios of means, 95 % bootstrap intervals)",
            "",
            markdown_table(f),
            "",
            "## Means",
            "",
            markdown_table(m),
            "",
        ]
    )
    atomic_write_text(run_a / f"{stem}.md", text)
    return {"labels": labels, "means": m, "findings": f, "path": run_a / f"{stem}.md"}


__all__ = ["compare_findings", "compare_means", "make_comparison", "run_labels"]
