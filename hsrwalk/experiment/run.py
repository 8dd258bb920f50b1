"""`hsrwalk run-experiment` as a library call: the paper's three conditions, end to end, replicated.

For every named perturbation and condition, the maximum step length is searched over the replicates
(see :class:`~hsrwalk.experiment.max_step.ReplicatedSearch`); then every replicate walks the final
walks under two protocols:

- ``paper``: each condition at its own maximum step, the feedback condition at the CPG condition's
  (the paper's protocol; ``feedback_step`` selects);
- ``common``: every condition at one step length (``common_step``, or the largest that all reach),
  since f grows with the step length.

The replicates are the same perturbations in every condition (micro-perturbations, or drawn robots
and worlds for model replicates), so that comparisons are paired.
All independent walks of a round run in parallel on the configured backend. Every finished walk is
cached in the run directory, so that an interrupted run resumes without redoing any. Replicate 0's
final walks keep a rerun recording; every final walk keeps its trace.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from hsrwalk.experiment.cache import RolloutCache, walk_key
from hsrwalk.experiment.controls import height_matched
from hsrwalk.experiment.layout import walk_dir_name
from hsrwalk.experiment.lock import claim_run_dir
from hsrwalk.experiment.max_step import GridSearch, ReplicatedSearch, worked
from hsrwalk.experiment.replicates import Replicate, draws_table, perturbed, replicates
from hsrwalk.experiment.robustness import (
    Trial,
    planned_advance,
    survives,
    walk_bisect,
    walk_grid,
    walks_table,
    write_robustness,
)
from hsrwalk.experiment.tasks import run_branched, run_walks
from hsrwalk.experiment.walk import check_slope_of
from hsrwalk.io import atomic_write, atomic_write_json
from hsrwalk.optim.evaluators import Evaluator, make_evaluator
from hsrwalk.progress import SILENT, Progress
from hsrwalk.sim.walk.footholds import check_step
from hsrwalk.spec.experiment import (
    HEIGHT_MATCHED,
    ExperimentSpec,
    MaxStepSpec,
    Perturbation,
    condition_name,
    split_condition,
)
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.robustness import RobustnessTest, terrain_seed
from hsrwalk.spec.walk import WalkSpec

#: f by gait phase (:mod:`hsrwalk.sim.walk.phases`) and the CPG's lag behind the gait, per walk.
PHASE_COLUMNS = (
    "f_touchdown_N", "f_liftoff_N", "f_single_N", "f_double_N", "f_other_N", "cpg_lag_mean_ms",
    "cpg_lag_max_ms", "cpg_lag_drift_ms",
)  # fmt: skip
#: The DCM stabilizer's error and its estimator's against the engine (NaN open loop).
BALANCE_COLUMNS = (
    "dcm_error_rms_mm", "com_shift_max_mm", "est_com_rms_mm", "est_vel_rms_mps", "est_dcm_rms_mm",
)  # fmt: skip
RESULT_COLUMNS = (
    "perturbation", "replicate", "seed", "condition", "protocol", "step_length_cm", "f_N",
    "zmp_var_x_cm2", "zmp_var_y_cm2", *PHASE_COLUMNS, "max_step_cm", "replicate_max_step_cm",
    "max_step_capped", "max_step_bound_by", "fell", "outcome", "n_steps", *BALANCE_COLUMNS,
    "walk_dir",
)  # fmt: skip

#: Groups of walks run per worker between two writes of the cache (a kill loses at most these).
GROUP_CHUNK = 8
#: Makes the walk of one search key at (step length [m], replicate index).
Maker = Callable[[float, int], WalkSpec]


def walk_spec(
    spec: ExperimentSpec,
    pert: Perturbation,
    condition: str,
    step: float,
    rep: Replicate | None = None,
) -> WalkSpec:
    """The walk of one condition, named perturbation and replicate at step length ``step`` [m]
    (a height-matched control: the constant-height walk at the heights of the ``cpg`` walk of
    the same perturbation, replicate and step, :mod:`hsrwalk.experiment.controls`)."""
    vertical, law = split_condition(condition)
    if law != "open-loop":
        walk = walk_spec(spec, pert, vertical, step, rep)
        return walk.model_copy(update={"balance": spec.balance.model_copy(update={"kind": law})})
    if condition in HEIGHT_MATCHED:
        return height_matched(walk_spec(spec, pert, "cpg", step, rep), condition)
    robot = spec.robot  # an imported robot's perturbations set no torso COM (the spec refuses it)
    if isinstance(robot, RobotSpec):
        torso = robot.torso.model_copy(
            update={
                k: v
                for k, v in (("com_y", pert.torso_com_y), ("com_x", pert.torso_com_x))
                if v is not None
            }
        )
        robot = robot.model_copy(update={"torso": torso})
    command = spec.gait.command.model_copy(update={"step_length": step})
    gait = spec.gait.model_copy(update={"command": command})
    walk = WalkSpec(
        robot=robot,
        sim=spec.sim,
        gait=gait,
        condition=condition,  # type: ignore[arg-type]
        cpg=None if condition == "constant" else spec.cpg,
        cpg_warmup=spec.cpg_warmup,
        metrics=spec.metrics,
        disturbances=spec.disturbances,
        seed=pert.seed,
    )
    return walk if rep is None else perturbed(walk, rep)


def paper_step(spec: ExperimentSpec, max_step: dict[Any, float], condition: str) -> float:
    """The paper protocol's step of ``condition`` given each condition's maximum step [m]: its own,
    or for the feedback condition the CPG condition's (``feedback_step: same-as-cpg``)."""
    vertical, law = split_condition(condition)
    cpg = condition_name("cpg", law)
    if vertical == "cpg-feedback" and spec.feedback_step == "same-as-cpg" and cpg in max_step:
        return max_step[cpg]
    return max_step[condition]


