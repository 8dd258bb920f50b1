"""TPEP against CMA-ES at the same budget on an expensive constrained problem (the walk problem).

:func:`walk_optimizer_comparison` takes any :class:`~hsrwalk.optim.problem.Problem` (the CPG walk
problem of ``hsrwalk optimize``, or its replicate-mean variant) and runs both optimisers on it with
the same evaluation budget and seeds, each population evaluated as one batch by the same evaluator
(so walks run in parallel for both). CMA-ES (the ``cma`` package) works in the box scaled to
[0, 1]^n and handles the constraints with cma's ``ConstrainedFitnessAL`` (an augmented Lagrangian),
an equality as the two inequalities |h| - tol <= 0; it stops when the budget is spent. Both are
scored the same way: the best point evaluated by the feasibility rule at ``tol`` (feasible first,
then lower f, then lower violation).

``python -m bench --only walk-optimizers`` runs it on the default optimisation's walk problem in
MuJoCo with the spec's feedback-gain bounds (:func:`walk_suite`); tests run it on a cheap benchmark
problem.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from hsrwalk.optim.evaluators import Evaluator, SerialEvaluator
from hsrwalk.optim.problem import Evaluation, Problem
from hsrwalk.optim.tpep import minimize_problem


def _better(a: Evaluation, b: Evaluation | None, tol: float) -> bool:
    if b is None:
        return True
    fa, fb = a.violation() <= tol, b.violation() <= tol
    if fa and fb:
        return a.f < b.f
    return fa if fa != fb else a.violation() < b.violation()


def _row(
    name: str, seed: int, best: Evaluation | None, x: Any, n: int, tol: float
) -> dict[str, Any]:
    feasible = best is not None and best.violation() <= tol
    return {
        "optimizer": name,
        "seed": seed,
        "f": best.f if best is not None else math.inf,
        "max_violation": best.violation() if best is not None else math.inf,
        "feasible": feasible,
        "n_evals": n,
        "x": [float(v) for v in x] if x is not None else None,
    }


def _cma_run(
    problem: Problem,
    bounds: np.ndarray,
    budget: int,
    seed: int,
    evaluator: Evaluator,
    tol: float,
    x0: Sequence[float] | None,
) -> dict[str, Any]:
    """CMA-ES with ``ConstrainedFitnessAL`` in ask/tell form, a generation per evaluator batch."""
    import cma

    lo, span = bounds[:, 0], bounds[:, 1] - bounds[:, 0]
    z0 = (np.asarray(x0, dtype=float) - lo) / span if x0 is not None else np.full(len(lo), 0.5)
    cache: dict[bytes, Evaluation] = {}
    best: list[Any] = [None, None]  # evaluation, x
    n = 0

    def lookup(z: np.ndarray) -> Evaluation:
        return cache[np.asarray(z, dtype=float).tobytes()]

    opts = {"bounds": [0.0, 1.0], "seed": seed + 1, "verbose": -9, "verb_log": 0}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cfun = cma.ConstrainedFitnessAL(
            lambda z: lookup(z).f,
            lambda z: [*(abs(h) - tol for h in lookup(z).h), *lookup(z).g],
            logging=False,
        )
        es = cma.CMAEvolutionStrategy(np.clip(z0, 0.0, 1.0), 0.3, opts)
        while n < budget:
            Z = [np.asarray(z, dtype=float) for z in es.ask()][: budget - n]
            E = evaluator.evaluate(problem, [lo + z * span for z in Z])
            n += len(Z)
            for z, e in zip(Z, E, strict=True):
                cache[z.tobytes()] = e
                if _better(e, best[0], tol):
                    best[0], best[1] = e, lo + z * span
            if len(Z) < es.popsize:  # the budget ends inside a generation
                break
            es.tell(Z, [cfun(z) for z in Z])
            cfun.update(es)
            cache.clear()
    return _row("cma-es", seed, best[0], best[1], n, tol)


def walk_optimizer_comparison(
    problem: Problem,
    budget: int,
    seeds: Sequence[int],
    *,
    bounds: Sequence[tuple[float, float]] | None = None,
    tol: float = 0.01,
    evaluator: Evaluator | None = None,
    tpep_options: dict[str, Any] | None = None,
    x0: Sequence[float] | None = None,
) -> list[dict[str, Any]]:
    """TPEP and CMA-ES on ``problem`` at the same budget, for each seed.

    Args:
        problem: The constrained problem (e.g. the CPG walk problem).
        budget: Evaluations (walks) per run, for both optimisers; never exceeded.
        seeds: Seeds; each optimiser runs once per seed.
        bounds: Box bounds; default ``problem.bounds``.
        tol: Feasibility tolerance on |h| and g (the walk's ``tpep.feasibility_tol``) [1].
        evaluator: Backend for both (default serial).
        tpep_options: :class:`~hsrwalk.optim.tpep.TpepOptions` fields (default: TPEP's defaults).
        x0: CMA-ES's start (default the box centre); give TPEP the same point with
            ``tpep_options={"initial": (x0,)}``.

    Returns:
        One row per (optimiser, seed): f and max_violation of the best point, feasible, n_evals,
        x and wall_time_s.
    """
    b = np.asarray(bounds if bounds is not None else problem.bounds, dtype=float)
    ev = evaluator or SerialEvaluator()
    rows: list[dict[str, Any]] = []
    for seed in seeds:
        t0 = time.perf_counter()
        r = minimize_problem(
            problem, [tuple(v) for v in b], seed=seed, max_evals=budget, evaluator=ev,
            feasibility_tol=tol, **(tpep_options or {}),
        )  # fmt: skip
        rows.append({**_row("tpep", seed, r.evaluation, r.x, r.n_evals, tol)})
        rows[-1]["wall_time_s"] = time.perf_counter() - t0
        t0 = time.perf_counter()
        rows.append(_cma_run(problem, b, budget, seed, ev, tol, x0))
        rows[-1]["wall_time_s"] = time.perf_counter() - t0
    return rows


#: Seeds of :func:`walk_suite`.
WALK_SEEDS = (0, 1, 2)

#: The walk comparison's overrides of ``experiments/optimize.yaml`` (issue 28): MuJoCo (whose walks are
#: smooth at the SQP's difference step, so TPEP's local refinement is on); the gain bounds are the
#: spec's own, both signs of both gains (k_com in [-0.01, 0.01], k_foot in [-0.1, 0.4] 1/N: the
#: feedback issue's gain map has its optimum inside them).
WALK_OVERRIDES: dict[str, Any] = {
    "sim.engine": "mujoco",
    "tpep.local_search": True,
}


def _start_rows(
    problem: Any, initial: Sequence[Sequence[float]], tol: float
) -> list[dict[str, Any]]:
    """The known starts (Table 3, the presolve's point with gains 0 and with Table 3's), walked."""
    names = ("table3", "presolve-gains-0", "presolve-gains-table3")[-len(initial) :]
    rows = []
    for name, x in zip(names, initial, strict=True):
        e = problem.evaluate(np.asarray(x, dtype=float))
        rows.append(_row(name, -1, e, x, 1, tol))
    return rows


def walk_suite(overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """TPEP (the default spec's settings, TpepOptions' defaults for the rest) and CMA-ES on the
    default optimisation's walk problem (the mean f of 2 paired replicates per candidate) in MuJoCo
    with :data:`WALK_OVERRIDES`, 480 candidates each, seeds :data:`WALK_SEEDS`, walks in
    a 2-worker pool: ``python -m bench --only walk-optimizers``.

    Both start where ``hsrwalk optimize`` starts: TPEP's first population holds Table 3 and the
    presolve's two points (:func:`~hsrwalk.experiment.optimize.initial_population`); CMA-ES's
    mean starts at the presolve's point with Table 3's feedback gains. The starts' own f and
    violation are the ``starts`` rows.
    """
    from pathlib import Path

    from hsrwalk.experiment.cpg_problem import CpgWalkProblem
    from hsrwalk.experiment.optimize import initial_population
    from hsrwalk.optim.evaluators import make_evaluator
    from hsrwalk.spec.optimize import load_optimize

    spec = load_optimize(
        Path(__file__).resolve().parents[1] / "experiments" / "optimize.yaml",
        {**WALK_OVERRIDES, **(overrides or {})},
    )
    initial = initial_population(spec, None)
    x0 = initial[-1]
    t = spec.tpep
    opts = {
        **t.model_dump(exclude={"max_evals", "include_start", "feasibility_tol"}),
        "initial": initial,
    }
    problem = CpgWalkProblem(spec)
    ev = make_evaluator("pool", 2, None)
    try:
        rows = walk_optimizer_comparison(
            problem, t.max_evals, WALK_SEEDS, bounds=spec.bounds.as_list(),
            tol=t.feasibility_tol, evaluator=ev, tpep_options=opts, x0=x0,
        )  # fmt: skip
    finally:
        ev.close()
    return {
        "budget": t.max_evals,
        "replicates": spec.replicates.n,
        "engine": spec.sim.engine,
        "presolve": spec.presolve,
        "bounds": spec.bounds.as_list(),
        "starts": _start_rows(problem, initial, t.feasibility_tol),
        "runs": rows,
    }


SUITES = {"walk-optimizers": walk_suite}
