"""Standard constrained test problems with known optima, as picklable batch problems.

- Bracken-McCormick: min (x1-2)^2 + (x2-1)^2, x1 - 2 x2 + 1 = 0, x1^2/4 + x2^2 <= 1; f* = 1.393465.
- g06 (CEC 2006): min (x1-10)^3 + (x2-20)^3, two non-convex inequalities; f* = -6961.81388.
- g11 (CEC 2006): min x1^2 + (x2-1)^2, x2 - x1^2 = 0; f* = 0.7499 (0.75).
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from hsrwalk.optim.problem import Evaluation, Vec


@dataclass(frozen=True)
class BrackenMcCormick:
    """Bracken and McCormick (1968); equality and inequality constraint."""

    n_eq: int = 1
    n_ineq: int = 1
    bounds: tuple[tuple[float, float], ...] = ((-10.0, 10.0), (-10.0, 10.0))
    f_star: float = 1.393465

    def evaluate(self, x: Vec) -> Evaluation:
        return Evaluation(
            (x[0] - 2) ** 2 + (x[1] - 1) ** 2,
            (x[0] - 2 * x[1] + 1,),
            (x[0] ** 2 / 4 + x[1] ** 2 - 1,),
        )


@dataclass(frozen=True)
class G06:
    """CEC 2006 g06: a thin crescent; the optimum sits where both constraints are active."""

    n_eq: int = 0
    n_ineq: int = 2
    bounds: tuple[tuple[float, float], ...] = ((13.0, 100.0), (0.0, 100.0))
    f_star: float = -6961.81388

    def evaluate(self, x: Vec) -> Evaluation:
        return Evaluation(
            (x[0] - 10) ** 3 + (x[1] - 20) ** 3,
            (),
            (-((x[0] - 5) ** 2) - (x[1] - 5) ** 2 + 100, (x[0] - 6) ** 2 + (x[1] - 5) ** 2 - 82.81),
        )


@dataclass(frozen=True)
class G11:
    """CEC 2006 g11: one equality constraint, two symmetric optima."""

    n_eq: int = 1
    n_ineq: int = 0
    bounds: tuple[tuple[float, float], ...] = ((-1.0, 1.0), (-1.0, 1.0))
    f_star: float = 0.7499

    def evaluate(self, x: Vec) -> Evaluation:
        return Evaluation(x[0] ** 2 + (x[1] - 1) ** 2, (x[1] - x[0] ** 2,))


@dataclass(frozen=True)
class Faulty:
    """A test problem whose evaluations fail on purpose (to exercise the backends' retries).

    Attributes:
        inner: The problem to evaluate.
        raise_above: Raise for x[0] above this (every time).
        die_marker: If set, the first evaluation that finds this file missing creates it and kills
            its own process (``os._exit``), as a crashing simulation would.
    """

    inner: BrackenMcCormick = BrackenMcCormick()
    raise_above: float = np.inf
    die_marker: str | None = None
    n_eq: int = 1
    n_ineq: int = 1

    def evaluate(self, x: Vec) -> Evaluation:
        if x[0] > self.raise_above:
            raise RuntimeError(f"simulated failure at x0={x[0]:.3f}")
        if self.die_marker is not None and not os.path.exists(self.die_marker):
            with open(self.die_marker, "w") as fh:
                fh.write("died\n")
            os._exit(17)
        return self.inner.evaluate(x)


PROBLEMS = {"bracken-mccormick": BrackenMcCormick(), "g06": G06(), "g11": G11()}
