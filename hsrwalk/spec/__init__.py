"""Specs: frozen pydantic models loaded from YAML, with one-line errors naming the field and value.

A spec file may name its robot by path (relative to the spec file) instead of inlining it; the resolved
spec written into a run directory always inlines it, so that it is self-contained.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hsrwalk.spec.base import SpecModel, field, load_yaml, to_yaml, validate
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.sim import SimSpec

__all__ = [
    "RobotSpec",
    "SimSpec",
    "SpecModel",
    "field",
    "load_robot",
    "load_yaml",
    "resolve_includes",
    "to_yaml",
    "validate",
]


def load_robot(path: str | Path) -> RobotSpec:
    """Load and validate a robot spec file (e.g. ``data/robots/hsrix.yaml``)."""
    return validate(RobotSpec, load_yaml(path), prefix="robot")


def resolve_includes(data: dict[str, Any], base: Path, keys: tuple[str, ...]) -> dict[str, Any]:
    """Replace each ``key: path.yaml`` of ``data`` by the mapping in that file.

    Args:
        data: A spec mapping.
        base: Directory that relative paths are taken from (the spec file's).
        keys: The keys that may hold a path.
    """
    from hsrwalk.errors import SpecError

    out = dict(data)
    for key in keys:
        value = out.get(key)
        if isinstance(value, str):
            target = (base / value).resolve()
            try:
                out[key] = load_yaml(target)
            except SpecError as exc:
                raise SpecError(f"{key}: {exc}") from None
    return out
