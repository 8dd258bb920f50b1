"""The walk optimisation's objective: the mean f of K paired replicates, constraints on replicate 0."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.experiment.cpg_problem import CpgWalkProblem, params_of, walk_of
from hsrwalk.experiment.replicates import perturbed, replicates
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.spec.optimize import DECISION, load_optimize

from .conftest import ROOT


@pytest.fixture(scope="module")
def spec():
    return load_optimize(
        ROOT / "experiments" / "optimize-quick.yaml",
        {"gait.n_steps": 2, "replicates": {"n": 2, "kind": "ladder", "com_offset": 1e-6}},
    )


def test_objective_is_the_replicate_mean(spec):
    """f is the mean of the K replicates' f (each walked separately here), the constraints are
    those of replicate 0, and every candidate walks the same replicates."""
    x = np.array([getattr(spec.cpg, n) for n in DECISION])
    e = CpgWalkProblem(spec).evaluate(x)
    walk = walk_of(spec, params_of(spec.cpg, x))
    fs = [
        rollout(perturbed(walk, r), keep_trace=False).metrics.f_N
        for r in replicates(spec.replicates)
    ]
    assert e.f == pytest.approx(float(np.mean(fs)), rel=1e-12)
    assert e.info["f_replicates_N"] == pytest.approx(fs, rel=1e-12)
    assert fs[0] != fs[1]  # the replicates are different walks
    assert e.info["completed"] == 2
    again = CpgWalkProblem(spec).evaluate(x)
    assert again.f == e.f and again.h == e.h  # bit-identical: the same replicates every time
