"""The robustness protocol: a test's magnitude disturbs the walk as stated, the replicated search
flags a replicate whose outcomes are not monotone, the findings are paired ratios of the largest
survived magnitudes with the reason when they are imprecise, and a small run writes one row per
condition, test and replicate on the test's grid."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from hsrwalk.experiment.max_step import GridSearch, ReplicatedSearch
from hsrwalk.experiment.robustness import (
    PRECISION,
    ROBUSTNESS_COLUMNS,
    robustness_findings,
    robustness_summary,
)
from hsrwalk.spec.disturbance import DisturbanceSpec, RoughTerrain, StepTerrain
from hsrwalk.spec.robustness import RobustnessTest

from .conftest import ROOT


def _test(**more: object) -> RobustnessTest:
    return RobustnessTest.model_validate({"name": "t", "low": 0, "high": 1, "resolution": 0.1,
                                          **more})  # fmt: skip


def test_magnitudes_disturb_as_stated():
    """A push test adds a push of the magnitude as impulse; a rough (step) test replaces the
    terrain by one of that amplitude (height)."""
    base = DisturbanceSpec()
    d = _test(kind="push", direction=(1, 0, 0), step=2).disturbance(base, 0.7)
    (p,) = d.pushes
    assert (p.impulse, p.direction, p.step, p.duration) == (0.7, (1.0, 0.0, 0.0), 2, 0.1)
    t = _test(kind="rough", high=0.02, resolution=0.001).disturbance(d, 0.004).terrain
    assert isinstance(t, RoughTerrain) and t.amplitude == 0.004
    t = _test(kind="step", high=0.02, resolution=0.001, distance=0.3).disturbance(base, 0.01)
    assert isinstance(t.terrain, StepTerrain) and (t.terrain.height, t.terrain.distance) == (
        0.01,
        0.3,
    )


def _search(limits: list[float], odd: dict[int, set[int]] | None = None) -> ReplicatedSearch:
    """A search where replicate r survives magnitudes <= limits[r] (grid 0..1 by 0.1), except the
    grid indices ``odd[r]`` whose outcome is flipped."""
    s = ReplicatedSearch(GridSearch(0.0, 1.0, 0.1), len(limits), 1.0)
    while (asks := s.propose()) is not None:
        for v, r in asks:
            k = round(v / 0.1)
            ok = v <= limits[r] + 1e-9
            s.tell(v, r, not ok if k in (odd or {}).get(r, set()) else ok)
    return s


def test_monotone_search_finds_each_replicates_limit():
    """With monotone outcomes each replicate's maximum is its limit on the grid, none flagged."""
    s = _search([0.5, 0.3, 0.7])
    assert s.per_replicate() == pytest.approx([0.5, 0.3, 0.7])
    assert s.non_monotone() == []


def test_non_monotone_replicate_is_flagged():
    """A replicate that fails a magnitude below one it survives is flagged, the others not."""
    s = _search([0.5, 0.6, 0.5], odd={1: {2}})
    s.tell(0.2, 1, False)  # (in case the window had not walked it)
    assert s.non_monotone() == [1]


def _table(values: dict[str, list[float]], capped: bool = False) -> pd.DataFrame:
    rows = [
        {"perturbation": "nominal", "condition": c, "test": "lateral-push", "kind": "push",
         "unit": "N*s", "replicate": r, "max_survived": v, "pooled_max_survived": min(vs),
         "capped": capped, "monotone": True}
        for c, vs in values.items()
        for r, v in enumerate(vs)
    ]  # fmt: skip
    return pd.DataFrame(rows, columns=list(ROBUSTNESS_COLUMNS))


