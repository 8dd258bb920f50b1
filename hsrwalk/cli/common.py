"""What every command shares: the error handling, the option types, the spec overrides, the
Ctrl-C handling and the shipped tree's root."""

from __future__ import annotations

import functools
import logging
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any, TypeVar

import typer

from hsrwalk.errors import HsrwalkError

F = TypeVar("F", bound=Callable[..., Any])

BackendOpt = Annotated[str | None, typer.Option(help="serial | pool | ray (overrides the spec).")]

WorkersOpt = Annotated[int | None, typer.Option(help="Workers (overrides the spec).", min=1)]

RayAddressOpt = Annotated[
    str | None,
    typer.Option(
        help="Ray cluster (HOST:PORT of `ray start --head`, ray://HOST:10001 or auto); implies "
        "--backend ray. Without it, --backend ray uses RAY_ADDRESS, else starts a local Ray."
    ),
]

EngineOpt = Annotated[
    str | None,
    typer.Option(help="pybullet | mujoco: the physics engine (overrides the spec's sim.engine)."),
]

ForceOpt = Annotated[
    bool,
    typer.Option(help="Start the run directory afresh, even when it holds another spec's run."),
]
#: The source tree (the shipped experiments/ and data/ live here).
ROOT = Path(__file__).resolve().parents[2]


def handles_errors(fn: F) -> F:
    """Decorator: HsrwalkError -> ``error: <message>`` on stderr, exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        show_warnings()
        try:
            return fn(*args, **kwargs)
        except HsrwalkError as exc:
            typer.echo(f"error: {exc}", err=True)
            raise typer.Exit(code=2) from None

    return wrapper  # type: ignore[return-value]


def show_warnings() -> None:
    """Print the library's warnings (e.g. a stale lock taken over) as ``warning: <message>``."""
    log = logging.getLogger("hsrwalk")
    if not any(getattr(h, "hsrwalk_cli", False) for h in log.handlers):
        handler = logging.StreamHandler()
        handler.setFormatter(logging.Formatter("warning: %(message)s"))
        handler.setLevel(logging.WARNING)
        handler.hsrwalk_cli = True  # type: ignore[attr-defined]
        log.addHandler(handler)
        log.setLevel(logging.WARNING)


def engine_override(
    overrides: dict[str, Any], engine: str | None, key: str = "sim.engine"
) -> dict[str, Any]:
    """``overrides`` with ``--engine`` set at ``key`` (the spec validates the name)."""
    if engine is not None:
        overrides[key] = engine
    return overrides


def backend_overrides(
    backend: str | None, workers: int | None, ray_address: str | None = None
) -> dict[str, Any]:
    """The spec overrides of ``--backend``, ``--workers`` and ``--ray-address``."""
    out: dict[str, Any] = {}
    if backend is not None:
        out["backend"] = backend
    if workers is not None:
        out["workers"] = workers
    if ray_address is not None:
        out["backend"] = "ray"
        out["ray_address"] = ray_address
    return out


@contextmanager
def resumable(command: str) -> Iterator[None]:
    """On Ctrl-C: ``interrupted: resume with  <command>`` on stderr, and exit code 130."""
    try:
        yield
    except KeyboardInterrupt:
        typer.echo(f"interrupted: resume with  {command}", err=True)
        raise typer.Exit(code=130) from None
