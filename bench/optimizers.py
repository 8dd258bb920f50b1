"""TPEP beside scipy's differential evolution, CMA-ES (cma) and pymoo's ISRES on the constrained suite.

The suite is :data:`hsrwalk.optim.benchmarks.SUITE` (15 problems with published optima, 2 to 13
variables, 0 to 5 equalities); every solver gets the same budget of evaluations per run and the same
seeds. An evaluation is one point: its objective and all its constraints at once, as in the walking
problem (a solver that asks for f and the constraints of one point separately is charged once). A
run stops when it asks for more than the budget, so none exceeds it, or once it has evaluated a
successful point (its score can no longer change). Scoring
(:mod:`hsrwalk.optim.scoring`): feasible is |h| <= 1e-4 and g <= 1e-4; success is feasible and
f - f* <= 1e-4 max(1, |f*|); evaluations to success is the index of the first successful evaluation.

Every solver is told the equality tolerance 1e-4:

- ``tpep``: :func:`hsrwalk.optim.tpep.minimize_problem` with its defaults and ``feasibility_tol=1e-4``;
  ``tpep-1997`` the same with the new options off (the scheme as reconstructed before issue 15), and
  ``tpep-no-<option>`` with one new option off (the ablation).
- ``scipy-de``: ``scipy.optimize.differential_evolution`` (best1bin, popsize 15, no polishing) with
  ``NonlinearConstraint`` objects (Lampinen's feasibility rules), equalities as -1e-4 <= h <= 1e-4.
- ``cma-es``: ``cma.fmin_con2``: CMA-ES on cma's ``ConstrainedFitnessAL`` (an augmented Lagrangian
  with adaptive multipliers and penalties), equalities as the two inequalities |h| - 1e-4 <= 0, with
  IPOP restarts (population doubled at each) until the budget is spent; sigma0 = 0.3 of the mean range.
- ``pymoo-isres``: pymoo's ISRES (Runarsson & Yao 2005: stochastic ranking, differential variation
  of the elites), 200 offspring per generation, pymoo's equality tolerance 1e-4.
"""

from __future__ import annotations

import math
import os
import time
import warnings
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from dataclasses import asdict
from typing import Any

import numpy as np

from hsrwalk.optim.benchmarks import SUITE, Benchmark
from hsrwalk.optim.problem import Evaluation
from hsrwalk.optim.scoring import FEAS_TOL, Observed, score
from hsrwalk.optim.tpep import OPTIONS_1997, OPTIONS_ISSUE15, minimize_problem

BUDGET = 100_000
SEEDS = (0, 1)

#: The options issue 15 added, with the values that turn each off (the 1997 scheme as reconstructed).
NEW_OPTIONS_OFF: dict[str, dict[str, Any]] = {
    "normalise": {"normalise": False},
    "epsilon": {"epsilon_quantile": 0.0},
    "hold": {"penalty_hold_feasible": False},
    "growth": {"penalty_growth": 10.0, "penalty_max": 1e10, "inner_generations": 15},
    "floor": {"sigma_floor": 0.0},
    "restarts": {"restarts": 1},
    "final": {"final_fraction": 0.0},
    "runs": {"run_budget": 0},
    "local": {"local_search": False},
}
TPEP_1997: dict[str, Any] = {k: v for off in NEW_OPTIONS_OFF.values() for k, v in off.items()}
assert TPEP_1997 == OPTIONS_1997


class _SpentError(Exception):
    """The budget is spent: the run stops here."""


