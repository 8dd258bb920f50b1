"""Experiment commands: ``run-experiment`` (the paper's three conditions over paired
replicates), ``sensitivity``, ``sweep`` and ``report``."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from hsrwalk.cli.app import app
from hsrwalk.cli.common import (
    ROOT,
    BackendOpt,
    EngineOpt,
    ForceOpt,
    RayAddressOpt,
    WorkersOpt,
    backend_overrides,
    engine_override,
    handles_errors,
    resumable,
)
from hsrwalk.cli.progress import Display
from hsrwalk.errors import ArgumentError

if TYPE_CHECKING:
    import pandas as pd

    from hsrwalk.spec.experiment import ExperimentSpec

ExperimentArg = Annotated[
    Path | None, typer.Argument(help="Experiment spec (default experiments/paper.yaml).")
]
CopiesOpt = Annotated[int, typer.Option("--n", help="Perturbed copies of each condition.", min=2)]
KindOpt = Annotated[
    str,
    typer.Option(help="ladder (torso COM y offsets of k * --offset) | seeded (COM and posture)."),
]
OffsetOpt = Annotated[
    float, typer.Option(help="Perturbation scale [um] (and [urad] for seeded postures).")
]
ResumedOutOpt = Annotated[
    Path | None, typer.Option(help="Run directory; an existing one of the same spec is resumed.")
]
SensitivityOutOpt = Annotated[
    Path | None, typer.Option(help="Run directory (default: runs/<time>-sensitivity).")
]
SweepArg = Annotated[
    Path, typer.Argument(help="Sweep spec YAML, e.g. experiments/sweep-fidelity.yaml.")
]
OneStepOpt = Annotated[
    float | None, typer.Option("--step-length", help="One step length for all conditions [cm].")
]


@app.command("run-experiment")
@handles_errors
def run_experiment_cmd(
    spec_file: ExperimentArg = None,
    out: ResumedOutOpt = None,
    backend: BackendOpt = None,
    workers: WorkersOpt = None,
    ray_address: RayAddressOpt = None,
    engine: EngineOpt = None,
    force: ForceOpt = False,
) -> None:
    """Run the paper's three conditions: maximum step length, then the seven-step walks.

    Prints the results table and writes results.csv / results.parquet, every walk's trace and
    recording, the resolved spec and provenance. Re-running with the same --out resumes without
    redoing finished walks.

    Examples:

      hsrwalk run-experiment

      hsrwalk run-experiment experiments/paper-uncalibrated.yaml --out runs/uncal

      hsrwalk run-experiment experiments/paper-mujoco.yaml --out runs/paper-mujoco

      hsrwalk run-experiment --backend ray --ray-address head:6379 --out /shared/runs/paper

      hsrwalk report runs/uncal
    """
    from hsrwalk.experiment.run import run_experiment
    from hsrwalk.experiment.runs import default_run_dir
    from hsrwalk.spec.experiment import load_experiment

    spec = load_experiment(
        spec_file or ROOT / "experiments" / "paper.yaml",
        engine_override(backend_overrides(backend, workers, ray_address), engine),
    )
    target = out if out is not None else default_run_dir("experiment")
    with resumable(f"hsrwalk run-experiment ... --out {target}"):  # the printing too
        with Display("run-experiment") as shown:
            table = run_experiment(spec, target, progress=shown, force=force)
        _print_experiment(target, table, spec)


def _print_experiment(target: Path, table: pd.DataFrame, spec: ExperimentSpec) -> None:
    """Print an experiment's means, findings and (if any) robustness tables."""
    from hsrwalk.experiment.findings import findings
    from hsrwalk.report.report import means, model_sensitivity, phase_means, spread_note
    from hsrwalk.report.tables import print_report

    seed, sens = spec.replicates.seed, model_sensitivity(target, table)
    found = findings(table, seed, spec.findings)
    print_report(means(table, seed), found, sens, phase_means(table))
    note = spread_note(found["verdict"], spec.replicates.kind)
    if note:
        typer.echo(note)
    if (target / "robustness.csv").exists():
        _print_robustness(target, spec)
    typer.echo(f"run directory: {target}   (next: hsrwalk report {target})")


def _print_robustness(run_dir: Path, spec: ExperimentSpec) -> None:
    """Print the robustness protocol's tables (80 columns at most)."""

    from hsrwalk.experiment.survival import read_units, robustness_findings, robustness_summary
    from hsrwalk.report.tables import print_tables, robustness_tables

    table = read_units(run_dir / "robustness.csv")
    seed = spec.replicates.seed
    found = robustness_findings(table, seed, spec.findings)
    print_tables(robustness_tables(robustness_summary(table, seed), found), width=80)


