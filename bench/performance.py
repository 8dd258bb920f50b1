"""Performance: each figure a ratio or a median measured side by side in one run.

- ``tick_us``: one 5 ms controller sample (pattern + CPG + COM-tracking IK + sensor processing), no physics.
- ``rollout_overhead``: a seven-step walk against the bare ``stepSimulation`` of the same robot, settings and
  time (inside the same walk; also in separate runs), the world's own floor, and the per-sample cost.
- ``recording_overhead``: the same walk with the parquet trace and the rerun recording against without.
- ``pool_speedup`` / ``ray_speedup``: a batch of walks on 2 workers against serial; peak RSS per worker.
- ``growth``: wall time against the number of steps and against the batch (population) size.
- ``fidelity``: coarser physics steps and fewer solver iterations: time, f and ZMP variance.
"""

from __future__ import annotations

import os
import resource
import statistics
import tempfile
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np

from hsrwalk.spec.walk import WalkSpec, load_walk

ROOT = Path(__file__).resolve().parents[1]
REPEATS = 3


def _spec(**overrides: Any) -> WalkSpec:
    base = {"condition": "cpg-feedback", "robot": str(ROOT / "data/robots/hsrix-calibrated.yaml")}
    base.update(overrides)
    robot = base.pop("robot")
    from hsrwalk.spec.base import load_yaml

    return load_walk(ROOT / "experiments" / "walk.yaml", {**base, "robot": load_yaml(robot)})


def _medians(runs: dict[str, list[float]]) -> dict[str, float]:
    """The median of each figure over the repeats."""
    return {name: statistics.median(values) for name, values in runs.items()}


def tick() -> dict[str, float]:
    """Median time of one controller sample without physics [us], and its parts."""
    from hsrwalk.cpg.matsuoka import MatsuokaCpg
    from hsrwalk.robot.kinematics.ik import ComTrackingIK
    from hsrwalk.robot.kinematics.rotations import rot_z
    from hsrwalk.robot.model import RobotModel
    from hsrwalk.sim.engines.sensors import foot_reading, zmp
    from hsrwalk.sim.walk.setup import make_pattern
    from hsrwalk.sim.walk.vertical import cpg_start_state

    spec = _spec()
    assert spec.cpg is not None
    model = RobotModel(spec.robot)
    ik = ComTrackingIK(spec.robot, model)
    parts = {"pattern": 0.0, "cpg": 0.0, "ik": 0.0, "sensors": 0.0}
    rng = np.random.default_rng(0)
    u, v, f = rng.uniform(-0.04, 0.04, 4), rng.uniform(-0.02, 0.02, 4), rng.uniform(5, 15, 4)
    contacts = np.array([(a, b, -0.03, c) for a, b, c in zip(u, v, f, strict=True)])
    eye = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    foot = spec.robot.legs.foot
    n = 0
    best = None
    for _ in range(REPEATS):
        pattern = make_pattern(spec)
        cpg = MatsuokaCpg(spec.cpg, 0.005, cpg_start_state(spec.cpg, spec.cpg_warmup, 0.005))
        p_guess = None
        com_prev = np.zeros(3)
        acc = dict.fromkeys(parts, 0.0)
        count = 0
        while not pattern.done:
            t0 = time.perf_counter()
            smp = pattern.next()
            t1 = time.perf_counter()
            o1, _ = cpg.step(0.01, 0.001)
            t2 = time.perf_counter()
            com = np.array([smp.com[0], smp.com[1], 0.2395 + 0.01 * (o1 - 1)])
            feet = {
                "left": (smp.left.pos, rot_z(smp.left.yaw)),
                "right": (smp.right.pos, rot_z(smp.right.yaw)),
            }
            guess = None if p_guess is None else p_guess + (com - com_prev)
            sol = ik.solve(com, np.eye(3), feet, guess)
            p_guess, com_prev = sol.p_torso, com
            t3 = time.perf_counter()
            readings = [foot_reading(contacts, smp.com, eye, foot, 0.03) for _ in "lr"]
            zmp(*readings)
            t4 = time.perf_counter()
            for k, dt in zip(parts, (t1 - t0, t2 - t1, t3 - t2, t4 - t3), strict=True):
                acc[k] += dt
            count += 1
        total = sum(acc.values())
        if best is None or total < best[0]:
            best = (total, acc, count)
    assert best is not None
    total, acc, n = best
    return {"tick_us": 1e6 * total / n, **{f"tick_{k}_us": 1e6 * v / n for k, v in acc.items()}}


class _PhysicsTimer:
    """Wraps a world's physics step and adds up the wall time spent inside stepSimulation."""

    def __init__(self, world: Any) -> None:
        self.step = world.physics_step
        self.total = 0.0
        world.physics_step = self

    def __call__(self, physicsClientId: int) -> None:
        t0 = time.perf_counter()
        self.step(physicsClientId=physicsClientId)
        self.total += time.perf_counter() - t0


