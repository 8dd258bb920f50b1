"""Two-phase evolutionary programming (TPEP) for constrained optimisation (Kim & Myung, IEEE TEC 1997).

Phase 1 is standard evolutionary programming on a penalised objective
``F(x) = f(x) + r * (sum h_i^2 + sum max(0, g_j)^2)``. Phase 2 starts from phase 1's best individuals
and runs EP on the augmented Lagrangian

    L(x) = f(x) + sum_i (lambda_i h_i + s_i/2 h_i^2)
                + sum_j s_j/2 (max(0, g_j + lambda_j/s_j)^2 - (lambda_j/s_j)^2),

updating the multipliers from the best individual, ``lambda_i += s_i h_i``,
``lambda_j = max(0, lambda_j + s_j g_j)``, and raising the penalty ``s`` of a constraint by
``penalty_growth`` while its violation does not fall below a quarter of what it was.

Reconstructed details (the paper's text is not available here; method notes section 4), each an option:
- Gaussian mutation with self-adaptive step sizes (log-normal, tau = 1/sqrt(2 sqrt(n)),
  tau' = 1/sqrt(2n)), children reflected into the box bounds;
- (mu + mu) stochastic tournament selection with ``tournament`` opponents per individual;
- the switch to phase 2 after ``phase1_fraction`` of the evaluation budget;
- ``initial``: known points placed in the first population (the rest is uniform in the bounds);
- phase 2's schedule: an outer loop of multiplier updates, each after ``inner_generations`` EP
  generations at fixed multipliers (markedly more robust than updating every generation).

Reconstructed for accuracy (issue 15; the paper is silent on all of them; each is an option, measured
on the constrained suite of :mod:`hsrwalk.optim.benchmarks` by ``python -m bench --only
optimizers-comparison``, and :data:`OPTIONS_1997` turns them all off):
- ``normalise``: each constraint's penalty, in both phases, is weighted by 1/scale_i^2, scale_i its
  median violation in the first population over the geometric mean of those medians (badly scaled
  equalities, as in g21, otherwise leave the small ones unmet);
- ``epsilon_quantile``, ``epsilon_power``: an epsilon-feasibility schedule in phase 1 (after Takahama
  & Sakai 2006): violations below eps_i(t) = eps0_i (1 - t/T1)^p are not penalised, eps0_i the
  ``epsilon_quantile`` of the first population's scaled violations, falling to 0 at the switch to
  phase 2; the population first spreads along thin equality manifolds towards low f;
- ``penalty_hold_feasible``: a constraint whose violation is already within ``feasibility_tol`` keeps
  its penalty s (growing it makes the Lagrangian ill-conditioned and the multiplier updates noise);
  ``penalty_growth`` 2 up to ``penalty_max`` 1e8 (scaled by 1/scale_i^2) every ``inner_generations``
  50 (the 1997 reconstruction: 10, 1e10, 15);
- ``sigma_floor``, ``sigma_floor_end``: a dynamic lower bound of the self-adapted steps, falling
  geometrically from ``sigma_floor`` to ``sigma_floor_end`` of each variable's range over the budget
  before the final phase (self-adaptation under (mu + mu) tournaments collapses the steps long
  before the optimum: after Liang, Yao & Newton 2001);
- ``restarts``, ``elite_distance``: phase 2's budget (less the final phase) is split into
  ``restarts`` runs, each from another phase-1 elite (greedily the best that lie ``elite_distance``
  of the box diagonal apart) with its phase-1 neighbours, fresh multipliers and penalties; the best
  run's state goes on into the final phase;
- ``final_fraction``, ``sigma_final``: the last share of phase 2 is EP on the Lagrangian with steps
  no longer self-adapted but shrinking geometrically from the population's median step to
  ``sigma_final`` of the range.

Added for issue 28 (where issue 15's TPEP lost to CMA-ES and ISRES: its steps ride the floor's
budget-long schedule, so precision comes only late in the budget, and isotropic steps cannot follow
thin equality manifolds; :data:`OPTIONS_ISSUE15` turns both off):
- ``run_budget``, ``run_growth``, ``run_population_growth``: the budget is spent in runs of the whole
  two-phase scheme, run k with ``run_budget`` run_growth^k evaluations (the last run all that remains
  once the next would not fit) and populations grown by run_population_growth^k, each from its own
  uniform first population (holding ``initial``): restarts with a growing population after IPOP
  (A. Auger and N. Hansen, "A restart CMA evolution strategy with increasing population size", IEEE
  CEC 2005). Each run's schedules (phase-1 share, epsilon, step floor, restarts, final phase) are
  fractions of its own budget; ``run_budget`` 0 is one run over the whole budget;
- ``local_search``, ``local_step``, ``local_tolerance``: each run's final stage opens with a local
  refinement of the run's best individual by SQP on forward differences (step ``local_step`` of
  each range; :mod:`hsrwalk.optim.sqp`: Powell 1978, the equality step a Newton projection onto the
  manifold as in Chootinan & Chen 2006's repair), with |h| and g held within ``local_tolerance``
  ``feasibility_tol``, the feasibility the rule accepts; it stops when an iteration no longer fits in
  the run, the step falls below 1e-10 of the range, or after two iterations without a decrease of
  the l1 merit; the final stage's EP then spends the rest of the run from a population holding the
  refined point (Lamarckian).

With the defaults, on the 15-problem suite at 100,000 evaluations, TPEP reaches the published optimum
on 14 problems in one of two seeds (12 with :data:`OPTIONS_ISSUE15`, 5 with :data:`OPTIONS_1997`);
see docs/tpep.md (TPEP on constrained benchmarks).

Reproducibility: generation k draws all its random numbers from ``numpy.random.default_rng([seed, k])``
and a population is evaluated as a whole, its results placed by index, so that the result is
bit-identical whatever the backend or the number of workers. With ``checkpoint`` set, the complete
state is written atomically after every generation, and ``resume=True`` continues from it to the same
result as an uninterrupted run.
"""