class Runner:
    """Walks through an evaluator, with every finished walk cached in a run directory.

    Args:
        evaluator: Where walks run.
        cache: The run directory's cache.
        record: Whether walks written to a directory keep a rerun recording.
        progress: Told how many of each batch's walks are done, as they finish.
    """

    def __init__(
        self,
        evaluator: Evaluator,
        cache: RolloutCache,
        record: bool,
        progress: Progress = SILENT,
    ) -> None:
        self.ev, self.cache, self.record, self.progress = evaluator, cache, record, progress

    def walks(
        self,
        specs: list[WalkSpec],
        outs: list[str | None],
        records: list[bool] | None = None,
    ) -> list[dict[str, Any]]:
        """Metrics of each walk, in order; with ``outs[i]`` set, the walk's directory is written
        (and recorded where ``records[i]``, default the runner's ``record``)."""
        recs = [self.record and (records is None or records[i]) for i in range(len(specs))]
        keys = [
            walk_key(s, "metrics" if o is None else f"walk:{o}:{r}")
            for s, o, r in zip(specs, outs, recs, strict=True)
        ]
        results: list[dict[str, Any] | None] = [self.cache.get(k) for k in keys]
        todo = [i for i, r in enumerate(results) if r is None]
        count = [len(specs) - len(todo)]
        self.progress.walks(count[0], len(specs))
        if not todo:
            return [r for r in results if r is not None]

        def tick() -> None:
            count[0] += 1
            self.progress.walks(count[0], len(specs))

        fresh = run_walks(
            self.ev,
            [specs[i] for i in todo],
            [outs[i] for i in todo],
            [recs[i] for i in todo],
            tick,
        )
        for i, m in zip(todo, fresh, strict=True):
            if m.get("outcome") != "error":
                self.cache.put(keys[i], m)
            results[i] = m
        return [r for r in results if r is not None]

    def groups(self, groups: list[list[WalkSpec]]) -> list[list[dict[str, Any]]]:
        """Metrics of each group's walks (one unit of a robustness grid each), in order, every
        walk cached; a group's walks still to do are one task, branched at their push where
        they can be (:func:`~hsrwalk.experiment.tasks.run_branched`), run :data:`GROUP_CHUNK`
        groups per worker at a time and cached after each chunk. No directories written; the
        progress counts groups."""
        keys = [[walk_key(s, "metrics") for s in g] for g in groups]
        results = [[self.cache.get(k) for k in ks] for ks in keys]
        todo = [i for i, rs in enumerate(results) if any(r is None for r in rs)]
        count = [len(groups) - len(todo)]
        self.progress.walks(count[0], len(groups))

        def tick() -> None:
            count[0] += 1
            self.progress.walks(count[0], len(groups))

        missing = {i: [j for j, r in enumerate(results[i]) if r is None] for i in todo}
        chunk = GROUP_CHUNK * max(1, int(getattr(self.ev, "workers", 1)))
        for at in range(0, len(todo), chunk):  # cached chunk by chunk: a kill loses one chunk
            part = todo[at : at + chunk]
            fresh = run_branched(self.ev, [[groups[i][j] for j in missing[i]] for i in part], tick)
            for i, ms in zip(part, fresh, strict=True):
                for j, m in zip(missing[i], ms, strict=True):
                    if m.get("outcome") != "error":
                        self.cache.put(keys[i][j], m)
                    results[i][j] = m
        return [[r for r in rs if r is not None] for rs in results]


