"""Developer sessions: tests, lint (ruff + mypy), docs, bench, viewer (screenshots, not default)."""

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
    session.run("ruff", "check", "hsrwalk", "tests", "bench", "tools", "noxfile.py")
    session.run("ruff", "format", "--check", "hsrwalk", "tests", "bench", "tools", "noxfile.py")
    session.run("mypy", "hsrwalk")


@nox.session
def docs(session: nox.Session) -> None:
    """The documentation site (mkdocs.yml, docs/) into site/, warnings as errors (.ci/run too)."""
    session.install("-e", ".[docs]")
    session.run("mkdocs", "build", "--strict", *session.posargs, env={"NO_MKDOCS_2_WARNING": "1"})


#: The lowest MuJoCo that pyproject.toml admits (the highest is what a plain install takes).
MUJOCO_LOWEST = "4.0.0"
#: The tests that touch MuJoCo's library and mjData (the compiled physics and its fallback).
ENGINE_TESTS = ["tests/test_mujoco.py", "tests/test_compiled.py", "tests/test_world.py"]


@nox.session
def mujoco_lowest(session: nox.Session) -> None:
    """The engine tests on the lowest admitted MuJoCo (.ci/run runs the same commands)."""
    session.install("-e", ".[dev]", f"mujoco=={MUJOCO_LOWEST}")
    session.run("pytest", "-n", "2", *ENGINE_TESTS, *session.posargs)


@nox.session
def bench(session: nox.Session) -> None:
    """Benchmarks: ratios measured side by side in one run, written to bench/results.json."""
    session.install("-e", ".[dev,ray]")
    session.run("python", "-m", "bench", *session.posargs)


@nox.session
def viewer(session: nox.Session) -> None:
    """Screenshots of a walk in the rerun viewer, headless, into runs/viewer (and into
    docs/figures/viewer.png).

    Needs a virtual X server and software Vulkan: apt-get install -y xvfb xauth mesa-vulkan-drivers.
    Arguments go to tools/viewer_screenshots.py, e.g. ``nox -s viewer -- --times 2.6``.
    """
    import shutil

    if shutil.which("xvfb-run") is None:
        session.error("xvfb-run not found: apt-get install -y xvfb xauth mesa-vulkan-drivers")
    session.install("-e", ".")
    args = session.posargs or ["--out", "runs/viewer", "--readme", "docs/figures/viewer.png"]
    screen = "-screen 0 1600x2000x24"  # taller than the window: the pointer rests below it
    session.run(
        "xvfb-run", "-a", "-s", screen, "python", "tools/viewer_screenshots.py", *args,
        env={"RERUN_ANALYTICS": "0"}, external=True,
    )  # fmt: skip