from __future__ import annotations

import math
import pickle
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hsrwalk.errors import CheckpointError, OptionsError
from hsrwalk.io import atomic_write
from hsrwalk.optim import sqp
from hsrwalk.optim.evaluators import Evaluator, SerialEvaluator
from hsrwalk.optim.problem import Evaluation, FunctionProblem, Problem, Vec

CHECKPOINT_VERSION = 3


@dataclass(frozen=True)
class TpepOptions:
    """TPEP settings (see the module docstring for the reconstructed and added ones).

    The issue-28 fields: ``run_budget`` (evaluations of the first run; 0: one run), ``run_growth``
    (budget factor per run), ``run_population_growth`` (population factor per run), ``local_search``
    (SQP refinement opening each run's final stage), ``local_step`` (its difference step, fraction of
    each range) and ``local_tolerance`` (the share of ``feasibility_tol`` its |h| and g may use).
    """

    population: int = 30
    tournament: int = 10
    phase1_fraction: float = 0.4
    penalty: float = 1e3
    phase2_population: int = 15
    inner_generations: int = 50
    penalty2_init: float = 10.0
    penalty_growth: float = 2.0
    penalty_max: float = 1e8
    sigma_init: float = 0.1
    sigma_min: float = 1e-12
    feasibility_tol: float = 1e-6
    phase2_sigma: str = "spread"
    initial: tuple[tuple[float, ...], ...] = ()
    normalise: bool = True
    epsilon_quantile: float = 0.2
    epsilon_power: float = 5.0
    penalty_hold_feasible: bool = True
    sigma_floor: float = 0.01
    sigma_floor_end: float = 1e-5
    restarts: int = 2
    elite_distance: float = 0.1
    final_fraction: float = 0.3
    sigma_final: float = 1e-9
    run_budget: int = 600
    run_growth: float = 2.0
    run_population_growth: float = 1.5
    local_search: bool = True
    local_step: float = 1e-7
    local_tolerance: float = 0.9

    def __post_init__(self) -> None:
        if self.population < 2:
            raise OptionsError(f"population: must be >= 2, got {self.population}")
        if self.phase2_population < 2:
            raise OptionsError(f"phase2_population: must be >= 2, got {self.phase2_population}")
        if self.tournament < 1:
            raise OptionsError(f"tournament: must be >= 1, got {self.tournament}")
        if not 0.0 <= self.phase1_fraction <= 1.0:
            raise OptionsError(f"phase1_fraction: must be in [0, 1], got {self.phase1_fraction}")
        if self.phase2_sigma not in ("spread", "inherit"):
            raise OptionsError(
                f"phase2_sigma: must be 'spread' or 'inherit', got {self.phase2_sigma!r}"
            )
        if self.inner_generations < 1:
            raise OptionsError(f"inner_generations: must be >= 1, got {self.inner_generations}")
        if not 0.0 <= self.epsilon_quantile <= 1.0:
            raise OptionsError(f"epsilon_quantile: must be in [0, 1], got {self.epsilon_quantile}")
        if self.restarts < 1:
            raise OptionsError(f"restarts: must be >= 1, got {self.restarts}")
        if not 0.0 <= self.final_fraction < 1.0:
            raise OptionsError(f"final_fraction: must be in [0, 1), got {self.final_fraction}")
        if not 0.0 < self.sigma_final < 1.0:
            raise OptionsError(f"sigma_final: must be in (0, 1), got {self.sigma_final}")
        if self.run_budget != 0 and self.run_budget < 2 * self.population:
            raise OptionsError(
                f"run_budget: must be 0 or >= 2 population ({2 * self.population}), "
                f"got {self.run_budget}"
            )
        if self.run_growth < 1.0 or self.run_population_growth < 1.0:
            raise OptionsError("run_growth, run_population_growth: must be >= 1")
        if not 0.0 <= self.local_tolerance < 1.0:
            raise OptionsError(f"local_tolerance: must be in [0, 1), got {self.local_tolerance}")
        if not 0.0 < self.local_step < 0.5:
            raise OptionsError(f"local_step: must be in (0, 0.5), got {self.local_step}")


#: The options that issue 15 added or retuned, at the values that give back the scheme as first
#: reconstructed (before the constrained benchmark suite), for comparison and ablation.
OPTIONS_1997: dict[str, Any] = {
    "normalise": False,
    "epsilon_quantile": 0.0,
    "penalty_hold_feasible": False,
    "penalty_growth": 10.0,
    "penalty_max": 1e10,
    "inner_generations": 15,
    "sigma_floor": 0.0,
    "restarts": 1,
    "final_fraction": 0.0,
    "run_budget": 0,
    "local_search": False,
}

#: The options that issue 28 added, at the values that give back issue 15's defaults (one run over
#: the whole budget, no local refinement).
OPTIONS_ISSUE15: dict[str, Any] = {"run_budget": 0, "local_search": False}