def rollout_overhead() -> dict[str, float]:
    """A full walk against the bare stepSimulation of the same robot, settings and simulated time.

    ``rollout_overhead`` is a walk's wall time over the time spent inside stepSimulation during that
    same walk (interleaved at the microsecond scale, so the machine's drifts cancel); the median of
    the repeats. ``rollout_overhead_separate`` times bare stepping of the standing robot in separate
    runs, alternated with the walks. ``world_overhead`` is the floor of this world: holding the
    nominal posture with the same per-sample motor interpolation and sensing, no controller.
    ``controller_us`` is the walk's cost per 5 ms sample beyond physics (everything else: pattern,
    CPG, IK, motor commands, sensing, metrics).
    """
    import pybullet

    from hsrwalk.sim.engines.pybullet_engine import PybulletEngine as World
    from hsrwalk.sim.walk.rollout import rollout

    spec = _spec()
    samples = round((spec.sim.settle_time + 10.5) / spec.sim.control_period)
    with World(spec.robot, spec.sim) as world:
        steps = samples * spec.sim.substeps
        timer = _PhysicsTimer(world)
        rollout(spec, keep_trace=False, world=world)  # warm up (compiled kernels, caches)
        runs: dict[str, list[float]] = defaultdict(list)
        for _ in range(max(REPEATS, 3)):
            world.reset()
            world.step(world.nominal.q)  # motors set once, as a walk sets them
            t0 = time.perf_counter()
            for _ in range(steps):
                pybullet.stepSimulation(physicsClientId=world.cid)
            t_bare = time.perf_counter() - t0
            timer.total = 0.0
            t0 = time.perf_counter()
            rollout(spec, keep_trace=False, world=world)
            t_walk = time.perf_counter() - t0
            runs["rollout_overhead"].append(t_walk / timer.total)
            runs["rollout_overhead_separate"].append(t_walk / t_bare)
            runs["rollout_s"].append(t_walk)
            runs["physics_in_walk_s"].append(timer.total)
            runs["controller_us"].append(1e6 * (t_walk - timer.total) / samples)
            world.reset()
            timer.total = 0.0
            t0 = time.perf_counter()
            for _ in range(samples):
                world.step(world.nominal.q)
                world.sense()
            runs["world_overhead"].append((time.perf_counter() - t0) / timer.total)
    return _medians(runs)


def recording_overhead() -> dict[str, float]:
    """The walk with its trace, parquet and rerun recording against the walk alone.

    Plain and recorded walks alternate. The physics inside each walk is timed and taken out, so that
    the ratio compares like with like: (plain walk + the extra non-physics time of the traced walk +
    parquet + rerun) / plain walk, median of the pairs. ``recording_overhead_raw`` is the plain ratio
    of wall times, which the machine's drift between two walks can swamp.
    """
    from hsrwalk.record.rerun import record_walk
    from hsrwalk.record.trace import write_trace
    from hsrwalk.sim.engines.pybullet_engine import PybulletEngine as World
    from hsrwalk.sim.walk.rollout import rollout

    spec = _spec()
    runs: dict[str, list[float]] = defaultdict(list)
    with World(spec.robot, spec.sim) as world, tempfile.TemporaryDirectory() as d:
        timer = _PhysicsTimer(world)
        r = rollout(spec, keep_trace=True, world=world)  # warm up: imports, kernels
        assert r.trace is not None
        write_trace(r.trace, Path(d) / "t.parquet")
        record_walk(r.trace, spec.robot, Path(d) / "r.rrd", cpg=True)
        for _ in range(max(REPEATS, 5)):
            timer.total = 0.0
            t0 = time.perf_counter()
            rollout(spec, keep_trace=False, world=world)
            t1 = time.perf_counter()
            physics_plain, timer.total = timer.total, 0.0
            r = rollout(spec, keep_trace=True, world=world)
            t2 = time.perf_counter()
            extra = (t2 - t1 - timer.total) - (t1 - t0 - physics_plain)
            assert r.trace is not None
            write_trace(r.trace, Path(d) / "t.parquet")
            t3 = time.perf_counter()
            record_walk(r.trace, spec.robot, Path(d) / "r.rrd", cpg=True)
            t4 = time.perf_counter()
            runs["recording_overhead"].append((t1 - t0 + extra + t4 - t2) / (t1 - t0))
            runs["recording_overhead_raw"].append((t4 - t1) / (t1 - t0))
            runs["walk_s"].append(t1 - t0)
            runs["trace_in_walk_s"].append(extra)
            runs["parquet_s"].append(t3 - t2)
            runs["rerun_s"].append(t4 - t3)
    return _medians(runs)


def _batch(evaluator: Any, n: int, n_steps: int = 7, first: int = 0) -> float:
    """Wall time of walks ``first`` .. ``first + n - 1`` of the benchmark batch (2 cm + 2 mm each)."""
    from hsrwalk.experiment.tasks import run_walks

    specs = [
        _spec(**{"gait.command.step_length": 0.02 + 0.002 * i, "gait.n_steps": n_steps})
        for i in range(first, first + n)
    ]
    t0 = time.perf_counter()
    run_walks(evaluator, specs)
    return time.perf_counter() - t0


