"""Engines: the same seven-step walk in PyBullet and in MuJoCo, measured side by side in one run.

- ``mujoco_walk_speedup``: the PyBullet walk's wall time over MuJoCo's (same spec, controller and
  robot: the cpg-feedback walk of experiments/walk.yaml, calibrated robot), PyBullet and MuJoCo
  walks alternating; the median of the pairs' ratios.
- ``mujoco_rollout_overhead``: the MuJoCo walk over bare physics for the same simulated time (one
  ``mj_step`` call advancing the standing robot all the steps in C), alternating with the walks.
- Where a MuJoCo walk's time goes, per 5 ms sample (the walk runs in the compiled loop of
  :mod:`hsrwalk.sim.walk.compiled`): ``mujoco_physics_us`` (the walk's own joint targets replayed through
  :func:`hsrwalk.sim.engines.mjnative.sample_steps` in one compiled loop: mj_forwardSkip and mj_Euler with
  the target ramps and torque-limit re-solves) and ``mujoco_controller_us`` (the rest of the walk:
  settling, the pattern's recording, CPG, IK, sensing, scoring); ``mujoco_rollout_overhead_in_walk``
  is the walk over that physics. ``imported_controller_us`` is ``mujoco_controller_us`` for
  JVRC-1 (an imported robot: numeric leg IK), alternating with HSR-IX's walks, and
  ``imported_controller_ratio`` the two's ratio (each from the fastest walk and the fastest replay
  of 8 repeats). ``mujoco_python_loop_s`` is the same walk in the Python loop
  (:func:`hsrwalk.sim.walk.rollout._walk`, what PyBullet and traced walks run) and
  ``mujoco_compiled_speedup`` its time over the compiled walk's.
- ``mujoco_candidate_s``: one optimisation candidate of experiments/optimize.yaml (two walks,
  worlds built) in MuJoCo, and ``mujoco_optimize_estimate_s``: its 480 candidates on 2 workers
  with a perfect pool (``pybullet_candidate_s`` and ``pybullet_optimize_estimate_s`` alike).
"""

from __future__ import annotations

import time
from collections import defaultdict
from typing import Any

import numpy as np
from numba import njit

from hsrwalk.sim.engines.mjnative import native_step

from .performance import REPEATS, ROOT, _medians, _spec

#: Candidates of a default optimisation and the cores they share.
CANDIDATES, CORES = 480, 2


def _walk_pairs(runs: dict[str, list[float]]) -> None:
    """PyBullet and MuJoCo walks alternating; MuJoCo's against bare mj_step of the same steps."""
    import mujoco

    from hsrwalk.sim.engines.world import make_world
    from hsrwalk.sim.walk.rollout import rollout

    specs = {e: _spec(**{"sim.engine": e}) for e in ("pybullet", "mujoco")}
    worlds = {e: make_world(s.robot, s.sim) for e, s in specs.items()}
    mj = worlds["mujoco"]
    steps = round((specs["mujoco"].sim.settle_time + 10.5) / specs["mujoco"].sim.time_step)
    for e, w in worlds.items():
        rollout(specs[e], keep_trace=False, world=w)  # warm up (compiled kernels, caches)
    for _ in range(max(REPEATS, 5)):
        t = {}
        for e, w in worlds.items():
            t0 = time.perf_counter()
            rollout(specs[e], keep_trace=False, world=w)
            t[e] = time.perf_counter() - t0
        mj.reset()
        t0 = time.perf_counter()
        mujoco.mj_step(mj.mjmodel, mj.data, steps)
        t_bare = time.perf_counter() - t0
        runs["mujoco_walk_speedup"].append(t["pybullet"] / t["mujoco"])
        runs["mujoco_rollout_overhead"].append(t["mujoco"] / t_bare)
        runs["pybullet_walk_s"].append(t["pybullet"])
        runs["mujoco_walk_s"].append(t["mujoco"])
        runs["mujoco_bare_physics_s"].append(t_bare)
    for w in worlds.values():
        w.close()


@njit
def _replay(step: Any, targets: np.ndarray) -> None:
    """The walk's joint targets through its physics, one compiled loop: no Python call per sample
    (a call from Python costs about a microsecond, a fifth of HSR-IX's controller)."""
    for k in range(targets.shape[0]):
        native_step(step, targets[k])


