"""hsrwalk report: means with intervals, the paper's findings as verdicts, 80-column tables, and
refusal of non-run directories."""

from __future__ import annotations

import re

import pandas as pd
import pytest

from hsrwalk.errors import RunDirError
from hsrwalk.experiment.findings import findings, summary
from hsrwalk.paper import PAPER
from hsrwalk.report.report import load_results, make_report, means, phase_means
from hsrwalk.report.tables import findings_table, means_tables, phase_table, print_tables
from hsrwalk.spec.experiment import FindingsSpec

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
    interval): no spread, no verdict; without the spread floor and the margin its verdict
    follows from the ratio's side of 1."""
    assert set(findings(_table())["verdict"]) <= {"no spread", "inconclusive"}
    plain = FindingsSpec(margin=0.0, min_spread=0.0)
    f = findings(_table(), rule=plain).set_index(["finding", "protocol"])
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


def _cells(table) -> list[str]:
    """Every header line and cell of a rich table, as printed when nothing is cut or folded."""
    out = []
    for col in table.columns:
        out.extend(str(col.header).split("\n"))
        out.extend(str(c) for c in col._cells)
    return [c for c in out if c]


def _assert_whole_at_80(tables) -> str:
    """Print ``tables`` at 80 columns: no line longer, no ellipsis, and every header and cell
    whole on one line (not folded across lines)."""
    text = print_tables(tables, width=80)
    assert max(len(line) for line in text.splitlines()) <= 80
    assert "…" not in text
    for t in tables:
        for cell in _cells(t):
            assert any(cell in line for line in text.splitlines()), cell
    return text


def test_tables_cut_no_cell_at_80_columns():
    """At 80 columns every number of the means and findings tables is printed whole."""
    t = _table()
    m, f = means(t), findings(t)
    text = _assert_whole_at_80([*means_tables(m), findings_table(f)])
    for v in (*m["f_N"], *m["paper_f_N"], *f["ratio"]):
        assert re.search(rf"(^|\s){v:.1f}" if v > 100 else rf"{v:.3f}", text)
    for v in f["verdict"]:
        assert v in text


