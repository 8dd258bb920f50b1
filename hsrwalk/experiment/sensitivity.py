"""How chaotic a walk is: the spread of f and the ZMP variances under micro-perturbations.

`hsrwalk sensitivity` walks N micro-perturbed copies (see
:class:`~hsrwalk.spec.replicate.ReplicateSpec`, default the ladder of torso COM offsets of k
micrometres, k = 0..N-1) of each condition at the experiment's step lengths, and reports for each
condition the mean, standard deviation and coefficient of variation (CV) of f and of the x and y ZMP
variances over the walks that completed all their steps, with the outcome counts. A CV of a few per
cent means that single walks can be compared; tens of per cent means they are draws.
"""

from __future__ import annotations

import math
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from hsrwalk.experiment.replicates import perturbed, replicates
from hsrwalk.progress import SILENT, Progress
from hsrwalk.spec.experiment import ExperimentSpec
from hsrwalk.spec.replicate import ReplicateSpec

#: The metrics whose spread is measured.
METRICS = ("f_N", "zmp_var_x_cm2", "zmp_var_y_cm2")


def spread(values: list[float]) -> dict[str, float]:
    """Mean, sample standard deviation and CV (std / |mean|) of the finite values."""
    x = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if len(x) < 2:
        mean = float(x[0]) if len(x) else math.nan
        return {"mean": mean, "std": math.nan, "cv": math.nan, "n": len(x)}
    mean, std = float(x.mean()), float(x.std(ddof=1))
    return {"mean": mean, "std": std, "cv": std / abs(mean) if mean else math.nan, "n": len(x)}


def summarise(walks: list[dict[str, Any]]) -> dict[str, Any]:
    """One condition's outcome counts and spreads (over the completed walks)."""
    done = [m for m in walks if m.get("outcome") == "completed"]
    out: dict[str, Any] = {"outcomes": dict(Counter(str(m.get("outcome")) for m in walks))}
    for key in METRICS:
        out[key] = spread([float(m[key]) for m in done])
    return out


def sensitivity(
    spec: ExperimentSpec,
    steps: dict[str, float],
    runner: Any,
    family: ReplicateSpec | None = None,
) -> dict[str, Any]:
    """Walk every condition's micro-perturbed copies and measure their spread.

    Args:
        spec: The experiment (its first perturbation is the robot perturbed).
        steps: Step length of each condition [m].
        runner: A :class:`~hsrwalk.experiment.run.Runner` (backend and cache).
        family: The micro-perturbations (default: a ladder of 1 micrometre torso COM offsets, 8).

    Returns:
        ``{"perturbation": ..., "conditions": {condition: summary}, "worst_cv_f": float}``; each
        summary holds ``step_length_cm``, ``outcomes`` and, per metric, mean, std, cv and n.
    """
    from hsrwalk.experiment.run import walk_spec

    family = family or ReplicateSpec(n=8, kind="ladder")
    reps = replicates(family)
    pert = spec.perturbations[0]
    keys = [(c, r) for c in steps for r in reps]
    specs = [perturbed(walk_spec(spec, pert, c, steps[c]), r) for c, r in keys]
    metrics = runner.walks(specs, [None] * len(specs))
    out: dict[str, Any] = {}
    for c in steps:
        walks = [m for (cc, _), m in zip(keys, metrics, strict=True) if cc == c]
        out[c] = {"step_length_cm": 100 * steps[c], **summarise(walks)}
    cvs = [s["f_N"]["cv"] for s in out.values()]
    worst = max(cvs) if cvs and all(math.isfinite(v) for v in cvs) else math.nan
    return {"perturbation": family.model_dump(), "conditions": out, "worst_cv_f": worst}


def experiment_steps(spec: ExperimentSpec, runner: Any) -> dict[str, float]:
    """The paper protocol's step length of every condition, from the maximum-step search on the
    unperturbed robot [m] (the feedback condition at the CPG condition's, as the spec says)."""
    from hsrwalk.experiment.run import paper_step, replicate_maker, search_max_steps

    pert, nominal = spec.perturbations[0], replicates(ReplicateSpec(n=1))
    makers = {c: replicate_maker(spec, pert, c, nominal) for c in spec.conditions}
    searches = search_max_steps(runner, makers, spec.max_step, 1, runner.progress)
    found = {c: g.result for c, g in searches.items()}
    return {c: paper_step(spec, found, c) for c in spec.conditions if not math.isnan(found[c])}


def write_sensitivity(result: dict[str, Any], out: Path) -> Path:
    """Write ``sensitivity.json`` into ``out`` atomically."""
    from hsrwalk.io import atomic_write_json

    target = out / "sensitivity.json"
    atomic_write_json(target, result)
    return target


def run_sensitivity(
    spec: ExperimentSpec,
    out: Path,
    family: ReplicateSpec | None = None,
    step: float | None = None,
    progress: Progress = SILENT,
) -> dict[str, Any]:
    """`hsrwalk sensitivity` as a library call: steps, walks, ``sensitivity.json`` in ``out``.

    Args:
        spec: The experiment.
        out: Run directory (its walk cache makes a rerun redo nothing).
        family: The micro-perturbations (default: 8 rungs of a 1 micrometre COM ladder).
        step: One step length for every condition [m]; default the paper protocol's steps from
            the maximum-step search.
        progress: Told of the search rounds and of the walks as they finish.
    """
    from hsrwalk.experiment.cache import RolloutCache
    from hsrwalk.experiment.lock import claim_run_dir
    from hsrwalk.experiment.run import Runner
    from hsrwalk.optim.evaluators import make_evaluator

    with claim_run_dir(out, spec, spec.perturbations[0].seed):
        ev = make_evaluator(spec.backend, spec.workers, spec.ray_address)
        try:
            runner = Runner(ev, RolloutCache(out), False, progress)
            steps: dict[str, float] = (
                {str(c): step for c in spec.conditions}
                if step is not None
                else experiment_steps(spec, runner)
            )
            progress.stage("the perturbed copies")
            result = sensitivity(spec, steps, runner, family)
        finally:
            ev.close()
        write_sensitivity(result, out)
    return result
