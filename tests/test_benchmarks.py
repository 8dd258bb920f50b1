"""The benchmark suite: published optima hold, the scoring harness counts what it should."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hsrwalk.optim.benchmarks import G11, SUITE
from hsrwalk.optim.problem import Evaluation
from hsrwalk.optim.scoring import FEAS_TOL, Observed, is_feasible, is_success, score, tolerance

#: The CEC 2006 best points of problems with equalities meet them within 1e-4 exactly; their printed
#: digits leave |h| above 1e-4 by round-off of at most this.
ROUND_OFF = 1e-10


@pytest.mark.parametrize("name", list(SUITE))
def test_published_optimum_is_feasible_and_gives_f_star(name):
    """The published x* lies in the bounds, meets every constraint within 1e-4 (up to the round-off
    of its printed digits) and gives the published f* within a hundredth of the success tolerance."""
    b = SUITE[name]
    x = np.array(b.x_star, dtype=float)
    assert len(x) == b.dim
    lo, hi = np.array(b.bounds).T
    assert np.all(lo <= x) and np.all(x <= hi)
    e = b.evaluate(x)
    assert len(e.h) == b.n_eq and len(e.g) == b.n_ineq
    assert e.violation() <= FEAS_TOL + ROUND_OFF
    assert abs(e.f - b.f_star) <= 0.01 * tolerance(b.f_star)


def test_suite_covers_the_issue():
    """At least 12 problems; several with 2-5 equalities; one with >= 10 variables; active
    inequalities at the published optimum of some."""
    assert len(SUITE) >= 12
    assert sum(2 <= b.n_eq <= 5 for b in SUITE.values()) >= 4
    assert max(b.dim for b in SUITE.values()) >= 10
    active = [
        n for n, b in SUITE.items() if any(abs(g) <= 1e-6 for g in b.evaluate(np.array(b.x_star)).g)
    ]
    assert len(active) >= 3, active


def test_every_problem_pickles():
    """Problems go to worker processes: they pickle and evaluate the same afterwards."""
    import pickle

    for b in SUITE.values():
        c = pickle.loads(pickle.dumps(b))
        x = np.array(b.x_star)
        assert c.evaluate(x) == b.evaluate(x)


def test_scoring_thresholds():
    """Feasible at |h| = 1e-4, not above; success 1e-4 max(1, |f*|) above f*, and below it."""
    assert is_feasible(Evaluation(0.0, (1e-4,), (1e-4,)))
    assert not is_feasible(Evaluation(0.0, (1.01e-4,)))
    assert not is_feasible(Evaluation(0.0, (), (1.01e-4,)))
    assert is_success(Evaluation(5000.5, ()), 5000.0)  # tolerance 0.5
    assert not is_success(Evaluation(5000.6, ()), 5000.0)
    assert is_success(Evaluation(0.0, ()), 0.0001) and not is_success(Evaluation(0.0002, ()), 0.0)
    assert is_success(Evaluation(4999.0, ()), 5000.0)  # below f* within the feasibility tolerance
    assert not is_success(Evaluation(0.75, (2e-4,)), 0.75)
    assert tolerance(-30665.5) == pytest.approx(3.06655)


def test_observed_counts_and_finds_first_success():
    """The observer counts every evaluation, keeps the best by the feasibility rule and the index
    of the first successful one."""
    obs = Observed(G11)
    points = [(0.0, 0.5), (0.0, 0.0), (0.70710678, 0.5), (-0.70710678, 0.5)]
    for p in points:
        obs.evaluate(np.array(p))
    assert obs.n_evals == 4
    assert obs.first_success == 3
    s = score(obs, seed=7)
    assert s.success and s.feasible and s.seed == 7 and s.n_evals == 4
    assert s.error <= tolerance(G11.f_star)
    empty = score(Observed(G11), seed=0)
    assert not empty.feasible and not empty.success and math.isinf(empty.error)
