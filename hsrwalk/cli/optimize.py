"""Tuning commands: ``optimize`` (TPEP on the walking robot) and ``calibrate`` (the unknown leg
length, or the FSR noise, fitted to one datum of the paper)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hsrwalk.cli import common
from hsrwalk.cli.app import app
from hsrwalk.cli.progress import Display
from hsrwalk.errors import ArgumentError

if TYPE_CHECKING:
    from hsrwalk.optim.tpep import TpepResult
    from hsrwalk.spec.optimize import OptimizeSpec

QuickOpt = Annotated[
    bool, typer.Option(help="Use experiments/optimize-quick.yaml (about 2 minutes).")
]
RobotOpt = Annotated[
    Path | None,
    typer.Option(
        help="Robot spec YAML (either kind): the spec scaled to it by Froude similarity "
        "(as `hsrwalk robot scale`)."
    ),
]
MaxEvalsOpt = Annotated[
    int | None, typer.Option(help="Evaluation budget [candidates] (overrides the spec).", min=2)
]


@app.command(short_help="Tune the CPG with TPEP: minimise the GRF oscillation under c1..c12.")
@common.handles_errors
def optimize(
    spec_file: Annotated[
        Path | None, typer.Argument(help="Optimisation spec (default experiments/optimize.yaml).")
    ] = None,
    out: Annotated[
        Path | None, typer.Option(help="Run directory (default: runs/<time>-optimize).")
    ] = None,
    resume: Annotated[
        Path | None, typer.Option(help="Continue the run in this directory from its checkpoint.")
    ] = None,
    quick: QuickOpt = False,
    robot: RobotOpt = None,
    backend: common.BackendOpt = None,
    workers: common.WorkersOpt = None,
    max_evals: MaxEvalsOpt = None,
    ray_address: common.RayAddressOpt = None,
    engine: common.EngineOpt = None,
    force: common.ForceOpt = False,
) -> None:
    """Tune the CPG with TPEP (paper eq. 8): minimise the GRF oscillation under c1..c12.

    Ctrl-C leaves a checkpoint; continue with --resume RUN_DIR (or the same spec and --out).

    Examples:

      hsrwalk optimize --quick

      hsrwalk optimize --quick --robot data/robots/jvrc1.yaml --engine mujoco

      hsrwalk optimize experiments/optimize.yaml --out runs/opt --backend pool --workers 2

      hsrwalk optimize --resume runs/opt

      hsrwalk optimize --ray-address auto      # on a Ray cluster
    """
    overrides = common.engine_override(
        common.backend_overrides(backend, workers, ray_address), engine
    )
    if max_evals is not None:
        overrides["tpep.max_evals"] = max_evals
    spec, target = _optimize_spec(spec_file, out, resume, quick, overrides, robot)
    with common.resumable(f"hsrwalk optimize --resume {target}"):  # the printing too
        result = _run_tpep(spec, target, resume is not None, force)
        _print_result(spec, result, target)


def _print_result(spec: OptimizeSpec, result: TpepResult, target: Path) -> None:
    """The best candidate's f and constraints, its validation, and where the files are."""
    k = spec.replicates.n
    typer.echo(
        f"best mean f over {k} replicates = {result.fun:.3f} N, max |c| = "
        f"{result.max_violation:.3g}, {result.n_evals} candidates ({k * result.n_evals} walks)"
    )
    _print_validation(target)
    typer.echo(f"optimised CPG parameters: {target / 'cpg.optimized.yaml'}")
    typer.echo(f"run directory: {target}")


def _run_tpep(spec: OptimizeSpec, target: Path, resume: bool, force: bool) -> TpepResult:
    """TPEP into ``target``, its candidates shown as they are evaluated, generation by generation."""
    from hsrwalk.experiment.optimize import run_optimize

    with Display("optimize", "candidates") as shown:
        total = spec.tpep.max_evals

        def show(row: dict[str, Any]) -> None:
            shown.note(_tpep_status(row))
            shown.walks(int(row["n_evals"]), total)

        return run_optimize(spec, target, resume=resume, callback=show, force=force)


def _optimize_spec(
    spec_file: Path | None,
    out: Path | None,
    resume: Path | None,
    quick: bool,
    overrides: dict[str, Any],
    robot: Path | None = None,
) -> tuple[OptimizeSpec, Path]:
    """`optimize`'s spec and run directory: the resumed run's, or the spec file's (scaled to
    ``robot`` if given) and --out."""
    from hsrwalk.experiment.optimize import load_run_spec
    from hsrwalk.experiment.runs import default_run_dir
    from hsrwalk.robot.scaling.files import load_scaled
    from hsrwalk.spec.optimize import load_optimize

    if resume is not None:
        return load_run_spec(resume, overrides), resume
    default = common.ROOT / "experiments" / ("optimize-quick.yaml" if quick else "optimize.yaml")
    source = spec_file or default
    if robot is not None:
        spec = load_scaled("optimize", source, robot, overrides)
    else:
        spec = load_optimize(source, overrides)
    return spec, out if out is not None else default_run_dir("optimize")


def _tpep_status(row: dict[str, Any]) -> str:
    """The progress bar's status of a TPEP history row."""
    return (
        f"gen {row['generation']} phase {row['phase']} "
        f"best f {row['best_f']:.1f} N max|c| {row['max_violation']:.3g}"
    )


