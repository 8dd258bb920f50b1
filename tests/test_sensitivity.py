"""hsrwalk sensitivity: spreads of f and the ZMP variances under micro-perturbations."""

from __future__ import annotations

import json
import math

import pytest

from hsrwalk.experiment.sensitivity import run_sensitivity, spread, summarise
from hsrwalk.spec.experiment import load_experiment
from hsrwalk.spec.replicate import ReplicateSpec

from .conftest import ROOT


def test_spread_is_mean_std_cv():
    """spread(): the mean, the sample standard deviation and their ratio; NaN and None ignored."""
    s = spread([1.0, 2.0, 3.0, math.nan, None])  # type: ignore[list-item]
    assert s == {"mean": 2.0, "std": 1.0, "cv": 0.5, "n": 3}
    assert math.isnan(spread([4.0])["cv"])


def test_summarise_counts_outcomes_and_scores_completed_walks():
    """Outcomes are counted; only completed walks enter the spreads."""
    walks = [
        {"outcome": "completed", "f_N": 10.0, "zmp_var_x_cm2": 1.0, "zmp_var_y_cm2": 1.0},
        {"outcome": "completed", "f_N": 14.0, "zmp_var_x_cm2": 3.0, "zmp_var_y_cm2": 1.0},
        {"outcome": "fall", "f_N": 1e5, "zmp_var_x_cm2": 99.0, "zmp_var_y_cm2": 99.0},
    ]
    s = summarise(walks)
    assert s["outcomes"] == {"completed": 2, "fall": 1}
    assert s["f_N"]["mean"] == 12.0 and s["zmp_var_y_cm2"]["cv"] == 0.0


def test_run_sensitivity_writes_the_figures(tmp_path):
    """A small run at one step writes sensitivity.json with every condition and the worst CV."""
    spec = load_experiment(
        ROOT / "experiments" / "paper.yaml",
        {"gait.n_steps": 2, "backend": "serial", "conditions": ["constant", "cpg"]},
    )
    r = run_sensitivity(spec, tmp_path, ReplicateSpec(n=3, kind="ladder"), step=0.03)
    on_disk = json.loads((tmp_path / "sensitivity.json").read_text())
    assert set(on_disk["conditions"]) == {"constant", "cpg"}
    assert on_disk["worst_cv_f"] == pytest.approx(r["worst_cv_f"])
    cvs = [c["f_N"]["cv"] for c in r["conditions"].values()]
    assert r["worst_cv_f"] == max(cvs) and all(
        c["outcomes"] == {"completed": 3} for c in r["conditions"].values()
    )
