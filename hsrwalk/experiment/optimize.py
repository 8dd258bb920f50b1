"""`hsrwalk optimize` as a library call: TPEP on the walking robot, into a resumable run directory.

The run directory holds ``spec.resolved.yaml``, ``provenance.json``, ``tpep.ckpt`` (the optimiser's
state after every generation), and when done ``history.parquet`` (convergence), ``result.json``,
``cpg.optimized.yaml`` (the format of ``data/cpg/paper-table3.yaml``: any command that takes a CPG
file takes it), and the best individual's walk (``best/metrics.json``, ``best/trace.parquet``,
``best/run.rrd``).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pandas as pd

from hsrwalk.errors import RunDirError
from hsrwalk.experiment.cpg_problem import CpgWalkProblem, as_list, params_of, walk_of
from hsrwalk.experiment.lock import claim_run_dir
from hsrwalk.io import atomic_write, atomic_write_json, atomic_write_text
from hsrwalk.optim.evaluators import make_evaluator
from hsrwalk.optim.tpep import TpepResult, minimize_problem
from hsrwalk.spec.base import load_spec, to_yaml
from hsrwalk.spec.imported import ROBOT_PATHS
from hsrwalk.spec.optimize import DECISION, OptimizeSpec

CHECKPOINT = "tpep.ckpt"


def load_run_spec(run_dir: Path, overrides: dict[str, Any] | None = None) -> OptimizeSpec:
    """The resolved spec of an optimisation run directory (for ``--resume``).

    Args:
        run_dir: The run directory.
        overrides: Values to set before validating, by dotted YAML path (e.g.
            ``{"workers": 2}``), as :func:`~hsrwalk.spec.base.load_spec` does.

    Raises:
        RunDirError: ``run_dir`` holds no ``spec.resolved.yaml``.
        SpecError: The spec, with the overrides set, is invalid.
    """
    f = run_dir / "spec.resolved.yaml"
    if not run_dir.is_dir() or not f.exists():
        raise RunDirError(f"{run_dir}: not an optimisation run directory (no spec.resolved.yaml)")
    return load_spec(OptimizeSpec, f, overrides, resolve=ROBOT_PATHS)


def run_optimize(
    spec: OptimizeSpec,
    out: Path,
    *,
    resume: bool = False,
    callback: Callable[[dict[str, Any]], None] | None = None,
    record: bool = True,
    force: bool = False,
) -> TpepResult:
    """Optimise the CPG and write the run directory (see the module docstring).

    ``out`` is locked for the run and must be new or ``spec``'s (see
    :func:`~hsrwalk.experiment.lock.claim_run_dir`); a run of ``spec`` found there with a checkpoint
    is continued from it, as with ``resume``.

    Args:
        spec: The optimisation spec.
        out: Run directory.
        resume: Continue from ``out``'s checkpoint (``out`` must be a run directory).
        callback: Called after every generation with its history row (for progress bars).
        record: Write the best walk's rerun recording.
        force: Start ``out`` afresh even when it holds a run (of this or another spec).
    """
    if resume:
        load_run_spec(out)
    with claim_run_dir(out, spec, spec.seed, force=force) as existing:
        resume = existing and (out / CHECKPOINT).exists()
        result, checked = _optimize(spec, out, resume, callback)
        write_outputs(spec, out, result, record, checked)
    return result


def _optimize(
    spec: OptimizeSpec,
    out: Path,
    resume: bool,
    callback: Callable[[dict[str, Any]], None] | None,
) -> tuple[TpepResult, dict[str, Any] | None]:
    """The search, then its optimum validated on replicates (see :func:`validate_optimum`)."""
    problem = CpgWalkProblem(spec)
    t = spec.tpep
    initial = initial_population(spec, out)
    evaluator = make_evaluator(spec.backend, spec.workers, spec.ray_address)
    try:
        result = minimize_problem(
            problem,
            spec.bounds.as_list(),
            seed=spec.seed,
            max_evals=t.max_evals,
            evaluator=evaluator,
            checkpoint=out / CHECKPOINT,
            resume=resume,
            callback=callback,
            **t.model_dump(exclude={"max_evals", "include_start"}),
            initial=initial,
        )
        checked = validate_optimum(spec, result, evaluator) if spec.validation_replicates else None
    finally:
        evaluator.close()
    return result, checked


def initial_population(spec: OptimizeSpec, out: Path | None) -> tuple[tuple[float, ...], ...]:
    """The known points of TPEP's first population: the base parameters (``tpep.include_start``)
    and the presolve's two starts (``presolve`` > 0), which it also writes to ``out/presolve.json``
    (unless ``out`` is None)."""
    points: list[tuple[float, ...]] = []
    if spec.tpep.include_start:
        points.append(tuple(float(getattr(spec.cpg, n)) for n in DECISION))
    if spec.presolve:
        from dataclasses import asdict

        from hsrwalk.experiment.presolve import presolve

        found = presolve(spec, spec.presolve)
        if out is not None:
            atomic_write_json(out / "presolve.json", asdict(found))
        points += found.starts(spec.cpg)
    return tuple(points)


def validate_optimum(spec: OptimizeSpec, result: TpepResult, evaluator: Any) -> dict[str, Any]:
    """The optimum's and the base parameters' f over the same ``validation_replicates`` paired
    replicates, with 95 % bootstrap intervals, and their paired ratio."""
    from hsrwalk.experiment.replicates import perturbed, replicates
    from hsrwalk.experiment.tasks import run_walks
    from hsrwalk.stats import mean_interval, ratio_interval

    reps = replicates(spec.replicates.model_copy(update={"n": spec.validation_replicates}))
    sets = {"optimum": params_of(spec.cpg, result.x), "base": spec.cpg}
    walks = [perturbed(walk_of(spec, p), r) for p in sets.values() for r in reps]
    ms = run_walks(evaluator, walks)
    n = len(reps)
    f = {k: [float(m["f_N"]) if m.get("outcome") == "completed" else float("nan")  # type: ignore[arg-type]
             for m in ms[i * n : (i + 1) * n]] for i, k in enumerate(sets)}  # fmt: skip
    seed = spec.replicates.seed
    ratio = ratio_interval(f["optimum"], f["base"], seed)
    out: dict[str, Any] = {"replicates": n, "seed": spec.replicates.seed}
    for k, v in f.items():
        iv = mean_interval(v, seed)
        out[k] = {"f_N": iv.value, "ci_low": iv.low, "ci_high": iv.high, "n": iv.n, "walks": v}
    out["ratio_optimum_over_base"] = {
        "ratio": ratio.value,
        "ci_low": ratio.low,
        "ci_high": ratio.high,
    }
    return out


def write_outputs(
    spec: OptimizeSpec,
    out: Path,
    result: TpepResult,
    record: bool = True,
    validation: dict[str, Any] | None = None,
) -> None:
    """History, result (with the validation on replicates), the optimised CPG file and the best
    walk (replicate 0)."""
    history = pd.DataFrame(result.history)
    history["lambdas"] = history["lambdas"].map(lambda v: list(map(float, v)))

    def write_history(tmp: Path) -> None:
        history.to_parquet(tmp, index=False)

    atomic_write(out / "history.parquet", write_history)
    params = params_of(spec.cpg, result.x)
    header = (
        "# CPG parameters optimised by TPEP (hsrwalk optimize), seed "
        f"{spec.seed}, {result.n_evals} candidates x {spec.replicates.n} replicates; mean f = "
        f"{result.fun:.3f} N, max |c| = {result.max_violation:.3g}\n"
    )
    atomic_write_text(out / "cpg.optimized.yaml", header + to_yaml(params))
    atomic_write_json(
        out / "result.json",
        {
            "x": dict(zip(DECISION, as_list(result.x), strict=True)),
            "f_N": result.fun,
            "max_violation": result.max_violation,
            "constraints": {f"c{i + 1}": v for i, v in enumerate(result.evaluation.h)},
            "n_evals": result.n_evals,
            "walk": result.evaluation.info,
            "failures": result.failures,
            "success": result.success,
            "validation": validation,
        },
    )
    from hsrwalk.experiment.walk import run_walk

    run_walk(walk_of(spec, params), out / "best", record=record)
