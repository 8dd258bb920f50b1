"""bench.walk_comparison: TPEP and CMA-ES at the same budget, on a cheap benchmark problem."""

from __future__ import annotations

from bench.walk_comparison import walk_optimizer_comparison
from hsrwalk.optim.benchmarks import HS071
from hsrwalk.optim.scoring import Observed


def test_same_budget_never_exceeded_and_deterministic():
    """Both optimisers use at most the budget (counted at the problem), are scored at the given
    tolerance, and the same seeds give the same rows."""
    obs = Observed(HS071)
    rows = walk_optimizer_comparison(obs, 1001, [0, 1], bounds=HS071.bounds, tol=1e-2)
    assert [(r["optimizer"], r["seed"]) for r in rows] == [
        ("tpep", 0), ("cma-es", 0), ("tpep", 1), ("cma-es", 1)
    ]  # fmt: skip
    assert all(r["n_evals"] <= 1001 for r in rows)
    assert obs.n_evals == sum(r["n_evals"] for r in rows)
    for r in rows:
        e = HS071.evaluate(r["x"])
        assert e.f == r["f"] and e.violation() == r["max_violation"]
        assert r["feasible"] == (r["max_violation"] <= 1e-2)
    again = walk_optimizer_comparison(HS071, 1001, [0, 1], tol=1e-2)
    strip = [{k: v for k, v in r.items() if k != "wall_time_s"} for r in rows]
    assert strip == [{k: v for k, v in r.items() if k != "wall_time_s"} for r in again]
