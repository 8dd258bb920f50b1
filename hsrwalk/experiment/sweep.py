"""`hsrwalk sweep` as a library call: a grid over spec fields, each point walked with replicates.

Every grid point's walks (all its replicates) run as one parallel batch on the configured backend;
every finished walk is cached in the run directory, so that an interrupted sweep resumes without
redoing any. Outputs: ``sweep.csv``/``sweep.parquet`` (one row per walk), ``sweep-summary.csv``
(per point and metric: n, mean, std, CV and a 95 % bootstrap interval over the completed walks,
and the seconds per walk) and one figure per swept field (``figures/sweep-<field>.png``).
"""

from __future__ import annotations

import copy
import itertools
import math
import time
from pathlib import Path
from typing import Any

import pandas as pd
from pydantic import BaseModel
from pydantic_core import to_jsonable_python

from hsrwalk.errors import SpecError
from hsrwalk.experiment.replicates import Replicate, replicates
from hsrwalk.progress import SILENT, Progress
from hsrwalk.spec.base import validate
from hsrwalk.spec.experiment import ExperimentSpec
from hsrwalk.spec.sweep import WALK_AXES, SweepSpec
from hsrwalk.stats import mean_interval

#: Experiment fields a sweep may change (what a walk is made of).
SWEEPABLE = (
    "robot", "sim", "gait", "cpg", "cpg_warmup", "metrics", "disturbances", "balance", "replicates"
)  # fmt: skip
METRICS = ("f_N", "zmp_var_x_cm2", "zmp_var_y_cm2")


def expand(grid: dict[str, list[Any]]) -> list[dict[str, Any]]:
    """The Cartesian product of the grid, in the order written (the last key varies fastest)."""
    keys = list(grid)
    return [dict(zip(keys, combo, strict=True)) for combo in itertools.product(*grid.values())]


def points(sweep: SweepSpec) -> list[dict[str, Any]]:
    """Every point: each case (``case`` holds its name) crossed with every grid combination."""
    grid = expand(sweep.grid)
    if not sweep.cases:
        return grid
    return [{"case": name, **case, **g} for name, case in sweep.cases.items() for g in grid]


def swept(sweep: SweepSpec) -> list[str]:
    """The columns that tell points apart: ``case`` (if any), then the grid's fields."""
    return (["case"] if sweep.cases else []) + list(sweep.grid)


def _set(data: dict[str, Any], key: str, value: Any, where: str) -> None:
    """Set dotted ``key`` in the experiment mapping; an error names ``<where>.<key>``."""
    path = key.split(".")
    if path[0] not in SWEEPABLE:
        allowed = ", ".join((*SWEEPABLE, *WALK_AXES))
        raise SpecError(f"{where}.{key}: not a field a walk is made of (sweep {allowed})")
    node: Any = data
    for i, part in enumerate(path[:-1]):
        if node.get(part) is None:
            node[part] = {}
        node = node[part]
        if not isinstance(node, dict):
            raise SpecError(f"{where}.{key}: {'.'.join(path[: i + 1])} is not a mapping")
    node[path[-1]] = copy.deepcopy(value)


def point_spec(sweep: SweepSpec, values: dict[str, Any]) -> ExperimentSpec:
    """The experiment spec of one point (the walk axes left out).

    Raises:
        SpecError: The point is not a valid spec; the message names ``grid.<field>`` or
            ``cases.<name>.<field>``.
    """
    case = values.get("case")
    own = set(sweep.cases[case]) if case is not None else set()
    data = copy.deepcopy(sweep.experiment)
    if sweep.disturbances is not None:
        data["disturbances"] = sweep.disturbances.model_dump(mode="json")
    for key, value in values.items():
        if key not in (*WALK_AXES, "case"):
            _set(data, key, value, f"cases.{case}" if key in own else "grid")
    try:
        return validate(ExperimentSpec, data)
    except SpecError as exc:
        msg = str(exc)
        where = "grid"
        if any(msg.startswith(f"{k}:") or msg.startswith(f"{k}.") for k in own):
            where = f"cases.{case}"
        raise SpecError(f"{where}.{msg}") from None


