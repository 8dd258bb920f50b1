"""The feasibility presolve: the open-loop constraints are the walk's at zero gains, and TPEP on
them lowers max |c_i| from the base parameters' within its budget."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.experiment.cpg_problem import CpgWalkProblem
from hsrwalk.experiment.presolve import open_loop_constraints, presolve
from hsrwalk.spec.optimize import load_optimize

from .conftest import ROOT


@pytest.fixture(scope="module")
def spec():
    return load_optimize(ROOT / "experiments" / "optimize-quick.yaml", {"replicates": 1})


def test_open_loop_constraints_are_the_walks_without_feedback(spec):
    """With k_com = k_foot = 0 the walk's c1..c12 equal the open-loop CPG's (to rounding of the
    sample times): the presolve optimises exactly the walk's constraints."""
    x = np.array([spec.cpg.c, spec.cpg.tau, spec.cpg.tau_prime, spec.cpg.a, 0.0, 0.0])
    walk = CpgWalkProblem(spec).evaluate(x)
    params = spec.cpg.model_copy(update={"k_com": 0.0, "k_foot": 0.0})
    assert np.allclose(walk.h, open_loop_constraints(spec, params), atol=1e-9)


def test_presolve_lowers_the_violation_within_its_budget(spec):
    """500 open-loop runs at least halve Table 3's max |c_i| (0.038), stay in the bounds, never
    exceed the budget, and the two starts carry zero and the base's feedback gains."""
    found = presolve(spec, 500)
    assert found.n_evals <= 500
    assert found.base_violation == pytest.approx(0.0382, abs=5e-4)
    assert found.max_violation < found.base_violation / 2
    for (lo, hi), v in zip(spec.bounds.as_list()[:4], found.x, strict=True):
        assert lo <= v <= hi
    zero, base = found.starts(spec.cpg)
    assert zero[4:] == (0.0, 0.0) and base[4:] == (spec.cpg.k_com, spec.cpg.k_foot)
    assert zero[:4] == base[:4] == found.x
    again = presolve(spec, 500)
    assert again == found  # seeded: the same start every time


def test_the_shipped_presolve_meets_the_constraints_to_its_tolerance():
    """The default spec's presolve (2000 open-loop runs, one run of TPEP without the SQP) brings
    max |c_i| to 0.003 or less, within the 1 % feasibility tolerance (the issue-15 result; TPEP's
    growing runs would leave it at 0.012)."""
    from hsrwalk.experiment.presolve import presolve
    from hsrwalk.spec.optimize import load_optimize

    from .conftest import ROOT

    r = presolve(load_optimize(ROOT / "experiments" / "optimize.yaml"), 2000)
    assert r.max_violation <= 0.003 < r.base_violation
