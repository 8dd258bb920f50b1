"""The DCM stabilizer's cost (:mod:`hsrwalk.balance`), measured side by side in one run.

- ``dcm_kernel_us``: one control sample of the stabilizer's kernels (estimator, DCM law, COM
  shift, foot damping, then the ankles' turn), replayed on the sensing of a recorded seven-step
  HSR-IX walk in MuJoCo: the median over the walk's samples of the best of repeats.
- ``dcm_controller_us``: the whole stabilizer's cost per sample in the Python walk loop (the
  kernels, the engine's COM state for the estimator's error, the arrays handed over): the
  stabilized walk's wall time less the open-loop walk's in the same loop, per sample, the best
  of repeats of each.
"""

from __future__ import annotations

import statistics
import time
from typing import Any

import numpy as np

from hsrwalk.balance.damping import ankle_turn
from hsrwalk.balance.stabilizer import Stabilizer, balance_sample
from hsrwalk.sim.walk import rollout as walk_loop
from hsrwalk.spec.balance import BalanceSpec

from .performance import _spec

REPEATS = 5


def _walk_time(spec: Any) -> tuple[float, int]:
    """The Python loop's wall time of ``spec`` [s] and its samples."""
    world = walk_loop.new_world(spec)
    try:
        t0 = time.perf_counter()
        state = walk_loop.start_walk(spec, world, keep_trace=False)
        walk_loop.walk_on(state)
        metrics = walk_loop.finish_walk(state).metrics
        return time.perf_counter() - t0, round(metrics.duration_s / spec.sim.control_period)
    finally:
        world.close()


def _recorded(spec: Any) -> tuple[Stabilizer, list[tuple[Any, ...]]]:
    """A stabilizer and the inputs of each of its samples along the stabilized walk."""
    inputs: list[tuple[Any, ...]] = []
    original = Stabilizer.shift

    def shift(self: Stabilizer, row: np.void, sensed: Any) -> Any:
        forces = np.array([sensed.left.force, sensed.right.force])
        cops = np.stack([sensed.left.cop, sensed.right.cop])
        inputs.append((row.copy(), sensed.q.copy(), sensed.base_quat.copy(), forces, cops,
                       sensed.zmp.copy(), self.truth.copy()))  # fmt: skip
        return original(self, row, sensed)

    Stabilizer.shift = shift  # type: ignore[method-assign]
    try:
        world = walk_loop.new_world(spec)
        state = walk_loop.start_walk(spec, world, keep_trace=False)
        walk_loop.walk_on(state)
        assert state.balance is not None
        return state.balance, inputs
    finally:
        Stabilizer.shift = original  # type: ignore[method-assign]
        world.close()


def run() -> dict[str, float]:
    """``dcm_kernel_us`` and ``dcm_controller_us`` (see the module)."""
    dcm = _spec(**{"sim.engine": "mujoco", "balance": {"kind": "dcm"}})
    plain = dcm.model_copy(update={"balance": BalanceSpec()})
    stab, inputs = _recorded(dcm)
    q = np.zeros(12)
    per_sample = []
    for args in inputs:
        best = np.inf
        for _ in range(REPEATS):
            t0 = time.perf_counter()
            balance_sample(*args, stab.mg, stab.c, stab.ik, stab.b, stab.Rw, stab.pw)
            ankle_turn(stab.ik.legs, stab.Rw, stab.b, q)
            best = min(best, time.perf_counter() - t0)
        per_sample.append(best)
    walks = {}
    for name, spec in (("dcm", dcm), ("open-loop", plain)):
        runs = [_walk_time(spec) for _ in range(REPEATS)]
        walks[name] = (min(t for t, _ in runs), runs[0][1])
    extra = (walks["dcm"][0] - walks["open-loop"][0]) / walks["dcm"][1]
    return {
        "dcm_kernel_us": 1e6 * statistics.median(per_sample),
        "dcm_controller_us": 1e6 * extra,
        "dcm_walk_s": walks["dcm"][0],
        "open_loop_python_walk_s": walks["open-loop"][0],
        "samples": float(walks["dcm"][1]),
    }


SUITES = {"balance": run}
