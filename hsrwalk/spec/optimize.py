"""The optimisation spec: paper eq. (8), the CPG tuned by TPEP on the walking robot."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import model_validator

from hsrwalk.spec.base import SpecModel, check_order, field, load_spec
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.disturbance import DisturbanceSpec, check_disturbances
from hsrwalk.spec.gait import GaitSpec
from hsrwalk.spec.imported import ROBOT_PATHS, AnyRobotSpec
from hsrwalk.spec.replicate import ReplicateSpec
from hsrwalk.spec.sim import SimSpec

#: The decision vector of eq. (8), in order.
DECISION = ("c", "tau", "tau_prime", "a", "k_com", "k_foot")


class Bound(SpecModel):
    """A box bound of one decision variable (units as the variable's)."""

    low: float = field("Lower bound")
    high: float = field("Upper bound")

    @model_validator(mode="after")
    def _ordered(self) -> Bound:
        check_order(self.low, self.high, ("low", "high"))
        return self


class DecisionBounds(SpecModel):
    """Bounds of x = (c, tau, tau', a, k_com, k_foot)."""

    c: Bound = field("External input c [1]")
    tau: Bound = field("tau [s]")
    tau_prime: Bound = field("tau' [s]")
    a: Bound = field("Asymmetry a [1]")
    k_com: Bound = field("Feedback gain k_com [1/N]")
    k_foot: Bound = field("Feedback gain k_foot [1/N]")

    @model_validator(mode="after")
    def _positive(self) -> DecisionBounds:
        for name in ("c", "tau", "tau_prime", "a"):
            b: Bound = getattr(self, name)
            if b.low <= 0:
                raise ValueError(f"{name}.low must be > 0 (the CPG needs it positive), got {b.low}")
        return self

    def as_list(self) -> list[tuple[float, float]]:
        """(low, high) per decision variable, in :data:`DECISION` order."""
        return [(getattr(self, n).low, getattr(self, n).high) for n in DECISION]


class TpepSpec(SpecModel):
    """TPEP settings (see :class:`hsrwalk.optim.tpep.TpepOptions`)."""

    max_evals: int = field(
        "Evaluation budget: candidates scored (each walks every replicate)", "1", ge=2
    )
    population: int = field("Phase-1 population mu", "1", default=12, ge=2)
    phase2_population: int = field("Phase-2 population", "1", default=6, ge=2)
    tournament: int = field(
        "Opponents per individual in the stochastic tournament", "1", default=6, ge=1
    )
    phase1_fraction: float = field(
        "Share of the budget spent in phase 1", "1", default=0.5, ge=0, le=1
    )
    penalty: float = field(
        "Phase-1 penalty weight r on the squared violations", "N", default=1e5, gt=0
    )
    inner_generations: int = field(
        "Phase-2 generations between multiplier updates", "1", default=4, ge=1
    )
    penalty2_init: float = field("Phase-2 initial penalty s", "N", default=1e3, gt=0)
    sigma_init: float = field(
        "Initial mutation step, as a fraction of each variable's range", "1", default=0.1, gt=0
    )
    include_start: bool = field(
        "Put the base CPG parameters (cpg:, e.g. the paper's Table 3) into the first population; the "
        "rest is uniform in the bounds",
        default=False,
    )
    feasibility_tol: float = field(
        "An individual counts as feasible when every |c_i| is at most this: the normalised constraints "
        "are measured on 5 ms samples (0.6 % of Tss, 1.25 % of Tds)",
        "1",
        default=0.01,
        gt=0,
    )
    normalise: bool = field(
        "Weigh each constraint's penalty by its median violation in the first population "
        "(TpepOptions.normalise)",
        default=True,
    )
    epsilon_quantile: float = field(
        "Phase 1 ignores violations below an epsilon falling from this quantile of the first "
        "population's violations to 0 (TpepOptions.epsilon_quantile; 0: off)",
        "1",
        default=0.2,
        ge=0,
        le=1,
    )
    restarts: int = field(
        "Phase 2 runs, each from another phase-1 elite (TpepOptions.restarts)", "1", default=2, ge=1
    )
    final_fraction: float = field(
        "Share of phase 2 spent at the end with a step shrinking to sigma_final "
        "(TpepOptions.final_fraction)",
        "1",
        default=0.3,
        ge=0,
        lt=1,
    )
    run_budget: int = field(
        "Evaluations of the first of the growing runs (TpepOptions.run_budget; 0: one run)",
        "1",
        default=600,
        ge=0,
    )
    local_search: bool = field(
        "Open each run's final stage with the SQP refinement on finite differences "
        "(TpepOptions.local_search); off where the objective is chaotic at the difference step",
        default=True,
    )


class OptimizeSpec(SpecModel):
    """The CPG optimisation: minimise f = sum |F_l + F_r - m g| + P over a seven-step walk with
    feedback, subject to the twelve equality constraints c1..c12 (paper eq. 8)."""

    robot: AnyRobotSpec = field(
        "The robot, parametric or imported (kind: imported), or a path to its YAML (relative to this "
        "file; an imported spec's own paths are relative to its YAML)"
    )
    sim: SimSpec = field(
        "Physics settings (engine, time step, contact, FSRs)", default_factory=SimSpec
    )
    gait: GaitSpec = field("The walk each evaluation simulates", default_factory=GaitSpec)
    cpg: CpgParams = field(
        "Base CPG parameters: Table 1's weights and the start of the search (or a path)"
    )
    bounds: DecisionBounds = field("Box bounds of the decision vector")
    fall_penalty: float = field(
        "P of eq. (8), added when the robot falls or meets the singularity (the paper's value is lost)",
        "N",
        default=1e5,
        ge=0,
    )
    cpg_warmup: float = field("Open-loop CPG time before each walk", "s", default=3.6, ge=0)
    disturbances: DisturbanceSpec = field(
        "Terrain and pushes that disturb every walk (default: flat ground, no push)",
        default_factory=DisturbanceSpec,
    )
    replicates: ReplicateSpec = field(
        "K paired replicates: every candidate walks the same K micro-perturbed copies and is scored"
        " by their mean f (also a bare count); each evaluation then costs K walks",
        default_factory=lambda: ReplicateSpec(n=2),
    )
    validation_replicates: int = field(
        "After the search, the optimum and the base parameters (cpg:, e.g. Table 3) walk this many"
        " paired replicates, for their f with intervals (0: skip)",
        "1",
        default=8,
        ge=0,
    )
    tpep: TpepSpec = field("Optimiser settings")
    presolve: int = field(
        "Open-loop CPG runs of the feasibility presolve, whose result joins TPEP's first population"
        " twice (feedback gains 0 and the base's; hsrwalk.experiment.presolve); 0: off",
        "1",
        default=2000,
        ge=0,
    )
    seed: int = field("Seed of every random choice", "1", default=0, ge=0)
    backend: Literal["serial", "pool", "ray"] = field("Where walks are simulated", default="pool")
    workers: int | None = field(
        "Worker processes (pool) or CPUs (local Ray); default one per core", "1", default=None, ge=1
    )
    ray_address: str | None = field(
        "Address of an existing Ray cluster; none starts a local one", default=None
    )

    @model_validator(mode="after")
    def _disturbed(self) -> OptimizeSpec:
        check_disturbances(self.disturbances, self.robot, self.sim, self.gait)
        return self


def load_optimize(path: str | Path, overrides: dict[str, Any] | None = None) -> OptimizeSpec:
    """Load a OptimizeSpec file; ``robot:`` and ``cpg:`` may be paths relative to it (see
    :func:`hsrwalk.spec.base.load_spec`)."""
    return load_spec(OptimizeSpec, path, overrides, resolve=ROBOT_PATHS)
