"""TPEP beside scipy's differential_evolution and CMA-ES (cma) on constrained problems with known optima.

Same problems, same evaluation budget, several seeds. An evaluation is one objective call (the
constraints of the same point come with it, as in the walking problem). Success: |f - f*| <= rel_tol
|f*| with every constraint violated by at most 1e-4. "evals to success" is the first evaluation at
which a successful point was evaluated (median over the successful seeds).
"""

from __future__ import annotations

import contextlib
import math
import time
import warnings
from typing import Any

import numpy as np

from hsrwalk.optim.benchmarks import G06, G11, BrackenMcCormick
from hsrwalk.optim.tpep import minimize_problem

PROBLEMS = {
    "bracken-mccormick": (BrackenMcCormick(), 1e-4),
    "g11": (G11(), 2e-4),
    "g06": (G06(), 5e-3),
}
FEAS = 1e-4


class _Counter:
    """Wraps a problem; records the first evaluation index at which a point succeeds."""

    def __init__(self, problem: Any, rel_tol: float) -> None:
        self.p, self.rel_tol = problem, rel_tol
        self.n = 0
        self.first: int | None = None
        self.n_eq, self.n_ineq = problem.n_eq, problem.n_ineq

    def evaluate(self, x: np.ndarray) -> Any:
        e = self.p.evaluate(x)
        self.n += 1
        ok = e.violation() <= FEAS and abs(e.f - self.p.f_star) <= self.rel_tol * abs(self.p.f_star)
        if ok and self.first is None:
            self.first = self.n
        return e


def _tpep(c: _Counter, seed: int, budget: int) -> None:
    minimize_problem(c, c.p.bounds, seed=seed, max_evals=budget)


def _de(c: _Counter, seed: int, budget: int) -> None:
    from scipy.optimize import NonlinearConstraint, differential_evolution

    cons = []
    if c.n_eq:
        cons.append(NonlinearConstraint(lambda x: np.array(c.p.evaluate(x).h), 0.0, 0.0))
    if c.n_ineq:
        cons.append(NonlinearConstraint(lambda x: np.array(c.p.evaluate(x).g), -np.inf, 0.0))
    popsize = 15
    d = len(c.p.bounds)
    maxiter = max(1, budget // (popsize * d) - 1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        differential_evolution(
            lambda x: c.evaluate(x).f, c.p.bounds, constraints=cons, seed=seed, maxiter=maxiter,
            popsize=popsize, tol=0, atol=0, polish=False,
        )  # fmt: skip


def _cma(c: _Counter, seed: int, budget: int) -> None:
    import cma

    lo = np.array([b[0] for b in c.p.bounds])
    hi = np.array([b[1] for b in c.p.bounds])
    rng = np.random.default_rng(seed)
    x0 = lo + rng.random(len(lo)) * (hi - lo)

    def cons(x: np.ndarray) -> list[float]:
        e = c.p.evaluate(x)
        return [*(h for h in e.h), *(-h for h in e.h), *e.g]

    opts = {
        "bounds": [lo.tolist(), hi.tolist()],
        "maxfevals": budget,
        "seed": seed + 1,
        "verbose": -9,
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cma.fmin_con2(
            lambda x: c.evaluate(np.asarray(x)).f,
            x0,
            0.3 * float(np.mean(hi - lo)),
            cons,
            options=opts,
        )


SOLVERS = {"tpep": _tpep, "scipy-de": _de, "cma-es": _cma}


def run(seeds: int = 5, budget: int = 20_000) -> dict[str, Any]:
    """Run every solver on every problem; return per (problem, solver) the success rate etc."""
    out: dict[str, Any] = {}
    for pname, (problem, rel_tol) in PROBLEMS.items():
        for sname, solver in SOLVERS.items():
            firsts, times = [], []
            for seed in range(seeds):
                c = _Counter(problem, rel_tol)
                t0 = time.perf_counter()
                with contextlib.suppress(Exception):  # a solver that crashes counts as a failure
                    solver(c, seed, budget)
                times.append(time.perf_counter() - t0)
                if c.first is not None and c.first <= budget:
                    firsts.append(c.first)
            out[f"{pname}/{sname}"] = {
                "success_rate": len(firsts) / seeds,
                "evals_to_success_median": float(np.median(firsts)) if firsts else math.nan,
                "wall_time_s_median": float(np.median(times)),
            }
    return out


def table(results: dict[str, Any]) -> str:
    """Markdown table of :func:`run`'s results."""
    lines = [
        "| problem | solver | success rate | evals to success (median) | wall time [s] |",
        "|---|---|---|---|---|",
    ]
    for key, r in results.items():
        p, s = key.split("/")
        ev = (
            "-"
            if math.isnan(r["evals_to_success_median"])
            else f"{r['evals_to_success_median']:.0f}"
        )
        lines.append(
            f"| {p} | {s} | {r['success_rate']:.0%} | {ev} | {r['wall_time_s_median']:.2f} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    res = run()
    print(table(res))