@dataclass
class TpepResult:
    """The outcome of :func:`minimize`.

    Attributes:
        x: Best decision vector (feasible within ``feasibility_tol`` if any was; else least violating).
        fun: Its objective.
        max_violation: Its largest constraint violation.
        n_evals: Evaluations used (never more than ``max_evals``).
        history: Per generation: generation, phase, n_evals, best_f, max_violation, lambdas.
        evaluation: The best individual's full evaluation (constraint values, extras).
        failures: Evaluations that failed twice: generation, index, reason.
        multipliers: Final Lagrange multipliers (equality then inequality).
    """

    x: Vec
    fun: float
    max_violation: float
    n_evals: int
    history: list[dict[str, Any]]
    evaluation: Evaluation
    failures: list[dict[str, Any]] = field(default_factory=list)
    multipliers: Vec = field(default_factory=lambda: np.zeros(0))

    @property
    def success(self) -> bool:
        """Whether a feasible individual (within ``feasibility_tol``) was found."""
        return bool(self.history) and self.history[-1].get("feasible", False)


@dataclass
class _State:
    seed: int
    max_evals: int
    options: dict[str, Any]
    bounds: NDArray[np.float64]
    generation: int = 0
    phase: int = 1
    n_evals: int = 0
    X: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 0)))
    S: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 0)))
    E: list[Evaluation] = field(default_factory=list)
    lam: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    pen: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    prev_viol: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    inner: int = 0
    eps0: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    scale: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    p1_evals: int = 0
    p1_x: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 0)))
    p1_s: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 0)))
    p1_e: list[Evaluation] = field(default_factory=list)
    elites: list[int] = field(default_factory=list)
    restart: int = 0
    final: bool = False
    final_start: int = 0
    sigma_start: NDArray[np.float64] = field(default_factory=lambda: np.zeros(0))
    snapshot: dict[str, Any] | None = None
    best_x: NDArray[np.float64] | None = None
    best_e: Evaluation | None = None
    run: int = 0
    run_start: int = 0
    run_end: int = 0
    ep_end: int = 0
    pop: int = 0
    pop2: int = 0
    run_best_x: NDArray[np.float64] | None = None
    run_best_e: Evaluation | None = None
    local: dict[str, Any] | None = None
    history: list[dict[str, Any]] = field(default_factory=list)
    failures: list[dict[str, Any]] = field(default_factory=list)
    version: int = CHECKPOINT_VERSION


def _penalised(e: Evaluation, r: float, eps: Vec | None = None, scale: Vec | None = None) -> float:
    """Phase 1's F = f + r sum_i max(0, v_i / scale_i - eps_i)^2 over the violations v_i = |h_i|,
    max(0, g_j) (scale 1 and eps 0 unless given)."""
    if e.failed is not None or not math.isfinite(e.f):
        return math.inf
    if eps is None and scale is None:
        v = sum(h * h for h in e.h) + sum(max(0.0, g) ** 2 for g in e.g)
    else:
        viol = _violations(e)
        if scale is not None:
            viol = viol / scale
        if eps is not None:
            viol = np.maximum(0.0, viol - eps)
        v = float(np.sum(viol * viol))
    out = e.f + r * v
    return out if math.isfinite(out) else math.inf


def _lagrangian(e: Evaluation, lam: Vec, pen: Vec, n_eq: int) -> float:
    if e.failed is not None or not math.isfinite(e.f):
        return math.inf
    out = e.f
    for i, h in enumerate(e.h):
        out += lam[i] * h + 0.5 * pen[i] * h * h
    for j, g in enumerate(e.g):
        k = n_eq + j
        ratio = lam[k] / pen[k]
        out += 0.5 * pen[k] * (max(0.0, g + ratio) ** 2 - ratio * ratio)
    return out if math.isfinite(out) else math.inf


def _violations(e: Evaluation) -> Vec:
    """Per-constraint violation |h_i|, max(0, g_j)."""
    return np.array([abs(h) for h in e.h] + [max(0.0, g) for g in e.g], dtype=float)


def _better(a: Evaluation, b: Evaluation | None, tol: float) -> bool:
    """Feasibility rule: feasible beats infeasible, lower f among feasible, lower violation otherwise."""
    if b is None:
        return True
    va, vb = a.violation(), b.violation()
    fa, fb = va <= tol, vb <= tol
    if fa and fb:
        return a.f < b.f
    if fa != fb:
        return fa
    return va < vb


def _reflect(x: Vec, lo: Vec, hi: Vec) -> Vec:
    x = np.where(x < lo, 2 * lo - x, x)
    x = np.where(x > hi, 2 * hi - x, x)
    return np.clip(x, lo, hi)


def _tournament(fitness: Vec, keep: int, q: int, rng: np.random.Generator) -> NDArray[np.int64]:
    """(mu + mu) stochastic tournament: indices of the ``keep`` individuals with the most wins."""
    n = len(fitness)
    opponents = rng.integers(0, n, size=(n, q))
    fit = np.where(np.isfinite(fitness), fitness, np.inf)
    wins = np.sum(fit[:, None] <= fit[opponents], axis=1)
    # most wins first; ties by fitness, then by index (deterministic)
    order = np.lexsort((np.arange(n), fit, -wins))
    return np.asarray(order[:keep])


