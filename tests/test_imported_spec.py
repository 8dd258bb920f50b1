"""The imported robot spec (``kind: imported``): discriminated against the parametric one, exact
one-line errors naming the field and the value."""

from __future__ import annotations

import copy

import pytest
import yaml

from hsrwalk.errors import SpecError
from hsrwalk.spec import RobotSpec, load_robot, validate
from hsrwalk.spec.imported import ImportedRobotSpec, load_any_robot

SHIPPED = "data/robots/hsrix.yaml"
BASE = {
    "kind": "imported",
    "description": "robot.urdf",
    "base_link": "torso",
    "legs": {
        "left": {"sole": {"frame": "l_sole", "length": 0.1, "width": 0.06}},
        "right": {"sole": {"parent": "r_foot", "xyz": [0, 0, -0.03], "length": 0.1, "width": 0.06}},
    },
}


def _err(data) -> str:
    with pytest.raises(SpecError) as info:
        validate(ImportedRobotSpec, data, "robot")
    return str(info.value)


def _with(path: list[str], value) -> dict:
    data = copy.deepcopy(BASE)
    node = data
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value
    return data


def test_parametric_yaml_loads_unchanged_and_dumps_without_kind():
    """A shipped parametric YAML (no ``kind``) loads as the parametric spec through either loader,
    the same model; its dump has no ``kind`` (resolved specs and their hashes unchanged)."""
    spec = load_robot(SHIPPED)
    assert spec.kind == "parametric"
    assert load_any_robot(SHIPPED) == spec
    assert "kind" not in spec.model_dump()


def test_imported_spec_loads_with_paths_relative_to_the_file(tmp_path):
    """``kind: imported`` gives the imported spec, its description, package dirs and SRDF made
    absolute against the YAML's directory."""
    data = _with(["package_dirs"], ["pkgs"])
    data["posture"] = {"srdf": "srdf/r.srdf", "state": "half_sitting"}
    (tmp_path / "r.yaml").write_text(yaml.safe_dump(data))
    spec = load_any_robot(tmp_path / "r.yaml")
    assert isinstance(spec, ImportedRobotSpec)
    assert spec.description == str(tmp_path / "robot.urdf")
    assert spec.package_dirs == (str(tmp_path / "pkgs"),)
    assert spec.posture.srdf == str(tmp_path / "srdf" / "r.srdf")


def test_unknown_kind_is_named(tmp_path):
    """A kind that is neither is named with its value."""
    (tmp_path / "r.yaml").write_text(yaml.safe_dump(_with(["kind"], "scanned")))
    with pytest.raises(SpecError) as info:
        load_any_robot(tmp_path / "r.yaml")
    assert str(info.value) == "robot.kind: must be parametric or imported, got 'scanned'"


def test_parametric_kind_refused_on_an_imported_mapping():
    """The parametric model refuses ``kind: imported`` (it does not silently ignore it)."""
    with pytest.raises(SpecError) as info:
        validate(RobotSpec, {"kind": "imported"}, "robot")
    assert str(info.value).startswith("robot.kind: input should be 'parametric', got 'imported'")


def test_five_joints_named():
    """A leg of five joints: the field, the count and the joints."""
    data = _with(["legs", "left", "joints"], ["a", "b", "c", "d", "e"])
    assert _err(data) == (
        "robot.legs.left.joints: 5 joints, a 6-DoF leg needs 6, got [a, b, c, d, e]"
    )


def test_joint_named_twice():
    """A joint twice in one leg is named."""
    data = _with(["legs", "right", "joints"], ["a", "b", "c", "b", "e", "f"])
    assert _err(data) == "robot.legs.right.joints: joint b named twice, got [a, b, c, b, e, f]"


def test_joint_in_both_legs():
    """A joint in both legs is named."""
    data = _with(["legs", "left", "joints"], ["a", "b", "c", "d", "e", "f"])
    data["legs"]["right"]["joints"] = ["g", "h", "c", "i", "j", "k"]
    assert _err(data) == "robot.legs: joint c is in both legs, got legs.left, legs.right"


def test_sole_needs_frame_or_parent():
    """A sole with both a frame and a parent (or neither) is refused, naming both."""
    data = _with(["legs", "left", "sole", "parent"], "l_foot")
    assert _err(data) == (
        "robot.legs.left.sole: give either frame or parent, got frame=l_sole, parent=l_foot"
    )


def test_sole_size_has_its_unit():
    """A negative sole width names the unit."""
    data = _with(["legs", "left", "sole", "width"], -0.06)
    assert _err(data) == "robot.legs.left.sole.width: must be > 0 m, got -0.06"


def test_srdf_without_state():
    """An SRDF file without a state name is refused."""
    data = _with(["posture"], {"srdf": "r.srdf"})
    assert _err(data) == ("robot.posture: srdf and state go together, got srdf=r.srdf, state=None")


