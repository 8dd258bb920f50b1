"""Shipped reference intervals: what another machine must reproduce, and the check that it does.

Bits are identical only for one machine, commit, spec and seed: another CPU or library build may
round differently, and a walk amplifies the difference a little. A result carries over when it
lands inside its interval. :func:`reference_intervals` walks a small replicate set of the default
walk (``experiments/walk.yaml``, shortened) and gives each condition's mean f and its 95 % bootstrap
interval; ``data/reference/walk-replicates.json`` ships them, and a test reruns the same set and
asserts that the recomputed means lie inside the shipped intervals.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hsrwalk.experiment.replicates import perturbed, replicates
from hsrwalk.spec.replicate import ReplicateSpec
from hsrwalk.spec.walk import load_walk
from hsrwalk.stats import mean_interval

ROOT = Path(__file__).resolve().parents[2]
#: The shipped reference file, and the walks it was made from.
REFERENCE = ROOT / "data" / "reference" / "walk-replicates.json"
SETUP: dict[str, Any] = {
    "spec": "experiments/walk.yaml",
    "overrides": {"gait.n_steps": 3},
    "conditions": ["constant", "cpg-feedback"],
    "replicates": {"n": 8, "kind": "seeded", "seed": 0},
}


def reference_intervals(setup: dict[str, Any] = SETUP) -> dict[str, Any]:
    """Each condition's f over the replicate set: mean, 95 % interval and every walk's value [N]."""
    from hsrwalk.sim.walk.rollout import rollout

    reps = replicates(ReplicateSpec.model_validate(setup["replicates"]))
    out: dict[str, Any] = {"setup": setup, "conditions": {}}
    for c in setup["conditions"]:
        walk = load_walk(ROOT / setup["spec"], {**setup["overrides"], "condition": c})
        fs = [rollout(perturbed(walk, r), keep_trace=False).metrics.f_N for r in reps]
        iv = mean_interval(fs, reps[0].number)
        out["conditions"][c] = {
            "mean_f_N": iv.value,
            "ci_low": iv.low,
            "ci_high": iv.high,
            "f_N": fs,
        }
    return out
