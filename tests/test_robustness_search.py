"""The robustness protocol: a test's magnitude disturbs the walk as stated, the replicated search
flags a replicate whose outcomes are not monotone and says what ended each replicate's search, a
small grid run walks every magnitude and its units are what its walks say, and a bisection run
says that it assumes monotone outcomes."""

from __future__ import annotations

import math

import pandas as pd
import pytest

from hsrwalk.experiment.max_step import GridSearch, ReplicatedSearch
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


def test_bound_by_names_what_ended_each_replicate():
    """Each replicate's search ends at the outcome of its walk one grid step above its maximum:
    the one told for that walk; a replicate that reaches the grid's end is capped."""
    limits = [0.5, 0.3, 1.0]
    s = ReplicatedSearch(GridSearch(0.0, 1.0, 0.1), 3, 1.0)
    while (asks := s.propose()) is not None:
        for v, r in asks:
            ok = v <= limits[r] + 1e-9
            s.tell(v, r, ok, "completed" if ok else ("singularity" if r == 0 else "fall"))
    assert s.bound_by() == ["singularity", "fall", "capped"]


def test_non_monotone_replicate_is_flagged():
    """A replicate that fails a magnitude below one it survives is flagged, the others not."""
    s = _search([0.5, 0.6, 0.5], odd={1: {2}})
    s.tell(0.2, 1, False)  # (in case the window had not walked it)
    assert s.non_monotone() == [1]


def _small_spec(search: str, conditions: list[str] | None = None):
    from hsrwalk.spec.experiment import load_experiment

    tests = [
        {"name": "lateral-push", "kind": "push", "step": 1, "low": 0.0, "high": 2.0,
         "resolution": 0.25},
        {"name": "rough", "kind": "rough", "low": 0.0, "high": 0.02, "resolution": 0.005},
    ]  # fmt: skip
    more = {"conditions": conditions} if conditions else {}
    return tests, load_experiment(
        ROOT / "experiments" / "paper-robustness.yaml",
        {"gait.n_steps": 2, "max_step.low": 0.02, "max_step.high": 0.06,
         "max_step.resolution": 0.02, "replicates": 2, "robustness.tests": tests,
         "robustness.search": search, **more},
    )  # fmt: skip


def test_small_grid_run_walks_every_magnitude(tmp_path):
    """Two steps, two replicates, a coarse lateral-push grid and a rough-ground grid in MuJoCo,
    searched on the whole grid: robustness_walks.csv has one row per condition, test, replicate
    and grid magnitude; each unit of robustness.csv is what its walks say (first failure, last
    survived, largest survived, area, the push's capture-point bound J₀ and η = first failure /
    J₀); the survival table counts the walks; the findings have a row per test, measure and
    comparison."""
    from hsrwalk.experiment.run import run_experiment
    from hsrwalk.optim.evaluators import SerialEvaluator

    tests, spec = _small_spec("grid", ["constant", "cpg", "cpg-feedback"])
    run_experiment(spec, tmp_path, evaluator=SerialEvaluator())
    walks = pd.read_csv(tmp_path / "robustness_walks.csv")
    points = {t["name"]: round((t["high"] - t["low"]) / t["resolution"]) + 1 for t in tests}
    assert len(walks) == 3 * 2 * sum(points.values())
    units = pd.read_csv(tmp_path / "robustness.csv")
    assert len(units) == 3 * 2 * 2
    for _, u in units.iterrows():
        w = walks[(walks["condition"] == u["condition"]) & (walks["test"] == u["test"])
                  & (walks["replicate"] == u["replicate"])].sort_values("magnitude")  # fmt: skip
        assert len(w) == points[u["test"]] == u["walks"]
        failed = w.loc[~w["survived"], "magnitude"]
        if len(failed):
            assert u["first_failure"] == failed.min() and not u["capped"]
            assert bool(u["monotone"]) == (
                not w.loc[w["magnitude"] > failed.min(), "survived"].any()
            )
        else:
            assert math.isnan(u["first_failure"]) and u["capped"]
        assert u["area"] == pytest.approx(u["resolution"] * w["survived"].sum())
        if u["test"] == "lateral-push":  # J₀ measured before the push: one value per unit
            bounds = w["push_capture_bound_ns"].dropna()
            assert len(bounds) == len(w) - 1 and bounds.nunique() == 1  # all but 0 N s
            assert 0 < u["capture_bound_ns"] == bounds.iloc[0]
            if not u["capped"]:
                assert u["eta_first_failure"] == u["first_failure"] / u["capture_bound_ns"]
        else:
            assert math.isnan(u["capture_bound_ns"])
    survival = pd.read_csv(tmp_path / "robustness_survival.csv")
    assert (survival["n"] == 2).all() and len(survival) == 3 * sum(points.values())
    found = pd.read_csv(tmp_path / "robustness_findings.csv")
    assert len(found) == 2 * 2 * 2 and set(found["measure"]) == {"first_failure", "area"}


