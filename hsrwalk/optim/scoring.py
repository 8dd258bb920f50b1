"""Scoring an optimiser on a benchmark with a known optimum: feasible, success, evaluations to success.

A point is *feasible* when every ``|h| <= 1e-4`` and every ``g <= 1e-4``; it is a *success* when it is
feasible and ``f - f* <= 1e-4 * max(1, |f*|)``. The test is one-sided on purpose: a point within the
feasibility tolerance may lie below a published f* of an exactly feasible optimum by more than the
tolerance (on Bracken-McCormick, a violation of 1e-4 of the active inequality lowers f by 2.6e-4,
twice the tolerance 1.4e-4), and such a point has found the optimum, not missed it. :class:`Observed` wraps a problem and watches every
evaluation the optimiser asks for, so that any optimiser (TPEP, scipy, cma, pymoo) is scored the same
way: by the best point it evaluated (feasible beats infeasible, then lower f, then lower violation)
and by the first evaluation that was a success.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hsrwalk.optim.benchmarks import Benchmark
from hsrwalk.optim.problem import Evaluation, Vec

#: Largest |h| and g of a feasible point.
FEAS_TOL = 1e-4
#: Largest |f - f*| of a success, relative to max(1, |f*|).
REL_TOL = 1e-4


def tolerance(f_star: float) -> float:
    """The largest error |f - f*| of a success: 1e-4 max(1, |f*|)."""
    return REL_TOL * max(1.0, abs(f_star))


def is_feasible(e: Evaluation) -> bool:
    """Whether every |h| and every g is at most :data:`FEAS_TOL` (a failed evaluation is not)."""
    return e.violation() <= FEAS_TOL


def is_success(e: Evaluation, f_star: float) -> bool:
    """Whether ``e`` is feasible and at most :func:`tolerance` above ``f_star``."""
    return is_feasible(e) and e.f - f_star <= tolerance(f_star)


def _better(a: Evaluation, b: Evaluation | None) -> bool:
    if b is None:
        return True
    fa, fb = is_feasible(a), is_feasible(b)
    if fa and fb:
        return a.f < b.f
    if fa != fb:
        return fa
    return a.violation() < b.violation()


class Observed:
    """A benchmark that records what an optimiser evaluates on it (a :class:`Problem`).

    Attributes:
        benchmark: The problem.
        n_evals: Evaluations asked for so far.
        first_success: The 1-based index of the first successful evaluation, or None.
        best: The best evaluation so far (see the module docstring), or None.
        best_x: Its decision vector.
    """

    def __init__(self, benchmark: Benchmark) -> None:
        self.benchmark = benchmark
        self.n_eq, self.n_ineq = benchmark.n_eq, benchmark.n_ineq
        self.n_evals = 0
        self.first_success: int | None = None
        self.best: Evaluation | None = None
        self.best_x: Vec | None = None

    def evaluate(self, x: Vec) -> Evaluation:
        """Evaluate ``x`` and record it."""
        e = self.benchmark.evaluate(x)
        self.n_evals += 1
        if self.first_success is None and is_success(e, self.benchmark.f_star):
            self.first_success = self.n_evals
        if _better(e, self.best):
            self.best, self.best_x = e, np.array(x, dtype=float)
        return e


@dataclass(frozen=True)
class Score:
    """One optimiser run on one benchmark.

    Attributes:
        problem: Benchmark name.
        seed: The run's seed.
        n_evals: Evaluations used.
        feasible: Whether the best evaluated point is feasible.
        success: Whether the best evaluated point is a success.
        error: |f - f*| of the best point (inf if none is feasible).
        violation: The best point's largest violation.
        evals_to_success: Index of the first successful evaluation, or None.
    """

    problem: str
    seed: int
    n_evals: int
    feasible: bool
    success: bool
    error: float
    violation: float
    evals_to_success: int | None


def score(observed: Observed, seed: int) -> Score:
    """The :class:`Score` of the run that ``observed`` watched."""
    b, best = observed.benchmark, observed.best
    feasible = best is not None and is_feasible(best)
    return Score(
        problem=b.name,
        seed=seed,
        n_evals=observed.n_evals,
        feasible=feasible,
        success=best is not None and is_success(best, b.f_star),
        error=abs(best.f - b.f_star) if (best is not None and feasible) else math.inf,
        violation=best.violation() if best is not None else math.inf,
        evals_to_success=observed.first_success,
    )