def test_every_field_has_a_description():
    """Every field of the imported spec is described (units in the text where it has one)."""
    from hsrwalk.spec.imported import ImportedLeg, ImportedLegs, PostureSpec, SoleSpec

    for model in (ImportedRobotSpec, ImportedLegs, ImportedLeg, PostureSpec, SoleSpec):
        for name, info in model.model_fields.items():
            assert info.description, (model.__name__, name)
    assert SoleSpec.model_fields["length"].description.endswith("[m].")


def test_srdf_and_keyframe_exclusive():
    """An SRDF state and a keyframe at once is refused, naming both."""
    data = _with(["posture"], {"srdf": "r.srdf", "state": "s", "keyframe": "k"})
    assert (
        _err(data) == "robot.posture: give an SRDF state or a keyframe, got srdf=r.srdf, keyframe=k"
    )


def test_walk_spec_robot_path_resolves_imported_paths_against_the_robot_yaml(tmp_path):
    """A walk spec naming an imported robot's YAML by path (relative to the walk) gets the robot's
    description, package dirs and SRDF made absolute against the robot's YAML, not the walk's; an
    imported robot inlined in the walk resolves against the walk's file."""
    from hsrwalk.spec.walk import load_walk

    sub = tmp_path / "robots"
    sub.mkdir()
    data = copy.deepcopy(BASE) | {"package_dirs": ["pkgs"]}
    data["posture"] = {"srdf": "r.srdf", "state": "half_sitting"}
    (sub / "r.yaml").write_text(yaml.safe_dump(data))
    (tmp_path / "walk.yaml").write_text("robot: robots/r.yaml\n")
    robot = load_walk(tmp_path / "walk.yaml").robot
    assert isinstance(robot, ImportedRobotSpec)
    assert robot.description == str((sub / "robot.urdf").resolve())
    assert robot.package_dirs == (str((sub / "pkgs").resolve()),)
    assert robot.posture.srdf == str((sub / "r.srdf").resolve())
    (tmp_path / "inline.yaml").write_text(yaml.safe_dump({"robot": BASE}))
    inline = load_walk(tmp_path / "inline.yaml").robot
    assert inline.description == str((tmp_path / "robot.urdf").resolve())


def test_walk_spec_parametric_robot_keeps_its_key():
    """A parametric robot in a walk spec is a RobotSpec, dumped without ``kind``: the walk's cache
    key is the one before walk specs took either kind (8390f4ff0fc020f89077, at 83a7231)."""
    from hsrwalk.experiment.cache import walk_key
    from hsrwalk.spec.walk import load_walk

    spec = load_walk("experiments/walk.yaml")
    assert isinstance(spec.robot, RobotSpec)
    assert "kind" not in spec.model_dump()["robot"]
    assert walk_key(spec, "walk") == "8390f4ff0fc020f89077"


def test_model_replicates_of_an_imported_robot_accepted():
    """An imported robot's experiment takes ``replicates.kind: model`` (its plant drawn: see
    tests/test_model_factors.py)."""
    from hsrwalk.spec.experiment import load_experiment

    spec = load_experiment("experiments/jvrc1.yaml", {"replicates": {"kind": "model", "n": 2}})
    assert spec.replicates.kind == "model"


def test_torso_com_perturbation_of_an_imported_robot_refused():
    """An imported robot's torso COM is its file's: a perturbation setting ``torso_com_y`` is
    refused in one line naming the perturbation's field and value."""
    from hsrwalk.spec.experiment import load_experiment

    pert = [{"name": "nominal"}, {"name": "heavy-left", "torso_com_y": 0.002}]
    with pytest.raises(SpecError) as info:
        load_experiment("experiments/talos.yaml", {"perturbations": pert})
    assert str(info.value) == (
        "perturbations.1.torso_com_y: an imported robot's torso COM is its file's (leave it out), "
        "got 0.002"
    )


def test_imported_robot_slope_checked_before_the_experiment(tmp_path):
    """A slope an imported robot cannot stand on is refused before the experiment runs, as a
    parametric robot's is by its spec: JVRC-1's half sole (0.125 m) over its Zc (0.8585 m) allows
    atan(0.1456) = 8.3 deg, so 20 deg is refused in one line naming the field; nothing is written."""
    from hsrwalk.experiment.run import run_experiment
    from hsrwalk.spec.experiment import load_experiment

    terrain = {"kind": "slope", "angle_deg": 20.0, "axis": "sagittal"}
    spec = load_experiment("experiments/jvrc1.yaml", {"disturbances.terrain": terrain})
    with pytest.raises(SpecError) as info:
        run_experiment(spec, tmp_path / "run")
    assert str(info.value) == (
        "disturbances.terrain.angle_deg: the robot cannot stand on a sagittal slope steeper than "
        "8.3 deg, got 20.0"
    )
    assert not (tmp_path / "run").exists()
