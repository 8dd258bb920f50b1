"""hsrwalk report: the paper's numbers beside ours, ratios, and refusal of non-run directories."""

from __future__ import annotations

import pandas as pd
import pytest

from hsrwalk.errors import RunDirError
from hsrwalk.report.report import load_results, make_report, ratios, summary
from hsrwalk.report.tables import PAPER


def _table() -> pd.DataFrame:
    rows = []
    for pert, scale in (("a", 1.0), ("b", 1.1)):
        for cond, f, ms in (
            ("constant", 1000.0, 5.5),
            ("cpg", 1300.0, 6.5),
            ("cpg-feedback", 900.0, 6.5),
        ):
            for protocol in ("paper", "common"):
                rows.append({"perturbation": pert, "seed": 0, "condition": cond, "protocol": protocol,
                             "step_length_cm": ms, "f_N": f * scale, "zmp_var_x_cm2": 1.0, "zmp_var_y_cm2": 2.0,
                             "max_step_cm": ms, "max_step_capped": False, "fell": False, "outcome": "completed",
                             "n_steps": 7, "walk_dir": ""})  # fmt: skip
    return pd.DataFrame(rows)


def test_summary_mean_spread_and_paper_values():
    """Means and sample spreads over repeats, with the paper's f and maximum step beside them."""
    s = summary(_table()).set_index(["protocol", "condition"])
    row = s.loc[("paper", "cpg")]
    assert row["f_N"] == pytest.approx(1365.0)
    assert row["f_N_sd"] == pytest.approx(pd.Series([1300.0, 1430.0]).std())
    assert row["paper_f_N"] == PAPER["cpg"]["f_N"] == 20199.36
    assert row["paper_max_step_cm"] == 6.5


def test_ratios_against_paper():
    """Ratios between conditions: ours from the table, the paper's from its Table of results."""
    r = ratios(summary(_table())).set_index(["protocol", "ratio"])
    assert r.loc[("paper", "f cpg / constant"), "ours"] == pytest.approx(1.3)
    assert r.loc[("paper", "f cpg / constant"), "paper"] == pytest.approx(20199.36 / 15341.43)
    assert r.loc[("paper", "max step cpg / constant"), "ours"] == pytest.approx(6.5 / 5.5)


def test_report_files(tmp_path):
    """report.md, report.csv and ratios.csv are written; the Markdown has the paper's numbers."""
    _table().to_csv(tmp_path / "results.csv", index=False)
    make_report(tmp_path)
    md = (tmp_path / "report.md").read_text()
    assert "15341.430" in md and "| paper | cpg-feedback |" in md
    assert pd.read_csv(tmp_path / "report.csv").shape[0] == 6


def test_not_a_run_directory(tmp_path):
    """A directory without results, a missing path and a corrupt results file are refused by name."""
    with pytest.raises(RunDirError, match=r"not an experiment run directory \(no results.csv\)$"):
        load_results(tmp_path)
    with pytest.raises(RunDirError, match=r"nope: not a directory$"):
        load_results(tmp_path / "nope")
    (tmp_path / "results.csv").write_text("a,b\n1,2\n")
    with pytest.raises(
        RunDirError, match=r"corrupt results file \(missing columns: condition, protocol"
    ):
        load_results(tmp_path)