def minimize(
    fun: Callable[[Vec], float],
    bounds: Sequence[tuple[float, float]],
    *,
    eq_constraints: Sequence[Callable[[Vec], float]] = (),
    ineq_constraints: Sequence[Callable[[Vec], float]] = (),
    **settings: Any,
) -> TpepResult:
    """Minimise ``fun(x)`` subject to h(x) = 0 and g(x) <= 0 within box bounds, by TPEP.

    Args:
        fun: Scalar objective of a 1-D array.
        bounds: (low, high) per variable.
        eq_constraints: Callables h with h(x) = 0 at feasibility.
        ineq_constraints: Callables g with g(x) <= 0 at feasibility.
        **settings: :func:`minimize_problem`'s keywords (``seed``, ``max_evals``, ``evaluator``,
            ``checkpoint``, ``resume``, ``callback``) and :class:`TpepOptions` fields.

    Returns:
        The best individual and the run's history.
    """
    problem = FunctionProblem(fun, tuple(eq_constraints), tuple(ineq_constraints))
    return minimize_problem(problem, bounds, **settings)


def minimize_problem(
    problem: Problem,
    bounds: Sequence[tuple[float, float]],
    *,
    seed: int = 0,
    max_evals: int = 20_000,
    evaluator: Evaluator | None = None,
    checkpoint: str | Path | None = None,
    resume: bool = False,
    callback: Callable[[dict[str, Any]], None] | None = None,
    **options: Any,
) -> TpepResult:
    """Minimise a batch :class:`~hsrwalk.optim.problem.Problem` (one evaluation gives f, h and g)
    within box bounds, by TPEP.

    Args:
        problem: The problem.
        bounds: (low, high) per variable.
        seed: Seed of every random choice.
        max_evals: Evaluation budget; never exceeded.
        evaluator: Backend (default serial); see :mod:`hsrwalk.optim.evaluators`.
        checkpoint: File for the state after every generation.
        resume: Continue from ``checkpoint`` if it exists.
        callback: Called after every generation with its history row.
        **options: :class:`TpepOptions` fields.

    Returns:
        The best individual and the run's history.
    """
    opts = TpepOptions(**options)
    b = np.asarray(bounds, dtype=float)
    if b.ndim != 2 or b.shape[1] != 2 or len(b) == 0:
        raise OptionsError(f"bounds: must be a sequence of (low, high) pairs, got {bounds!r}")
    for i, (lo, hi) in enumerate(b):
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo >= hi:
            raise OptionsError(f"bounds[{i}]: low must be < high and both finite, got ({lo}, {hi})")
    if max_evals < opts.population:
        raise OptionsError(f"max_evals: must be >= population ({opts.population}), got {max_evals}")
    ev = evaluator or SerialEvaluator()
    path = Path(checkpoint) if checkpoint is not None else None
    state = (
        _load(path, seed, max_evals, opts, b)
        if (resume and path is not None and path.exists())
        else None
    )
    if state is None:
        state = _State(seed, max_evals, asdict(opts), b)
    n_con = problem.n_eq + problem.n_ineq
    if not state.history:  # a fresh run (a checkpoint always holds generation 0's row)
        _start_run(state, problem, ev, opts, n_con)
        _after_generation(state, problem, opts, path, callback)
    while state.n_evals < state.max_evals:
        _generation(state, problem, ev, opts)
        _after_generation(state, problem, opts, path, callback)
    assert state.best_x is not None and state.best_e is not None
    return TpepResult(
        state.best_x.copy(), state.best_e.f, state.best_e.violation(), state.n_evals,
        list(state.history), state.best_e, list(state.failures), state.lam.copy(),
    )  # fmt: skip


def _load(path: Path, seed: int, max_evals: int, opts: TpepOptions, bounds: Vec) -> _State:
    try:
        with open(path, "rb") as fh:
            state = pickle.load(fh)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError) as exc:
        raise CheckpointError(f"{path}: not a readable TPEP checkpoint ({exc})") from None
    if not isinstance(state, _State) or state.version != CHECKPOINT_VERSION:
        raise CheckpointError(f"{path}: not a TPEP checkpoint of version {CHECKPOINT_VERSION}")
    if (
        state.seed != seed
        or state.options != asdict(opts)
        or not np.array_equal(state.bounds, bounds)
    ):
        raise CheckpointError(
            f"{path}: checkpoint is of another run (seed, options or bounds differ)"
        )
    state.max_evals = max_evals
    if state.run_end >= state.max_evals or (
        opts.run_budget == 0 and state.local is None and not state.final
    ):  # the last run, or the only one: its schedule follows the new budget
        state.run_end = state.ep_end = state.max_evals
    return state


def _save(path: Path, state: _State) -> None:
    def write(tmp: Path) -> None:
        with open(tmp, "wb") as fh:
            pickle.dump(state, fh, protocol=pickle.HIGHEST_PROTOCOL)

    atomic_write(path, write)


def _evaluate(state: _State, problem: Problem, ev: Evaluator, X: Vec) -> list[Evaluation]:
    out = ev.evaluate(problem, [x for x in X])
    for i, e in enumerate(out):
        if e.failed is not None:
            state.failures.append({"generation": state.generation, "index": i, "reason": e.failed})
    state.n_evals += len(X)
    return out


def _track_best(state: _State, X: Vec, E: list[Evaluation], tol: float) -> None:
    """The best individual of the whole search and of the current run (feasibility rule)."""
    for x, e in zip(X, E, strict=True):
        if _better(e, state.best_e, tol):
            state.best_x, state.best_e = np.array(x), e
        if _better(e, state.run_best_e, tol):
            state.run_best_x, state.run_best_e = np.array(x), e