def test_small_bisect_run_says_it_assumes_monotone_outcomes(tmp_path):
    """The same run by bisection walks fewer magnitudes, and its findings compare the largest
    survived under a name that says the search assumes monotone outcomes."""
    from hsrwalk.experiment.run import run_experiment
    from hsrwalk.optim.evaluators import SerialEvaluator

    _, spec = _small_spec("bisect", ["cpg", "cpg-feedback"])
    run_experiment(spec, tmp_path, evaluator=SerialEvaluator())
    walks = pd.read_csv(tmp_path / "robustness_walks.csv")
    assert set(walks["search"]) == {"bisect"} and len(walks) < 2 * 2 * (9 + 5)
    found = pd.read_csv(tmp_path / "robustness_findings.csv")
    assert list(found["finding"]) == [
        "max survived (bisect: assumes monotone outcomes) lateral-push cpg-feedback/cpg > 1",
        "max survived (bisect: assumes monotone outcomes) rough cpg-feedback/cpg > 1",
    ]


def test_survival_needs_the_advance():
    """A walk survives when it completes and its torso gets at least half as far as planned: a
    completed walk that marked time behind a step does not survive, nor a fall however far."""
    from hsrwalk.experiment.robustness import ADVANCE_FRACTION, survives

    assert ADVANCE_FRACTION == 0.5
    assert survives({"outcome": "completed", "advance_m": 0.2}, 0.24)
    assert not survives({"outcome": "completed", "advance_m": 0.04}, 0.24)
    assert not survives({"outcome": "fall", "advance_m": 0.3}, 0.24)
    assert not survives({"outcome": "completed"}, 0.24)


def test_rough_ground_is_seeded_per_replicate_and_shared_by_conditions():
    """A rough trial's ground is the replicate's: the same seed for every condition, different
    across replicates and across a replicate's grounds."""
    from hsrwalk.experiment.replicates import replicates
    from hsrwalk.experiment.robustness import Trial
    from hsrwalk.experiment.run import disturbed_walk
    from hsrwalk.spec.experiment import load_experiment

    spec = load_experiment(ROOT / "experiments" / "paper-robustness.yaml")
    assert spec.robustness is not None
    rough = next(t for t in spec.robustness.tests if t.kind == "rough")
    rough = rough.model_copy(update={"seeds": 2})
    reps = replicates(spec.replicates)

    def seed(cond: str, r: int, g: int) -> int:
        walk = disturbed_walk(spec, Trial(("nominal", cond, "rough"), r, g, 0.004), rough, reps[r])
        return walk.disturbances.terrain.seed  # type: ignore[union-attr]

    assert seed("constant", 1, 0) == seed("cpg-feedback", 1, 0) == seed("constant-low", 1, 0)
    assert len({seed("cpg", r, g) for r in range(4) for g in range(2)}) == 8


def test_a_step_under_a_sole_is_refused_before_any_walk(tmp_path):
    """A step test whose edge lies under a planned sole stops the run before it walks, in one
    line naming the test, the edge and the sole, unless the test allows it."""
    from hsrwalk.errors import SpecError
    from hsrwalk.experiment.run import run_experiment
    from hsrwalk.optim.evaluators import SerialEvaluator
    from hsrwalk.spec.experiment import load_experiment

    step = {"name": "step-up", "kind": "step", "distance": 0.06, "low": 0.0, "high": 0.01,
            "resolution": 0.005}  # fmt: skip
    spec = load_experiment(
        ROOT / "experiments" / "paper-robustness.yaml",
        {"gait.n_steps": 2, "max_step.low": 0.02, "max_step.high": 0.06,
         "max_step.resolution": 0.02, "replicates": 1, "robustness.tests": [step],
         "conditions": ["constant"]},
    )  # fmt: skip
    with pytest.raises(SpecError) as err:
        run_experiment(spec, tmp_path / "run", evaluator=SerialEvaluator())
    assert str(err.value) == (
        "step-up: distance 0.06 m lies under the sole planned at x = 0.04 m "
        "(allow_straddle: true to accept)"
    )
    assert not (tmp_path / "run").exists()


def test_a_killed_grid_keeps_its_finished_chunks(tmp_path, monkeypatch):
    """The grid's groups are cached chunk by chunk: when the run is killed in its third chunk,
    the first two chunks' walks are in the cache, and the rerun walks only the rest."""
    import numpy as np

    from hsrwalk.experiment import run as run_module
    from hsrwalk.experiment.cache import RolloutCache, walk_key
    from hsrwalk.optim.evaluators import SerialEvaluator
    from hsrwalk.spec.walk import load_walk

    class KilledError(Exception):
        pass

    class Dies(SerialEvaluator):
        calls = 0

        def evaluate(self, problem, xs, done=None):
            Dies.calls += 1
            if Dies.calls == 3:
                raise KilledError
            return super().evaluate(problem, xs, done)

    monkeypatch.setattr(run_module, "GROUP_CHUNK", 1)
    walk = load_walk(ROOT / "experiments" / "walk.yaml", {"gait.n_steps": 1})
    groups = [[walk.model_copy(update={"seed": 10 * g + i}) for i in range(2)] for g in range(4)]
    runner = run_module.Runner(Dies(), RolloutCache(tmp_path), record=False)
    with pytest.raises(KilledError):
        runner.groups(groups)
    cached = [[walk_key(s, "metrics") in {p.stem for p in (tmp_path / "rollouts").iterdir()}
               for s in g] for g in groups]  # fmt: skip
    assert cached == [[True, True], [True, True], [False, False], [False, False]]
    again = run_module.Runner(SerialEvaluator(), RolloutCache(tmp_path), record=False)
    out = again.groups(groups)
    assert again.cache.hits == 4 and again.cache.misses == 4
    assert [len(g) for g in out] == [2, 2, 2, 2] and np.isfinite(out[0][0]["f_N"])