def test_report_command_cuts_nothing_at_80_columns(tmp_path):
    """`hsrwalk report RUN` in an 80-column terminal prints no cut cell and no line over 80."""
    from typer.testing import CliRunner

    from hsrwalk.cli import app

    _table().to_csv(tmp_path / "results.csv", index=False)
    result = CliRunner().invoke(app, ["report", str(tmp_path)], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    tables = result.output.split("\nwrote ")[0]  # the file names after the tables are paths
    assert "…" not in tables
    assert max(len(line) for line in tables.splitlines()) <= 80
    assert "protocol" in tables
    for verdict in findings(_table())["verdict"]:
        assert verdict in tables


def test_command_tables_cut_nothing_at_80_columns():
    """The robot, cpg, simulate, sensitivity and sweep tables print whole at 80 columns."""
    import numpy as np

    from hsrwalk.cpg.analysis import analyze
    from hsrwalk.cpg.matsuoka import run_open_loop
    from hsrwalk.experiment.sensitivity import summarise
    from hsrwalk.report.tables import (
        cpg_table,
        metrics_table,
        robot_table,
        sensitivity_table,
        sweep_table,
    )
    from hsrwalk.robot.model import RobotModel
    from hsrwalk.sim.engines.stand import StandReport
    from hsrwalk.spec import load_robot, load_yaml, validate
    from hsrwalk.spec.cpg import CpgParams

    from .conftest import ROBOT_YAML, ROOT

    spec = load_robot(ROBOT_YAML)
    stood = StandReport(3.0, 1.0, 0.123, True, 1.2e-4, None, np.zeros(1), np.zeros((1, 2)))
    params = validate(CpgParams, load_yaml(ROOT / "data" / "cpg" / "paper-table3.yaml"))
    cpg = analyze(run_open_loop(params, 8.4), 0.8, 0.4)
    metrics = {"condition": "cpg-feedback", "step_length_cm": 5.6, "outcome": "completed",
               "n_steps": 7, "f_N": 13513.123, "zmp_var_x_cm2": 0.3456, "zmp_var_y_cm2": 0.1234,
               "fell": False, "singularity": False}  # fmt: skip
    walks = [{"outcome": "completed", "f_N": 1000.0 + k, "zmp_var_x_cm2": 0.3 + k / 100,
              "zmp_var_y_cm2": 0.1} for k in range(8)]  # fmt: skip
    sens = {"conditions": {c: {"step_length_cm": 5.5, **summarise(walks)} for c in F}}
    means_of = {"f_N": 15341.43, "zmp_var_x_cm2": 0.3456, "zmp_var_y_cm2": 0.1234}
    rows = [{"point": p, "case": case, "sim.fsr.noise": noise, "condition": c,
             "step_length_cm": 5.5, "metric": metric, "walks": 4, "n": 4, "mean": mean,
             "std": mean / 100, "cv": 0.0123, "ci_low": 0.98 * mean, "ci_high": 1.02 * mean,
             "s_per_walk": 3.2}
            for p, (case, noise) in enumerate([("compliant", 0.0), ("rigid", 4.3228)])
            for c in F for metric, mean in means_of.items()]  # fmt: skip
    _assert_whole_at_80(
        [
            robot_table(spec.name, RobotModel(spec), spec.nominal.com_height, stood),
            cpg_table(cpg, 8.4, 0.8, 0.4),
            metrics_table(metrics),
            sensitivity_table(sens),
            sweep_table(pd.DataFrame(rows)),
        ]
    )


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


def test_f_by_phase_rows_and_figure(tmp_path):
    """f's parts by gait phase: their means per condition add up to the mean f, the table prints
    whole at 80 columns, and the report draws the stacked bars."""
    t = _table()
    share = {"touchdown": 0.2, "liftoff": 0.25, "single": 0.35, "double": 0.2, "other": 0.0}
    for part, w in share.items():
        t[f"f_{part}_N"] = t["f_N"] * w
    t["cpg_lag_mean_ms"], t["cpg_lag_max_ms"], t["cpg_lag_drift_ms"] = -3.5, 22.1, 7.6
    pm = phase_means(t)
    parts = pm[[f"f_{p}_N" for p in share]].sum(axis=1)
    assert parts.to_numpy() == pytest.approx(pm["f_N"].to_numpy(), rel=1e-12)
    text = _assert_whole_at_80([phase_table(pm)])
    assert f"{pm['f_N'].iloc[0]:.0f}" in text and "-3.5" in text
    t.to_csv(tmp_path / "results.csv", index=False)
    make_report(tmp_path)
    assert (tmp_path / "figures" / "f_phases.png").exists()
    assert "## f by gait phase" in (tmp_path / "report.md").read_text()


def test_report_of_a_model_run_says_which_uncertainty_matters(mujoco_model_run):
    """On a model-replicate run, report writes sensitivity.csv and a section naming, per finding,
    the ratio's spread and every factor's share; the command prints it whole at 80 columns."""
    from typer.testing import CliRunner

    from hsrwalk.cli import app

    _, out, _ = mujoco_model_run
    made = make_report(out)
    assert made["sensitivity"] is not None and (out / "sensitivity.csv").exists()
    md = (out / "report.md").read_text()
    assert "## Which uncertainty matters" in md and "| pad k | pad c | servo Kp |" in md
    result = CliRunner().invoke(app, ["report", str(out)], env={"COLUMNS": "80"})
    assert result.exit_code == 0, result.output
    tables = result.output.split("\nwrote ")[0]
    assert "which uncertainty matters" in tables and "sd " in tables
    assert max(len(line) for line in tables.splitlines()) <= 80 and "…" not in tables
