"""JSON Schemas of the spec families a user edits, for editors to complete and check YAML.

The shipped copies live in ``docs/schemas/<kind>.json``; every shipped YAML names its schema on
its first line (``# yaml-language-server: $schema=...``).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from hsrwalk.errors import ArgumentError
from hsrwalk.io import atomic_write_text
from hsrwalk.spec.base import INCLUDES
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.experiment import ExperimentSpec
from hsrwalk.spec.imported import ImportedRobotSpec
from hsrwalk.spec.optimize import OptimizeSpec
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.sim import SimSpec
from hsrwalk.spec.sweep import SweepSpec
from hsrwalk.spec.walk import WalkSpec

#: Spec family -> its top-level model.
FAMILIES: dict[str, type[BaseModel]] = {
    "robot": RobotSpec,
    "sim": SimSpec,
    "walk": WalkSpec,
    "cpg": CpgParams,
    "experiment": ExperimentSpec,
    "optimize": OptimizeSpec,
    "sweep": SweepSpec,
    "imported": ImportedRobotSpec,
}
#: Per family, the top-level keys that may be a path to another YAML file instead (see
#: :func:`~hsrwalk.spec.base.load_spec` and :func:`~hsrwalk.spec.sweep.load_sweep`).
PATH_KEYS = {
    "walk": INCLUDES,
    "experiment": INCLUDES,
    "optimize": INCLUDES,
    "sweep": ("experiment",),
}


#: The shipped schemas, in the source tree (an installed wheel has none).
SCHEMA_DIR = Path(__file__).resolve().parents[2] / "docs" / "schemas"


def schema(kind: str) -> dict[str, Any]:
    """The JSON Schema of spec family ``kind`` (one of :data:`FAMILIES`).

    Raises:
        ArgumentError: ``kind`` is no spec family.
    """
    if kind not in FAMILIES:
        raise ArgumentError(
            f"schema: unknown spec family {kind!r} (choose from {', '.join(FAMILIES)})"
        )
    doc = FAMILIES[kind].model_json_schema()
    props = doc["properties"]
    for key in PATH_KEYS.get(kind, ()):
        if key in props:
            props[key] = _or_path(props[key])
    return doc


def _or_path(prop: dict[str, Any]) -> dict[str, Any]:
    """A property's schema that also admits a path (a string) to a YAML file holding the value."""
    prop = dict(prop)
    outer: dict[str, Any] = {
        k: prop.pop(k) for k in ("description", "default", "title") if k in prop
    }
    alternatives = prop.pop("anyOf", None) or [prop]
    path = {"type": "string", "description": "Path to a YAML file, relative to this file"}
    return {"anyOf": [*alternatives, path], **outer}


def schema_text(kind: str) -> str:
    """:func:`schema` as the text of a shipped ``<kind>.json`` (2-space indent, final newline)."""
    return json.dumps(schema(kind), indent=2) + "\n"


def write_schemas(out: Path) -> list[Path]:
    """Write every family's schema to ``out/<kind>.json`` (atomically); returns the paths."""
    out.mkdir(parents=True, exist_ok=True)
    return [atomic_write_text(out / f"{kind}.json", schema_text(kind)) for kind in FAMILIES]


def schema_comment(kind: str, yaml_path: Path) -> str:
    """The first line of a YAML file at ``yaml_path`` that names ``kind``'s shipped schema (by a
    path relative to the file), as every shipped YAML starts; empty without the source tree's
    ``docs/schemas``."""
    target = SCHEMA_DIR / f"{kind}.json"
    if not target.exists():
        return ""
    rel = Path(os.path.relpath(target, Path(yaml_path).resolve().parent)).as_posix()
    return f"# yaml-language-server: $schema={rel}\n"
