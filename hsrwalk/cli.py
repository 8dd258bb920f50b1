"""The ``hsrwalk`` command line: thin wrappers over library functions.

Every command turns an :class:`~hsrwalk.errors.HsrwalkError` into one line on stderr and exit code 2,
with no traceback.
"""

from __future__ import annotations

import functools
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer

from hsrwalk import __version__
from hsrwalk.errors import HsrwalkError

app = typer.Typer(
    name="hsrwalk",
    help=(
        "Hong & Lee 2016 humanoid walking (MWPG + Matsuoka CPG + TPEP) on a HanSaRam-IX-like robot "
        "in PyBullet.\n\nExamples:\n\n  hsrwalk robot data/robots/hsrix.yaml\n\n"
        "  hsrwalk schema robot > robot.schema.json"
    ),
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
)

F = TypeVar("F", bound=Callable[..., Any])


def handles_errors(fn: F) -> F:
    """Decorator: HsrwalkError -> ``error: <message>`` on stderr, exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except HsrwalkError as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(code=2) from None

    return wrapper  # type: ignore[return-value]


def _version(value: bool) -> None:
    if value:
        typer.echo(f"hsrwalk {__version__}")
        raise typer.Exit()


@app.callback()
def main(
    version: Annotated[
        bool, typer.Option("--version", callback=_version, is_eager=True, help="Print the version.")
    ] = False,
) -> None:
    """hsrwalk command line."""


SCHEMAS = ("robot", "sim")


@app.command()
@handles_errors
def schema(
    kind: Annotated[str, typer.Argument(help=f"Spec family: one of {', '.join(SCHEMAS)}.")],
) -> None:
    """Print the JSON Schema of a spec family, for editors to complete and check YAML.

    Example: hsrwalk schema robot > robot.schema.json
    """
    from hsrwalk.spec import RobotSpec, SimSpec

    models: dict[str, Any] = {"robot": RobotSpec, "sim": SimSpec}
    if kind not in models:
        raise HsrwalkError(
            f"schema: unknown spec family {kind!r} (choose from {', '.join(models)})"
        )
    typer.echo(json.dumps(models[kind].model_json_schema(), indent=2))


@app.command()
@handles_errors
def urdf(
    robot_file: Annotated[Path, typer.Argument(help="Robot spec YAML.")],
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", help="Write here (default: beside the spec, .urdf)."),
    ] = None,
) -> None:
    """Generate the robot's URDF from its spec (never edit the URDF by hand).

    Example: hsrwalk urdf data/robots/hsrix.yaml
    """
    from hsrwalk.robot.urdf import write_urdf
    from hsrwalk.spec import load_robot

    spec = load_robot(robot_file)
    target = out if out is not None else robot_file.with_suffix(".urdf")
    write_urdf(spec, target)
    typer.echo(f"wrote {target}")


@app.command()
@handles_errors
def robot(
    robot_file: Annotated[Path, typer.Argument(help="Robot spec YAML.")],
    seconds: Annotated[float, typer.Option(help="Standing time to simulate [s].", min=0.1)] = 3.0,
) -> None:
    """Check a robot spec: mass, height, nominal posture, and a standing test in PyBullet.

    Example: hsrwalk robot data/robots/hsrix.yaml --seconds 10
    """
    from rich.console import Console
    from rich.table import Table

    from hsrwalk.spec import SimSpec, load_robot

    spec = load_robot(robot_file)
    from hsrwalk.robot.model import RobotModel
    from hsrwalk.sim.stand import stand

    model = RobotModel(spec)
    report = stand(spec, SimSpec(), duration=seconds, settle=min(1.0, seconds / 2))
    table = Table(title=f"robot {spec.name}", highlight=False)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_row("mass [kg]", f"{model.mass:.4f}")
    table.add_row("height [cm]", f"{100 * model.height():.2f}")
    table.add_row("nominal COM height Zc [cm]", f"{100 * spec.nominal.com_height:.2f}")
    table.add_row("standing: max |F_l+F_r-mg| after settle [N]", f"{report.max_grf_error:.3g}")
    table.add_row("standing: ZMP inside support", str(report.zmp_inside))
    table.add_row("standing: torso drift [mm]", f"{1000 * report.drift:.3f}")
    table.add_row("standing: outcome", report.outcome or "stood")
    Console().print(table, markup=False)


def run() -> None:  # pragma: no cover - console entry for `python -m hsrwalk`
    app(prog_name="hsrwalk")
    sys.exit(0)
