"""The robustness protocol: how each condition survives disturbances of growing magnitude.

For every named perturbation, condition, test of ``robustness.tests`` (a push's impulse, a rough
ground's amplitude, a height step) and replicate, the test's grid of magnitudes
(``low + k * resolution`` up to ``high``) is walked (``robustness.search``):

- ``grid`` (default): every magnitude of the grid, for every unit. Nothing is assumed of the
  outcomes: a walk that falls at 8 mm of rough ground and survives 9 mm is seen as such. Push
  walks of one unit share their start, and are branched from one walk at the push
  (:func:`~hsrwalk.experiment.tasks.run_branched`) where the engine allows;
- ``bisect``: bisection on replicate 0, then the window every replicate walks
  (:class:`~hsrwalk.experiment.max_step.ReplicatedSearch`). It **assumes monotone outcomes** (a
  walk that survives a magnitude survives every smaller one), which pushes and rough ground are
  known to break; its findings say so.

A walk survives when it completes all its steps without a fall and without the singularity, and
its torso advances at least :data:`ADVANCE_FRACTION` of the plan's. Every walk is a row of
``robustness_walks.csv``; the units, survival curves and findings are computed from it
(:mod:`hsrwalk.experiment.survival`) into ``robustness.csv``, ``robustness_survival.csv``,
``robustness_summary.csv`` and ``robustness_findings.csv``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from hsrwalk.experiment.max_step import GridSearch, ReplicatedSearch, worked
from hsrwalk.experiment.survival import (
    CONTEXT_COLUMNS,
    WALK_COLUMNS,
    robustness_findings,
    robustness_summary,
    survival_table,
    unit_table,
    why_failed,
)
from hsrwalk.gait.tape import PatternRecorder
from hsrwalk.io import atomic_write
from hsrwalk.progress import SILENT, Progress
from hsrwalk.sim.walk.setup import make_pattern, max_samples
from hsrwalk.spec.experiment import ExperimentSpec, FindingsSpec
from hsrwalk.spec.robustness import RobustnessSpec, RobustnessTest
from hsrwalk.spec.walk import WalkSpec

#: Key of one search: (perturbation name, condition, test name).
Key = tuple[str, str, str]


@dataclass(frozen=True)
class Trial:
    """One robustness walk: a unit (key, replicate, ground) at one magnitude (N*s or m)."""

    key: Key
    replicate: int
    ground: int
    magnitude: float

    @property
    def unit(self) -> tuple[Key, int, int]:
        """The unit the trial belongs to."""
        return self.key, self.replicate, self.ground


#: Makes the walk of a trial under its test.
TrialMaker = Callable[[Trial, RobustnessTest], WalkSpec]
#: Walks groups of specs (each group one unit's walks, branched where it can be) and gives their
#: metrics, in order.
Walks = Callable[[list[list[WalkSpec]]], list[list[dict[str, Any]]]]
#: A walk survives when it completes and its torso advances at least this share of the plan's.
ADVANCE_FRACTION = 0.5


def planned_advance(walk: WalkSpec) -> float:
    """How far the MWPG moves the COM along x over the walk [m] (it does not see the robot)."""
    pattern = make_pattern(walk, lambda s: 0.0)
    tape = PatternRecorder(pattern, max_samples(walk, pattern))
    tape.extend(tape.n_max)
    com = tape.samples["com"][: tape.n, 0]
    return float(com[-1] - com[0])


def survives(metrics: dict[str, Any], planned: float) -> bool:
    """Whether a disturbed walk survived: it completed (no fall, no singularity) and its torso
    advanced at least :data:`ADVANCE_FRACTION` of ``planned`` [m] (a walk blocked by a height
    step completes its pattern marking time)."""
    advance = metrics.get("advance_m", math.nan)
    ok = isinstance(advance, float) and advance >= ADVANCE_FRACTION * planned
    return worked(metrics) and ok


def grid_of(test: RobustnessTest) -> GridSearch:
    """The test's grid of magnitudes (N*s or m)."""
    return GridSearch(test.low, test.high, test.resolution, "bisect")


def units_of(spec: ExperimentSpec, n: int) -> list[tuple[Key, int, int]]:
    """Every unit (key, replicate, ground) of the experiment's robustness tests, ``n``
    replicates."""
    rob = spec.robustness
    assert rob is not None
    return [
        ((p.name, str(c), t.name), r, g)
        for p in spec.perturbations
        for c in spec.conditions
        for t in rob.tests
        for r in range(n)
        for g in range(grounds(t))
    ]


def grounds(test: RobustnessTest) -> int:
    """How many grounds a replicate walks the test on (several rough grounds; 1 otherwise)."""
    return test.seeds if test.kind == "rough" else 1


def grid_trials(spec: ExperimentSpec, n: int) -> list[list[Trial]]:
    """Every unit's trials at every magnitude of its test's grid, one list per unit."""
    rob = spec.robustness
    assert rob is not None
    tests = {t.name: t for t in rob.tests}
    out = []
    for key, r, g in units_of(spec, n):
        grid = grid_of(tests[key[2]])
        out.append([Trial(key, r, g, grid.point(k)) for k in range(grid.n + 1)])
    return out


