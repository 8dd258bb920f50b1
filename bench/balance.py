"""The DCM stabilizer's cost (:mod:`hsrwalk.balance`), measured side by side in one run.

- ``dcm_kernel_us``: one control sample of the stabilizer's kernels (estimator, DCM law, COM
  shift, foot damping, then the ankles' turn), replayed inside one compiled loop on the sensing
  of a recorded seven-step HSR-IX walk in MuJoCo (no call from Python per sample, as in the
  compiled walk): the best of repeats of the replay's time per sample.
- ``dcm_controller_us``: the stabilizer's whole cost per sample in MuJoCo's compiled walk loop
  (kernels, ``mj_subtreeVel`` for the estimator's error, the soles raised, the IK's extra passes,
  the ankles), measured as ``mujoco_controller_us`` is: each walk's time less its own joint
  targets replayed as bare physics (a walk that moves otherwise costs the engine otherwise, which
  is not the controller's), the stabilized walk's controller time less the open-loop walk's, per
  sample, from the fastest of repeats of each. ``dcm_walk_extra_us`` is the plain difference of
  the two walks' times per sample, and ``dcm_physics_extra_us`` that of their physics replayed.
- ``dcm_python_us``: the same in the Python walk loop (its calls from Python, the engine's COM
  state through the bindings, the arrays handed over).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np
from numba import njit

from hsrwalk.balance.damping import ankle_turn
from hsrwalk.balance.stabilizer import Stabilizer, balance_sample
from hsrwalk.balance.state import new_balance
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


@njit(cache=True)
def _replay(rows, qs, quats, forces, cops, zmps, truths, mg, c, ik, b, Rw, q) -> None:
    """The stabilizer's kernels on every recorded sample, in one compiled loop."""
    for k in range(rows.shape[0]):
        balance_sample(rows[k], qs[k], quats[k], forces[k], cops[k], zmps[k], truths[k], mg, c,
                       ik, b, Rw)  # fmt: skip
        ankle_turn(ik.legs, Rw, b, q)


def _kernel_us(stab: Stabilizer, inputs: list[tuple[Any, ...]]) -> float:
    """The best replay's time per sample [us] (:func:`_replay`)."""
    arrays = [np.stack([x[i] for x in inputs]) for i in range(7)]
    best = np.inf
    for _ in range(REPEATS + 1):  # the first compiles
        b = new_balance()
        t0 = time.perf_counter()
        _replay(*arrays, stab.mg, stab.c, stab.ik, b, stab.Rw, np.zeros(12))
        best = min(best, time.perf_counter() - t0)
    return 1e6 * best / len(inputs)


def _extra_us(time_of: Any, dcm: Any, plain: Any) -> float:
    """The stabilized walk's time less the open-loop walk's, per sample [us], best of repeats."""
    walks = {}
    for name, spec in (("dcm", dcm), ("open-loop", plain)):
        runs = [time_of(spec) for _ in range(REPEATS)]
        walks[name] = (min(t for t, _ in runs), runs[0][1])
    return 1e6 * (walks["dcm"][0] - walks["open-loop"][0]) / walks["dcm"][1]


def _controller_us(dcm: Any, plain: Any) -> dict[str, float]:
    """The compiled walks' controller time per sample [us] (walk less its physics replayed,
    :class:`~bench.engines._SplitWalk`), alternating, fastest of :data:`SPLIT_REPEATS` each."""
    from .engines import SPLIT_REPEATS, _SplitWalk

    walks = {"dcm": _SplitWalk(dcm), "open-loop": _SplitWalk(plain)}
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in walks}
    try:
        for _ in range(SPLIT_REPEATS):
            for name, walk in walks.items():
                t_walk, physics, _ = walk.measure()
                times[name].append((t_walk, physics))
    finally:
        for walk in walks.values():
            walk.world.close()
    best = {name: np.min(np.array(t), axis=0) for name, t in times.items()}
    n = {name: len(walk.targets) for name, walk in walks.items()}
    per = {name: 1e6 * b / n[name] for name, b in best.items()}  # walk, physics [us / sample]
    dcm, plain = per["dcm"], per["open-loop"]
    return {
        "dcm_controller_us": (dcm[0] - dcm[1]) - (plain[0] - plain[1]),
        "dcm_walk_extra_us": dcm[0] - plain[0],
        "dcm_physics_extra_us": dcm[1] - plain[1],
    }


def run() -> dict[str, float]:
    """``dcm_kernel_us``, ``dcm_controller_us`` and ``dcm_python_us`` (see the module)."""
    dcm = _spec(**{"sim.engine": "mujoco", "balance": {"kind": "dcm"}})
    plain = dcm.model_copy(update={"balance": BalanceSpec()})
    stab, inputs = _recorded(dcm)
    return {
        "dcm_kernel_us": _kernel_us(stab, inputs),
        **_controller_us(dcm, plain),
        "dcm_python_us": _extra_us(_walk_time, dcm, plain),
        "samples": float(len(inputs)),
    }


SUITES = {"balance": run}