def _run_end(state: _State, opts: TpepOptions) -> int:
    """The evaluation count at which the current run ends: ``run_budget`` run_growth^k evaluations
    for run k, the last run (the one after which the next would not fit) all that remains."""
    if opts.run_budget == 0:
        return state.max_evals
    size = int(opts.run_budget * opts.run_growth**state.run)
    following = int(opts.run_budget * opts.run_growth ** (state.run + 1))
    if state.max_evals - state.run_start - size < following:
        return state.max_evals
    return state.run_start + size


def _run_population(opts: TpepOptions, k: int) -> tuple[int, int]:
    """Phase-1 and phase-2 population of run k (grown by ``run_population_growth`` per run)."""
    g = opts.run_population_growth**k
    return round(opts.population * g), round(opts.phase2_population * g)


def _start_run(
    state: _State, problem: Problem, ev: Evaluator, opts: TpepOptions, n_con: int
) -> None:
    """Run ``state.run``: its budget and populations, then phase 1's first population (``initial``
    and the rest uniform in the bounds), evaluated."""
    k = state.run
    rng = np.random.default_rng([state.seed, 0] if k == 0 else [state.seed, 0, k])
    state.pop, state.pop2 = _run_population(opts, k)
    state.run_start = state.n_evals
    state.run_end = _run_end(state, opts)
    state.ep_end = state.run_end
    state.phase, state.final, state.snapshot, state.local = 1, False, None, None
    state.restart, state.inner = 0, 0
    state.run_best_x, state.run_best_e = None, None
    lo, hi = state.bounds[:, 0], state.bounds[:, 1]
    X = lo + rng.random((state.pop, len(lo))) * (hi - lo)
    for i, x0 in enumerate(opts.initial[: state.pop]):
        X[i] = np.clip(np.asarray(x0, dtype=float), lo, hi)
    state.X = X
    state.S = np.tile(opts.sigma_init * (hi - lo), (state.pop, 1))
    state.E = _evaluate(state, problem, ev, X)
    state.lam = np.zeros(n_con)
    state.prev_viol = np.full(n_con, np.inf)
    _init_scales(state, opts, n_con)
    state.pen = opts.penalty2_init / state.scale**2
    _track_best(state, X, state.E, opts.feasibility_tol)
    if opts.phase1_fraction == 0.0:
        _enter_phase2(state, problem, opts)


def _init_scales(state: _State, opts: TpepOptions, n_con: int) -> None:
    """Per-constraint scales (``normalise``: the median violation of the first population over the
    geometric mean of those medians, 1 where the median is 0) and the epsilon schedule's start (its ``epsilon_quantile`` of the scaled violations)."""
    rows = [_violations(e) for e in state.E if e.failed is None]
    V = np.array(rows, dtype=float).reshape(len(rows), n_con)  # (0 constraints: no columns)
    V = np.where(np.isfinite(V), V, np.nan)
    state.scale = np.ones(n_con)
    if opts.normalise and len(V):
        med = np.nan_to_num(np.nanmedian(V, axis=0), nan=0.0)
        pos = med[med > 0.0]
        if len(pos):  # relative to their geometric mean: the overall weight stays r
            state.scale = np.where(med > 0.0, med / math.exp(float(np.mean(np.log(pos)))), 1.0)
    state.eps0 = np.zeros(n_con)
    if opts.epsilon_quantile > 0.0 and len(V):
        q = np.nanquantile(V / state.scale, opts.epsilon_quantile, axis=0)
        state.eps0 = np.nan_to_num(q, nan=0.0)


def _epsilon(state: _State, opts: TpepOptions) -> Vec | None:
    """Phase 1's tolerances eps(t) = eps0 (1 - t / T1)^p after t of the T1 phase-1 evaluations."""
    if not np.any(state.eps0 > 0.0):
        return None
    t1 = opts.phase1_fraction * (state.ep_end - state.run_start)
    done = (state.n_evals - state.run_start) / t1
    return state.eps0 * max(0.0, 1.0 - done) ** opts.epsilon_power


def _fitness(state: _State, E: list[Evaluation], problem: Problem, opts: TpepOptions) -> Vec:
    if state.phase == 1:
        eps = _epsilon(state, opts)
        scale = state.scale if opts.normalise else None
        return np.array([_penalised(e, opts.penalty, eps, scale) for e in E])
    return np.array([_lagrangian(e, state.lam, state.pen, problem.n_eq) for e in E])


def _elites(state: _State, fit: Vec, opts: TpepOptions) -> list[int]:
    """Indices of the phase-1 population that start the phase-2 restarts (method notes 4).

    Greedily, best penalised fitness first, each at a normalised distance of at least
    ``elite_distance`` from those chosen; when too few are that far apart, the best of the rest.
    """
    order = [int(i) for i in np.lexsort((np.arange(len(fit)), fit))]
    span = state.bounds[:, 1] - state.bounds[:, 0]
    Z = state.X / span
    chosen = [order[0]]
    for i in order[1:]:
        if len(chosen) == opts.restarts:
            break
        if min(
            float(np.linalg.norm(Z[i] - Z[j])) for j in chosen
        ) >= opts.elite_distance * math.sqrt(len(span)):
            chosen.append(i)
    rest = [i for i in order if i not in chosen]
    return (
        (chosen + rest)[: opts.restarts]
        if len(order) >= opts.restarts
        else (chosen + rest) * opts.restarts
    )


def _enter_phase2(state: _State, problem: Problem, opts: TpepOptions) -> None:
    fit = _fitness(state, state.E, problem, opts)
    state.p1_x, state.p1_s, state.p1_e = state.X, state.S, state.E
    state.p1_evals = state.n_evals
    state.elites = _elites(state, fit, opts)[: opts.restarts]
    state.phase = 2
    _start_restart(state, problem, opts, 0)


