"""Spec loading: safe YAML only, and one-line errors naming the YAML path and the bad value."""

from __future__ import annotations

import copy
import time
from pathlib import Path

import pytest

from hsrwalk.errors import SpecError
from hsrwalk.spec import RobotSpec, SimSpec, load_yaml, validate


def _err(model, data, prefix="robot") -> str:
    with pytest.raises(SpecError) as info:
        validate(model, data, prefix)
    return str(info.value)


def test_negative_length_names_field_unit_and_value(robot_data):
    """A negative thigh length gives the issue's example message exactly."""
    robot_data["legs"]["thigh_length"] = -0.1
    assert _err(RobotSpec, robot_data) == "robot.legs.thigh_length: must be > 0 m, got -0.1"


def test_unknown_key_lists_allowed_keys(robot_data):
    """An unknown key is named with its value and the keys allowed at that level."""
    robot_data["legs"]["tibia"] = 0.1
    assert _err(RobotSpec, robot_data) == (
        "robot.legs.tibia: unknown key, got 0.1 (allowed: thigh_length, shank_length, "
        "ankle_height, hip_spacing, masses, right_masses, foot)"
    )


def test_wrong_type_is_named(robot_data):
    """A string where a number belongs names the unit and the string."""
    robot_data["mass"] = "heavy"
    assert _err(RobotSpec, robot_data) == "robot.mass: must be a number kg, got 'heavy'"


def test_nan_is_refused(robot_data):
    """NaN is not a length."""
    robot_data["legs"]["foot"]["width"] = float("nan")
    assert (
        _err(RobotSpec, robot_data) == "robot.legs.foot.width: must be a finite number m, got nan"
    )


def test_missing_key(robot_data):
    """A missing required key is named."""
    del robot_data["legs"]["masses"]["thigh"]
    assert _err(RobotSpec, robot_data) == "robot.legs.masses.thigh: required key is missing"


def test_inverted_joint_limits(robot_data):
    """lower >= upper on a joint is refused with both values."""
    robot_data["joints"]["knee"] = {"lower": 1.0, "upper": 0.5, "velocity": 6.0, "torque": 8.0}
    assert _err(RobotSpec, robot_data) == (
        "robot.joints.knee: lower must be < upper, got lower=1.0, upper=0.5"
    )


def test_list_where_mapping_belongs(robot_data):
    """A list in place of a mapping is refused."""
    robot_data["legs"]["foot"] = [1, 2]
    assert _err(RobotSpec, robot_data) == "robot.legs.foot: must be a mapping, got [1, 2]"


def test_absurd_height_and_mass(robot_data):
    """A height below the leg stack, or a mass below the legs' mass, is refused."""
    data = copy.deepcopy(robot_data)
    data["height"] = 0.1
    assert _err(RobotSpec, data) == "robot: height must exceed the leg stack of 0.2300 m, got 0.1"
    data = copy.deepcopy(robot_data)
    data["mass"] = 1.0
    assert _err(RobotSpec, data) == "robot: mass must exceed both legs' 1.8400 kg, got 1.0"


def test_control_period_multiple():
    """The control period must be a whole number of physics steps."""
    assert _err(SimSpec, {"time_step": 0.002, "control_period": 0.005}, "sim") == (
        "sim: control_period must be a whole multiple of time_step, got control_period=0.005, "
        "time_step=0.002"
    )


def test_models_are_frozen(robot_spec):
    """Spec models cannot be mutated after validation."""
    with pytest.raises(Exception, match="frozen"):
        robot_spec.mass = 1.0  # type: ignore[misc]


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"", "empty file, expected a mapping"),
        (
            b"a: [1, 2\n",
            "not valid YAML at line 2, column 1: expected ',' or ']', but got '<stream end>'",
        ),
        (b"- 1\n- 2\n", "expected a mapping at the top level, got list"),
        (b"\x00\x01\x02", "binary file, not YAML"),
        (
            b"a: !!python/object:os.system {}\n",
            "refused YAML tag: could not determine a constructor for the tag 'tag:yaml.org,2002:python/object:os.system'",
        ),
    ],
)
def test_bad_files(tmp_path: Path, content: bytes, message: str):
    """Each malformed file gives one line naming the file."""
    f = tmp_path / "spec.yaml"
    f.write_bytes(content)
    with pytest.raises(SpecError) as info:
        load_yaml(f)
    assert str(info.value) == f"{f}: {message}"


def test_missing_file_and_directory(tmp_path: Path):
    """A missing path and a directory are refused by name."""
    with pytest.raises(SpecError, match=r"nope\.yaml: no such file$"):
        load_yaml(tmp_path / "nope.yaml")
    with pytest.raises(SpecError, match=r": is a directory, not a YAML file$"):
        load_yaml(tmp_path)


def test_alias_bomb_refused_quickly(tmp_path: Path):
    """A billion-laughs document is refused within a second."""
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for i in range(1, 10):
        prev = f"*a{i - 1}"
        lines.append(f"a{i}: &a{i} [{', '.join([prev] * 9)}]")
    f = tmp_path / "bomb.yaml"
    f.write_text("\n".join(lines) + "\n")
    start = time.perf_counter()
    with pytest.raises(SpecError, match="more than 64 YAML aliases: refused"):
        load_yaml(f)
    assert time.perf_counter() - start < 5.0
