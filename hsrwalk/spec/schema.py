"""JSON Schemas of the spec families a user edits, for editors to complete and check YAML.

The shipped copies live in ``docs/schemas/<kind>.json``; every shipped YAML names its schema on
its first line (``# yaml-language-server: $schema=...``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from pydantic import BaseModel

from hsrwalk.errors import ArgumentError
from hsrwalk.io import atomic_write_text
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.experiment import ExperimentSpec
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
}


def schema(kind: str) -> dict[str, Any]:
    """The JSON Schema of spec family ``kind`` (one of :data:`FAMILIES`).

    Raises:
        ArgumentError: ``kind`` is no spec family.
    """
    if kind not in FAMILIES:
        raise ArgumentError(
            f"schema: unknown spec family {kind!r} (choose from {', '.join(FAMILIES)})"
        )
    return FAMILIES[kind].model_json_schema()


def schema_text(kind: str) -> str:
    """:func:`schema` as the text of a shipped ``<kind>.json`` (2-space indent, final newline)."""
    return json.dumps(schema(kind), indent=2) + "\n"


def write_schemas(out: Path) -> list[Path]:
    """Write every family's schema to ``out/<kind>.json`` (atomically); returns the paths."""
    out.mkdir(parents=True, exist_ok=True)
    return [atomic_write_text(out / f"{kind}.json", schema_text(kind)) for kind in FAMILIES]