class _SplitWalk:
    """One MuJoCo walk, compiled, timed against its own joint targets replayed as bare physics."""

    def __init__(self, spec: Any) -> None:
        from hsrwalk.sim.engines.mujoco_engine import MujocoEngine
        from hsrwalk.sim.engines.world import make_world
        from hsrwalk.sim.walk.rollout import _walk, rollout

        self.spec, self.world = spec, make_world(spec.robot, spec.sim)
        w = self.world
        self.targets: list[np.ndarray] = []
        step = w.step
        w.step = lambda q: self.targets.append(np.array(q)) or step(q)  # type: ignore[method-assign]
        _walk(spec, w, keep_trace=False)  # the walk's targets, settling included
        del w.step
        rollout(spec, keep_trace=False, world=w)  # warm up
        assert isinstance(w, MujocoEngine)
        self.handle = w.native_handle()
        assert self.handle is not None
        self.target_rows = np.array(self.targets)
        w.reset()
        _replay(self.handle.step, self.target_rows[:1])  # compile

    def measure(self) -> tuple[float, float, float]:
        """(walk [s], its physics [s], the Python loop's walk [s]) of one repeat."""
        from hsrwalk.sim.walk.rollout import _walk, rollout

        t0 = time.perf_counter()
        rollout(self.spec, keep_trace=False, world=self.world)
        t_walk = time.perf_counter() - t0
        t0 = time.perf_counter()
        _walk(self.spec, self.world, keep_trace=False)
        t_python = time.perf_counter() - t0
        self.world.reset()  # the targets ramp from the nominal posture's, as the walk's did
        t0 = time.perf_counter()
        _replay(self.handle.step, self.target_rows)
        physics = time.perf_counter() - t0
        return t_walk, physics, t_python


#: Repeats of the split walks: the controller's share is small beside the physics, so its estimate
#: needs the best of several.
SPLIT_REPEATS = 8


def _split(runs: dict[str, list[float]]) -> None:
    """Where the MuJoCo walk's time goes: its physics replayed, the rest; the Python loop's time.
    JVRC-1's walk (experiments/jvrc1.yaml's, imported robot, numeric leg IK) alternates with
    HSR-IX's: ``imported_controller_us`` and its ratio to ``mujoco_controller_us``.

    The controller's time is a difference of two times about ten times larger (walk and physics),
    so each is taken as its fastest of :data:`SPLIT_REPEATS` (timing noise only adds); the per-repeat
    differences swing by more than the controller's own time on a busy machine.
    """
    from hsrwalk.experiment.run import walk_spec
    from hsrwalk.spec.experiment import load_experiment

    jvrc = load_experiment(ROOT / "experiments" / "jvrc1.yaml")
    step = jvrc.gait.command.step_length  # 4 cm times lambda, as HSR-IX's walk
    jvrc_walk = walk_spec(jvrc, jvrc.perturbations[0], "cpg-feedback", step)
    hsrix = _SplitWalk(_spec(**{"sim.engine": "mujoco"}))
    walks = {"hsrix": hsrix, "jvrc1": _SplitWalk(jvrc_walk)}
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in walks}
    for _ in range(SPLIT_REPEATS):
        for name, walk in walks.items():
            t_walk, physics, t_python = walk.measure()
            times[name].append((t_walk, physics))
            if name == "hsrix":
                runs["mujoco_rollout_overhead_in_walk"].append(t_walk / physics)
                runs["mujoco_physics_us"].append(1e6 * physics / len(walk.targets))
                runs["mujoco_python_loop_s"].append(t_python)
                runs["mujoco_compiled_speedup"].append(t_python / t_walk)
    us = {}
    for name, walk in walks.items():
        best = np.min(np.array(times[name]), axis=0)
        us[name] = 1e6 * (best[0] - best[1]) / len(walk.targets)
        walk.world.close()
    runs["mujoco_controller_us"].append(us["hsrix"])
    runs["imported_controller_us"].append(us["jvrc1"])
    runs["imported_controller_ratio"].append(us["jvrc1"] / us["hsrix"])


def _candidates(runs: dict[str, list[float]]) -> None:
    """One candidate of the default optimisation (two walks, worlds built), in each engine."""
    from hsrwalk.experiment.cpg_problem import CpgWalkProblem
    from hsrwalk.spec.optimize import DECISION, load_optimize

    for engine in ("pybullet", "mujoco"):
        spec = load_optimize(ROOT / "experiments" / "optimize.yaml", {"sim.engine": engine})
        problem = CpgWalkProblem(spec)
        x = np.array([getattr(spec.cpg, n) for n in DECISION])
        problem.evaluate(x)  # warm up
        for _ in range(max(REPEATS, 2) if engine == "mujoco" else 1):
            t0 = time.perf_counter()
            problem.evaluate(x)
            t = time.perf_counter() - t0
            runs[f"{engine}_candidate_s"].append(t)
            runs[f"{engine}_optimize_estimate_s"].append(CANDIDATES * t / CORES)


def run() -> dict[str, float]:
    """All the engine figures of this module's docstring (medians over the repeats)."""
    runs: dict[str, list[float]] = defaultdict(list)
    _walk_pairs(runs)
    _split(runs)
    _candidates(runs)
    return _medians(runs)


SUITES = {"mujoco": run}