def check(sweep: SweepSpec) -> list[ExperimentSpec]:
    """Validate the base experiment and every grid point before any walk runs."""
    validate(ExperimentSpec, sweep.experiment, "experiment")
    return [point_spec(sweep, values) for values in points(sweep)]


def point_values(spec: ExperimentSpec, values: dict[str, Any]) -> dict[str, Any]:
    """The swept values as the validated spec holds them (``"4e5"`` read as 400000.0); values
    that are not scalars as their repr."""
    out: dict[str, Any] = {}
    for key, value in values.items():
        if key not in (*WALK_AXES, "case"):
            node: Any = spec
            for part in key.split("."):  # attributes: a field at its default leaves the dump
                node = getattr(node, part) if isinstance(node, BaseModel) else node[part]
            value = to_jsonable_python(node)
        out[key] = value if isinstance(value, int | float | str | bool) else repr(value)
    return out


def _step(sweep: SweepSpec, values: dict[str, Any], condition: str) -> float:
    if "step_length" in values:
        return float(values["step_length"])
    s = sweep.step_length
    if isinstance(s, dict):
        if condition not in s:
            raise SpecError(f"step_length: no step for condition {condition!r}, got {s}")
        return float(s[condition])
    return float(s)


def point_replicates(sweep: SweepSpec, spec: ExperimentSpec) -> list[Replicate]:
    """The replicates of one grid point: the sweep's, or with ``replicates_of: experiment`` the
    point's experiment's (its swept ``replicates.*`` applied)."""
    return replicates(spec.replicates if sweep.replicates_of == "experiment" else sweep.replicates)


def point_walks(sweep: SweepSpec, spec: ExperimentSpec, values: dict[str, Any]) -> list[Any]:
    """(condition, step [m], replicate, walk spec) of every walk of one grid point."""
    from hsrwalk.experiment.run import walk_spec

    conditions = [values["condition"]] if "condition" in values else list(spec.conditions)
    pert = spec.perturbations[0]
    out = []
    for c in conditions:
        step = _step(sweep, values, c)
        for r in point_replicates(sweep, spec):
            out.append((c, step, r.number, walk_spec(spec, pert, c, step, r)))
    return out