def _print_validation(run_dir: Path) -> None:
    """The optimum's and the base parameters' f on the validation replicates, if any."""
    v = json.loads((run_dir / "result.json").read_text()).get("validation")
    if not v:
        return
    for key, name in (("optimum", "optimum"), ("base", "base (cpg:)")):
        d = v[key]
        typer.echo(
            f"{name}: f = {_num(d['f_N'], 1)} N [{_num(d['ci_low'], 1)}, {_num(d['ci_high'], 1)}] "
            f"over {d['n']} replicates"
        )
    r = v["ratio_optimum_over_base"]
    typer.echo(
        f"optimum / base: {_num(r['ratio'], 3)} [{_num(r['ci_low'], 3)}, {_num(r['ci_high'], 3)}]"
    )


def _num(value: float | None, digits: int) -> str:
    """A number of a strict JSON file (null: not a number) with ``digits`` decimals."""
    return "nan" if value is None else f"{value:.{digits}f}"


@app.command()
@common.handles_errors
def calibrate(
    spec_file: Annotated[
        Path | None,
        typer.Argument(help="Experiment spec (default experiments/paper-uncalibrated.yaml)."),
    ] = None,
    target_cm: Annotated[
        float, typer.Option(help="Constant-height maximum step to match [cm] (paper: 5.5).")
    ] = 5.5,
    out: Annotated[Path, typer.Option(help="Calibrated robot YAML to write.")] = Path(
        "data/robots/hsrix-calibrated.yaml"
    ),
    run_dir: Annotated[
        Path | None, typer.Option(help="Where the calibration's walks are kept.")
    ] = None,
    backend: common.BackendOpt = None,
    workers: common.WorkersOpt = None,
    fsr_noise: Annotated[
        bool,
        typer.Option(
            "--fsr-noise",
            help="Calibrate the FSR noise instead: its sigma so that the constant-height mean f "
            "is --target-f (experiment spec default experiments/paper.yaml).",
        ),
    ] = False,
    target_f: Annotated[
        float, typer.Option(help="With --fsr-noise: the f to match [N] (paper: 15341.43).")
    ] = 15341.43,
    ray_address: common.RayAddressOpt = None,
    force: common.ForceOpt = False,
) -> None:
    """Scale the (unknown) leg length so that the constant-height maximum step is the paper's.

    The CPG conditions' maximum step then stays a prediction, never a calibration target. With
    --fsr-noise, fit instead the one unknown of the noisy-FSR variant to the paper's one datum.

    Examples:

      hsrwalk calibrate --target-cm 5.5 --out data/robots/hsrix-calibrated.yaml

      hsrwalk calibrate --fsr-noise --run-dir runs/noise
    """
    if fsr_noise:
        _calibrate_noise(spec_file, target_f, run_dir, common.backend_overrides(backend, workers))
    else:
        overrides = common.backend_overrides(backend, workers, ray_address)
        _calibrate_legs(spec_file, target_cm, out, run_dir, overrides, force)


def _calibrate_legs(
    spec_file: Path | None,
    target_cm: float,
    out: Path,
    run_dir: Path | None,
    overrides: dict[str, Any],
    force: bool,
) -> None:
    """`calibrate` without --fsr-noise: the leg scale, written to ``out``."""
    from hsrwalk.experiment.calibrate import run_leg_calibration
    from hsrwalk.experiment.runs import default_run_dir
    from hsrwalk.spec.experiment import load_experiment

    if not target_cm > 0:
        raise ArgumentError(f"--target-cm: must be > 0 cm, got {target_cm:g}")
    spec = load_experiment(
        spec_file or common.ROOT / "experiments" / "paper-uncalibrated.yaml", overrides
    )
    where = run_dir or default_run_dir("calibrate")
    source = str(spec_file or "experiments/paper-uncalibrated.yaml")
    with Display("calibrate") as shown:
        result = run_leg_calibration(
            spec, out, where, target_cm, source, progress=shown, force=force
        )
    typer.echo(
        f"leg scale {result.scale:.4f}: thigh = shank = {100 * result.robot.legs.thigh_length:.3f} cm, "
        f"constant-height maximum step {100 * result.max_step:.2f} cm; wrote {out}"
    )


def _calibrate_noise(
    spec_file: Path | None, target: float, run_dir: Path | None, overrides: dict[str, Any]
) -> None:
    from hsrwalk.experiment.calibrate import run_noise_calibration
    from hsrwalk.experiment.runs import default_run_dir
    from hsrwalk.spec.experiment import load_experiment

    if not target > 0:
        raise ArgumentError(f"--target-f: must be > 0 N, got {target:g}")
    spec = load_experiment(spec_file or common.ROOT / "experiments" / "paper.yaml", overrides)
    where = run_dir or default_run_dir("calibrate-noise")
    with Display("calibrate --fsr-noise"):
        result = run_noise_calibration(spec, where, target)
    typer.echo(
        f"FSR noise sigma = {result.noise:.4f} N per reading: constant-height mean f "
        f"{result.f:.1f} N (target {target:g} N); wrote {where / 'fsr_noise.json'}"
    )
