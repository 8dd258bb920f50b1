"""End to end through the CLI: optimize -> run-experiment (with the optimised CPG) -> report."""

from __future__ import annotations

import json
import re

import pandas as pd
import yaml
from typer.testing import CliRunner

from hsrwalk.cli import app
from hsrwalk.spec import load_yaml, validate
from hsrwalk.spec.cpg import CpgParams

from .conftest import ROOT

runner = CliRunner()
ROBOT = str(ROOT / "data" / "robots" / "hsrix-calibrated.yaml")
TABLE3 = str(ROOT / "data" / "cpg" / "paper-table3.yaml")


def test_pipeline(tmp_path):
    """A reduced optimisation gives a CPG file that run-experiment takes; report tables its results."""
    opt = yaml.safe_load((ROOT / "experiments" / "optimize-quick.yaml").read_text())
    opt.update(robot=ROBOT, cpg=TABLE3, backend="serial")
    opt["gait"]["n_steps"] = 2
    opt["tpep"].update(max_evals=8, population=4, phase2_population=2, tournament=2)
    opt.update(replicates=2, validation_replicates=2)
    (tmp_path / "opt.yaml").write_text(yaml.safe_dump(opt))
    r = runner.invoke(app, ["optimize", str(tmp_path / "opt.yaml"), "--out", str(tmp_path / "opt")])
    assert r.exit_code == 0, r.output
    result = json.loads((tmp_path / "opt" / "result.json").read_text())
    assert result["n_evals"] == 8 and len(result["constraints"]) == 12
    v = result["validation"]  # the optimum of 8 candidates may fall; Table 3 walks
    assert v["replicates"] == 2 and len(v["optimum"]["walks"]) == 2 and v["base"]["n"] == 2
    assert v["base"]["ci_low"] <= v["base"]["f_N"] <= v["base"]["ci_high"]
    assert v["optimum"]["n"] == sum(f is not None for f in v["optimum"]["walks"])  # null: fell
    history = pd.read_parquet(tmp_path / "opt" / "history.parquet")
    assert list(history["n_evals"]) == [4, 8]
    params = validate(CpgParams, load_yaml(tmp_path / "opt" / "cpg.optimized.yaml"))
    assert params.c == result["x"]["c"] and params.k_foot == result["x"]["k_foot"]
    assert (tmp_path / "opt" / "best" / "run.rrd").exists()

    exp = yaml.safe_load((ROOT / "experiments" / "paper.yaml").read_text())
    exp.update(robot=ROBOT, cpg=str(tmp_path / "opt" / "cpg.optimized.yaml"), backend="serial")
    exp["gait"]["n_steps"] = 2
    exp["max_step"] = {"low": 0.02, "high": 0.1, "resolution": 0.04, "method": "stepped"}
    exp["replicates"] = 2
    (tmp_path / "exp.yaml").write_text(yaml.safe_dump(exp))
    r = runner.invoke(
        app, ["run-experiment", str(tmp_path / "exp.yaml"), "--out", str(tmp_path / "exp")]
    )
    assert r.exit_code == 0, r.output
    # not a terminal: plain progress lines with counts on stderr, and the last one
    lines = r.stderr.splitlines()
    assert re.fullmatch(
        r"run-experiment: max-step search, round 1 \(\d+ walks\): walks 0/\d+, 0:00:0\d elapsed",
        lines[0],
    ), lines
    assert re.fullmatch(r"run-experiment: done, \d+ walks in \d:\d\d:\d\d", lines[-1]), lines
    table = pd.read_csv(tmp_path / "exp" / "results.csv")
    assert len(table) == 12  # 3 conditions x 2 protocols x 2 replicates
    for _, row in table[table["outcome"] == "completed"].iterrows():  # f by gait phase sums to f
        parts = [row[f"f_{p}_N"] for p in ("touchdown", "liftoff", "single", "double", "other")]
        total = 0.0
        for v in parts:
            total += v
        assert total == row["f_N"]
    resolved = load_yaml(tmp_path / "exp" / "spec.resolved.yaml")
    assert resolved["cpg"]["c"] == params.c  # the optimised parameters were used

    r = runner.invoke(
        app,
        ["report", str(tmp_path / "exp"), "--history", str(tmp_path / "opt" / "history.parquet")],
    )
    assert r.exit_code == 0, r.output
    md = (tmp_path / "exp" / "report.md").read_text()
    paper_const = table[(table.protocol == "paper") & (table.condition == "constant")]
    assert f"{paper_const['f_N'].mean():.3f}" in md
    figs = {p.name for p in (tmp_path / "exp" / "figures").iterdir()}
    walked = set(table[(table.protocol == "paper") & table.walk_dir.notna()].condition)
    assert "constant" in walked  # the constant-height walk does not depend on the optimisation
    expected = {"tpep_convergence.png", "fig07_10_12_zmp.png", "fig08_11_13_grf.png",
                "grf_band.png", "f_box.png", "f_phases.png"}  # fmt: skip
    if "cpg" in walked:
        expected.add("fig09_cpg.png")
    if "cpg-feedback" in walked:
        expected.add("fig14_feedback.png")
    assert figs == expected

    r = runner.invoke(app, ["view", str(tmp_path / "exp"), "--condition", "constant", "--dry-run"])
    assert r.exit_code == 0 and r.output.count(".rrd") >= 1 and "constant-S" in r.output


def test_bad_pipeline_inputs(tmp_path):
    """Unknown condition, a non-run directory, and a CPG file with missing fields: one line, exit 2."""
    exp = yaml.safe_load((ROOT / "experiments" / "paper.yaml").read_text())
    exp.update(robot=ROBOT, cpg=TABLE3, conditions=["constant", "jump"])
    (tmp_path / "e.yaml").write_text(yaml.safe_dump(exp))
    r = runner.invoke(
        app, ["run-experiment", str(tmp_path / "e.yaml"), "--out", str(tmp_path / "x")]
    )
    assert r.exit_code == 2
    assert (
        r.output.strip()
        == "error: conditions.1: unknown condition 'jump' (vertical motions: constant,"
        " constant-mean, constant-low, cpg-foot, cpg-com, cpg, cpg-feedback; balance laws:"
        " open-loop, dcm, as e.g. 'cpg+dcm'), got 'jump'"
    )
    assert not (tmp_path / "x").exists()
    r = runner.invoke(app, ["report", str(tmp_path)])
    assert r.exit_code == 2
    assert (
        r.output.strip() == f"error: {tmp_path}: not an experiment run directory (no results.csv)"
    )
    (tmp_path / "cpg.yaml").write_text("c: 2.9\ntau: 0.3\n")
    exp.update(conditions=["cpg"], cpg=str(tmp_path / "cpg.yaml"))
    (tmp_path / "e2.yaml").write_text(yaml.safe_dump(exp))
    r = runner.invoke(
        app, ["run-experiment", str(tmp_path / "e2.yaml"), "--out", str(tmp_path / "y")]
    )
    assert r.exit_code == 2
    assert r.output.strip() == "error: cpg.tau_prime: required key is missing (and 3 more errors)"
