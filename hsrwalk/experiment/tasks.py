"""Walks as tasks for the evaluation backends (so that experiments scale out like optimisations).

A :class:`WalkTasks` is a picklable batch "problem" whose decision vector is the index of a walk: the
backends' ordering, retry and failure handling then apply to experiments unchanged. A
:class:`BranchTasks` is the same for groups of walks branched at a push
(:mod:`hsrwalk.sim.walk.branch`): one task per group.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hsrwalk.optim.evaluators import Evaluator
from hsrwalk.optim.problem import Evaluation, Vec
from hsrwalk.spec.walk import WalkSpec


@dataclass(frozen=True)
class WalkTasks:
    """Walk ``specs[i]``; with ``outs[i]`` set, write its run directory there (trace, and the
    recording where ``records[i]``)."""

    specs: tuple[WalkSpec, ...]
    outs: tuple[str | None, ...]
    records: tuple[bool, ...]
    n_eq: int = 0
    n_ineq: int = 0

    def part(self, x: Vec) -> tuple[WalkTasks, Vec]:
        """Walk ``x``'s batch of one (what a pool worker is sent), and its index there."""
        i = int(x[0])
        one = WalkTasks((self.specs[i],), (self.outs[i],), (self.records[i],))
        return one, np.array([0.0])

    def evaluate(self, x: Vec) -> Evaluation:
        i = int(x[0])
        out = self.outs[i]
        if out is None:
            from hsrwalk.sim.walk.rollout import rollout

            metrics = rollout(self.specs[i], keep_trace=False).metrics.to_dict()
        else:
            from hsrwalk.experiment.walk import run_walk

            metrics = run_walk(self.specs[i], Path(out), record=self.records[i]).metrics.to_dict()
        return Evaluation(float(metrics["f_N"]), info=dict(metrics))


def run_walks(
    evaluator: Evaluator,
    specs: list[WalkSpec],
    outs: list[str | None] | None = None,
    records: list[bool] | bool = True,
    done: Callable[[], None] | None = None,
) -> list[dict[str, object]]:
    """Metrics of each walk, in order; a walk that failed twice gets ``{"outcome": "error", ...}``.

    Args:
        evaluator: Where the walks run.
        specs: The walks.
        outs: Run directory of each walk, or None for metrics only.
        records: Whether each walk written to a directory keeps its recording (or one for all).
        done: Called once per walk as it ends.
    """
    if not specs:
        return []
    recs = [records] * len(specs) if isinstance(records, bool) else list(records)
    # absolute: a cluster's workers do not run in this process's working directory
    where = tuple(
        None if o is None else str(Path(o).resolve()) for o in outs or [None] * len(specs)
    )
    tasks = WalkTasks(tuple(specs), where, tuple(recs))
    results = evaluator.evaluate(tasks, [np.array([float(i)]) for i in range(len(specs))], done)
    return [
        e.info if e.failed is None else _error(spec, e.failed)
        for spec, e in zip(specs, results, strict=True)
    ]


def _error(spec: WalkSpec, why: str) -> dict[str, object]:
    """The metrics of a walk whose task failed (twice) for ``why``."""
    return {"outcome": "error", "error": why, "fell": False, "f_N": float("nan"),
            "step_length_cm": 100 * spec.gait.command.step_length, "condition": spec.condition}  # fmt: skip


@dataclass(frozen=True)
class BranchTasks:
    """Walk ``groups[i]`` branched at its last push (:func:`~hsrwalk.sim.walk.branch.rollout_branches`,
    which walks a group that does not branch walk by walk); the metrics dicts in ``info["walks"]``."""

    groups: tuple[tuple[WalkSpec, ...], ...]
    n_eq: int = 0
    n_ineq: int = 0

    def part(self, x: Vec) -> tuple[BranchTasks, Vec]:
        """Group ``x`` alone (what a pool worker is sent), and its index there."""
        return BranchTasks((self.groups[int(x[0])],)), np.array([0.0])

    def evaluate(self, x: Vec) -> Evaluation:
        from hsrwalk.sim.walk.branch import rollout_branches

        walks = [m.to_dict() for m in rollout_branches(self.groups[int(x[0])])]
        return Evaluation(0.0, info={"walks": walks})


def run_branched(
    evaluator: Evaluator,
    groups: list[list[WalkSpec]],
    done: Callable[[], None] | None = None,
) -> list[list[dict[str, object]]]:
    """Metrics of each group's walks, in order, each group one task branched at its last push
    (the same metrics as :func:`run_walks` of the walks); a group whose task failed twice gets
    ``{"outcome": "error", ...}`` for each of its walks.

    Args:
        evaluator: Where the groups run.
        groups: The walks, grouped (a group: one walk at several impulses of its last push).
        done: Called once per group as it ends (not per walk).
    """
    if not groups:
        return []
    tasks = BranchTasks(tuple(tuple(g) for g in groups))
    results = evaluator.evaluate(tasks, [np.array([float(i)]) for i in range(len(groups))], done)
    out: list[list[dict[str, object]]] = []
    for group, e in zip(groups, results, strict=True):
        walks = e.info.get("walks") if e.failed is None else None
        assert walks is None or isinstance(walks, list)
        out.append(walks if walks is not None else [_error(s, str(e.failed)) for s in group])
    return out