def walk_grid(
    spec: ExperimentSpec, walks: Walks, make: TrialMaker, n: int, progress: Progress = SILENT
) -> list[tuple[Trial, dict[str, Any]]]:
    """Walk every trial of :func:`grid_trials` (one group per unit); each trial with its
    metrics."""
    rob = spec.robustness
    assert rob is not None
    tests = {t.name: t for t in rob.tests}
    groups = grid_trials(spec, n)
    progress.stage(f"robustness grid ({sum(map(len, groups))} walks, {len(groups)} units)")
    metrics = walks([[make(t, tests[t.key[2]]) for t in g] for g in groups])
    return [
        (t, m) for g, ms in zip(groups, metrics, strict=True) for t, m in zip(g, ms, strict=True)
    ]


def walk_bisect(
    spec: ExperimentSpec,
    walks: Walks,
    make: TrialMaker,
    n: int,
    progress: Progress = SILENT,
    survived: Callable[[dict[str, Any]], bool] = worked,
) -> list[tuple[Trial, dict[str, Any]]]:
    """Every (perturbation, condition, test, ground)'s replicated bisection, in lockstep rounds
    (monotone outcomes assumed); each walked trial with its metrics."""
    rob = spec.robustness
    assert rob is not None
    tests = {t.name: t for t in rob.tests}
    searches = {
        (key, g): ReplicatedSearch(grid_of(tests[key[2]]), n, rob.fraction)
        for key, r, g in units_of(spec, 1)
    }
    done: list[tuple[Trial, dict[str, Any]]] = []
    rounds = 0
    while asks := [
        Trial(k, r, g, v) for (k, g), s in searches.items() for v, r in s.propose() or []
    ]:
        rounds += 1
        progress.stage(f"robustness search, round {rounds} ({len(asks)} walks)")
        metrics = walks([[make(t, tests[t.key[2]])] for t in asks])
        for t, (m,) in zip(asks, metrics, strict=True):
            searches[(t.key, t.ground)].tell(t.magnitude, t.replicate, survived(m))
            done.append((t, m))
    return done


def walks_table(
    rob: RobustnessSpec,
    walked: list[tuple[Trial, dict[str, Any]]],
    survived: Callable[[dict[str, Any]], bool],
    seeds: Callable[[Trial], int],
) -> pd.DataFrame:
    """One row per walk (:data:`~hsrwalk.experiment.survival.WALK_COLUMNS` and the context
    columns the walks' metrics have), from the trials and their metrics.

    Args:
        rob: The robustness spec.
        walked: Each trial with its walk's metrics.
        survived: Whether a walk's metrics count as surviving.
        seeds: The rough ground's seed of a trial (-1 for the other tests).
    """
    tests = {t.name: t for t in rob.tests}
    rows = []
    for t, m in walked:
        test, ok = tests[t.key[2]], survived(m)
        rows.append(
            {"perturbation": t.key[0], "condition": t.key[1], "test": test.name,
             "kind": test.kind, "unit": test.unit, "search": rob.search,
             "replicate": t.replicate, "ground": t.ground, "terrain_seed": seeds(t),
             "magnitude": t.magnitude, "survived": ok, "why": why_failed(m, ok),
             "advance_m": m.get("advance_m", math.nan),
             **{c: m[c] for c in CONTEXT_COLUMNS if c in m}}
        )  # fmt: skip
    return pd.DataFrame(rows, columns=[*WALK_COLUMNS, *_context(rows)])


def _context(rows: list[dict[str, Any]]) -> list[str]:
    """The context columns some row has, in :data:`CONTEXT_COLUMNS`' order."""
    have = set().union(*(r.keys() for r in rows)) if rows else set()
    return [c for c in CONTEXT_COLUMNS if c in have]


def grids(rob: RobustnessSpec) -> dict[str, dict[str, float]]:
    """Each test's grid (low, high, resolution; N*s or m)."""
    return {t.name: {"low": t.low, "high": t.high, "resolution": t.resolution} for t in rob.tests}


def write_robustness(
    out: Path,
    rob: RobustnessSpec,
    walks: pd.DataFrame,
    seed: int = 0,
    rule: FindingsSpec | None = None,
) -> dict[str, pd.DataFrame]:
    """Write robustness_walks.csv and the tables computed from it (robustness.csv: the units;
    robustness_survival.csv, robustness_summary.csv, robustness_findings.csv), atomically.

    Returns:
        The written tables by file stem.
    """
    units = unit_table(walks, grids(rob))
    tables = {
        "robustness_walks": walks,
        "robustness": units,
        "robustness_survival": survival_table(walks),
        "robustness_summary": robustness_summary(units, seed),
        "robustness_findings": robustness_findings(units, seed, rule),
    }
    for stem, frame in tables.items():
        _write_csv(out / f"{stem}.csv", frame)
    return tables


def _write_csv(path: Path, frame: pd.DataFrame) -> None:
    """``frame`` as CSV at ``path``, atomically."""
    atomic_write(path, lambda tmp: frame.to_csv(tmp, index=False))