def run_sweep(
    sweep: SweepSpec, out: Path, progress: Progress = SILENT
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Run the sweep into ``out`` (resuming what a previous run there finished).

    Returns:
        (one row per walk, the per-point summary); both also written, with the figures.
    """
    from hsrwalk.experiment.lock import claim_run_dir

    specs = check(sweep)
    with claim_run_dir(out, sweep, sweep.seed):
        return _run_sweep(sweep, specs, out, progress)


def _run_sweep(
    sweep: SweepSpec, specs: list[ExperimentSpec], out: Path, progress: Progress
) -> tuple[pd.DataFrame, pd.DataFrame]:
    from hsrwalk.experiment.cache import RolloutCache
    from hsrwalk.experiment.run import Runner
    from hsrwalk.optim.evaluators import make_evaluator

    ev = make_evaluator(sweep.backend, sweep.workers, sweep.ray_address)
    rows: list[dict[str, Any]] = []
    seconds: dict[int, float] = {}
    max_steps: dict[tuple[int, str], float] = {}
    try:
        runner = Runner(ev, RolloutCache(out), False, progress)
        for i, (values, spec) in enumerate(zip(points(sweep), specs, strict=True)):
            progress.stage(f"point {i + 1}/{len(specs)}")
            rows += _walk_point(sweep, runner, i, values, spec, seconds, max_steps)

    finally:
        ev.close()
    table = pd.DataFrame(rows)
    summary = summarise(table, swept(sweep), seconds, sweep.seed)
    if sweep.max_step:
        summary["max_step_cm"] = [
            100 * max_steps.get((int(p), str(c)), math.nan)
            for p, c in zip(summary["point"], summary["condition"], strict=True)
        ]
    write_sweep(out, table, summary)
    return table, summary


def _walk_point(
    sweep: SweepSpec,
    runner: Any,
    i: int,
    values: dict[str, Any],
    spec: ExperimentSpec,
    seconds: dict[int, float],
    max_steps: dict[tuple[int, str], float],
) -> list[dict[str, Any]]:
    walks = point_walks(sweep, spec, values)
    if sweep.max_step:
        _max_steps(sweep, runner, spec, values, max_steps, i)
    misses = runner.cache.misses
    start = time.perf_counter()
    metrics = runner.walks([w[3] for w in walks], [None] * len(walks))
    fresh = runner.cache.misses - misses
    if fresh == len(walks):  # a point partly resumed from the cache has no honest time
        seconds[i] = (time.perf_counter() - start) * runner.ev.workers / len(walks)
    shown = point_values(spec, values)
    return [
        {"point": i, **shown, "condition": c, "step_length_cm": 100 * step, "replicate": r,
         "outcome": m.get("outcome"), **{k: m.get(k, math.nan) for k in METRICS},
         "n_steps": m.get("n_steps", 0), "fell": bool(m.get("fell", False))}
        for (c, step, r, _), m in zip(walks, metrics, strict=True)
    ]  # fmt: skip


def _max_steps(
    sweep: SweepSpec,
    runner: Any,
    spec: ExperimentSpec,
    values: dict[str, Any],
    out: dict[tuple[int, str], float],
    i: int,
) -> None:
    """The point's maximum step of each condition over the replicates [m], into ``out``."""
    from hsrwalk.experiment.run import replicate_maker, search_max_steps

    reps = point_replicates(sweep, spec)
    pert = spec.perturbations[0]
    conditions = [values["condition"]] if "condition" in values else list(spec.conditions)
    makers = {c: replicate_maker(spec, pert, c, reps) for c in conditions}
    for c, s in search_max_steps(runner, makers, spec.max_step, len(reps)).items():
        out[(i, c)] = s.result


def summarise(
    table: pd.DataFrame, fields: list[str], seconds: dict[int, float], seed: int = 0
) -> pd.DataFrame:
    """Per grid point, condition and metric: n completed, mean, std, CV and the 95 % interval."""
    keys = ["point", *[f for f in fields if f not in ("condition", "step_length")], "condition"]
    rows = []
    for _, g in table.groupby(["point", "condition", "step_length_cm"], sort=False):
        first = g.iloc[0]
        done = g[g["outcome"] == "completed"]
        for metric in METRICS:
            iv = mean_interval(done[metric].astype(float).tolist(), seed)
            rows.append(
                {**{k: first[k] for k in keys}, "step_length_cm": first["step_length_cm"],
                 "metric": metric, "walks": len(g), "n": iv.n, "mean": iv.value, "std": iv.std,
                 "cv": iv.std / abs(iv.value) if iv.value else math.nan,
                 "ci_low": iv.low, "ci_high": iv.high,
                 "s_per_walk": seconds.get(int(first["point"]), math.nan)}
            )  # fmt: skip
    return pd.DataFrame(rows)


def write_sweep(out: Path, table: pd.DataFrame, summary: pd.DataFrame) -> None:
    """Write sweep.csv/.parquet and sweep-summary.csv (the figures are the report layer's:
    :func:`hsrwalk.report.figures.sweep_figures`)."""
    from hsrwalk.io import atomic_write

    atomic_write(out / "sweep.csv", lambda tmp: table.to_csv(tmp, index=False))
    atomic_write(out / "sweep.parquet", lambda tmp: table.to_parquet(tmp, index=False))
    atomic_write(out / "sweep-summary.csv", lambda tmp: summary.to_csv(tmp, index=False))
