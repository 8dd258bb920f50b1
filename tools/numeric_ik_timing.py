"""Numeric leg IK against the closed form on HSR-IX: agreement, steps per sample, time per solve.

Not a benchmark of the suite (no timed test): a measurement to report. Run from the repository:
``python tools/numeric_ik_timing.py [robot.yaml]``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from numba import njit

from hsrwalk.robot.kinematics import kernels
from hsrwalk.robot.kinematics.chain import leg_chain, pack
from hsrwalk.robot.kinematics.ik import ComTrackingIK, LegIK
from hsrwalk.robot.kinematics.numeric_ik import leg_ik_numeric
from hsrwalk.robot.kinematics.rotations import rot_x, rot_y, rot_z
from hsrwalk.robot.model import RobotModel
from hsrwalk.sim.walk.body import track_sample
from hsrwalk.spec import load_robot
from hsrwalk.spec.robot import JOINT_ORDER

N = 2000  # samples of the walk-like sequence (5 ms apart)


def walk(n: int) -> tuple[np.ndarray, ...]:
    """Torso and left-sole poses of a walk-like sequence, 5 ms apart (0.2 m/s swing, yawing)."""
    pt, Rt, ps, Rs = np.empty((n, 3)), np.empty((n, 3, 3)), np.empty((n, 3)), np.empty((n, 3, 3))
    for k in range(n):
        s = k * 0.005
        pt[k] = [0.1 * s, 0.01 * np.sin(3 * s), 0.2 + 0.005 * np.cos(5 * s)]
        Rt[k] = rot_z(0.2 * np.sin(s))
        ps[k] = [
            0.1 * s - 0.05 * np.cos(2 * s),
            0.035 + 0.005 * np.sin(s),
            0.02 * np.sin(4 * s) ** 2,
        ]
        Rs[k] = rot_z(0.25 * np.sin(s)) @ rot_y(0.05 * np.sin(2 * s))
    return pt, Rt, ps, Rs


@njit(cache=True)
def run_closed(pt, Rt, ps, Rs, leg, out):
    for k in range(pt.shape[0]):
        kernels.leg_ik(1.0, pt[k], Rt[k], ps[k], Rs[k], leg, out[k])


@njit(cache=True)
def run_numeric(pt, Rt, ps, Rs, chain, start, out, steps):
    q = start.copy()
    for k in range(pt.shape[0]):
        steps[k] = leg_ik_numeric(pt[k], Rt[k], ps[k], Rs[k], chain, q)[2]
        out[k] = q


def best(f, repeat: int = 7) -> float:
    """Best wall time of ``f()`` over ``repeat`` runs [s]."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return min(times)


def random_agreement(spec, chain, n: int = 20000) -> tuple[float, int, int, np.ndarray]:
    """Cold starts from a bent posture on random reachable targets: max |q - closed| [rad]."""
    rng = np.random.default_rng(0)
    ik = LegIK(spec)
    worst, compared, failed, steps = 0.0, 0, 0, []
    packed = pack(chain)
    for _ in range(n):
        pt = np.array([0.0, 0.0, rng.uniform(0.15, 0.197) + spec.legs.ankle_height])
        Rt = rot_z(rng.uniform(-0.3, 0.3))
        hip = pt + Rt @ [0.0, ik.half_spacing, 0.0]
        ps = np.array([hip[0] + rng.uniform(-0.06, 0.06), hip[1] + rng.uniform(-0.03, 0.03), 0.0])
        Rs = (
            rot_z(rng.uniform(-0.4, 0.4))
            @ rot_x(rng.uniform(-0.15, 0.15))
            @ rot_y(rng.uniform(-0.15, 0.15))
        )
        qc = np.empty(6)
        if kernels.leg_ik(1.0, pt, Rt, ps, Rs, ik.params, qc)[0] != kernels.OK:
            continue
        if not (np.all(qc > chain.lower) and np.all(qc < chain.upper)):
            continue
        q = np.array([0.0, 0.0, -0.4, 0.8, -0.4, 0.0])
        status, _, s = leg_ik_numeric(pt, Rt, ps, Rs, packed, q)
        compared += 1
        if status != kernels.OK:
            failed += 1
            continue
        steps.append(s)
        worst = max(worst, float(np.max(np.abs(q - qc))))
    return worst, compared, failed, np.bincount(steps)