def search_max_steps(
    runner: Runner,
    makers: dict[Any, Maker],
    ms: MaxStepSpec,
    n: int = 1,
    progress: Progress = SILENT,
) -> dict[Any, ReplicatedSearch]:
    """Run one replicated maximum-step search per key in lockstep: each round walks every open
    search's proposals in parallel."""
    searches = {
        key: ReplicatedSearch(
            GridSearch(ms.low, ms.high, ms.resolution, ms.method), n, ms.fraction, ms.window
        )
        for key in makers
    }
    rounds = 0
    while True:
        asks = [(key, st, r) for key, s in searches.items() for st, r in (s.propose() or [])]
        if not asks:
            return searches
        rounds += 1
        progress.stage(f"max-step search, round {rounds} ({len(asks)} walks)")
        specs = [makers[key](st, r) for key, st, r in asks]
        for (key, st, r), m in zip(asks, runner.walks(specs, [None] * len(specs)), strict=True):
            searches[key].tell(st, r, worked(m), str(m.get("outcome", "")))


def run_experiment(
    spec: ExperimentSpec,
    out: Path,
    progress: Progress = SILENT,
    evaluator: Evaluator | None = None,
    force: bool = False,
) -> pd.DataFrame:
    """Run the experiment into ``out`` (resuming what a previous run of ``spec`` there finished).

    ``out`` is locked for the run, and must be new or ``spec``'s (see
    :func:`~hsrwalk.experiment.lock.claim_run_dir`; ``force`` starts it afresh).

    Returns:
        The results table (one row per walk: perturbation, replicate, condition and protocol),
        also written as ``results.csv`` and ``results.parquet``, with ``summary.csv`` and
        ``findings.csv`` (see :mod:`hsrwalk.experiment.findings`) and ``max_step.json``.

    Raises:
        SpecError: The terrain's slope is one an imported robot cannot stand on
            (:func:`~hsrwalk.experiment.walk.check_slope_of`), or a robustness step's edge lies
            under a planned sole (:func:`check_steps`).
    """
    check_slope_of(walk_spec(spec, spec.perturbations[0], spec.conditions[0], 0.0))
    if spec.robustness is not None:
        check_steps(spec, replicates(spec.replicates)[0])
    with claim_run_dir(out, spec, spec.perturbations[0].seed, force=force):
        own = evaluator is None
        ev = evaluator or make_evaluator(spec.backend, spec.workers, spec.ray_address)
        try:
            return _run(spec, out, Runner(ev, RolloutCache(out), spec.record, progress), progress)
        finally:
            if own:
                ev.close()


@dataclass(frozen=True)
class FinalWalk:
    """One final walk: perturbation name, condition, step length [m], replicate."""

    pert: str
    condition: str
    step: float
    replicate: int


def plan_protocols(
    spec: ExperimentSpec, max_step: dict[tuple[str, str], float]
) -> list[tuple[str, str, str, float]]:
    """(perturbation, condition, protocol, step [m]) of every protocol's walk, before replicates."""
    plan: list[tuple[str, str, str, float]] = []
    for pert in spec.perturbations:
        mine = {c: max_step[(pert.name, c)] for c in spec.conditions}
        for c in spec.conditions:
            plan.append((pert.name, c, "paper", paper_step(spec, mine, c)))
        common = spec.common_step if spec.common_step is not None else common_of(mine)
        plan.extend((pert.name, c, "common", common) for c in spec.conditions)
    return plan


