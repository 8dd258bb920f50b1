"""Paper eq. (8) as an optimisation problem: one walk per decision vector gives f and c1..c12."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hsrwalk.cpg.analysis import analyze
from hsrwalk.optim.problem import Evaluation, Vec
from hsrwalk.sim.rollout import rollout
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.optimize import DECISION, OptimizeSpec
from hsrwalk.spec.walk import WalkSpec


def params_of(base: CpgParams, x: Vec) -> CpgParams:
    """The CPG parameters with the decision vector x = (c, tau, tau', a, k_com, k_foot) set."""
    return base.model_copy(update={n: float(v) for n, v in zip(DECISION, x, strict=True)})


def walk_of(spec: OptimizeSpec, params: CpgParams) -> WalkSpec:
    """The walk an evaluation simulates: the CPG with feedback, at the spec's command state."""
    return WalkSpec(
        robot=spec.robot,
        sim=spec.sim,
        gait=spec.gait,
        condition="cpg-feedback",
        cpg=params,
        cpg_warmup=spec.cpg_warmup,
        seed=spec.seed,
    )


@dataclass(frozen=True)
class CpgWalkProblem:
    """Minimise f = sum |F_l + F_r - m g| + P (fall or singularity) s.t. c1..c12 = 0 (eq. 8).

    The constraints are measured on the CPG outputs o1, o2 during the walk, with the feedback acting
    (the walk is what the CPG must fit). Picklable, for worker processes and Ray tasks.
    """

    spec: OptimizeSpec
    n_eq: int = 12
    n_ineq: int = 0

    def evaluate(self, x: Vec) -> Evaluation:
        params = params_of(self.spec.cpg, x)
        result = rollout(walk_of(self.spec, params), keep_trace=False)
        m = result.metrics
        g = self.spec.gait.command
        analysis = (
            analyze(result.cpg_trace, g.single_support, g.double_support)
            if len(result.cpg_trace)
            else None
        )
        h = tuple(float(v) for v in analysis.constraints) if analysis is not None else (1e3,) * 12
        failed = m["outcome"] not in ("completed",)
        f = float(m["f_N"]) + (self.spec.fall_penalty if failed else 0.0)  # type: ignore[arg-type]
        info = {k: m[k] for k in ("outcome", "f_N", "zmp_var_x_cm2", "zmp_var_y_cm2", "n_steps")}
        return Evaluation(f, h, (), None, info)


def as_list(x: Vec) -> list[float]:
    """A decision vector as plain floats."""
    return [float(v) for v in np.asarray(x)]
