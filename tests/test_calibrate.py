"""Leg calibration as a library call: what it writes, around the search (stubbed here: the search
itself walks robots and is exercised by the shipped calibrated robot's tests)."""

from __future__ import annotations

import json

from typer.testing import CliRunner

import hsrwalk.experiment.calibrate as calibrate
from hsrwalk.cli import app
from hsrwalk.experiment.calibrate import Calibration, run_leg_calibration, scaled_robot
from hsrwalk.spec import load_robot
from hsrwalk.spec.experiment import load_experiment

from .conftest import ROOT


def test_run_leg_calibration_writes_robot_and_record(tmp_path, monkeypatch):
    """The calibrated robot YAML (schema line, header, the scaled robot) and calibration.json are
    written from the search's result; the run directory is claimed for the spec."""
    spec = load_experiment(ROOT / "experiments" / "paper-uncalibrated.yaml", {"backend": "serial"})
    found = Calibration(0.95, scaled_robot(spec.robot, 0.95), 0.0551, [(0.9, 0.05), (1.1, 0.06)])
    asked = []

    def search(spec_, runner, target, **kwargs):
        asked.append(target)
        return found

    monkeypatch.setattr(calibrate, "calibrate_legs", search)
    out, run = tmp_path / "robot.yaml", tmp_path / "run"
    result = run_leg_calibration(spec, out, run, 5.5, "experiments/x.yaml")
    assert result is found and asked == [5.5 / 100]
    lines = out.read_text().splitlines()
    assert lines[0].startswith("# yaml-language-server: $schema=")
    assert (out.parent / lines[0].split("=", 1)[1]).resolve().name == "robot.json"
    assert lines[1] == (
        "# Calibrated by `hsrwalk calibrate --target-cm 5.5`: thigh and shank of the robot in"
    )
    assert lines[2].startswith("# experiments/x.yaml scaled by 0.950000,")
    assert load_robot(out) == found.robot
    record = json.loads((run / "calibration.json").read_text())
    assert record["scale"] == 0.95 and record["target_cm"] == 5.5
    assert record["max_step_cm"] == 100 * 0.0551
    assert record["thigh_length_m"] == found.robot.legs.thigh_length
    assert record["trials"] == [
        {"scale": 0.9, "max_step_cm": 5.0},
        {"scale": 1.1, "max_step_cm": 6.0},
    ]
    assert (run / "spec.resolved.yaml").exists()


def test_calibrate_refuses_a_non_positive_target(tmp_path):
    """--target-cm 0 is refused by name before any walk, exit code 2."""
    r = CliRunner().invoke(
        app, ["calibrate", "--target-cm", "0", "--out", str(tmp_path / "r.yaml")]
    )
    assert r.exit_code == 2
    assert "--target-cm: must be > 0 cm, got 0" in r.output
    assert not (tmp_path / "r.yaml").exists()