@njit(cache=True)
def track_walk_compiled(args, coms, q, passes):
    """:func:`track_walk` in one compiled loop (what the compiled walk does per sample)."""
    R, p, c = np.eye(3), np.empty(3), np.empty(3)
    pl, pr = np.array([0.0, 0.035, 0.0]), np.array([0.03, -0.035, 0.0])
    p_start = np.array([0.0, 0.0, 0.22])
    for k in range(coms.shape[0]):
        a = args
        out = kernels.track_com(
            coms[k], R, pl, R, pr, R, p_start, a.gain, a.tol, a.max_iter, a.leg, a.parent, a.axis,
            a.axis_vec, a.place_R, a.place_p, a.mass, a.lever, a.numeric, a.legs, q, p, c,
        )  # fmt: skip
        passes[k] = out[1]
        p_start[:] = p


def track_walk(args, coms, q) -> list[int]:
    """track_com along ``coms``, each sample warm-started from the last; the passes per sample."""
    R, p, c = np.eye(3), np.empty(3), np.empty(3)
    pl, pr = np.array([0.0, 0.035, 0.0]), np.array([0.03, -0.035, 0.0])
    p_start, passes = np.array([0.0, 0.0, 0.22]), []
    for com in coms:
        out = kernels.track_com(com, R, pl, R, pr, R, p_start, *args, q, p, c)
        passes.append(out[1])
        p_start = p.copy()
    return passes


def tracking(spec) -> None:
    """COM tracking along 400 COM targets 5 ms apart, warm-started: HSR-IX in closed form against
    the same legs with the hip roll and knee axes negated (numeric)."""
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
    from tests.leg_variants import negated

    coms = [np.array([0.015 * k / 400, 0.01 * np.sin(k / 15), 0.225]) for k in range(400)]
    arr, counts = np.array(coms), np.empty(len(coms), dtype=np.int64)
    for name, model in (("closed", RobotModel(spec)), ("numeric", RobotModel(spec, negated(spec)))):
        ik = ComTrackingIK(spec, model)
        q, args = ik.leg.start(), ik.args
        passes = track_walk(args, coms, q)
        t = best(lambda a=args, q=q: track_walk(a, coms, q)) / len(coms)
        track_walk_compiled(args, arr, q, counts)
        tc = best(lambda a=args, q=q: track_walk_compiled(a, arr, q, counts)) / len(coms)
        print(
            f"  {name:8s} {tc * 1e6:.2f} us/sample compiled loop, {t * 1e6:.2f} from Python; "
            f"passes/sample {np.bincount(passes)}"
        )


@njit(cache=True)
def _replay_samples(rows, coms, states, qs, ik, tracker, b, passes):
    """track_sample over a walk's recorded inputs, each from the state the walk had."""
    for k in range(rows.shape[0]):
        tracker.p_torso[:], tracker.com_prev[:] = states[k].p_torso, states[k].com_prev
        tracker.offset_prev[:], tracker.q_prev[:] = states[k].offset_prev, states[k].q_prev
        b.q[:] = qs[k]
        passes[k] = track_sample(rows[k], coms[k], ik, tracker, b)[3]


