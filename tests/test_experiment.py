"""run-experiment end to end on a reduced spec: protocols, cached resume, perturbations, calibration."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from hsrwalk.experiment.calibrate import scaled_robot
from hsrwalk.experiment.run import run_experiment, walk_spec
from hsrwalk.optim.evaluators import SerialEvaluator
from hsrwalk.spec.experiment import load_experiment

from .conftest import ROOT

REDUCED = {
    "gait.n_steps": 2,
    "max_step.low": 0.02,
    "max_step.high": 0.14,
    "max_step.resolution": 0.04,
    "record": False,
    "replicates": {"n": 2, "kind": "ladder"},
}


@pytest.fixture(scope="module")
def spec():
    return load_experiment(ROOT / "experiments" / "paper-table3.yaml", REDUCED)


@pytest.fixture(scope="module")
def done(spec, tmp_path_factory):
    out = tmp_path_factory.mktemp("exp")
    table = run_experiment(spec, out, evaluator=SerialEvaluator())
    return out, table


def test_results_table(done):
    """One row per condition, protocol and replicate with the required columns; the walks
    completed; summary.csv and findings.csv beside them."""
    out, table = done
    assert list(table["protocol"]) == ["paper"] * 6 + ["common"] * 6
    assert list(table["replicate"]) == [0, 1] * 6
    for col in (
        "condition",
        "step_length_cm",
        "f_N",
        "zmp_var_x_cm2",
        "zmp_var_y_cm2",
        "max_step_cm",
        "fell",
    ):
        assert col in table.columns
    assert (table["outcome"] == "completed").all()
    assert table.equals(pd.read_parquet(out / "results.parquet"))
    assert set(pd.read_csv(out / "results.csv")["condition"]) == {"constant", "cpg", "cpg-feedback"}
    summary = pd.read_csv(out / "summary.csv")
    assert list(summary.columns) == [
        "protocol",
        "condition",
        "metric",
        "n",
        "mean",
        "std",
        "ci_low",
        "ci_high",
    ]
    assert (summary[summary["metric"] == "f_N"]["n"] == 2).all()
    findings = pd.read_csv(out / "findings.csv")
    assert list(findings.columns) == ["finding", "protocol", "paper_ratio", "ratio", "ci_low",
                                      "ci_high", "verdict", "n"]  # fmt: skip
    assert set(findings["verdict"]) <= {
        "reproduced", "contradicted", "inconclusive", "small effect", "no material effect",
        "no spread",
    }  # fmt: skip


def test_replicates_are_paired_and_distinct(spec, done):
    """Replicate r is the same micro-perturbation in every condition (its robot differs from
    replicate 0's by r micrometres of torso COM), and replicates give different walks."""
    from hsrwalk.experiment.replicates import replicates
    from hsrwalk.spec.experiment import Perturbation

    reps = replicates(spec.replicates)
    for c in ("constant", "cpg"):
        w = walk_spec(spec, Perturbation(), c, 0.04, reps[1])
        assert w.robot.torso.com_y == spec.robot.torso.com_y + 1e-6 and w.replicate == 1
    _, t = done
    f = t[t["protocol"] == "paper"].groupby("condition")["f_N"]
    assert (f.nunique() == 2).all()


def test_protocols(done):
    """Paper: each at its maximum, feedback at the CPG's; common: all at the smallest maximum."""
    _, t = done
    paper = t[(t["protocol"] == "paper") & (t["replicate"] == 0)].set_index("condition")
    assert paper.loc["constant", "step_length_cm"] == paper.loc["constant", "max_step_cm"]
    assert paper.loc["cpg-feedback", "step_length_cm"] == paper.loc["cpg", "max_step_cm"]
    common = t[t["protocol"] == "common"]
    assert common["step_length_cm"].nunique() == 1
    assert common["step_length_cm"].iloc[0] == pytest.approx(paper["max_step_cm"].min())


def test_walk_directories(done):
    """Each final walk has its trace, metrics and resolved spec; the run has provenance."""
    out, t = done
    assert (out / "provenance.json").exists() and (out / "spec.resolved.yaml").exists()
    for d in t["walk_dir"]:
        assert (out / d / "trace.parquet").exists()
        assert (out / d / "metrics.json").exists()
    assert set(t["walk_dir"].str.rsplit("-", n=1).str[-1]) == {"r00", "r01"}


def test_resume_redoes_nothing(spec, done):
    """Running again into the same directory redoes no walk and gives the same table."""
    from hsrwalk.experiment import run as run_mod

    out, table = done
    calls = []
    original = run_mod.run_walks

    def counting(*args, **kwargs):
        calls.append(len(args[1]))
        return original(*args, **kwargs)

    run_mod.run_walks = counting
    try:
        again = run_experiment(spec, out, evaluator=SerialEvaluator())
    finally:
        run_mod.run_walks = original
    assert sum(calls) == 0
    assert again.equals(table)


def test_perturbation_changes_the_robot(spec):
    """A repeat's torso COM offset reaches the walk's robot; the nominal one is untouched."""
    from hsrwalk.spec.experiment import Perturbation

    w = walk_spec(spec, Perturbation(name="left", torso_com_y=0.003), "cpg", 0.04)
    assert w.robot.torso.com_y == 0.003
    assert walk_spec(spec, Perturbation(), "cpg", 0.04).robot.torso.com_y == spec.robot.torso.com_y
    assert w.gait.command.step_length == 0.04 and w.cpg is not None
    assert walk_spec(spec, Perturbation(), "constant", 0.04).cpg is None


def test_scaled_robot_keeps_height(spec):
    """Calibration scales thigh and shank; total height and mass stay the paper's."""
    r = scaled_robot(spec.robot, 1.02)
    assert r.legs.thigh_length == pytest.approx(spec.robot.legs.thigh_length * 1.02)
    assert r.height == spec.robot.height and r.mass == spec.robot.mass
    assert r.torso_height == pytest.approx(
        spec.robot.torso_height - 0.04 * spec.robot.legs.thigh_length
    )


def test_shipped_calibrated_robot_documents_itself():
    """The calibrated robot YAML says how it was made, and its legs are shorter than the default."""
    text = (ROOT / "data" / "robots" / "hsrix-calibrated.yaml").read_text()
    assert text.split("\n", 1)[1].startswith("# Calibrated by `hsrwalk calibrate --target-cm 5.5`")
    from hsrwalk.spec import load_robot

    cal, raw = (
        load_robot(ROOT / "data/robots/hsrix-calibrated.yaml"),
        load_robot(ROOT / "data/robots/hsrix.yaml"),
    )
    assert cal.legs.thigh_length < raw.legs.thigh_length
    assert np.isclose(cal.height, raw.height)


def test_model_replicates_in_mujoco_have_intervals(mujoco_model_run):
    """MuJoCo is not chaotic, so micro-perturbed replicates give point intervals; model replicates
    are different robots, and every f finding's interval has a non-zero width."""
    _, out, table = mujoco_model_run
    assert (table["outcome"] == "completed").all()
    from hsrwalk.experiment.findings import FINDINGS

    f = pd.read_csv(out / "findings.csv")
    f = f[f["finding"].isin([x.name for x in FINDINGS if x.metric == "f_N"])]  # the paper's
    assert len(f) == 6 and (f["ci_high"] - f["ci_low"] > 1e-3).all()
    assert (f["n"] == 4).all()


def test_model_run_writes_its_draws_and_sensitivity(mujoco_model_run):
    """replicates.csv holds every replicate's draws (replicate 0 nominal), as drawn from the spec;
    sensitivity.csv a share in [0, 1] or NaN per finding, protocol and drawn factor."""
    from hsrwalk.experiment.findings import FACTORS
    from hsrwalk.experiment.replicates import draws_table, replicates

    spec, out, _ = mujoco_model_run
    draws = pd.read_csv(out / "replicates.csv")
    expected = draws_table(replicates(spec.replicates), spec.robot)
    pd.testing.assert_frame_equal(draws, expected, check_exact=False, rtol=1e-12)
    assert draws.iloc[0]["pad_stiffness"] == 1.0 and draws.iloc[1]["pad_stiffness"] != 1.0
    sens = pd.read_csv(out / "sensitivity.csv")
    assert len(sens) == 15 * len(FACTORS)
    shares = sens["share"].dropna()
    assert len(shares) > 0 and ((shares >= 0) & (shares <= 1)).all()


def test_seeded_run_writes_its_offsets(done):
    """A micro-perturbed run writes replicates.csv too (its COM offsets), and no sensitivity."""
    out, _ = done
    draws = pd.read_csv(out / "replicates.csv")
    assert list(draws["replicate"]) == [0, 1]
    assert draws.iloc[1]["com_dy_m"] == pytest.approx(1e-6)
    assert not (out / "sensitivity.csv").exists()
