"""`hsrwalk run-experiment` as a library call: the paper's three conditions, end to end.

For every repeat (perturbation) and condition, the maximum step length is searched (see
:mod:`hsrwalk.experiment.max_step`); then the final walks are simulated with their traces and
recordings under two protocols:

- ``paper``: each condition at its own maximum step, the feedback condition at the CPG condition's
  (the paper's protocol; ``feedback_step`` selects);
- ``common``: every condition at one step length (``common_step``, or the largest that all reach),
  since f grows with the step length.

All independent walks of a round run in parallel on the configured backend. Every finished walk is
cached in the run directory, so that an interrupted run resumes without redoing any.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd

from hsrwalk.experiment.cache import RolloutCache, walk_key
from hsrwalk.experiment.lock import claim_run_dir
from hsrwalk.experiment.max_step import GridSearch, worked
from hsrwalk.experiment.tasks import run_walks
from hsrwalk.io import atomic_write, atomic_write_json
from hsrwalk.optim.evaluators import Evaluator, make_evaluator
from hsrwalk.spec.experiment import ExperimentSpec, MaxStepSpec, Perturbation
from hsrwalk.spec.walk import WalkSpec

RESULT_COLUMNS = (
    "perturbation", "seed", "condition", "protocol", "step_length_cm", "f_N", "zmp_var_x_cm2",
    "zmp_var_y_cm2", "max_step_cm", "max_step_capped", "fell", "outcome", "n_steps", "walk_dir",
)  # fmt: skip

Progress = Callable[[str, int, int], None]


def walk_spec(spec: ExperimentSpec, pert: Perturbation, condition: str, step: float) -> WalkSpec:
    """The walk of one condition and repeat at step length ``step`` [m]."""
    torso = spec.robot.torso.model_copy(
        update={
            k: v
            for k, v in (("com_y", pert.torso_com_y), ("com_x", pert.torso_com_x))
            if v is not None
        }
    )
    robot = spec.robot.model_copy(update={"torso": torso})
    command = spec.gait.command.model_copy(update={"step_length": step})
    gait = spec.gait.model_copy(update={"command": command})
    return WalkSpec(
        robot=robot,
        sim=spec.sim,
        gait=gait,
        condition=condition,  # type: ignore[arg-type]
        cpg=None if condition == "constant" else spec.cpg,
        cpg_warmup=spec.cpg_warmup,
        metrics=spec.metrics,
        seed=pert.seed,
    )


class Runner:
    def __init__(self, evaluator: Evaluator, cache: RolloutCache, record: bool) -> None:
        self.ev, self.cache, self.record = evaluator, cache, record

    def walks(self, specs: list[WalkSpec], outs: list[str | None]) -> list[dict[str, Any]]:
        keys = [
            walk_key(s, "metrics" if o is None else f"walk:{o}:{self.record}")
            for s, o in zip(specs, outs, strict=True)
        ]
        results: list[dict[str, Any] | None] = [self.cache.get(k) for k in keys]
        todo = [i for i, r in enumerate(results) if r is None]
        fresh = run_walks(self.ev, [specs[i] for i in todo], [outs[i] for i in todo], self.record)
        for i, m in zip(todo, fresh, strict=True):
            if m.get("outcome") != "error":
                self.cache.put(keys[i], m)
            results[i] = m
        return [r for r in results if r is not None]


def search_max_steps(
    runner: Runner,
    makers: dict[Any, Callable[[float], WalkSpec]],
    ms: MaxStepSpec,
    progress: Progress | None = None,
) -> dict[Any, GridSearch]:
    """Run one maximum-step search per key in lockstep: each round walks every open search's proposal
    in parallel."""
    searches = {key: GridSearch(ms.low, ms.high, ms.resolution, ms.method) for key in makers}
    rounds = 0
    while True:
        asks: list[tuple[Any, float]] = []
        for key, search in searches.items():
            proposal = search.propose()
            if proposal is not None:
                asks.append((key, proposal))
        if not asks:
            return searches
        rounds += 1
        if progress:
            progress(f"max-step search, round {rounds}", rounds, 0)
        specs = [makers[key](step) for key, step in asks]
        for (key, step), m in zip(asks, runner.walks(specs, [None] * len(specs)), strict=True):
            searches[key].tell(step, worked(m))


def run_experiment(
    spec: ExperimentSpec,
    out: Path,
    progress: Progress | None = None,
    evaluator: Evaluator | None = None,
    force: bool = False,
) -> pd.DataFrame:
    """Run the experiment into ``out`` (resuming what a previous run of ``spec`` there finished).

    ``out`` is locked for the run, and must be new or ``spec``'s (see
    :func:`~hsrwalk.experiment.lock.claim_run_dir`; ``force`` starts it afresh).

    Returns:
        The results table (one row per repeat, condition and protocol), also written as
        ``results.csv`` and ``results.parquet``.
    """
    with claim_run_dir(out, spec, spec.perturbations[0].seed, force=force):
        own = evaluator is None
        ev = evaluator or make_evaluator(spec.backend, spec.workers, spec.ray_address)
        try:
            return _run(spec, out, Runner(ev, RolloutCache(out), spec.record), progress)
        finally:
            if own:
                ev.close()


def _run(
    spec: ExperimentSpec, out: Path, runner: Runner, progress: Progress | None
) -> pd.DataFrame:
    perts = {p.name: p for p in spec.perturbations}
    makers: dict[Any, Callable[[float], WalkSpec]] = {
        (pert.name, c): functools.partial(walk_spec, spec, pert, c)
        for pert in spec.perturbations
        for c in spec.conditions
    }
    searches = search_max_steps(runner, makers, spec.max_step, progress)
    rounds = max(len(g.trials) for g in searches.values())
    max_step = {key: s.result for key, s in searches.items()}
    # the final walks
    plan: list[tuple[str, Any, str, float]] = []  # perturbation, condition, protocol, step
    for pert in spec.perturbations:
        for c in spec.conditions:
            step = max_step[(pert.name, c)]
            if (
                c == "cpg-feedback"
                and spec.feedback_step == "same-as-cpg"
                and "cpg" in spec.conditions
            ):
                step = max_step[(pert.name, "cpg")]
            plan.append((pert.name, c, "paper", step))
        reached = [max_step[(pert.name, c)] for c in spec.conditions]
        common = spec.common_step if spec.common_step is not None else min(reached)
        for c in spec.conditions:
            plan.append((pert.name, c, "common", common))
    unique: dict[tuple[str, Any, float], str] = {}
    for pname, c, _, step in plan:
        if not math.isnan(step):
            name = f"{c}-S{round(step * 1e4):04d}"
            unique.setdefault((pname, c, step), str(out / "walks" / pname / name))
    keys = list(unique)
    if progress:
        progress(f"final walks ({len(keys)})", rounds + 1, 0)
    specs = [walk_spec(spec, perts[pname], c, step) for pname, c, step in keys]
    metrics = runner.walks(specs, [unique[k] for k in keys])
    done = dict(zip(keys, metrics, strict=True))
    rows = []
    for pname, c, protocol, step in plan:
        m = done.get((pname, c, step), {"outcome": "no-step", "fell": False})
        s = searches[(pname, c)]
        rows.append(
            {
                "perturbation": pname,
                "seed": perts[pname].seed,
                "condition": c,
                "protocol": protocol,
                "step_length_cm": 100 * step,
                "f_N": m.get("f_N", math.nan),
                "zmp_var_x_cm2": m.get("zmp_var_x_cm2", math.nan),
                "zmp_var_y_cm2": m.get("zmp_var_y_cm2", math.nan),
                "max_step_cm": 100 * s.result,
                "max_step_capped": s.capped,
                "fell": bool(m.get("fell", False)),
                "outcome": m.get("outcome"),
                "n_steps": m.get("n_steps", 0),
                "walk_dir": str(Path(unique[(pname, c, step)]).relative_to(out))
                if (pname, c, step) in unique
                else "",
            }
        )
    table = pd.DataFrame(rows, columns=list(RESULT_COLUMNS))
    atomic_write(out / "results.csv", lambda tmp: table.to_csv(tmp, index=False))
    atomic_write(out / "results.parquet", lambda tmp: table.to_parquet(tmp, index=False))
    atomic_write_json(
        out / "max_step.json",
        {f"{pn}/{c}": {"max_step_cm": 100 * g.result, "capped": g.capped, "trials_cm": [[100 * a, b] for a, b in g.trials]}
         for (pn, c), g in searches.items()},
    )  # fmt: skip
    return table
