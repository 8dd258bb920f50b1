"""The ``hsrwalk`` typer app and its top-level options; the commands register on it from their
family's module (:mod:`hsrwalk.cli`)."""

from __future__ import annotations

import inspect
from typing import Annotated

import typer

from hsrwalk import __version__

app = typer.Typer(
    name="hsrwalk",
    help=(
        "Hong & Lee 2016 humanoid walking (MWPG + Matsuoka CPG + TPEP) on a HanSaRam-IX-like robot "
        "(or your own biped) in PyBullet or MuJoCo.\n\nExamples:\n\n"
        "  hsrwalk run-experiment --out runs/paper      # the paper's three conditions\n\n"
        "  hsrwalk report runs/paper                    # ours beside the paper's\n\n"
        "  hsrwalk view runs/paper --condition cpg-feedback\n\n"
        "  hsrwalk optimize --quick                     # TPEP on the walking robot\n\n"
        "  hsrwalk simulate experiments/walk.yaml --condition cpg --step-length 5"
    ),
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    rich_markup_mode=None,  # plain help: units in brackets ([cm]) stay, no type labels
    add_completion=False,
)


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


def unwrapped_examples(text: str) -> str:
    """``text`` with each indented paragraph (an example command) marked for click not to
    rewrap it (a ``\\b`` line before it), so that no example is broken across lines."""
    paragraphs = text.split("\n\n")
    marked = [
        f"\b\n{p}" if p.startswith("  ") and not p.startswith("\b") else p for p in paragraphs
    ]
    return "\n\n".join(marked)


def keep_examples(typer_app: typer.Typer) -> None:
    """Mark the examples of ``typer_app``'s help, its commands' and its sub-apps' (recursively)
    with :func:`unwrapped_examples`."""
    if isinstance(typer_app.info.help, str):
        typer_app.info.help = unwrapped_examples(typer_app.info.help)
    for command in typer_app.registered_commands:
        fn = command.callback
        if fn is not None and fn.__doc__:
            fn.__doc__ = unwrapped_examples(inspect.cleandoc(fn.__doc__))
    for group in typer_app.registered_groups:
        if group.typer_instance is not None:
            keep_examples(group.typer_instance)
