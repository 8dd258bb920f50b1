"""JSON Schemas: the shipped copies are current, every shipped YAML names its own, and the schemas
accept the shipped files and refuse a wrong one."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from hsrwalk.cli import app
from hsrwalk.errors import ArgumentError
from hsrwalk.spec import load_robot, load_yaml, validate
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.experiment import load_experiment
from hsrwalk.spec.imported import load_any_robot
from hsrwalk.spec.optimize import load_optimize
from hsrwalk.spec.schema import FAMILIES, SCHEMA_DIR, schema, schema_comment, schema_text
from hsrwalk.spec.sweep import load_sweep
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

#: The shipped specs (a shipped run directory's spec.resolved.yaml is a record of a run, not a spec
#: to edit: it carries no schema line).
SHIPPED = sorted(
    [*(ROOT / "experiments").glob("*.yaml"), *(ROOT / "data").rglob("*.yaml")],
    key=str,
)
SHIPPED = [p for p in SHIPPED if "runs" not in p.relative_to(ROOT).parts]
LOADERS = {
    "robot": load_robot,
    "imported": load_any_robot,
    "cpg": lambda p: validate(CpgParams, load_yaml(p), prefix="cpg"),
    "walk": load_walk,
    "experiment": load_experiment,
    "optimize": load_optimize,
    "sweep": load_sweep,
}
FIRST = re.compile(r"# yaml-language-server: \$schema=(\S+)\n")


def _kind(path: Path) -> str:
    """The spec family a shipped YAML names on its first line (which must point at docs/schemas)."""
    m = FIRST.match(path.read_text())
    assert m, f"{path}: first line names no schema"
    target = (path.parent / m.group(1)).resolve()
    assert target.parent == SCHEMA_DIR.resolve(), target
    return target.stem


def test_shipped_schemas_are_current():
    """docs/schemas holds exactly one file per spec family, each what the models give today
    (regenerate with `hsrwalk schema --all --out docs/schemas`)."""
    assert sorted(p.name for p in SCHEMA_DIR.iterdir()) == sorted(f"{k}.json" for k in FAMILIES)
    for kind in FAMILIES:
        assert (SCHEMA_DIR / f"{kind}.json").read_text() == schema_text(kind), kind


def test_schema_all_writes_the_shipped_files(tmp_path):
    """`hsrwalk schema --all --out DIR` writes the shipped files, byte for byte."""
    result = CliRunner().invoke(app, ["schema", "--all", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    for kind in FAMILIES:
        assert (tmp_path / f"{kind}.json").read_bytes() == (
            SCHEMA_DIR / f"{kind}.json"
        ).read_bytes()


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT)))
def test_shipped_yaml_names_its_schema_and_loads(path):
    """Every shipped YAML starts with the schema line of the family it loads as (its other
    comments follow), and loads with that family's loader."""
    kind = _kind(path)
    assert kind in LOADERS
    assert path.read_text().startswith(schema_comment(kind, path))
    LOADERS[kind](path)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT)))
def test_schema_validates_shipped_yaml(path):
    """The JSON Schema accepts each shipped YAML as written (paths to included files too), and
    refuses it with an unknown key added (the models forbid extra keys)."""
    jsonschema = pytest.importorskip("jsonschema")
    kind = _kind(path)
    validator = jsonschema.Draft202012Validator(schema(kind))
    data = load_yaml(path)
    validator.validate(data)
    assert not validator.is_valid({**data, "no_such_key": 1})


def test_schema_refuses_a_wrong_value():
    """A robot whose mass is a string, or negative, is refused by the schema as by the model."""
    jsonschema = pytest.importorskip("jsonschema")
    validator = jsonschema.Draft202012Validator(schema("robot"))
    data = load_yaml(ROOT / "data" / "robots" / "hsrix.yaml")
    assert not validator.is_valid({**data, "mass": "heavy"})
    assert not validator.is_valid({**data, "mass": -1.0})


def test_unknown_family_is_an_argument_error():
    """An unknown family names the known ones."""
    with pytest.raises(
        ArgumentError, match=r"^schema: unknown spec family 'nope' \(choose from robot, "
    ):
        schema("nope")


def test_schema_help_names_every_family():
    """`hsrwalk schema --help` names every spec family the library knows."""
    result = CliRunner().invoke(app, ["schema", "--help"], env={"COLUMNS": "200"})
    for kind in FAMILIES:
        assert kind in result.output
