"""The CLI: help and version, JSON Schema, and one-line errors with exit code 2."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest
import typer
from typer.testing import CliRunner

from hsrwalk import __version__
from hsrwalk.cli import app

from .conftest import ROBOT_YAML

runner = CliRunner()


def test_help_lists_commands_with_examples():
    """The main --help names every registered command, and every command's --help shows an example
    (``Example:`` or ``Examples:`` followed by an ``hsrwalk <command>`` line)."""
    commands = typer.main.get_command(app).commands
    assert len(commands) >= 10
    result = runner.invoke(app, ["--help"], env={"COLUMNS": "200"})
    assert result.exit_code == 0
    for name in commands:
        assert re.search(rf"^\W*{re.escape(name)}\s", result.output, re.MULTILINE), name
        sub = runner.invoke(app, [name, "--help"], env={"COLUMNS": "200"})
        assert sub.exit_code == 0, name
        assert re.search(rf"Examples?:.*?hsrwalk {re.escape(name)}\b", sub.output, re.DOTALL), name
    sub = runner.invoke(app, ["urdf", "--help"])
    assert "Example: hsrwalk urdf data/robots/hsrix.yaml" in sub.output


def _all_commands(group=None, path=()):
    """Every leaf command of the app, with its path of names."""
    group = group or typer.main.get_command(app)
    for name, cmd in group.commands.items():
        if hasattr(cmd, "commands"):
            yield from _all_commands(cmd, (*path, name))
        else:
            yield (*path, name), cmd


def test_help_keeps_every_unit_and_no_type_labels():
    """Every option's bracketed unit in the source ([cm], [s], [um], ...) is in its command's
    --help, whatever the width, and no flag is labelled ``<bool>``; examples are not broken
    across lines."""
    for path, cmd in _all_commands():
        out = runner.invoke(app, [*path, "--help"], env={"COLUMNS": "80"}).output
        flat = " ".join(out.split())
        assert "<bool>" not in out, path
        for param in cmd.params:
            for unit in re.findall(r"\[[^\]]+\]", getattr(param, "help", None) or ""):
                assert unit in flat, (path, param.name, unit)
    out = runner.invoke(app, ["simulate", "--help"], env={"COLUMNS": "80"}).output
    assert "Step length S [cm] (overrides the spec)." in " ".join(out.split())
    line = "hsrwalk simulate experiments/walk.yaml --condition cpg-feedback --step-length 5 --out runs/fb"
    assert line in out


def test_no_command_function_is_over_50_lines():
    """The CLI stays a thin layer: no function in hsrwalk/cli/ (decorators included) is longer
    than 50 lines."""
    import ast

    long = []
    for path in sorted((Path(__file__).parents[1] / "hsrwalk" / "cli").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef):
                start = node.decorator_list[0].lineno if node.decorator_list else node.lineno
                if node.end_lineno is not None and node.end_lineno - start + 1 > 50:
                    long.append(f"{path.name}:{node.name}")
    assert long == []


def test_robot_is_a_group_of_check_import_scale():
    """`hsrwalk robot` is a command group: check, import and scale, each --help with an
    ``hsrwalk robot <sub>`` example; the old form `hsrwalk robot ROBOT` is a usage error (exit 2)
    naming the file as an unknown command."""
    group = typer.main.get_command(app).commands["robot"]
    assert sorted(group.commands) == ["check", "import", "scale"]  # type: ignore[attr-defined]
    for name in group.commands:  # type: ignore[attr-defined]
        sub = runner.invoke(app, ["robot", name, "--help"], env={"COLUMNS": "200"})
        assert sub.exit_code == 0, name
        assert re.search(rf"Example:.*?hsrwalk robot {name}\b", sub.output, re.DOTALL), name
    old = runner.invoke(app, ["robot", str(ROBOT_YAML)])
    assert old.exit_code == 2 and "No such command" in old.output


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
        [sys.executable, "-m", "hsrwalk", "robot", "check", str(bad)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert proc.stderr == "error: robot.legs.thigh_length: must be > 0 m, got -0.1\n"
    assert proc.stdout == ""


def test_unknown_schema_family():
    """An unknown schema family is named, exit code 2."""
    result = runner.invoke(app, ["schema", "nope"])
    assert result.exit_code == 2
    assert (
        "error: schema: unknown spec family 'nope' (choose from robot, sim, walk, cpg, experiment, "
        "optimize, sweep, imported)" in result.output
    )


def _run(*args: str):
    return subprocess.run([sys.executable, "-m", "hsrwalk", *args], capture_output=True, text=True)


WALK = ROBOT_YAML.parents[2] / "experiments" / "walk.yaml"
TABLE3 = ROBOT_YAML.parents[1] / "cpg" / "paper-table3.yaml"


def test_simulate_writes_run_directory(tmp_path):
    """`simulate` writes metrics.json (with the issue's keys), trace.parquet, run.rrd, spec and provenance."""
    out = tmp_path / "run"
    result = runner.invoke(app, ["simulate", str(WALK), "--out", str(out), "--step-length", "3"])
    assert result.exit_code == 0, result.output
    m = json.loads((out / "metrics.json").read_text())
    for key in (
        "fell",
        "fall_time_s",
        "f_N",
        "zmp_var_x_cm2",
        "zmp_var_y_cm2",
        "n_steps",
        "singularity",
    ):
        assert key in m
    assert m["step_length_cm"] == 3.0 and m["n_steps"] == 7
    prov = json.loads((out / "provenance.json").read_text())
    assert prov["seed"] == 0 and "pybullet" in prov["packages"]
    assert "step_length: 0.03" in (out / "spec.resolved.yaml").read_text()
    assert (out / "trace.parquet").stat().st_size > 0 and (out / "run.rrd").stat().st_size > 0
    assert "f = sum |F_l + F_r - m g| [N]" in result.output


def _strict(text: str):
    """Parse JSON strictly: NaN and Infinity (not JSON, RFC 8259) raise."""

    def refuse(name: str):
        raise ValueError(f"not JSON: {name}")

    return json.loads(text, parse_constant=refuse)


def test_every_json_file_of_a_walk_is_strict(tmp_path):
    """A constant-height walk has no CPG lag (NaN in the metrics): every JSON file of its run
    directory parses with a strict parser, the lag written as null."""
    out = tmp_path / "run"
    args = ["simulate", str(WALK), "--out", str(out), "--condition", "constant", "--no-record"]
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    files = sorted(out.rglob("*.json"))
    assert len(files) >= 2
    parsed = {f.name: _strict(f.read_text()) for f in files}
    lags = [k for k in parsed["metrics.json"] if k.startswith("cpg_lag")]
    assert lags and all(parsed["metrics.json"][k] is None for k in lags)
    with pytest.raises(ValueError, match="not JSON: NaN"):
        _strict('{"a": NaN}')


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["--condition", "fly"],
            "error: condition: input should be 'constant', 'cpg', 'cpg-feedback', 'cpg-com' or"
            " 'cpg-foot', got 'fly'\n",
        ),
        (["--step-length", "-1"], "error: --step-length: must be >= 0 cm, got -1\n"),
        (
            ["--engine", "bullet"],
            "error: sim.engine: input should be 'pybullet' or 'mujoco', got 'bullet'\n",
        ),
        (
            ["--balance", "pid"],
            "error: balance.kind: input should be 'open-loop' or 'dcm', got 'pid'\n",
        ),
        (
            ["--step-length", "25"],
            "error: gait.command.step_length: the legs cannot reach a 25 cm step with the COM at 23.95 cm "
            "(left leg: target at the workspace boundary (knee-stretch singularity): hip-ankle distance "
            "0.220470 m >= limit 0.198000 m), got 0.25\n",
        ),
    ],
)
def test_simulate_bad_input(tmp_path, args, message):
    """Bad conditions and step lengths: one line, exit 2, no run directory left behind."""
    out = tmp_path / "run"
    proc = _run("simulate", str(WALK), "--out", str(out), *args)
    assert proc.returncode == 2
    assert proc.stderr == message
    assert not out.exists()