def _half_batch(index: int, barrier: Any, times: Any) -> None:
    """One of two independent processes: warm up, wait for the other, then walk half the batch."""
    from hsrwalk.optim.evaluators import SerialEvaluator

    _batch(SerialEvaluator(), 1)
    barrier.wait()
    times.put(_batch(SerialEvaluator(), 4, first=4 * index))


def _ceiling(t_serial: float) -> float:
    """Speed-up of two independent processes walking half the batch each: what the machine allows."""
    import multiprocessing as mp

    ctx = mp.get_context("spawn")
    barrier, times = ctx.Barrier(2), ctx.Queue()
    procs = [ctx.Process(target=_half_batch, args=(i, barrier, times)) for i in range(2)]
    for p in procs:
        p.start()
    halves = [times.get() for _ in procs]
    for p in procs:
        p.join()
    return t_serial / max(halves)


def parallel() -> dict[str, float]:
    """A batch of 8 walks: serial against a pool of 2, and against a local Ray with 2 CPUs.

    ``parallel_ceiling`` is the speed-up of two plain processes that each walk half the batch with
    no pool at all: on a machine whose two cores slow each other down it is below 2, and
    ``pool_efficiency`` = pool_speedup / parallel_ceiling is what the pool itself costs.
    """
    from hsrwalk.optim.evaluators import PoolEvaluator, SerialEvaluator

    out: dict[str, float] = {}
    t_serial = _batch(SerialEvaluator(), 8)
    pool = PoolEvaluator(2)
    _batch(pool, 2)  # start the workers
    t_pool = _batch(pool, 8)
    pool.close()
    rss_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    out.update(
        serial_s=t_serial,
        pool_s=t_pool,
        pool_speedup=t_serial / t_pool,
        peak_worker_rss_mb=rss_kb / 1024,
    )
    out["parallel_ceiling"] = _ceiling(t_serial)
    out["pool_efficiency"] = out["pool_speedup"] / out["parallel_ceiling"]
    try:
        from hsrwalk.optim.evaluators import RayEvaluator

        ray_ev = RayEvaluator(workers=2)
        _batch(ray_ev, 2)
        t_ray = _batch(ray_ev, 8)
        ray_ev.close()
        out.update(ray_s=t_ray, ray_speedup=t_serial / t_ray)
    except Exception as exc:  # ray is optional
        out["ray_error"] = str(exc)  # type: ignore[assignment]
    return out


def growth() -> dict[str, Any]:
    """Wall time against steps per walk and against batch size (should be linear)."""
    from hsrwalk.optim.evaluators import SerialEvaluator

    steps = [1, 3, 7, 14]
    t_steps = [_batch(SerialEvaluator(), 1, n) for n in steps]
    sizes = [1, 2, 4, 8]
    t_sizes = [_batch(SerialEvaluator(), n, 3) for n in sizes]

    def r2(x: list[int], y: list[float]) -> float:
        c = np.polyfit(x, y, 1)
        pred = np.polyval(c, x)
        return float(
            1 - np.sum((np.array(y) - pred) ** 2) / np.sum((np.array(y) - np.mean(y)) ** 2)
        )

    return {
        "steps": steps, "time_vs_steps_s": t_steps, "linear_r2_steps": r2(steps, t_steps),
        "batch": sizes, "time_vs_batch_s": t_sizes, "linear_r2_batch": r2(sizes, t_sizes),
    }  # fmt: skip


def fidelity() -> dict[str, Any]:
    """What coarser physics buys in time and changes in f and the ZMP variance."""
    from hsrwalk.sim.walk.rollout import rollout

    profiles = {
        "1ms-50it (default)": {"sim.time_step": 0.001, "sim.solver_iterations": 50},
        "1ms-20it": {"sim.time_step": 0.001, "sim.solver_iterations": 20},
        "2.5ms-50it": {"sim.time_step": 0.0025, "sim.solver_iterations": 50},
        "5ms-50it": {"sim.time_step": 0.005, "sim.solver_iterations": 50},
        "2.5ms-20it": {"sim.time_step": 0.0025, "sim.solver_iterations": 20},
        "1ms-50it, targets held": {"sim.interpolate_targets": False},
    }
    out = {}
    for name, ov in profiles.items():
        spec = _spec(**ov)
        t0 = time.perf_counter()
        m = rollout(spec, keep_trace=False).metrics.to_dict()
        out[name] = {"time_s": time.perf_counter() - t0, "f_N": m["f_N"], "zmp_var_x_cm2": m["zmp_var_x_cm2"],
                     "zmp_var_y_cm2": m["zmp_var_y_cm2"], "outcome": m["outcome"]}  # fmt: skip
    base = out["1ms-50it (default)"]["time_s"]
    for v in out.values():
        v["speedup"] = base / v["time_s"]
    return out


SUITES = {
    "tick": tick,
    "rollout": rollout_overhead,
    "recording": recording_overhead,
    "parallel": parallel,
    "growth": growth,
    "fidelity": fidelity,
}

if os.environ.get("HSRWALK_BENCH_QUICK"):
    REPEATS = 1