def walk_samples(spec) -> tuple[float, np.ndarray]:
    """The COM tracking of a whole walk (the Python loop's, recorded per sample, then replayed in a
    compiled loop): [s] per sample, best of 7, and the passes per sample."""
    from hsrwalk.sim.engines.world import make_world
    from hsrwalk.sim.walk import body
    from hsrwalk.sim.walk.rollout import _walk

    recorded, solve = [], body.BodyTracker.solve

    def spy(self, row, com):
        recorded.append((row.copy(), np.array(com), self.state.copy(), self.buffers.q.copy()))
        return solve(self, row, com)

    world = make_world(spec.robot, spec.sim)
    body.BodyTracker.solve = spy  # type: ignore[method-assign]
    try:
        tracker = body.BodyTracker(world)
        _walk(spec, world, keep_trace=False)
    finally:
        body.BodyTracker.solve = solve  # type: ignore[method-assign]
        world.close()
    rows, coms, states, qs = (np.array([r[i] for r in recorded]) for i in range(4))
    passes = np.empty(len(rows), dtype=np.int64)
    args = (rows, coms, states, qs, tracker.args, tracker.state, tracker.buffers, passes)
    _replay_samples(*args)
    return best(lambda: _replay_samples(*args)) / len(rows), passes


def walks() -> None:
    """HSR-IX's default walk (closed form) and JVRC-1's (numeric), replayed (:func:`walk_samples`)."""
    from hsrwalk.experiment.run import walk_spec
    from hsrwalk.spec.experiment import load_experiment
    from hsrwalk.spec.walk import load_walk

    root = Path(__file__).resolve().parents[1]
    jvrc = load_experiment(root / "experiments" / "jvrc1.yaml")
    specs = {
        "HSR-IX": load_walk(root / "experiments" / "walk.yaml", {"sim.engine": "mujoco"}),
        "JVRC-1": walk_spec(
            jvrc, jvrc.perturbations[0], "cpg-feedback", jvrc.gait.command.step_length
        ),
    }
    for name, spec in specs.items():
        t, passes = walk_samples(spec)
        print(f"  {name:7s} {t * 1e6:.2f} us/sample, passes/sample {passes.mean():.2f}")


def main() -> None:
    spec = load_robot(sys.argv[1] if len(sys.argv) > 1 else "data/robots/hsrix.yaml")
    model = RobotModel(spec)
    described = leg_chain(model.model, [f"l_{j}" for j in JOINT_ORDER], "l_sole", spec.knee_margin)
    chain = pack(described)
    leg = LegIK(spec).params
    pt, Rt, ps, Rs = walk(N)
    qc, qn, steps = np.empty((N, 6)), np.empty((N, 6)), np.empty(N, dtype=np.int64)
    start = np.array([0.0, 0.0, -0.4, 0.8, -0.4, 0.0])
    run_closed(pt, Rt, ps, Rs, leg, qc)
    run_numeric(pt, Rt, ps, Rs, chain, start, qn, steps)
    t_closed = best(lambda: run_closed(pt, Rt, ps, Rs, leg, qc)) / N
    t_numeric = best(lambda: run_numeric(pt, Rt, ps, Rs, chain, start, qn, steps)) / N
    print(f"walk-like sequence, {N} samples 5 ms apart (compiled loop):")
    print(f"  closed form  {t_closed * 1e6:.3f} us/solve")
    print(f"  numeric      {t_numeric * 1e6:.3f} us/solve  ({t_numeric / t_closed:.1f} x)")
    print(
        f"  steps/sample after the first: {np.bincount(steps[1:])} (index = steps), first {steps[0]}"
    )
    print(f"  max |q_numeric - q_closed| = {np.max(np.abs(qn - qc)):.3g} rad")
    q = start.copy()
    t = best(lambda: leg_ik_numeric(pt[5], Rt[5], ps[5], Rs[5], chain, q.copy()), 2000)
    tc = best(lambda: kernels.leg_ik(1.0, pt[5], Rt[5], ps[5], Rs[5], leg, q), 2000)
    print(
        f"one call from Python: closed {tc * 1e6:.2f} us, numeric (cold, {steps[0]} steps) {t * 1e6:.2f} us"
    )
    worst, compared, failed, hist = random_agreement(spec, described)
    print(f"random targets, cold start from a bent posture: {compared} compared, {failed} not OK,")
    print(f"  max |q - closed| = {worst:.3g} rad, steps histogram {hist}")
    print("COM tracking (track_com), 400 samples 5 ms apart:")
    tracking(spec)
    print("COM tracking of whole walks (track_sample, the walk's own inputs, compiled loop):")
    walks()


if __name__ == "__main__":
    main()