def common_of(max_steps: dict[str, float]) -> float:
    """The common protocol's step: the smallest of the conditions' maximum steps [m], over
    those that have one (a condition that no step passes, NaN, walks it too); NaN when none has."""
    finite = [v for v in max_steps.values() if not math.isnan(v)]
    return min(finite) if finite else math.nan


def final_walks(
    spec: ExperimentSpec, plan: list[tuple[str, str, str, float]], n: int
) -> list[FinalWalk]:
    """The distinct final walks of a plan, every replicate of each (NaN steps left out)."""
    seen = dict.fromkeys(
        FinalWalk(p, c, step, r) for p, c, _, step in plan if not math.isnan(step) for r in range(n)
    )
    return list(seen)


def _run(spec: ExperimentSpec, out: Path, runner: Runner, progress: Progress) -> pd.DataFrame:
    """Search the maximum steps, walk the final walks, and write the results into ``out``.

    Args:
        spec: The experiment.
        out: The run directory (already claimed).
        runner: Where walks run, cached in ``out``.
        progress: Called with a status line per round.

    Returns:
        The results table (see :func:`result_table`).
    """
    reps = replicates(spec.replicates)
    searches, plan = _plan(spec, runner, reps, progress)
    done, dirs = _walk_finals(spec, out, runner, plan, reps, progress)
    table = result_table(spec, plan, searches, done, dirs)
    write_results(out, spec, table, searches)
    if spec.robustness is not None:
        run_robustness(spec, out, runner, reps, progress)
    return table


def disturbed_walk(
    spec: ExperimentSpec, t: Trial, test: RobustnessTest, rep: Replicate
) -> WalkSpec:
    """The walk of a robustness trial (its perturbation, condition, replicate, ground and
    magnitude, N*s or m) under ``test``, at the robustness step length; a rough ground's seed is
    the replicate's (:func:`ground_seed`)."""
    rob = spec.robustness
    assert rob is not None
    step = rob.step_length if rob.step_length is not None else spec.gait.command.step_length
    seed = ground_seed(spec, test, rep, t.ground) if test.kind == "rough" else None
    disturbed = spec.model_copy(
        update={"disturbances": test.disturbance(spec.disturbances, t.magnitude, seed)}
    )
    pert = next(p for p in spec.perturbations if p.name == t.key[0])
    return walk_spec(disturbed, pert, t.key[1], step, rep)


def ground_seed(spec: ExperimentSpec, test: RobustnessTest, rep: Replicate, k: int) -> int:
    """The seed of rough ground ``k`` of replicate ``rep``: drawn from the replicates' seed and
    the replicate's number, so the same for every condition and different across replicates
    (:func:`~hsrwalk.spec.robustness.terrain_seed`)."""
    words = np.random.SeedSequence([spec.replicates.seed, rep.number]).generate_state(1)
    return terrain_seed(test, int(words[0]), k)


def check_steps(spec: ExperimentSpec, rep: Replicate) -> None:
    """Refuse a step test whose edge lies under a planned sole of the robustness walk, unless it
    allows it (:func:`~hsrwalk.sim.walk.footholds.check_step`).

    Raises:
        SpecError: Naming the test, the edge's distance and the straddling sole.
    """
    rob = spec.robustness
    assert rob is not None
    key = (spec.perturbations[0].name, spec.conditions[0], "")
    for test in (t for t in rob.tests if t.kind == "step"):
        walk = disturbed_walk(spec, Trial(key, 0, 0, 0.0), test, rep)
        check_step(walk, test.name, test.allow_straddle, test.distance)