class _Charged:
    """An :class:`Observed` that charges a point once and stops the run (raises) when the budget is
    spent or once a point was a success (nothing later changes the score)."""

    def __init__(self, obs: Observed, budget: int) -> None:
        self.obs, self.budget = obs, budget
        self.n_eq, self.n_ineq = obs.n_eq, obs.n_ineq
        self._cache: dict[bytes, Evaluation] = {}

    def evaluate(self, x: Any) -> Evaluation:
        x = np.asarray(x, dtype=float)
        key = x.tobytes()
        if key in self._cache:
            return self._cache[key]
        if self.obs.n_evals >= self.budget or self.obs.first_success is not None:
            raise _SpentError
        if len(self._cache) > 4096:
            self._cache.clear()
        e = self._cache[key] = self.obs.evaluate(x)
        return e


def _tpep(options: dict[str, Any]) -> Callable[[_Charged, Benchmark, int, int], None]:
    def run(c: _Charged, b: Benchmark, seed: int, budget: int) -> None:
        opts = {"feasibility_tol": FEAS_TOL, **options}
        minimize_problem(c, b.bounds, seed=seed, max_evals=budget, **opts)

    return run


def _de(c: _Charged, b: Benchmark, seed: int, budget: int) -> None:
    from scipy.optimize import NonlinearConstraint, differential_evolution

    cons = []
    if b.n_eq:
        cons.append(NonlinearConstraint(lambda x: np.array(c.evaluate(x).h), -FEAS_TOL, FEAS_TOL))
    if b.n_ineq:
        cons.append(NonlinearConstraint(lambda x: np.array(c.evaluate(x).g), -np.inf, 0.0))
    popsize = 15
    maxiter = budget // (popsize * b.dim) + 1  # the budget, not maxiter, ends the run
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        differential_evolution(
            lambda x: c.evaluate(x).f, b.bounds, constraints=cons, seed=seed, maxiter=maxiter,
            popsize=popsize, tol=0, atol=0, polish=False,
        )  # fmt: skip


def _cma(c: _Charged, b: Benchmark, seed: int, budget: int) -> None:
    import cma

    lo, hi = np.array(b.bounds).T
    x0 = lo + np.random.default_rng(seed).random(b.dim) * (hi - lo)

    def cons(x: np.ndarray) -> list[float]:
        e = c.evaluate(x)
        return [*(abs(h) - FEAS_TOL for h in e.h), *e.g]

    opts = {"bounds": [lo.tolist(), hi.tolist()], "seed": seed + 1, "verbose": -9, "verb_log": 0}
    opts["maxfevals"] = budget
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cma.fmin_con2(
            lambda x: c.evaluate(x).f, x0, 0.3 * float(np.mean(hi - lo)), cons,
            options=opts, restarts=9, incpopsize=2, kwargs_confit={"logging": False},
        )  # fmt: skip


def _isres(c: _Charged, b: Benchmark, seed: int, budget: int) -> None:
    from pymoo.algorithms.soo.nonconvex.isres import ISRES
    from pymoo.core.problem import ElementwiseProblem
    from pymoo.optimize import minimize

    class P(ElementwiseProblem):  # type: ignore[misc]
        def __init__(self) -> None:
            lo, hi = np.array(b.bounds).T
            super().__init__(
                n_var=b.dim, n_obj=1, n_ieq_constr=b.n_ineq, n_eq_constr=b.n_eq, xl=lo, xu=hi
            )

        def _evaluate(self, x: np.ndarray, out: dict[str, Any], *args: Any, **kw: Any) -> None:
            e = c.evaluate(x)
            out["F"] = e.f
            if b.n_ineq:
                out["G"] = list(e.g)
            if b.n_eq:
                out["H"] = list(e.h)

    algo = ISRES(n_offsprings=200, rule=1.0 / 7.0, gamma=0.85, alpha=0.2)
    minimize(P(), algo, ("n_evals", budget + 1), seed=seed, verbose=False)


