"""The ``hsrwalk`` command line: thin wrappers over library functions, one module per command
family (:mod:`~hsrwalk.cli.robot`, :mod:`~hsrwalk.cli.walk`, :mod:`~hsrwalk.cli.optimize`,
:mod:`~hsrwalk.cli.experiment`), all registered on one typer app (:mod:`~hsrwalk.cli.app`).

Every command turns an :class:`~hsrwalk.errors.HsrwalkError` into one line on stderr and exit code 2,
with no traceback; long commands show their progress (:mod:`~hsrwalk.cli.progress`).
"""

from hsrwalk.cli import experiment, optimize, robot, walk
from hsrwalk.cli.app import app, keep_examples

keep_examples(app)

__all__ = ["app", "experiment", "optimize", "robot", "walk"]