@app.command()
@handles_errors
def sensitivity(
    spec_file: ExperimentArg = None,
    n: CopiesOpt = 8,
    kind: KindOpt = "ladder",
    offset: OffsetOpt = 1.0,
    step_length: OneStepOpt = None,
    out: SensitivityOutOpt = None,
    backend: BackendOpt = None,
    workers: WorkersOpt = None,
    engine: EngineOpt = None,
) -> None:
    """Measure how chaotic the walks are: CV of f and of the ZMP variances under micro-perturbations.

    Walks N copies of each condition whose torso COM is moved by k micrometres (k = 0..N-1), at
    the experiment's step lengths, and writes sensitivity.json.

    Examples:

      hsrwalk sensitivity

      hsrwalk sensitivity --n 12 --kind seeded --offset 1

      hsrwalk sensitivity experiments/paper.yaml --step-length 5.6 --out runs/sens
    """
    from hsrwalk.experiment.runs import default_run_dir
    from hsrwalk.experiment.sensitivity import run_sensitivity
    from hsrwalk.report.tables import print_sensitivity
    from hsrwalk.spec.experiment import load_experiment

    if step_length is not None and not step_length > 0:
        raise ArgumentError(f"--step-length: must be > 0 cm, got {step_length:g}")
    family = _replicate_family(n, kind, offset)
    spec = load_experiment(
        spec_file or ROOT / "experiments" / "paper.yaml",
        engine_override(backend_overrides(backend, workers), engine),
    )
    target = out if out is not None else default_run_dir("sensitivity")
    step = None if step_length is None else step_length / 100
    with Display("sensitivity") as shown:
        result = run_sensitivity(spec, target, family, step, shown)
    print_sensitivity(result)
    typer.echo(f"wrote {target / 'sensitivity.json'}")


def _replicate_family(n: int, kind: str, offset: float) -> Any:
    """The ReplicateSpec of `sensitivity`'s --n, --kind and --offset [um, urad]; errors name the
    option, not the model's field."""
    from hsrwalk.errors import SpecError
    from hsrwalk.spec.base import validate
    from hsrwalk.spec.replicate import ReplicateSpec

    try:
        return validate(
            ReplicateSpec,
            {"n": n, "kind": kind, "com_offset": offset * 1e-6, "posture_offset": offset * 1e-6},
        )
    except SpecError as exc:
        raise SpecError(f"--{str(exc).replace('_', '-')}") from None


@app.command()
@handles_errors
def sweep(
    spec_file: SweepArg,
    out: ResumedOutOpt = None,
    backend: BackendOpt = None,
    workers: WorkersOpt = None,
    engine: EngineOpt = None,
) -> None:
    """Walk a grid over spec fields, every point with paired replicates; summaries with intervals.

    Writes sweep.csv / sweep.parquet (one row per walk), sweep-summary.csv (per point: mean, std,
    CV and 95 % interval of f and the ZMP variances, seconds per walk) and figures/sweep-*.png.
    Re-running with the same --out redoes no finished walk.

    Examples:

      hsrwalk sweep experiments/sweep-fidelity.yaml --out runs/fidelity

      hsrwalk sweep experiments/sweep-feedback.yaml --workers 2
    """
    import pandas as pd

    from hsrwalk.experiment.gain_map import is_gain_map
    from hsrwalk.experiment.runs import default_run_dir
    from hsrwalk.experiment.sweep import check, run_sweep, swept
    from hsrwalk.report.figures import sweep_figures
    from hsrwalk.report.tables import print_sweep
    from hsrwalk.spec.sweep import load_sweep

    overrides = engine_override(
        backend_overrides(backend, workers), engine, "experiment.sim.engine"
    )
    spec = load_sweep(spec_file, overrides)
    check(spec)  # every grid point valid before the first walk
    target = out if out is not None else default_run_dir("sweep")
    with resumable(f"hsrwalk sweep {spec_file} --out {target}"):  # the figures and tables too
        with Display("sweep") as shown:
            table, summary = run_sweep(spec, target, shown)
        fields = swept(spec)
        sweep_figures(target, summary, fields, table)
        if is_gain_map(fields):
            print_sweep(summary, pd.read_csv(target / "gain-map.csv"), fields)
        else:
            print_sweep(summary)
    typer.echo(f"run directory: {target}")


@app.command()
@handles_errors
def report(
    run_dir: Annotated[
        Path, typer.Argument(help="An experiment run directory (from run-experiment).")
    ],
    other: Annotated[
        Path | None,
        typer.Argument(help="A second run to put beside the first (e.g. the other engine's)."),
    ] = None,
    history: Annotated[
        Path | None, typer.Option(help="TPEP history.parquet to draw the convergence from.")
    ] = None,
) -> None:
    """Tabulate f, ZMP variance and maximum step beside the paper's numbers; draw the paper's figures.

    Writes report.md, report.csv, findings.csv and figures/*.png into RUN_DIR. With a second run,
    prints both runs' means and findings side by side instead and writes compare-<OTHER>.md/.csv
    into RUN_DIR.

    Examples:

      hsrwalk report runs/paper --history data/cpg/optimized-history.parquet

      hsrwalk report runs/paper runs/paper-mujoco
    """
    from hsrwalk.report.tables import print_tables

    if other is not None:
        from hsrwalk.report.compare import make_comparison
        from hsrwalk.report.tables import compare_findings_table, compare_means_table

        c = make_comparison(run_dir, other)
        labels = c["labels"]
        print_tables([compare_means_table(c["means"], labels),  # type: ignore[arg-type]
                      compare_findings_table(c["findings"], labels)])  # type: ignore[arg-type]  # fmt: skip
        typer.echo(f"wrote {c['path']}")
        return
    from hsrwalk.report.report import make_report, phase_means
    from hsrwalk.report.tables import print_report

    out = make_report(run_dir, history)
    print_report(out["means"], out["findings"], out["sensitivity"], phase_means(out["table"]))
    for f in out["figures"]:  # type: ignore[attr-defined]
        typer.echo(f"wrote {f}")
    typer.echo(f"wrote {run_dir / 'report.md'}")