SOLVERS: dict[str, Callable[[_Charged, Benchmark, int, int], None]] = {
    "tpep": _tpep({}),
    "tpep-1997": _tpep(TPEP_1997),
    "tpep-issue15": _tpep(OPTIONS_ISSUE15),
    "scipy-de": _de,
    "cma-es": _cma,
    "pymoo-isres": _isres,
    **{f"tpep-no-{k}": _tpep(off) for k, off in NEW_OPTIONS_OFF.items()},
}
COMPARISON = ("tpep", "tpep-issue15", "tpep-1997", "scipy-de", "cma-es", "pymoo-isres")
ABLATION = tuple(f"tpep-no-{k}" for k in NEW_OPTIONS_OFF)


def run_one(solver: str, problem: str, seed: int, budget: int = BUDGET) -> dict[str, Any]:
    """One run of ``solver`` on ``problem``: its :class:`~hsrwalk.optim.scoring.Score` and time."""
    b = SUITE[problem]
    obs = Observed(b)
    t0 = time.perf_counter()
    try:
        SOLVERS[solver](_Charged(obs, budget), b, seed, budget)
    except _SpentError:
        pass
    except Exception as exc:  # a solver that crashes is scored on what it evaluated
        print(f"{solver} on {problem} seed {seed}: {type(exc).__name__}: {exc}")
    out = asdict(score(obs, seed))
    out["wall_time_s"] = time.perf_counter() - t0
    return {"solver": solver, **out}


def _run_one(args: tuple[str, str, int, int]) -> dict[str, Any]:
    return run_one(*args)


def run(
    solvers: tuple[str, ...] = ("tpep",),
    budget: int = BUDGET,
    seeds: tuple[int, ...] = SEEDS,
    names: tuple[str, ...] | None = None,
    workers: int | None = None,
) -> dict[str, Any]:
    """Each solver on every problem of the suite with every seed, side by side on ``workers``
    processes (default: the CPUs). Returns the settings, the runs, the summary per solver and the
    headline ``tpep_solved`` (problems TPEP solves in either seed, of the suite)."""
    names = names or tuple(SUITE)
    jobs = [(s, p, seed, budget) for s in solvers for p in names for seed in seeds]
    with ProcessPoolExecutor(workers or os.cpu_count() or 1) as pool:
        runs = list(pool.map(_run_one, jobs))
    summary = summarise(runs)
    out: dict[str, Any] = {"budget": budget, "seeds": list(seeds), "summary": summary}
    if "tpep" in summary:
        out["tpep_solved"] = f"{summary['tpep']['solved']}/{summary['tpep']['problems']}"
    out["runs"] = runs
    return out


def run_comparison() -> dict[str, Any]:
    """TPEP (new defaults and 1997), scipy DE, CMA-ES and pymoo ISRES on the suite, and TPEP with
    each new option turned off in turn (the ablation)."""
    return run(COMPARISON + ABLATION)


