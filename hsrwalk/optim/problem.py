"""Optimisation problems: an objective with equality (h = 0) and inequality (g <= 0) constraints.

A :class:`Problem` evaluates one decision vector into an :class:`Evaluation`; the optimiser asks a
backend to evaluate a whole population, so that an expensive problem (one walking simulation gives the
objective and all twelve constraints) runs its simulation once per individual. Problems must be
picklable to run in worker processes or Ray tasks.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]


@dataclass(frozen=True)
class Evaluation:
    """The objective and constraint values of one individual.

    Attributes:
        f: Objective.
        h: Equality constraint values (feasible at 0).
        g: Inequality constraint values (feasible at <= 0).
        failed: Why the evaluation failed (the individual is then infeasible), or None.
        info: Problem-specific extras kept with the individual (e.g. the walk's outcome).
    """

    f: float
    h: tuple[float, ...] = ()
    g: tuple[float, ...] = ()
    failed: str | None = None
    info: dict[str, object] = field(default_factory=dict)

    def violation(self, tol_eq: float = 0.0) -> float:
        """Largest constraint violation: max(|h| - tol_eq, g, 0); infinite for a failed evaluation."""
        if self.failed is not None or not math.isfinite(self.f):
            return math.inf
        worst = 0.0
        for v in self.h:
            worst = max(worst, abs(v) - tol_eq)
        for v in self.g:
            worst = max(worst, v)
        return worst if math.isfinite(worst) else math.inf


def failed_evaluation(reason: str, n_eq: int, n_ineq: int) -> Evaluation:
    """An infeasible evaluation recording why it failed."""
    return Evaluation(math.inf, (math.inf,) * n_eq, (math.inf,) * n_ineq, failed=reason)


class Problem(Protocol):
    """A constrained problem: ``evaluate(x)`` gives the objective and all constraints at once."""

    @property
    def n_eq(self) -> int:
        """Number of equality constraints."""
        ...

    @property
    def n_ineq(self) -> int:
        """Number of inequality constraints."""
        ...

    def evaluate(self, x: Vec) -> Evaluation:
        """Evaluate one decision vector."""
        ...


def part_of(problem: Problem, x: Vec) -> tuple[Problem, Vec]:
    """The problem a worker needs for evaluating ``x``, and the ``x`` to give it: a problem with
    ``part(x)`` (a batch of walks, whose decision vector is an index) is cut down to that one
    evaluation, so that a process pool ships one walk's spec per task, not the whole batch's;
    any other problem is itself."""
    part = getattr(problem, "part", None)
    return part(x) if callable(part) else (problem, x)


@dataclass(frozen=True)
class FunctionProblem:
    """A problem made of scalar callables (``minimize``'s notebook interface).

    Attributes:
        fun: Objective f(x).
        eq_constraints: Callables h(x) = 0.
        ineq_constraints: Callables g(x) <= 0.
    """

    fun: Callable[[Vec], float]
    eq_constraints: Sequence[Callable[[Vec], float]] = ()
    ineq_constraints: Sequence[Callable[[Vec], float]] = ()

    @property
    def n_eq(self) -> int:
        return len(self.eq_constraints)

    @property
    def n_ineq(self) -> int:
        return len(self.ineq_constraints)

    def evaluate(self, x: Vec) -> Evaluation:
        return Evaluation(
            float(self.fun(x)),
            tuple(float(h(x)) for h in self.eq_constraints),
            tuple(float(g(x)) for g in self.ineq_constraints),
        )