def _start_restart(state: _State, problem: Problem, opts: TpepOptions, r: int) -> None:
    """Phase 2 from elite r: the elite and its phase-1 neighbours, fresh multipliers and penalties."""
    X, S, E = state.p1_x, state.p1_s, state.p1_e
    m = state.pop2
    if r == 0:  # the run's best individual and the best by penalised fitness
        scale = state.scale if opts.normalise else None
        fit = np.array([_penalised(e, opts.penalty, None, scale) for e in E])
        order = np.lexsort((np.arange(len(fit)), fit))[:m]
        assert state.run_best_x is not None and state.run_best_e is not None
        state.X = np.vstack([state.run_best_x[None, :], X[order[:-1]]])
        state.S = np.vstack([S[order[:1]], S[order[:-1]]])
        state.E = [state.run_best_e, *[E[i] for i in order[:-1]]]
    else:
        span = state.bounds[:, 1] - state.bounds[:, 0]
        dist = np.linalg.norm((X - X[state.elites[r]]) / span, axis=1)
        order = np.lexsort((np.arange(len(dist)), dist))[:m]
        state.X, state.S, state.E = X[order], S[order], [E[i] for i in order]
    if opts.phase2_sigma == "spread":
        lo, hi = state.bounds[:, 0], state.bounds[:, 1]
        spread = np.maximum(np.std(state.X, axis=0), opts.sigma_min * (hi - lo))
        state.S = np.tile(spread, (len(state.X), 1))
    n_con = problem.n_eq + problem.n_ineq
    state.lam = np.zeros(n_con)
    state.pen = opts.penalty2_init / state.scale**2
    state.prev_viol = np.full(n_con, np.inf)
    state.restart = r
    state.inner = 0


def _restart_end(state: _State, opts: TpepOptions, r: int) -> int:
    """The evaluation count at which restart r ends (the final phase takes the last share)."""
    p2 = state.ep_end - state.p1_evals
    explore = p2 - int(opts.final_fraction * p2)
    return state.p1_evals + (r + 1) * explore // opts.restarts


def _population_best(state: _State, opts: TpepOptions) -> Evaluation:
    best: Evaluation | None = None
    for e in state.E:
        if _better(e, best, opts.feasibility_tol):
            best = e
    assert best is not None
    return best


def _end_restart(state: _State, problem: Problem, ev: Evaluator, opts: TpepOptions) -> None:
    """Keep the restart's state if its best is the best so far; start the next or the final phase."""
    best = _population_best(state, opts)
    if state.snapshot is None or _better(best, state.snapshot["best"], opts.feasibility_tol):
        state.snapshot = {
            "best": best, "X": state.X, "S": state.S, "E": state.E, "lam": state.lam.copy(),
            "pen": state.pen.copy(), "prev_viol": state.prev_viol.copy(), "inner": state.inner,
        }  # fmt: skip
    if state.restart + 1 < opts.restarts:
        _start_restart(state, problem, opts, state.restart + 1)
        return
    snap = state.snapshot
    state.X, state.S, state.E = snap["X"], snap["S"], snap["E"]
    state.lam, state.pen, state.prev_viol = snap["lam"], snap["pen"], snap["prev_viol"]
    state.inner = snap["inner"]
    if opts.local_search:
        _enter_local(state, problem, ev, opts)
    else:
        _to_final(state, opts)


def _to_final(state: _State, opts: TpepOptions) -> None:
    """Start phase 2's final stage: the step scheduled from the population's median to
    ``sigma_final``."""
    state.final, state.final_start = True, state.n_evals
    lo, hi = state.bounds[:, 0], state.bounds[:, 1]
    state.sigma_start = np.maximum(
        np.median(state.S, axis=0),
        np.maximum(_sigma_floor(state, opts), opts.sigma_final * (hi - lo)),
    )


def _final_sigma(state: _State, opts: TpepOptions) -> Vec:
    """The final phase's step: geometric from sigma_start to ``sigma_final`` of the range."""
    span = state.bounds[:, 1] - state.bounds[:, 0]
    done = (state.n_evals - state.final_start) / max(1, state.ep_end - state.final_start)
    end = np.minimum(opts.sigma_final * span, state.sigma_start)
    return state.sigma_start * (end / state.sigma_start) ** done


def _sigma_floor(state: _State, opts: TpepOptions) -> Vec:
    """The lower bound of the self-adapted steps: ``sigma_min`` of the range, or with ``sigma_floor``
    set, a dynamic bound falling geometrically from ``sigma_floor`` to ``sigma_floor_end`` of the
    range over the evaluations before the final phase."""
    span = state.bounds[:, 1] - state.bounds[:, 0]
    if opts.sigma_floor <= 0.0:
        return opts.sigma_min * span
    end = (state.ep_end - state.run_start) * (
        1.0 - opts.final_fraction * (1.0 - opts.phase1_fraction)
    )
    done = min(1.0, (state.n_evals - state.run_start) / end)
    return opts.sigma_floor * (opts.sigma_floor_end / opts.sigma_floor) ** done * span