def test_simulate_bad_tss(tmp_path):
    """Tss <= 0 in the spec names the field."""
    spec = tmp_path / "walk.yaml"
    spec.write_text(
        WALK.read_text()
        .replace("../data/robots/hsrix.yaml", str(ROBOT_YAML))
        .replace("../data/cpg/paper-table3.yaml", str(TABLE3))
        .replace("single_support: 0.8", "single_support: 0")
    )
    proc = _run("simulate", str(spec), "--out", str(tmp_path / "r"))
    assert proc.returncode == 2
    assert proc.stderr == "error: gait.command.single_support: must be > 0 s, got 0\n"


def test_cpg_json_reproduces_paper():
    """`cpg --json` prints per oscillator the six quantities and c1..c12."""
    result = runner.invoke(app, ["cpg", str(TABLE3), "--json"])
    assert result.exit_code == 0
    doc = json.loads(result.output)
    for osc in ("o1", "o2"):
        assert abs(doc[osc]["positive_half_s"] - 0.8) < 0.02
        assert abs(doc[osc]["negative_half_s"] - 0.4) < 0.02
    assert sorted(doc["constraints"], key=lambda k: int(k[1:])) == [f"c{i}" for i in range(1, 13)]


def test_cpg_plot(tmp_path):
    """`cpg --plot` writes a PNG."""
    png = tmp_path / "fig9.png"
    result = runner.invoke(app, ["cpg", str(TABLE3), "--plot", str(png)])
    assert result.exit_code == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "c: 2.9\ntau: 0\ntau_prime: 0.2\na: 0.5\nk_com: 0\nk_foot: 0\n",
            "error: cpg.tau: must be > 0 s, got 0\n",
        ),
        (
            "c: 2.9\ntau: 0.3\ntau_prime: 0.2\na: -1\nk_com: 0\nk_foot: 0\n",
            "error: cpg.a: must be > 0, got -1\n",
        ),
        (
            "c: 2.9\ntau: 0.3\ntau_prime: 0.2\na: 0.5\nk_com: 0\n",
            "error: cpg.k_foot: required key is missing\n",
        ),
        (
            "c: many\ntau: 0.3\ntau_prime: 0.2\na: 0.5\nk_com: 0\nk_foot: 0\n",
            "error: cpg.c: must be a number, got 'many'\n",
        ),
        (
            "c: 2.9\ntau: 0.3\ntau_prime: 0.2\na: 0.5\nk_com: 0\nk_foot: 0\ncross: {ee: 0, ef: 0.5, fe: 0.5}\n",
            "error: cpg.cross.ff: required key is missing\n",
        ),
    ],
)
def test_cpg_bad_params(tmp_path, text, message):
    """Bad CPG parameters: the one-line error and exit code 2."""
    f = tmp_path / "p.yaml"
    f.write_text(text)
    proc = _run("cpg", str(f))
    assert proc.returncode == 2
    assert proc.stderr == message


