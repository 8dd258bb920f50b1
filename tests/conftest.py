from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import settings

from hsrwalk.spec import RobotSpec, load_robot, load_yaml

ROOT = Path(__file__).resolve().parents[1]
ROBOT_YAML = ROOT / "data" / "robots" / "hsrix.yaml"

settings.register_profile("ci", deadline=None, max_examples=60)
settings.load_profile("ci")


@pytest.fixture(scope="session")
def robot_spec() -> RobotSpec:
    return load_robot(ROBOT_YAML)


@pytest.fixture()
def robot_data() -> dict:
    return load_yaml(ROBOT_YAML)


@pytest.fixture(scope="session")
def mujoco_model_run(tmp_path_factory):
    """A reduced paper-model experiment in MuJoCo (2 steps, coarse search grid, 4 model
    replicates), serial: its run directory and results table."""
    from hsrwalk.experiment.run import run_experiment
    from hsrwalk.optim.evaluators import SerialEvaluator
    from hsrwalk.spec.experiment import load_experiment

    spec = load_experiment(
        ROOT / "experiments" / "paper-model-table3.yaml",
        {"gait.n_steps": 2, "max_step.low": 0.02, "max_step.high": 0.14,
         "max_step.resolution": 0.04, "record": False, "replicates.n": 4,
         "sim.engine": "mujoco"},
    )  # fmt: skip
    out = tmp_path_factory.mktemp("model-mujoco")
    return spec, out, run_experiment(spec, out, evaluator=SerialEvaluator())
