"""hsrwalk report: means with intervals, the paper's findings as verdicts, 80-column tables, and
refusal of non-run directories."""

from __future__ import annotations

import re

import pandas as pd
import pytest

from hsrwalk.errors import RunDirError
from hsrwalk.experiment.findings import findings, summary
from hsrwalk.paper import PAPER
from hsrwalk.report.report import load_results, make_report, means
from hsrwalk.report.tables import findings_table, means_tables, print_tables

#: f per condition, and how each replicate scales it (the same in every condition: paired).
F = {"constant": 1000.0, "cpg": 1300.0, "cpg-feedback": 900.0}
SCALE = [1.0, 1.1, 0.95, 1.05, 0.9, 1.02]


def _table() -> pd.DataFrame:
    rows = []
    for r, scale in enumerate(SCALE):
        for cond, f in F.items():
            ms = 5.5 if cond == "constant" else 6.5
            for protocol in ("paper", "common"):
                rows.append({"perturbation": "nominal", "replicate": r, "seed": 0,
                             "condition": cond, "protocol": protocol, "step_length_cm": ms,
                             "f_N": f * scale, "zmp_var_x_cm2": 1.0 + 0.01 * r,
                             "zmp_var_y_cm2": 2.0, "max_step_cm": ms, "replicate_max_step_cm": ms,
                             "max_step_capped": False, "fell": False, "outcome": "completed",
                             "n_steps": 7, "walk_dir": ""})  # fmt: skip
    return pd.DataFrame(rows)


def test_summary_means_and_intervals():
    """summary.csv: n, mean, sample std and an interval around the mean, per metric."""
    s = summary(_table()).set_index(["protocol", "condition", "metric"])
    row = s.loc[("paper", "cpg", "f_N")]
    assert row["n"] == len(SCALE)
    assert row["mean"] == pytest.approx(1300.0 * sum(SCALE) / len(SCALE))
    assert row["std"] == pytest.approx(pd.Series([1300.0 * k for k in SCALE]).std())
    assert row["ci_low"] < row["mean"] < row["ci_high"]


def test_findings_exact_for_proportional_pairs():
    """Every replicate scales all conditions alike, so each paired ratio is exact (a point
    interval) and its verdict follows from the ratio's side of 1."""
    f = findings(_table()).set_index(["finding", "protocol"])
    row = f.loc[("f cpg/constant > 1", "paper")]
    assert row["ratio"] == pytest.approx(1.3)
    assert row["ci_low"] == pytest.approx(1.3) and row["ci_high"] == pytest.approx(1.3)
    assert row["verdict"] == "reproduced"
    assert row["paper_ratio"] == pytest.approx(PAPER["cpg"]["f_N"] / PAPER["constant"]["f_N"])
    assert f.loc[("f cpg-feedback/cpg < 1", "common"), "verdict"] == "reproduced"
    assert f.loc[("f cpg-feedback/constant < 1", "paper"), "verdict"] == "reproduced"
    assert f.loc[("ZMP var y cpg/constant > 1", "paper"), "verdict"] == "inconclusive"
    assert f.loc[("max step cpg/constant > 1", "search"), "ratio"] == pytest.approx(6.5 / 5.5)


def test_failed_walks_leave_the_pairs():
    """A fall is not scored: its pair drops out of the finding's n."""
    t = _table()
    t.loc[(t["replicate"] == 2) & (t["condition"] == "cpg"), "outcome"] = "fall"
    f = findings(t).set_index(["finding", "protocol"])
    assert f.loc[("f cpg/constant > 1", "paper"), "n"] == len(SCALE) - 1
    assert f.loc[("f cpg-feedback/constant < 1", "paper"), "n"] == len(SCALE)


def test_report_files(tmp_path):
    """report.md, report.csv and findings.csv are written; the Markdown has the paper's numbers."""
    _table().to_csv(tmp_path / "results.csv", index=False)
    make_report(tmp_path)
    md = (tmp_path / "report.md").read_text()
    assert "15341.430" in md and "| paper | cpg-feedback |" in md and "reproduced" in md
    assert pd.read_csv(tmp_path / "report.csv").shape[0] == 6
    assert pd.read_csv(tmp_path / "findings.csv").shape[0] == 15
    assert (tmp_path / "figures" / "f_box.png").exists()


def test_tables_cut_no_cell_at_80_columns():
    """At 80 columns every number of the means and findings tables is printed whole."""
    t = _table()
    m, f = means(t), findings(t)
    text = print_tables([*means_tables(m), findings_table(f)], width=80)
    assert max(len(line) for line in text.splitlines()) <= 80
    assert "…" not in text
    for v in (*m["f_N"], *m["paper_f_N"], *f["ratio"]):
        assert re.search(rf"(^|\s){v:.1f}" if v > 100 else rf"{v:.3f}", text)
    for v in f["verdict"]:
        assert v in text


def test_not_a_run_directory(tmp_path):
    """A directory without results, a missing path and a corrupt results file are refused by name."""
    with pytest.raises(RunDirError, match=r"not an experiment run directory \(no results.csv\)$"):
        load_results(tmp_path)
    with pytest.raises(RunDirError, match=r"nope: not a directory$"):
        load_results(tmp_path / "nope")
    (tmp_path / "results.csv").write_text("a,b\n1,2\n")
    with pytest.raises(
        RunDirError, match=r"corrupt results file \(missing columns: perturbation, replicate"
    ):
        load_results(tmp_path)