def test_simulate_walks_an_imported_robot(tmp_path):
    """`simulate` on a walk spec whose robot is an imported robot's YAML (JVRC-1, by path, its
    description a package:// path) walks it: exit 0, both steps done without a fall, the resolved
    spec keeps ``kind: imported`` and reloads as the same walk."""
    from hsrwalk.spec.walk import load_walk

    spec = tmp_path / "walk.yaml"
    robot = Path(__file__).resolve().parents[1] / "data" / "robots" / "jvrc1.yaml"
    spec.write_text(
        f"robot: {robot}\n"
        "gait: {command: {step_length: 0.14, single_support: 1.5, double_support: 0.75},"
        " n_steps: 2, foot_height: 0.036, start_time: 1.9, stop_time: 1.9}\n"
        "sim: {engine: mujoco, contact: {pad: {youngs_modulus: 5.0e+6, viscosity: 2.4e+4}}}\n"
    )
    out = tmp_path / "run"
    result = runner.invoke(app, ["simulate", str(spec), "--out", str(out)])
    assert result.exit_code == 0, result.output
    m = json.loads((out / "metrics.json").read_text())
    assert (m["outcome"], m["fell"], m["n_steps"]) == ("completed", False, 2)
    resolved = load_walk(out / "spec.resolved.yaml")
    assert resolved == load_walk(spec)
    assert resolved.robot.kind == "imported"


def test_ctrl_c_while_the_results_print_still_says_how_to_resume(monkeypatch, tmp_path):
    """A Ctrl-C after the walks, while the tables print, exits 130 with the resume line, as one
    during the walks does (click alone would say "Aborted!" and exit 1)."""
    import hsrwalk.cli.experiment as cli_experiment
    import hsrwalk.experiment.run as run

    def interrupted(*args: object, **kwargs: object) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr(run, "run_experiment", lambda *a, **k: None)
    monkeypatch.setattr(cli_experiment, "_print_experiment", interrupted)
    res = CliRunner().invoke(app, ["run-experiment", "--out", str(tmp_path / "run")])
    assert res.exit_code == 130
    assert f"interrupted: resume with  hsrwalk run-experiment ... --out {tmp_path / 'run'}" in (
        res.output
    )