def _mutate(
    state: _State, opts: TpepOptions, rng: np.random.Generator, n_child: int
) -> tuple[Vec, Vec]:
    """Children of the first ``n_child`` individuals: self-adaptive Gaussian steps (log-normal),
    or, in the final phase, the scheduled step."""
    lo, hi = state.bounds[:, 0], state.bounds[:, 1]
    d = state.X.shape[1]
    tau, tau_p = 1.0 / math.sqrt(2.0 * math.sqrt(d)), 1.0 / math.sqrt(2.0 * d)
    parents = np.arange(n_child)
    common = rng.standard_normal((n_child, 1))
    own = rng.standard_normal((n_child, d))
    if state.final:
        S = np.tile(_final_sigma(state, opts), (n_child, 1))
    else:
        S = state.S[parents] * np.exp(tau_p * common + tau * own)
        S = np.maximum(S, _sigma_floor(state, opts))
    X = _reflect(state.X[parents] + S * rng.standard_normal((n_child, d)), lo, hi)
    return X, S


def _generation(state: _State, problem: Problem, ev: Evaluator, opts: TpepOptions) -> None:
    state.generation += 1
    if state.local is not None:
        _local_generation(state, problem, ev, opts)
        return
    _ep_generation(state, problem, ev, opts)
    if state.n_evals >= state.ep_end:
        _end_ep(state, problem, ev, opts)


def _ep_generation(state: _State, problem: Problem, ev: Evaluator, opts: TpepOptions) -> None:
    """One generation of EP: phase 1 on the penalised f, phase 2 on the Lagrangian."""
    rng = np.random.default_rng([state.seed, state.generation])
    mu = len(state.X)
    n_child = min(mu, state.ep_end - state.n_evals, state.max_evals - state.n_evals)
    if state.phase == 2 and not state.final:
        n_child = min(n_child, _restart_end(state, opts, state.restart) - state.n_evals)
    X, S = _mutate(state, opts, rng, n_child)
    E = _evaluate(state, problem, ev, X)
    _track_best(state, X, E, opts.feasibility_tol)
    allX = np.vstack([state.X, X])
    allS = np.vstack([state.S, S])
    allE = [*state.E, *E]
    keep = _tournament(_fitness(state, allE, problem, opts), mu, opts.tournament, rng)
    state.X, state.S, state.E = allX[keep], allS[keep], [allE[i] for i in keep]
    if state.phase == 1:
        done = state.n_evals - state.run_start
        if done >= opts.phase1_fraction * (state.ep_end - state.run_start):
            _enter_phase2(state, problem, opts)
        return
    state.inner += 1
    if state.inner % opts.inner_generations == 0:
        _update_multipliers(state, problem, opts)
    if not state.final and state.n_evals >= _restart_end(state, opts, state.restart):
        _end_restart(state, problem, ev, opts)


def _end_ep(state: _State, problem: Problem, ev: Evaluator, opts: TpepOptions) -> None:
    """The run's budget is spent: on to the next run (if any)."""
    if state.n_evals < state.max_evals:
        _end_run(state, problem, ev, opts)


def _end_run(state: _State, problem: Problem, ev: Evaluator, opts: TpepOptions) -> None:
    """Start the next run if the rest of the budget holds one (``run_budget`` and twice its
    population); otherwise spend the rest on the EP's final stage."""
    rest = state.max_evals - state.n_evals
    if rest <= 0:
        return
    if opts.run_budget and rest >= max(
        opts.run_budget, 2 * _run_population(opts, state.run + 1)[0]
    ):
        state.run += 1
        _start_run(state, problem, ev, opts, problem.n_eq + problem.n_ineq)
        return
    state.ep_end = state.run_end = state.max_evals
    if state.phase == 2 and not state.final:
        _to_final(state, opts)


#: Step lengths of the local refinement's line search, evaluated as one batch.
LINE_SEARCH = (1.0, 0.5, 0.25, 0.1)


def _enter_local(state: _State, problem: Problem, ev: Evaluator, opts: TpepOptions) -> None:
    """Start the local refinement (SQP, :mod:`hsrwalk.optim.sqp`) at the run's best individual."""
    e = state.run_best_e
    if state.run_best_x is None or e is None or e.failed is not None or not math.isfinite(e.f):
        _to_final(state, opts)
        return
    lo, span = state.bounds[:, 0], state.bounds[:, 1] - state.bounds[:, 0]
    z = np.clip((state.run_best_x - lo) / span, 0.0, 1.0)
    state.local = {"z": z, "e": e, "B": None, "prev": None, "mu": 0.0, "fails": 0, "step": 0.0}


def _local_generation(state: _State, problem: Problem, ev: Evaluator, opts: TpepOptions) -> None:
    """One SQP iteration: a batch of difference points, the QP step, a batch of step lengths;
    the refinement ends when the run's budget cannot hold another iteration, when the step falls
    below 1e-10 of the range, or after two iterations without a decrease of the merit."""
    L = state.local
    assert L is not None
    n = len(L["z"])
    if state.n_evals + n + len(LINE_SEARCH) > min(state.ep_end, state.max_evals):
        _end_local(state, problem, ev, opts)
        return
    lo, span = state.bounds[:, 0], state.bounds[:, 1] - state.bounds[:, 0]
    Z, h = sqp.fd_points(L["z"], opts.local_step)
    E = _evaluate(state, problem, ev, lo + Z * span)
    _track_best(state, lo + Z * span, E, opts.feasibility_tol)
    if any(e.failed is not None or not math.isfinite(e.f) for e in E):
        _end_local(state, problem, ev, opts)
        return
    tol = opts.local_tolerance * opts.feasibility_tol
    d = _local_step(L, *sqp.derivatives(L["e"], E, h), tol)
    if float(np.max(np.abs(d), initial=0.0)) < 1e-10:
        _end_local(state, problem, ev, opts)
        return
    Zc = np.clip(L["z"][None, :] + np.outer(LINE_SEARCH, d), 0.0, 1.0)
    Ec = _evaluate(state, problem, ev, lo + Zc * span)
    _track_best(state, lo + Zc * span, Ec, opts.feasibility_tol)
    _line_search(L, Zc, Ec, tol)
    if L["fails"] >= 2:
        _end_local(state, problem, ev, opts)