def run_robustness(
    spec: ExperimentSpec,
    out: Path,
    runner: Runner,
    reps: list[Replicate],
    progress: Progress,
) -> pd.DataFrame:
    """The robustness protocol (:mod:`hsrwalk.experiment.robustness`) into ``out``; returns
    ``robustness_walks.csv``'s table."""
    rob = spec.robustness
    assert rob is not None
    first = Trial((spec.perturbations[0].name, spec.conditions[0], rob.tests[0].name), 0, 0, 0.0)
    planned = planned_advance(disturbed_walk(spec, first, rob.tests[0], reps[0]))

    def make(t: Trial, test: RobustnessTest) -> WalkSpec:
        return disturbed_walk(spec, t, test, reps[t.replicate])

    def ok(m: dict[str, Any]) -> bool:
        return survives(m, planned)

    if rob.search == "grid":
        walked = walk_grid(spec, runner.groups, make, len(reps), progress)
    else:
        walked = walk_bisect(spec, runner.groups, make, len(reps), progress, ok)
    tests = {t.name: t for t in rob.tests}

    def seed(t: Trial) -> int:
        test = tests[t.key[2]]
        return ground_seed(spec, test, reps[t.replicate], t.ground) if test.kind == "rough" else -1

    table = walks_table(rob, walked, ok, seed)
    write_robustness(out, rob, table, spec.replicates.seed, spec.findings)
    return table


def _plan(
    spec: ExperimentSpec, runner: Runner, reps: list[Replicate], progress: Progress
) -> tuple[dict[Any, ReplicatedSearch], list[tuple[str, str, str, float]]]:
    """Planning: every (perturbation, condition)'s maximum-step search, then the protocols' walks.

    Args:
        spec: The experiment.
        runner: Where the search walks run.
        reps: The replicates every search walks.
        progress: Called with a status line per search round.

    Returns:
        The searches by (perturbation name, condition), and the plan of
        :func:`plan_protocols` (perturbation, condition, protocol, step [m]).
    """
    makers: dict[Any, Maker] = {
        (p.name, c): replicate_maker(spec, p, c, reps)
        for p in spec.perturbations
        for c in spec.conditions
    }
    searches = search_max_steps(runner, makers, spec.max_step, len(reps), progress)
    return searches, plan_protocols(spec, protocol_maxima(spec.max_step, searches))


def protocol_maxima(ms: MaxStepSpec, searches: dict[Any, ReplicatedSearch]) -> dict[Any, float]:
    """Each search's maximum step that the protocols start from [m]: the replicated one, or
    with ``walk_at: nominal`` replicate 0's (NaN when it completed no step)."""
    if ms.walk_at == "nominal":
        return {key: s.nominal.result for key, s in searches.items()}
    return {key: s.result for key, s in searches.items()}


def _walk_finals(
    spec: ExperimentSpec,
    out: Path,
    runner: Runner,
    plan: list[tuple[str, str, str, float]],
    reps: list[Replicate],
    progress: Progress,
) -> tuple[dict[FinalWalk, dict[str, Any]], dict[FinalWalk, str]]:
    """The final walks of a plan, every replicate, each written to its directory under ``out``.

    Replicate 0's walks keep a rerun recording.

    Args:
        spec: The experiment.
        out: The run directory.
        runner: Where the walks run.
        plan: The protocols' walks (see :func:`plan_protocols`).
        reps: The replicates.
        progress: Called once, before the walks.

    Returns:
        Each final walk's metrics, and its directory relative to ``out``.
    """
    perts = {p.name: p for p in spec.perturbations}
    walks = final_walks(spec, plan, len(reps))
    progress.stage(f"final walks ({len(walks)})")
    dirs = {
        w: out / "walks" / w.pert / walk_dir_name(w.condition, w.step, w.replicate) for w in walks
    }
    metrics = runner.walks(
        [walk_spec(spec, perts[w.pert], w.condition, w.step, reps[w.replicate]) for w in walks],
        [str(dirs[w]) for w in walks],
        [w.replicate == 0 for w in walks],
    )
    done = dict(zip(walks, metrics, strict=True))
    return done, {w: str(d.relative_to(out)) for w, d in dirs.items()}


def replicate_maker(
    spec: ExperimentSpec, pert: Perturbation, condition: str, reps: list[Replicate]
) -> Maker:
    """The walk maker of one perturbation and condition: (step [m], replicate) -> walk."""
    return lambda step, r: walk_spec(spec, pert, condition, step, reps[r])


