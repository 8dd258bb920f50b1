"""Calibration of the unknown leg length against the paper's one datum about it.

HSR-IX's link lengths are not public; the constant-height condition's maximum step length (5.5 cm,
paper section 3.1) is the only number that depends on them. :func:`calibrate_legs` scales the thigh
and the shank together (the total height and Zc stay the paper's; the torso absorbs the difference)
until that condition's maximum step matches the target. The CPG conditions' maximum step is then a
prediction to hold against the paper's 6.5 cm, never a calibration target.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hsrwalk.errors import CalibrationError, SpecError
from hsrwalk.experiment.cache import RolloutCache
from hsrwalk.experiment.lock import claim_run_dir
from hsrwalk.experiment.replicates import replicates
from hsrwalk.experiment.run import Maker, Runner, replicate_maker, search_max_steps
from hsrwalk.io import atomic_write_json, atomic_write_text
from hsrwalk.optim.evaluators import make_evaluator
from hsrwalk.progress import SILENT, Progress
from hsrwalk.spec.base import to_yaml
from hsrwalk.spec.experiment import ExperimentSpec
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.schema import schema_comment


@dataclass
class Calibration:
    """Result of :func:`calibrate_legs`.

    Attributes:
        scale: Factor applied to the thigh and shank lengths [1].
        robot: The calibrated robot spec.
        max_step: The constant condition's maximum step with it [m].
        trials: (scale, maximum step [m]) in the order tested.
    """

    scale: float
    robot: RobotSpec
    max_step: float
    trials: list[tuple[float, float]] = field(default_factory=list)


def scaled_robot(robot: RobotSpec, scale: float) -> RobotSpec:
    """The robot with thigh and shank scaled by ``scale`` (re-validated: the torso must stay positive)."""
    from hsrwalk.spec.base import validate

    data = robot.model_dump(mode="json")
    data["legs"]["thigh_length"] = round(robot.legs.thigh_length * scale, 9)
    data["legs"]["shank_length"] = round(robot.legs.shank_length * scale, 9)
    return validate(RobotSpec, data, "robot")


def calibrate_legs(
    spec: ExperimentSpec,
    runner: Runner,
    target: float,
    low: float = 0.9,
    high: float = 1.1,
    iterations: int = 6,
    progress: Progress = SILENT,
) -> Calibration:
    """Find the leg scale whose constant-height maximum step (over the spec's replicates, see
    :class:`~hsrwalk.experiment.max_step.ReplicatedSearch`) is ``target`` [m].

    Two scales are tried per iteration (in parallel), dividing the bracket in three; the search
    assumes the maximum step grows with the leg length.

    Raises:
        CalibrationError: The target lies outside what the scale bracket can reach.
        SpecError: The robot is imported (its legs are its file's, not scaled here).
    """
    if not isinstance(spec.robot, RobotSpec):
        raise SpecError(
            "robot.kind: calibrate-legs scales a parametric robot's legs, not an imported "
            "robot's, got 'imported'"
        )
    robot = spec.robot
    pert = spec.perturbations[0]
    reps = replicates(spec.replicates)
    trials: list[tuple[float, float]] = []

    def measure(scales: list[float]) -> list[float]:
        makers: dict[Any, Maker] = {}
        for s in scales:
            sub = spec.model_copy(update={"robot": scaled_robot(robot, s)})
            makers[s] = replicate_maker(sub, pert, "constant", reps)
        found = search_max_steps(runner, makers, spec.max_step, len(reps), progress)
        # a robot that cannot walk even the shortest step has a maximum step of 0
        out = [0.0 if math.isnan(found[s].result) else found[s].result for s in scales]
        trials.extend(zip(scales, out, strict=True))
        return out

    lo_step, hi_step = measure([low, high])
    if not (lo_step <= target <= hi_step):
        raise CalibrationError(
            f"calibration: target {100 * target:g} cm outside the reachable range "
            f"[{100 * lo_step:g}, {100 * hi_step:g}] cm for leg scales [{low}, {high}]"
        )
    lo, hi = low, high
    for _ in range(iterations):
        a, b = lo + (hi - lo) / 3, lo + 2 * (hi - lo) / 3
        sa, sb = measure([a, b])
        if sa >= target:
            hi = a
        elif sb >= target:
            lo, hi = a, b
        else:
            lo = b
        if math.isclose(sa, target, abs_tol=1e-9) or math.isclose(sb, target, abs_tol=1e-9):
            break
    # the scale tried whose maximum step is closest to the target (ties: the smaller scale)
    scale, step = min(trials, key=lambda t: (abs(t[1] - target), t[0]))
    return Calibration(scale, scaled_robot(robot, scale), step, trials)


@dataclass
class NoiseCalibration:
    """Result of :func:`calibrate_fsr_noise`.

    Attributes:
        noise: FSR noise standard deviation per reading [N].
        f: The constant condition's mean f with it [N].
        trials: (noise [N], mean f [N]) in the order tested.
    """

    noise: float
    f: float
    trials: list[tuple[float, float]] = field(default_factory=list)


def calibrate_fsr_noise(
    spec: ExperimentSpec,
    runner: Runner,
    target: float,
    step: float,
    rtol: float = 0.005,
    iterations: int = 12,
) -> NoiseCalibration:
    """Find the FSR noise whose constant-height mean f (over the spec's replicates, at ``step``
    [m]) is the paper's ``target`` [N] (15341.43 N): one unknown from one datum.

    Regula falsi (Illinois) on f(noise), which grows with the noise; stops within ``rtol``.

    Raises:
        CalibrationError: The target lies below the noise-free f.
    """
    from hsrwalk.experiment.run import walk_spec

    pert, reps = spec.perturbations[0], replicates(spec.replicates)
    trials: list[tuple[float, float]] = []

    def mean_f(noise: float) -> float:
        sim = spec.sim.model_copy(update={"fsr": spec.sim.fsr.model_copy(update={"noise": noise})})
        sub = spec.model_copy(update={"sim": sim})
        ms = runner.walks(
            [walk_spec(sub, pert, "constant", step, r) for r in reps], [None] * len(reps)
        )
        f = sum(float(m["f_N"]) for m in ms) / len(ms)
        trials.append((noise, f))
        return f

    a, fa = 0.0, mean_f(0.0) - target
    if fa >= 0:
        raise CalibrationError(
            f"calibration: the noise-free f {fa + target:.1f} N is already above {target:g} N"
        )
    b = 1.0
    while (fb := mean_f(b) - target) < 0:
        a, fa, b = b, fa, 2 * b
    side = 0
    for _ in range(iterations):
        c = (a * fb - b * fa) / (fb - fa)
        fc = mean_f(c) - target
        if abs(fc) <= rtol * target:
            return NoiseCalibration(c, fc + target, trials)
        if fc < 0:
            a, fa = c, fc
            fb, side = (fb / 2, side) if side == -1 else (fb, -1)
        else:
            b, fb = c, fc
            fa, side = (fa / 2, side) if side == 1 else (fa, 1)
    noise, f = min(trials, key=lambda t: abs(t[1] - target))
    return NoiseCalibration(noise, f, trials)


@contextmanager
def _runner(spec: ExperimentSpec, out: Path, progress: Progress = SILENT) -> Iterator[Runner]:
    """A runner on the spec's backend, caching in ``out``, without recordings; closed on exit."""
    ev = make_evaluator(spec.backend, spec.workers, spec.ray_address)
    try:
        yield Runner(ev, RolloutCache(out), False, progress)
    finally:
        ev.close()


def run_leg_calibration(
    spec: ExperimentSpec,
    robot_out: Path,
    run_dir: Path,
    target_cm: float,
    source: str,
    *,
    progress: Progress = SILENT,
    force: bool = False,
) -> Calibration:
    """`hsrwalk calibrate` as a library call: :func:`calibrate_legs`, walks cached in ``run_dir``.

    Writes the calibrated robot (see :func:`write_calibrated_robot`) and
    ``run_dir/calibration.json``.

    Args:
        spec: The (uncalibrated) experiment.
        robot_out: The calibrated robot YAML to write.
        run_dir: Where the calibration's walks are kept (locked, see
            :func:`~hsrwalk.experiment.lock.claim_run_dir`).
        target_cm: The constant-height maximum step to match [cm] (paper: 5.5).
        source: The experiment spec's file, as named in the robot file's header.
        progress: Called with a status line per search round.
        force: Start ``run_dir`` afresh even when it holds another spec's run.

    Raises:
        CalibrationError: The target lies outside what the scale bracket can reach.
    """
    with (
        claim_run_dir(run_dir, spec, spec.perturbations[0].seed, force=force),
        _runner(spec, run_dir, progress) as runner,
    ):
        result = calibrate_legs(spec, runner, target_cm / 100, progress=progress)
    write_calibrated_robot(robot_out, result, target_cm, source)
    legs = result.robot.legs
    atomic_write_json(
        run_dir / "calibration.json",
        {"scale": result.scale, "max_step_cm": 100 * result.max_step, "target_cm": target_cm,
         "thigh_length_m": legs.thigh_length, "shank_length_m": legs.shank_length,
         "trials": [{"scale": s, "max_step_cm": 100 * m} for s, m in result.trials]},
    )  # fmt: skip
    return result


def write_calibrated_robot(path: Path, result: Calibration, target_cm: float, source: str) -> Path:
    """Write the calibrated robot YAML (atomically): its schema line (see
    :func:`~hsrwalk.spec.schema.schema_comment`), then a header saying how it was made.

    Args:
        path: The robot YAML to write.
        result: The calibration.
        target_cm: The maximum step it matched [cm].
        source: The experiment spec's file whose robot was scaled.
    """
    header = (
        f"# Calibrated by `hsrwalk calibrate --target-cm {target_cm:g}`: thigh and shank of the robot in\n"
        f"# {source} scaled by {result.scale:.6f}, so that the constant-COM-height\n"
        f"# condition's maximum step is {100 * result.max_step:.2f} cm (paper: {target_cm:g} cm). Everything else as in the\n"
        "# uncalibrated spec (see data/robots/hsrix.yaml for where each number comes from).\n"
    )
    return atomic_write_text(path, schema_comment("robot", path) + header + to_yaml(result.robot))


def run_noise_calibration(spec: ExperimentSpec, out: Path, target: float) -> NoiseCalibration:
    """`hsrwalk calibrate --fsr-noise` as a library call: the constant condition's maximum step on
    the unperturbed robot, then :func:`calibrate_fsr_noise` there; writes ``fsr_noise.json``."""
    from hsrwalk.experiment.runs import init_run_dir

    init_run_dir(out, spec, spec.perturbations[0].seed)
    with _runner(spec, out) as runner:
        nominal = replicates(spec.replicates.model_copy(update={"n": 1}))
        maker = replicate_maker(spec, spec.perturbations[0], "constant", nominal)
        step = search_max_steps(runner, {"constant": maker}, spec.max_step)["constant"].result
        if math.isnan(step):
            raise CalibrationError("calibration: the constant condition completes no step length")
        result = calibrate_fsr_noise(spec, runner, target, step)
    atomic_write_json(
        out / "fsr_noise.json",
        {"noise_N": result.noise, "f_N": result.f, "target_f_N": target, "step_cm": 100 * step,
         "replicates": spec.replicates.n,
         "trials": [{"noise_N": s, "f_N": f} for s, f in result.trials]},
    )  # fmt: skip
    return result
