"""Developer sessions: tests, lint (ruff + mypy), bench."""

from __future__ import annotations

import nox

nox.options.sessions = ["tests", "lint"]
nox.options.reuse_existing_virtualenvs = True


@nox.session
def tests(session: nox.Session) -> None:
    """Run the test suite."""
    session.install("-e", ".[dev,ray]")
    session.run("pytest", "-n", "2", *session.posargs)


@nox.session
def lint(session: nox.Session) -> None:
    """ruff (lint + format check) and mypy."""
    session.install("-e", ".[dev]")
    session.run("ruff", "check", "hsrwalk", "tests", "bench", "noxfile.py")
    session.run("ruff", "format", "--check", "hsrwalk", "tests", "bench", "noxfile.py")
    session.run("mypy", "hsrwalk")


@nox.session
def bench(session: nox.Session) -> None:
    """Benchmarks: ratios measured side by side in one run, written to bench/results.json."""
    session.install("-e", ".[dev,ray]")
    session.run("python", "-m", "bench", *session.posargs)