def test_findings_are_paired_ratios_with_reasons():
    """The ratio is the ratio of the paired means; a tight interval above 1 and beyond the margin
    is reproduced and precise; a point interval (every pair the same ratio) has no spread; a wide
    one says why; a zero denominator has no ratio."""
    base = [1.0, 1.1, 0.9, 1.0, 1.05, 0.95, 1.0, 1.02]
    spread = [1.2 * v * (1.0 + 0.01 * (-1) ** i) for i, v in enumerate(base)]
    table = _table({"constant": [0.0] * 8, "cpg": base, "cpg-feedback": spread})
    f = robustness_findings(table).set_index("finding")
    fb = f.loc["max lateral-push cpg-feedback/cpg > 1"]
    assert fb["ratio"] == pytest.approx(1.2, rel=0.01)
    assert 1.02 < fb["ci_low"] < fb["ratio"] and fb["verdict"] == "reproduced"
    point = _table({"cpg": base, "cpg-feedback": [1.2 * v for v in base]})
    exact = (
        robustness_findings(point).set_index("finding").loc["max lateral-push cpg-feedback/cpg > 1"]
    )
    assert exact["ci_low"] == pytest.approx(1.2) and exact["verdict"] == "no spread"
    assert bool(fb["precise"]) and fb["reason"] == "" and fb["n"] == 8
    assert fb["monotone"] == 1.0
    cc = f.loc["max lateral-push cpg/constant > 1"]
    assert math.isnan(cc["ratio"]) and cc["verdict"] == "no data"
    assert cc["reason"] == "the ratio is 0 or undefined"
    noisy = _table({"cpg": [1, 3, 1, 3], "cpg-feedback": [3, 1, 3, 1]}, capped=True)
    g = robustness_findings(noisy).set_index("finding").loc["max lateral-push cpg-feedback/cpg > 1"]
    assert g["half_width"] > PRECISION and not bool(g["precise"])
    assert g["reason"] == "a replicate survives the largest magnitude searched (raise high)"
    s = robustness_summary(table).set_index("condition")
    assert s.loc["cpg", "mean"] == pytest.approx(sum(base) / 8) and s.loc["cpg", "n"] == 8


def test_small_run_writes_a_row_per_condition_test_and_replicate(tmp_path):
    """Two steps, two replicates, a coarse lateral-push grid and a rough-ground grid in MuJoCo:
    robustness.csv has a row per condition, test and replicate, every value on its grid, and
    the findings file a row per test and comparison."""
    from hsrwalk.experiment.run import run_experiment
    from hsrwalk.optim.evaluators import SerialEvaluator
    from hsrwalk.spec.experiment import load_experiment

    tests = [
        {"name": "lateral-push", "kind": "push", "step": 1, "low": 0.0, "high": 2.0,
         "resolution": 0.25},
        {"name": "rough", "kind": "rough", "low": 0.0, "high": 0.02, "resolution": 0.005},
    ]  # fmt: skip
    spec = load_experiment(
        ROOT / "experiments" / "paper-robustness.yaml",
        {"gait.n_steps": 2, "max_step.low": 0.02, "max_step.high": 0.06,
         "max_step.resolution": 0.02, "replicates": 2, "robustness.tests": tests},
    )  # fmt: skip
    run_experiment(spec, tmp_path, evaluator=SerialEvaluator())
    table = pd.read_csv(tmp_path / "robustness.csv")
    assert len(table) == 3 * 2 * 2
    assert set(table["test"]) == {"lateral-push", "rough"}
    for t in tests:
        values = table.loc[table["test"] == t["name"], "max_survived"].dropna()
        steps = values / t["resolution"]
        assert (steps - steps.round()).abs().max() < 1e-6
        assert values.between(t["low"], t["high"]).all()
    assert len(pd.read_csv(tmp_path / "robustness_findings.csv")) == 2 * 2


def test_survival_curves_and_tables(tmp_path):
    """The survival curve falls by 1/n at each replicate's largest survived magnitude (a replicate
    that survived nothing never counts); the figure is written; the tables fit 80 columns."""
    from hsrwalk.report.figures import survival_curves, survival_figure
    from hsrwalk.report.tables import print_tables, robustness_tables

    table = _table({"cpg": [0.5, 0.2, math.nan, 0.9], "cpg-feedback": [1.0, 1.1, 0.9, 1.2]})
    x, frac = survival_curves(table)["lateral-push"]["cpg"]
    assert list(x) == [0.2, 0.5, 0.9] and list(frac) == [0.75, 0.5, 0.25]
    assert survival_figure(table, tmp_path / "survival.png").stat().st_size > 0
    text = print_tables(
        robustness_tables(robustness_summary(table), robustness_findings(table)), width=80
    )
    assert "cpg-fb/cpg" in text and "lateral-push" in text
    assert max(len(line) for line in text.splitlines()) <= 80


def test_survival_needs_the_advance():
    """A walk survives when it completes and its torso gets at least half as far as planned: a
    completed walk that marked time behind a step does not survive, nor a fall however far."""
    from hsrwalk.experiment.robustness import ADVANCE_FRACTION, survives

    assert ADVANCE_FRACTION == 0.5
    assert survives({"outcome": "completed", "advance_m": 0.2}, 0.24)
    assert not survives({"outcome": "completed", "advance_m": 0.04}, 0.24)
    assert not survives({"outcome": "fall", "advance_m": 0.3}, 0.24)
    assert not survives({"outcome": "completed"}, 0.24)
