"""Paper eq. (8) as an optimisation problem: one walk per decision vector gives f and c1..c12."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hsrwalk.cpg.analysis import analyze
from hsrwalk.optim.problem import Evaluation, Vec
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.sim.walk.scoring import WalkMetrics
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
        disturbances=spec.disturbances,
        seed=spec.seed,
    )


@dataclass(frozen=True)
class CpgWalkProblem:
    """Minimise f = mean over K replicates of (sum |F_l + F_r - m g| + P) s.t. c1..c12 = 0 (eq. 8).

    Every candidate walks the same K paired replicates (``spec.replicates``: replicate 0 is the
    unperturbed robot), so that candidates are compared on common random numbers. P (a fall or the
    singularity) is added per replicate that did not complete. [Reconstructed choice] The twelve
    constraints are measured on the CPG outputs o1, o2 of replicate 0's walk, with the feedback
    acting: the CPG's timing is what they constrain, and the micro-perturbations move it by far
    less than the 1 % feasibility tolerance. Picklable, for worker processes and Ray tasks.
    """

    spec: OptimizeSpec
    n_eq: int = 12
    n_ineq: int = 0

    def evaluate(self, x: Vec) -> Evaluation:
        from hsrwalk.experiment.replicates import perturbed, replicates

        params = params_of(self.spec.cpg, x)
        walk = walk_of(self.spec, params)
        results = [
            rollout(perturbed(walk, r), keep_trace=False) for r in replicates(self.spec.replicates)
        ]
        g = self.spec.gait.command
        trace = results[0].cpg_trace
        analysis = analyze(trace, g.single_support, g.double_support) if len(trace) else None
        h = tuple(float(v) for v in analysis.constraints) if analysis is not None else (1e3,) * 12
        scores = [self._score(r.metrics) for r in results]
        f = float(np.mean(scores))
        m = results[0].metrics.to_dict()
        info = {k: m[k] for k in ("outcome", "f_N", "zmp_var_x_cm2", "zmp_var_y_cm2", "n_steps")}
        info |= {"f_replicates_N": scores, "completed": sum(_done(r.metrics) for r in results)}
        return Evaluation(f, h, (), None, info)

    def _score(self, m: WalkMetrics) -> float:
        return m.f_N + (0.0 if _done(m) else self.spec.fall_penalty)


def _done(m: WalkMetrics) -> bool:
    return m.outcome == "completed"


def as_list(x: Vec) -> list[float]:
    """A decision vector as plain floats."""
    return [float(v) for v in np.asarray(x)]
