"""Robustness walks branched at the push (:mod:`hsrwalk.sim.walk.branch`), measured in one run.

- ``robustness_branch_ratio``: the time per point of a push grid walked branched
  (:func:`~hsrwalk.sim.walk.branch.rollout_branches`: one walk to the push, then each impulse on)
  over the time per walk run whole, in MuJoCo (the compiled loop): experiments/paper-robustness.yaml's
  lateral push, cpg-feedback, replicate 1, at :data:`POINTS` impulses spread over the test's range
  (the larger ones fall); branched and whole grids alternating, the median of the pairs' ratios.
  ``robustness_whole_walk_s`` and ``robustness_branch_point_s`` are the two times per point [s].
"""

from __future__ import annotations

import time
from collections import defaultdict

import numpy as np

from .performance import REPEATS, ROOT, _medians

#: Impulses of the grid.
POINTS = 10


def _grid() -> list:
    """The grid's walks (:data:`POINTS` impulses of the lateral push, low to high)."""
    from hsrwalk.experiment.replicates import replicates
    from hsrwalk.experiment.robustness import Trial
    from hsrwalk.experiment.run import disturbed_walk
    from hsrwalk.spec.experiment import load_experiment

    spec = load_experiment(ROOT / "experiments" / "paper-robustness.yaml")
    assert spec.robustness is not None
    test, rep = spec.robustness.tests[0], replicates(spec.replicates)[1]
    key = (spec.perturbations[0].name, "cpg-feedback", test.name)
    values = np.linspace(test.low, test.high, POINTS)
    return [disturbed_walk(spec, Trial(key, 1, 0, float(v)), test, rep) for v in values]


def run() -> dict[str, float]:
    """The figures of this module's docstring (medians over the repeats)."""
    from hsrwalk.sim.walk.branch import rollout_branches
    from hsrwalk.sim.walk.rollout import rollout

    specs = _grid()
    rollout_branches(specs[:2])  # compile and warm up
    runs: dict[str, list[float]] = defaultdict(list)
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        whole = [rollout(s, keep_trace=False).metrics for s in specs]
        t1 = time.perf_counter()
        branched = rollout_branches(specs)
        t2 = time.perf_counter()
        assert [m.to_dict() for m in branched] == [m.to_dict() for m in whole]
        runs["robustness_whole_walk_s"].append((t1 - t0) / POINTS)
        runs["robustness_branch_point_s"].append((t2 - t1) / POINTS)
        runs["robustness_branch_ratio"].append((t2 - t1) / (t1 - t0))
    return _medians(runs)


SUITES = {"robustness": run}
