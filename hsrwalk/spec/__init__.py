"""Specs: frozen pydantic models loaded from YAML, with one-line errors naming the field and value.

A spec file may name its robot by path (relative to the spec file) instead of inlining it; the resolved
spec written into a run directory always inlines it, so that it is self-contained.
"""

from __future__ import annotations

from pathlib import Path

from hsrwalk.spec.base import SpecModel, field, load_spec, load_yaml, set_path, to_yaml, validate
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.sim import SimSpec

__all__ = [
    "RobotSpec",
    "SimSpec",
    "SpecModel",
    "field",
    "load_robot",
    "load_spec",
    "load_yaml",
    "set_path",
    "to_yaml",
    "validate",
]


def load_robot(path: str | Path) -> RobotSpec:
    """Load and validate a robot spec file (e.g. ``data/robots/hsrix.yaml``)."""
    return validate(RobotSpec, load_yaml(path), prefix="robot")
