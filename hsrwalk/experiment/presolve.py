"""A feasible start for the walk optimisation, found on the CPG alone (no walking).

[Reconstructed: the paper is silent on how TPEP's first population is drawn.] The twelve equality
constraints c1..c12 of eq. (8) are measured on the CPG outputs o1, o2 only. Without feedback
(k_com = k_foot = 0) the CPG inside a walk runs open loop, so its constraints are those of
:func:`~hsrwalk.cpg.matsuoka.run_open_loop` from the walk's start state over the walk's CPG time:
no physics is needed to evaluate them (0.4 ms, the CPG's compiled open loop, against 0.25 s for a
MuJoCo walk). :func:`presolve` minimises max |c_i| over (c, tau, tau', a) within the spec's bounds
with TPEP itself (unconstrained), from the base parameters; the walk optimisation then puts the result into its first population twice, with
the feedback gains at zero (feasible as found) and at the base parameters' gains. Measured on the
shipped optimisation spec: Table 3's max |c| is 0.038 open loop; 2000 presolve evaluations (about
1.2 s on one core) reach 0.0028, inside the 1 % tolerance that 480 walks of TPEP never reached.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hsrwalk.cpg.analysis import analyze
from hsrwalk.cpg.matsuoka import run_open_loop
from hsrwalk.optim.problem import Vec
from hsrwalk.optim.tpep import minimize
from hsrwalk.sim.walk.vertical import cpg_start_state
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.optimize import DECISION, OptimizeSpec

#: The decision variables the presolve sets (the oscillator's; the gains stay out of it).
OSCILLATOR = DECISION[:4]


@dataclass(frozen=True)
class Presolve:
    """The outcome of :func:`presolve`.

    Attributes:
        x: (c, tau, tau', a) found.
        max_violation: Its open-loop max |c_i| [1].
        base_violation: The base parameters' open-loop max |c_i| [1].
        n_evals: Open-loop CPG runs used.
    """

    x: tuple[float, float, float, float]
    max_violation: float
    base_violation: float
    n_evals: int

    def starts(self, base: CpgParams) -> tuple[tuple[float, ...], ...]:
        """Decision vectors for TPEP's first population: the found oscillator with the feedback
        gains at zero, and with the base parameters' gains."""
        return ((*self.x, 0.0, 0.0), (*self.x, base.k_com, base.k_foot))


def open_loop_constraints(spec: OptimizeSpec, params: CpgParams) -> Vec:
    """c1..c12 of the CPG run open loop over the walk's CPG time, from the walk's start state.

    The CPG of a walk steps from the last weight-shift sample through the n single and n - 1
    double supports: n Tss + (n - 1) Tds + one sample.
    """
    g, dt = spec.gait, spec.sim.control_period
    cmd = g.command
    duration = g.n_steps * cmd.single_support + (g.n_steps - 1) * cmd.double_support + dt
    start = cpg_start_state(params, spec.cpg_warmup, dt)
    trace = run_open_loop(params, duration, dt, start)
    return np.asarray(analyze(trace, cmd.single_support, cmd.double_support).constraints)


def presolve(spec: OptimizeSpec, max_evals: int) -> Presolve:
    """Minimise the open-loop max |c_i| over the oscillator's parameters by TPEP (see the module
    docstring), from the base parameters, with the spec's seed.

    Args:
        spec: The optimisation spec (bounds, gait, base CPG, seed).
        max_evals: Open-loop CPG runs.
    """
    base = spec.cpg.model_copy(update={"k_com": 0.0, "k_foot": 0.0})

    def violation(x: Vec) -> float:
        params = base.model_copy(update={n: float(v) for n, v in zip(OSCILLATOR, x, strict=True)})
        return float(np.max(np.abs(open_loop_constraints(spec, params))))

    x0 = tuple(float(getattr(base, n)) for n in OSCILLATOR)
    r = minimize(  # one run, no SQP refinement: max |c_i| is not smooth (issue 15's scheme)
        violation, spec.bounds.as_list()[:4], seed=spec.seed, max_evals=max_evals, initial=(x0,),
        local_search=False, run_budget=0,
    )  # fmt: skip
    x = tuple(float(v) for v in r.x)
    assert len(x) == 4
    return Presolve((x[0], x[1], x[2], x[3]), r.fun, violation(np.array(x0)), r.n_evals)