def summarise(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """Per solver: problems solved by at least one seed, problems feasible in every seed, and the
    median evaluations to success over the successful runs."""
    out: dict[str, Any] = {}
    for solver in dict.fromkeys(r["solver"] for r in runs):
        mine = [r for r in runs if r["solver"] == solver]
        problems = list(dict.fromkeys(r["problem"] for r in mine))
        solved = [p for p in problems if any(r["success"] for r in mine if r["problem"] == p)]
        feasible = [p for p in problems if all(r["feasible"] for r in mine if r["problem"] == p)]
        e2s = [r["evals_to_success"] for r in mine if r["evals_to_success"] is not None]
        out[solver] = {
            "problems": len(problems),
            "solved": len(solved),
            "feasible_all_seeds": len(feasible),
            "successful_runs": sum(r["success"] for r in mine),
            "runs": len(mine),
            "evals_to_success_median": float(np.median(e2s)) if e2s else math.nan,
            "wall_time_s_median": float(np.median([r["wall_time_s"] for r in mine])),
        }
    return out


def _cell(rs: list[dict[str, Any]]) -> str:
    ok = [r for r in rs if r["success"]]

    if ok:
        med = float(np.median([r["evals_to_success"] for r in ok]))
        return f"{len(ok)}/{len(rs)} ({med / 1000:.0f}k)"
    errs = [r["error"] for r in rs if r["feasible"]]
    return f"0/{len(rs)} (err {min(errs):.2g})" if errs else f"0/{len(rs)} infeasible"


def table(results: dict[str, Any], solvers_shown: tuple[str, ...] | None = None) -> str:
    """Markdown table: per problem and solver, successful seeds and median evaluations to success
    (or the smallest error |f - f*| of a feasible best, or "infeasible")."""
    runs = results["runs"]
    shown = solvers_shown or tuple(results["summary"])
    names = list(dict.fromkeys(r["problem"] for r in runs))
    head = "| problem | n | h | g | " + " | ".join(shown) + " |"
    lines = [head, "|---|---|---|---|" + "---|" * len(shown)]
    for p in names:
        b = SUITE[p]
        cells = [_cell([r for r in runs if r["problem"] == p and r["solver"] == s]) for s in shown]
        lines.append(f"| {p} | {b.dim} | {b.n_eq} | {b.n_ineq} | " + " | ".join(cells) + " |")
    summ = results["summary"]
    lines.append(
        "| **solved** (either seed) | | | | "
        + " | ".join(f"**{summ[s]['solved']}/{summ[s]['problems']}**" for s in shown)
        + " |"
    )
    lines.append(
        "| feasible (every seed) | | | | "
        + " | ".join(f"{summ[s]['feasible_all_seeds']}/{summ[s]['problems']}" for s in shown)
        + " |"
    )
    return "\n".join(lines)


if __name__ == "__main__":
    print(table(run_comparison()))


def _trace_row(h: dict[str, Any], b: Benchmark) -> dict[str, Any]:
    feasible = h["max_violation"] <= FEAS_TOL
    return {
        "n_evals": h["n_evals"],
        "feasible": feasible,
        "error": h["best_f"] - b.f_star if feasible else math.inf,
        "violation": h["max_violation"],
        "sigma": h.get("sigma", math.nan),
    }


def trace(problem: str, seed: int, budget: int = BUDGET, **options: Any) -> dict[str, Any]:
    """Where a TPEP run spends its budget: the best point's error f - f* (inf while infeasible),
    violation and the population's median step (fraction of the range) at the first feasible
    generation, the end of phase 1, the end of each phase-2 stage and of the run, and the evaluations
    to success (the diagnosis of issue 28)."""
    b = SUITE[problem]
    obs = Observed(b)
    opts = {"feasibility_tol": FEAS_TOL, **options}
    r = minimize_problem(obs, b.bounds, seed=seed, max_evals=budget, **opts)
    hist = r.history
    marks: dict[str, Any] = {}
    first = next((h for h in hist if h["max_violation"] <= FEAS_TOL), None)
    marks["first_feasible"] = _trace_row(first, b) if first else None
    for i, h in enumerate(hist):
        nxt = hist[i + 1] if i + 1 < len(hist) else None
        key = f"{h['phase']}:{h.get('stage', 'ep')}:{h.get('run', 0)}"
        if nxt is None or key != f"{nxt['phase']}:{nxt.get('stage', 'ep')}:{nxt.get('run', 0)}":
            marks[f"end {key}"] = _trace_row(h, b)
    return {
        "problem": problem, "seed": seed, "evals_to_success": obs.first_success, "marks": marks,
    }  # fmt: skip


def _trace_one(args: tuple[str, int, dict[str, Any]]) -> dict[str, Any]:
    return trace(args[0], args[1], **args[2])


def run_traces(
    pairs: list[tuple[str, int]], workers: int = 2, **options: Any
) -> list[dict[str, Any]]:
    """:func:`trace` for each (problem, seed), on ``workers`` processes."""
    with ProcessPoolExecutor(workers) as pool:
        return list(pool.map(_trace_one, [(p, s, options) for p, s in pairs]))
