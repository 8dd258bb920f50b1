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
