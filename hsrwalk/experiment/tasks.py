"""Walks as tasks for the evaluation backends (so that experiments scale out like optimisations).

A :class:`WalkTasks` is a picklable batch "problem" whose decision vector is the index of a walk: the
backends' ordering, retry and failure handling then apply to experiments unchanged.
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
    out = []
    for spec, e in zip(specs, results, strict=True):
        if e.failed is not None:
            out.append({"outcome": "error", "error": e.failed, "fell": False, "f_N": float("nan"),
                        "step_length_cm": 100 * spec.gait.command.step_length, "condition": spec.condition})  # fmt: skip
        else:
            out.append(e.info)
    return out
