"""TPEP: known optima across seeds, the evaluation budget, bit-identical backends and resume."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.errors import CheckpointError, OptionsError
from hsrwalk.optim.benchmarks import BRACKEN_MCCORMICK, G03, G06, G11, HS071, Faulty
from hsrwalk.optim.evaluators import PoolEvaluator, SerialEvaluator
from hsrwalk.optim.scoring import is_success
from hsrwalk.optim.tpep import OPTIONS_1997, minimize, minimize_problem

BUDGET = 20_000


@pytest.mark.parametrize("problem", [BRACKEN_MCCORMICK, G03, G11, HS071], ids=lambda b: b.name)
def test_reaches_published_optimum(problem):
    """At 100000 evaluations the returned point is feasible within 1e-4 and within
    1e-4 max(1, |f*|) of the published optimum (problems the 1997 scheme missed among them)."""
    r = minimize_problem(problem, problem.bounds, seed=0, max_evals=100_000, feasibility_tol=1e-4)
    assert r.n_evals == 100_000
    assert is_success(r.evaluation, problem.f_star), (r.fun, r.max_violation)


@pytest.mark.parametrize(("problem", "rel_tol"), [(G11, 2e-4), (G06, 5e-3)], ids=["g11", "g06"])
def test_1997_scheme_still_reaches_optimum_at_20000(problem, rel_tol):
    """With the new options off (the scheme as first reconstructed), 20000 evaluations still reach
    these optima as before."""
    r = minimize_problem(problem, problem.bounds, seed=1, max_evals=BUDGET, **OPTIONS_1997)
    assert r.max_violation <= 1e-4
    assert abs(r.fun - problem.f_star) <= rel_tol * abs(problem.f_star)


def test_scalar_interface_matches_batch():
    """minimize() with scalar callables gives the same result as the batch problem."""
    bm = BRACKEN_MCCORMICK
    a = minimize(
        lambda x: (x[0] - 2) ** 2 + (x[1] - 1) ** 2,
        bm.bounds,
        eq_constraints=[lambda x: x[0] - 2 * x[1] + 1],
        ineq_constraints=[lambda x: x[0] ** 2 / 4 + x[1] ** 2 - 1],
        seed=5,
        max_evals=3000,
    )
    b = minimize_problem(bm, bm.bounds, seed=5, max_evals=3000)
    assert np.array_equal(a.x, b.x) and a.fun == b.fun
    assert {"generation", "phase", "best_f", "max_violation"} <= set(a.history[0])
    assert a.history[0]["phase"] == 1 and a.history[-1]["phase"] == 2


@pytest.mark.parametrize("budget", [30, 47, 1000, 1013, 4999])
@pytest.mark.parametrize("restarts", [1, 3])
def test_never_exceeds_budget(budget, restarts):
    """The number of evaluations is exactly the budget and never more, restarts and final phase
    included."""
    calls = []

    def f(x):
        calls.append(1)
        return float(np.sum(x**2))

    r = minimize(
        f, [(-1, 1)] * 3, eq_constraints=[lambda x: x[0] - 0.5], max_evals=budget,
        population=30, restarts=restarts, final_fraction=0.3,
    )  # fmt: skip
    assert len(calls) == r.n_evals == budget


def test_bad_arguments():
    """Inverted bounds, a population of 1 and a budget below the population are refused by name."""
    with pytest.raises(
        OptionsError, match=r"^bounds\[1\]: low must be < high and both finite, got \(2.0, 1.0\)$"
    ):
        minimize(lambda x: 0.0, [(0, 1), (2, 1)])
    with pytest.raises(OptionsError, match=r"^population: must be >= 2, got 1$"):
        minimize(lambda x: 0.0, [(0, 1)], population=1)
    with pytest.raises(OptionsError, match=r"^max_evals: must be >= population \(30\), got 10$"):
        minimize(lambda x: 0.0, [(0, 1)], max_evals=10)
    with pytest.raises(OptionsError, match=r"^restarts: must be >= 1, got 0$"):
        minimize(lambda x: 0.0, [(0, 1)], restarts=0)
    with pytest.raises(OptionsError, match=r"^final_fraction: must be in \[0, 1\), got 1.0$"):
        minimize(lambda x: 0.0, [(0, 1)], final_fraction=1.0)
    with pytest.raises(OptionsError, match=r"^epsilon_quantile: must be in \[0, 1\], got 2.0$"):
        minimize(lambda x: 0.0, [(0, 1)], epsilon_quantile=2.0)


def _same(a, b):
    assert np.array_equal(a.x, b.x)
    assert a.fun == b.fun and a.n_evals == b.n_evals
    assert a.history == b.history


def test_pool_is_bit_identical_to_serial():
    """A process pool of 2 (and of 1) gives the serial result bit for bit."""
    bm = BRACKEN_MCCORMICK
    serial = minimize_problem(bm, bm.bounds, seed=3, max_evals=1200, evaluator=SerialEvaluator())
    for workers in (1, 2):
        pool = PoolEvaluator(workers)
        try:
            _same(serial, minimize_problem(bm, bm.bounds, seed=3, max_evals=1200, evaluator=pool))
        finally:
            pool.close()


def test_ray_is_bit_identical_to_serial():
    """A local Ray gives the serial result bit for bit."""
    pytest.importorskip("ray")
    from hsrwalk.optim.evaluators import RayEvaluator

    bm = BRACKEN_MCCORMICK
    serial = minimize_problem(bm, bm.bounds, seed=4, max_evals=600)
    ev = RayEvaluator(workers=2)
    try:
        _same(serial, minimize_problem(bm, bm.bounds, seed=4, max_evals=600, evaluator=ev))
    finally:
        ev.close()


class _StopError(Exception):
    pass


@pytest.mark.parametrize("stop_at", [0, 7, 40])
def test_resume_is_bit_identical(tmp_path, stop_at):
    """Interrupted after generation k and resumed from the checkpoint: the same result and history."""
    bm = BRACKEN_MCCORMICK
    full = minimize_problem(bm, bm.bounds, seed=9, max_evals=2400)
    ck = tmp_path / "tpep.ckpt"

    def interrupt(row):
        if row["generation"] == stop_at:
            raise _StopError

    with pytest.raises(_StopError):
        minimize_problem(bm, bm.bounds, seed=9, max_evals=2400, checkpoint=ck, callback=interrupt)
    resumed = minimize_problem(bm, bm.bounds, seed=9, max_evals=2400, checkpoint=ck, resume=True)
    _same(full, resumed)


def test_resume_refuses_other_run(tmp_path):
    """A checkpoint of another seed is refused, not silently mixed in."""
    bm = BRACKEN_MCCORMICK
    ck = tmp_path / "c.ckpt"
    minimize_problem(bm, bm.bounds, seed=1, max_evals=60, checkpoint=ck)
    with pytest.raises(CheckpointError, match="checkpoint is of another run"):
        minimize_problem(bm, bm.bounds, seed=2, max_evals=60, checkpoint=ck, resume=True)


def test_raising_evaluation_is_scored_infeasible():
    """An evaluation that raises twice is infeasible with its reason recorded; the run goes on."""
    p = Faulty(raise_above=5.0)
    r = minimize_problem(p, BRACKEN_MCCORMICK.bounds, seed=0, max_evals=BUDGET)
    assert r.failures
    assert r.failures[0]["reason"].startswith(
        "raised twice: RuntimeError: simulated failure at x0="
    )
    assert r.max_violation <= 1e-4
    assert abs(r.fun - 1.393465) <= 1e-3


def test_killed_worker_is_retried(tmp_path):
    """A worker killed mid-run (os._exit) is replaced and its individual retried: same result."""
    bm = BRACKEN_MCCORMICK
    clean = minimize_problem(bm, bm.bounds, seed=2, max_evals=300)
    pool = PoolEvaluator(2)
    try:
        faulty = Faulty(die_marker=str(tmp_path / "died"))
        r = minimize_problem(faulty, bm.bounds, seed=2, max_evals=300, evaluator=pool)
    finally:
        pool.close()
    assert (tmp_path / "died").exists()
    assert not r.failures
    _same(clean, r)


def test_walk_spec_defaults_are_tpep_defaults():
    """The optimisation spec's TPEP options that issue 15 added default to TpepOptions' values, so
    that ``hsrwalk optimize`` runs the new scheme."""
    from hsrwalk.optim.tpep import TpepOptions
    from hsrwalk.spec.optimize import TpepSpec

    spec = TpepSpec(max_evals=100)
    for name in ("normalise", "epsilon_quantile", "restarts", "final_fraction"):
        assert getattr(spec, name) == getattr(TpepOptions(), name), name


def test_unconstrained_problem():
    """Without constraints (normalisation and epsilon on, nothing to scale) TPEP minimises a
    shifted sphere to its known minimum 0 at (0.3, -0.2, 0.1)."""
    centre = np.array([0.3, -0.2, 0.1])
    r = minimize(lambda x: float(np.sum((x - centre) ** 2)), [(-1.0, 1.0)] * 3, max_evals=4000)
    assert r.max_violation == 0.0
    assert r.fun < 1e-8
    assert np.allclose(r.x, centre, atol=1e-4)