def result_table(
    spec: ExperimentSpec,
    plan: list[tuple[str, str, str, float]],
    searches: dict[Any, ReplicatedSearch],
    done: dict[FinalWalk, dict[str, Any]],
    dirs: dict[FinalWalk, str],
) -> pd.DataFrame:
    """Result rows: one per protocol walk and replicate (see :data:`RESULT_COLUMNS`).

    A walk the plan has no step for (no step length completed) is a ``no-step`` row with NaN metrics.

    Args:
        spec: The experiment.
        plan: The protocols' walks (see :func:`plan_protocols`).
        searches: The maximum-step searches by (perturbation name, condition).
        done: The final walks' metrics.
        dirs: The final walks' directories, relative to the run directory.

    Returns:
        The results table, steps and maximum steps in cm.
    """
    seeds = {p.name: p.seed for p in spec.perturbations}
    rows = []
    for pname, c, protocol, step in plan:
        s = searches[(pname, c)]
        own, bound = s.per_replicate(), s.bound_by()
        for r in range(spec.replicates.n):
            w = FinalWalk(pname, c, step, r)
            m = done.get(w, {"outcome": "no-step", "fell": False})
            rows.append(
                {
                    "perturbation": pname, "replicate": r, "seed": seeds[pname], "condition": c,
                    "protocol": protocol, "step_length_cm": 100 * step,
                    "f_N": m.get("f_N", math.nan), "zmp_var_x_cm2": m.get("zmp_var_x_cm2", math.nan),
                    "zmp_var_y_cm2": m.get("zmp_var_y_cm2", math.nan),
                    **{col: m.get(col, math.nan) for col in PHASE_COLUMNS},
                    "max_step_cm": 100 * s.result, "replicate_max_step_cm": 100 * own[r],
                    "max_step_capped": s.capped, "max_step_bound_by": bound[r],
                    "fell": bool(m.get("fell", False)),
                    "outcome": m.get("outcome"), "n_steps": m.get("n_steps", 0),
                    **{col: m.get(col, math.nan) for col in BALANCE_COLUMNS},
                    "walk_dir": dirs.get(w, ""),
                }
            )  # fmt: skip
    return pd.DataFrame(rows, columns=list(RESULT_COLUMNS))


def write_results(
    out: Path, spec: ExperimentSpec, table: pd.DataFrame, searches: dict[Any, ReplicatedSearch]
) -> None:
    """Writing: results.csv/.parquet, summary.csv, findings.csv, max_step_bounds.csv (what ended
    each maximum-step search), replicates.csv (what each replicate changes), max_step.json and,
    for model replicates, sensitivity.csv, atomically.

    Args:
        out: The run directory.
        spec: The experiment (its replicates' seed seeds the bootstrap intervals).
        table: The results table (see :func:`result_table`).
        searches: The maximum-step searches by (perturbation name, condition).
    """
    from hsrwalk.experiment.findings import findings, max_step_bounds, sensitivity, summary

    atomic_write(out / "results.csv", lambda tmp: table.to_csv(tmp, index=False))
    atomic_write(out / "results.parquet", lambda tmp: table.to_parquet(tmp, index=False))
    seed = spec.replicates.seed
    s, f = summary(table, seed), findings(table, seed, spec.findings)
    atomic_write(out / "summary.csv", lambda tmp: s.to_csv(tmp, index=False))
    atomic_write(out / "findings.csv", lambda tmp: f.to_csv(tmp, index=False))
    bounds = max_step_bounds(table)
    atomic_write(out / "max_step_bounds.csv", lambda tmp: bounds.to_csv(tmp, index=False))
    draws = draws_table(replicates(spec.replicates), spec.robot)
    atomic_write(out / "replicates.csv", lambda tmp: draws.to_csv(tmp, index=False))
    if spec.replicates.kind == "model":
        sens = sensitivity(table, draws)
        atomic_write(out / "sensitivity.csv", lambda tmp: sens.to_csv(tmp, index=False))
    atomic_write_json(
        out / "max_step.json",
        {
            f"{pn}/{c}": {
                "max_step_cm": 100 * g.result,
                "capped": g.capped,
                "fraction": g.fraction,
                "window_truncated": g.truncated,
                "completed_fraction": {f"{100 * k:.1f}": v for k, v in g.fractions().items()},
                "replicate_max_step_cm": [100 * v for v in g.per_replicate()],
                "replicate_bound_by": g.bound_by(),
                "nominal_trials_cm": [[100 * a, b] for a, b in g.nominal.trials],
            }
            for (pn, c), g in searches.items()
        },
    )