def _local_step(L: dict[str, Any], grad: Vec, jh: Vec, jg: Vec, tol: float) -> Vec:
    """The BFGS update from the last accepted step, then the QP's step at the current point
    (:func:`~hsrwalk.optim.sqp.linearised`: |h| and g within ``tol``, the unit box); raises the
    merit's weight mu above twice the largest multiplier."""
    z, e = L["z"], L["e"]
    n = len(z)
    if L["B"] is None:
        L["B"] = np.eye(n) * max(10.0 * float(np.linalg.norm(grad)), 1e-8)
    elif L["prev"] is not None:
        s, old, lam_h, lam_g = L["prev"]
        L["B"] = sqp.damped_bfgs(L["B"], s, grad + jh.T @ lam_h + jg.T @ lam_g - old)
    d, lam_e, lam_in = sqp.solve_qp(L["B"], grad, *sqp.linearised(e, jh, jg, z, tol))
    lam_h, lam_g = sqp.multipliers(lam_e, lam_in, len(e.h), len(e.g), tol)
    L["mu"] = max(L["mu"], 2.0 * float(np.max(np.abs(np.concatenate([lam_h, lam_g])), initial=0.0)))
    L["grad_l"] = (grad + jh.T @ lam_h + jg.T @ lam_g, lam_h, lam_g)
    return d


def _line_search(L: dict[str, Any], Zc: Vec, Ec: list[Evaluation], tol: float) -> None:
    """Accept the step length of lowest merit if it lowers the merit; otherwise count a failure
    and restart B from the identity."""
    phi = [sqp.merit(e, L["mu"], tol) for e in Ec]
    i = int(np.argmin(phi))
    if phi[i] < sqp.merit(L["e"], L["mu"], tol):
        s = Zc[i] - L["z"]
        old, lam_h, lam_g = L["grad_l"]
        L["prev"] = (s, old, lam_h, lam_g)
        L["z"], L["e"], L["fails"] = Zc[i], Ec[i], 0
        L["step"] = float(np.max(np.abs(s)))
    else:
        L["fails"] += 1
        L["B"], L["prev"] = None, None


def _end_local(state: _State, problem: Problem, ev: Evaluator, opts: TpepOptions) -> None:
    """The final stage's EP spends what the refinement left of the run, from a population holding
    the run's best individual in place of its last (Lamarckian); or the run is over."""
    state.local = None
    if state.n_evals >= min(state.ep_end, state.max_evals):
        _end_ep(state, problem, ev, opts)
        return
    assert state.run_best_x is not None and state.run_best_e is not None
    state.X = np.vstack([state.X[:-1], state.run_best_x[None, :]])
    state.S = np.vstack([state.S[:-1], np.median(state.S, axis=0)[None, :]])
    state.E = [*state.E[:-1], state.run_best_e]
    _to_final(state, opts)


def _update_multipliers(state: _State, problem: Problem, opts: TpepOptions) -> None:
    """lambda_i += s_i h_i, lambda_j = max(0, lambda_j + s_j g_j) at the population's best; s grows
    by ``penalty_growth`` where the violation did not fall below a quarter of the last."""
    fit = _fitness(state, state.E, problem, opts)
    best = state.E[int(np.lexsort((np.arange(len(fit)), fit))[0])]
    if best.failed is None and math.isfinite(best.f):
        viol = _violations(best)
        vals = np.array([*best.h, *best.g], dtype=float)
        n_eq = problem.n_eq
        state.lam[:n_eq] += state.pen[:n_eq] * vals[:n_eq]
        state.lam[n_eq:] = np.maximum(0.0, state.lam[n_eq:] + state.pen[n_eq:] * vals[n_eq:])
        grow = viol > 0.25 * state.prev_viol
        if opts.penalty_hold_feasible:
            grow &= viol > opts.feasibility_tol
        state.pen = np.where(
            grow,
            np.minimum(state.pen * opts.penalty_growth, opts.penalty_max / state.scale**2),
            state.pen,
        )
        state.prev_viol = viol


def _median_step(state: _State, opts: TpepOptions) -> float:
    """The population's median mutation step over the variables, as a fraction of their ranges."""
    if state.local is not None:
        return float(state.local["step"])
    span = state.bounds[:, 1] - state.bounds[:, 0]
    step = _final_sigma(state, opts) if state.final else np.median(state.S, axis=0)
    return float(np.median(step / span))


def _after_generation(
    state: _State,
    problem: Problem,
    opts: TpepOptions,
    path: Path | None,
    callback: Callable[[dict[str, Any]], None] | None,
) -> None:
    assert state.best_e is not None
    row = {
        "generation": state.generation,
        "phase": state.phase,
        "n_evals": state.n_evals,
        "best_f": state.best_e.f,
        "max_violation": state.best_e.violation(),
        "feasible": bool(state.best_e.violation() <= opts.feasibility_tol),
        "lambdas": state.lam.tolist(),
        "stage": "local" if state.local else ("final" if state.final else "ep"),
        "run": state.run,
        "sigma": _median_step(state, opts),
    }
    state.history.append(row)
    if path is not None:
        _save(path, state)
    if callback is not None:
        callback(row)
