"""The CLI: help and version, JSON Schema, and one-line errors with exit code 2."""

from __future__ import annotations

import json
import subprocess
import sys

from typer.testing import CliRunner

from hsrwalk import __version__
from hsrwalk.cli import app

from .conftest import ROBOT_YAML

runner = CliRunner()


def test_help_lists_commands_with_examples():
    """--help names every command; a command's help shows an example."""
    result = runner.invoke(app, ["--help"])
    assert result.exit_code == 0
    for cmd in ("schema", "urdf", "robot"):
        assert cmd in result.output
    sub = runner.invoke(app, ["urdf", "--help"])
    assert "Example: hsrwalk urdf data/robots/hsrix.yaml" in sub.output


def test_version():
    """--version prints the package version."""
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.output.strip() == f"hsrwalk {__version__}"


def test_schema_is_json_schema_with_units():
    """`schema robot` prints a JSON Schema whose field descriptions carry units."""
    result = runner.invoke(app, ["schema", "robot"])
    assert result.exit_code == 0
    doc = json.loads(result.output)
    assert doc["title"] == "RobotSpec"
    assert doc["properties"]["mass"]["description"] == "Total mass [kg]."


def test_bad_spec_exits_2_with_one_line(tmp_path):
    """A bad robot spec: exit code 2, exactly one line on stderr, no traceback, nothing on stdout."""
    bad = tmp_path / "bad.yaml"
    bad.write_text(ROBOT_YAML.read_text().replace("thigh_length: 0.10", "thigh_length: -0.1"))
    proc = subprocess.run(
        [sys.executable, "-m", "hsrwalk", "robot", str(bad)], capture_output=True, text=True
    )
    assert proc.returncode == 2
    assert proc.stderr == "error: robot.legs.thigh_length: must be > 0 m, got -0.1\n"
    assert proc.stdout == ""


def test_unknown_schema_family():
    """An unknown schema family is named, exit code 2."""
    result = runner.invoke(app, ["schema", "nope"])
    assert result.exit_code == 2
    assert "error: schema: unknown spec family 'nope' (choose from robot, sim)" in result.output
