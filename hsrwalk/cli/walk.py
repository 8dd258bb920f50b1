"""One-walk commands: ``cpg`` (the CPG open loop), ``simulate`` (one walk) and ``view`` (the
rerun viewer)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated, Any

import typer

from hsrwalk.cli.app import app
from hsrwalk.cli.common import EngineOpt, engine_override, handles_errors
from hsrwalk.errors import ArgumentError
from hsrwalk.io import strict_json


@app.command()
@handles_errors
def cpg(
    params_file: Annotated[
        Path, typer.Argument(help="CPG parameter YAML, e.g. data/cpg/paper-table3.yaml.")
    ],
    as_json: Annotated[bool, typer.Option("--json", help="Print the analysis as JSON.")] = False,
    plot: Annotated[
        Path | None, typer.Option(help="Draw z_com and z_foot (Fig. 9) to this PNG.")
    ] = None,
    duration: Annotated[float, typer.Option(help="Open-loop time [s].", min=0.1)] = 8.4,
    t_ss: Annotated[
        float, typer.Option("--tss", help="Single-support time Tss [s].", min=0.01)
    ] = 0.8,
    t_ds: Annotated[
        float, typer.Option("--tds", help="Double-support time Tds [s].", min=0.01)
    ] = 0.4,
    com_height: Annotated[
        float, typer.Option("--zc", help="COM height Zc [m] for the plot.")
    ] = 0.2395,
) -> None:
    """Run the CPG open loop and print its periods, amplitudes and the constraints c1..c12.

    Examples:

      hsrwalk cpg data/cpg/paper-table3.yaml

      hsrwalk cpg data/cpg/paper-table3.yaml --json --plot fig9.png
    """
    from hsrwalk.cpg.analysis import analyze
    from hsrwalk.cpg.matsuoka import run_open_loop
    from hsrwalk.report.tables import constraints_line, cpg_table, print_tables
    from hsrwalk.spec import load_yaml, validate
    from hsrwalk.spec.cpg import CpgParams

    params = validate(CpgParams, load_yaml(params_file), prefix="cpg")
    trace = run_open_loop(params, duration)
    result = analyze(trace, t_ss, t_ds)
    if plot is not None:
        from hsrwalk.cpg.plot import plot_fig9

        plot_fig9(trace, params, com_height, t_ss, plot)
    if as_json:
        typer.echo(json.dumps(strict_json(result.to_dict()), indent=2, allow_nan=False))
        return
    print_tables([cpg_table(result, duration, t_ss, t_ds)])
    typer.echo(constraints_line(result))
    if plot is not None:
        typer.echo(f"wrote {plot}")


@app.command()
@handles_errors
def simulate(
    spec_file: Annotated[Path, typer.Argument(help="Walk spec YAML, e.g. experiments/walk.yaml.")],
    condition: Annotated[
        str | None, typer.Option(help="constant | cpg | cpg-feedback (overrides the spec).")
    ] = None,
    step_length: Annotated[
        float | None, typer.Option("--step-length", help="Step length S [cm] (overrides the spec).")
    ] = None,
    out: Annotated[
        Path | None, typer.Option(help="Run directory (default: runs/<time>-walk).")
    ] = None,
    record: Annotated[bool, typer.Option(help="Write the rerun recording run.rrd.")] = True,
    engine: EngineOpt = None,
    balance: Annotated[
        str | None,
        typer.Option(help="open-loop | dcm: the balance law (overrides the spec's balance.kind)."),
    ] = None,
) -> None:
    """Walk once and write metrics.json, trace.parquet, run.rrd and the resolved spec.

    Examples:

      hsrwalk simulate experiments/walk.yaml

      hsrwalk simulate experiments/walk.yaml --condition cpg-feedback --step-length 5 --out runs/fb

      hsrwalk simulate experiments/walk.yaml --engine mujoco

      hsrwalk simulate experiments/walk.yaml --balance dcm   # under the DCM stabilizer
    """
    from hsrwalk.experiment.runs import default_run_dir
    from hsrwalk.spec.walk import load_walk

    spec = load_walk(spec_file, _walk_overrides(condition, step_length, engine, balance))
    target = out if out is not None else default_run_dir("walk")
    from hsrwalk.experiment.walk import run_walk
    from hsrwalk.report.tables import metrics_table, print_tables

    result = run_walk(spec, target, record=record)
    print_tables([metrics_table(result.metrics.to_dict())])
    typer.echo(f"run directory: {target}")


def _walk_overrides(
    condition: str | None, step_length: float | None, engine: str | None, balance: str | None
) -> dict[str, Any]:
    """The spec overrides of `simulate`'s options (the step length in cm)."""
    overrides = engine_override({}, engine)
    if condition is not None:
        overrides["condition"] = condition
    if balance is not None:
        overrides["balance.kind"] = balance
    if step_length is not None:
        if not step_length >= 0:
            raise ArgumentError(f"--step-length: must be >= 0 cm, got {step_length:g}")
        overrides["gait.command.step_length"] = step_length / 100.0
    return overrides


RunDirArg = Annotated[
    Path, typer.Argument(help="A run directory (simulate, optimize or run-experiment).")
]
OnlyConditionOpt = Annotated[
    str | None, typer.Option(help="Only this condition's walks (run-experiment directories).")
]


@app.command()
@handles_errors
def view(
    run_dir: RunDirArg,
    condition: OnlyConditionOpt = None,
    dry_run: Annotated[
        bool, typer.Option(help="Print the viewer command instead of starting it.")
    ] = False,
) -> None:
    """Open a run's recordings in the rerun viewer.

    Examples:

      hsrwalk view runs/walk

      hsrwalk view runs/exp --condition cpg-feedback
    """
    import subprocess

    from hsrwalk.experiment.layout import find_recordings
    from hsrwalk.record.rerun import rerun_cli

    files = find_recordings(run_dir, condition)
    cmd = [rerun_cli(), *map(str, files)]
    if dry_run:
        typer.echo(" ".join(cmd))
        return
    subprocess.Popen(cmd)
    typer.echo(f"opened {len(files)} recording(s) in the rerun viewer")
