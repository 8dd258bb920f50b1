"""``hsrwalk robot scale``: a robot's starting walk, experiment and optimisation specs, the paper's
shipped ones scaled by Froude similarity (:mod:`hsrwalk.robot.scaling.similarity`).

:func:`scaled_specs` loads each shipped spec (``experiments/walk.yaml``, ``paper.yaml``,
``optimize.yaml``, ``optimize-quick.yaml``), takes lambda and mu against that spec's own robot (HSR-IX), scales every
dimensional value, applies the ``--set`` overrides and validates the result against the target
robot (an imported robot through its parametric equivalent,
:func:`~hsrwalk.robot.importing.equivalent.engine_inputs`). :func:`write_scaled` writes the four files
atomically, each with a header stating lambda, mu and the rule; nothing is written on an error.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from hsrwalk.errors import ArgumentError
from hsrwalk.io import atomic_write_text
from hsrwalk.robot.scaling.similarity import Similarity, apply_overrides, scale_mapping, similarity
from hsrwalk.spec.robot import RobotSpec

#: The source tree (the shipped experiments/ live here).
ROOT = Path(__file__).resolve().parents[2]
#: Spec name -> the shipped spec it is scaled from.
SOURCES: dict[str, Path] = {
    "walk": ROOT / "experiments" / "walk.yaml",
    "experiment": ROOT / "experiments" / "paper.yaml",
    "optimize": ROOT / "experiments" / "optimize.yaml",
    "optimize-quick": ROOT / "experiments" / "optimize-quick.yaml",
}


@dataclass(frozen=True)
class Scaled:
    """One scaled spec.

    Attributes:
        name: walk, experiment or optimize.
        source: The shipped spec it is scaled from.
        similarity: lambda and mu against the source's robot.
        data: The spec mapping, without ``robot``.
    """

    name: str
    source: Path
    similarity: Similarity
    data: dict[str, Any]


def target_robot(robot_file: Path) -> RobotSpec:
    """The robot of ``robot_file`` as a parametric spec (an imported one: its equivalent)."""
    from hsrwalk.robot.inputs import robot_spec
    from hsrwalk.spec.imported import load_any_robot

    return robot_spec(load_any_robot(robot_file))


def scaled_specs(
    robot: RobotSpec,
    overrides: tuple[str, ...] = (),
    sources: dict[str, Path] | None = None,
) -> list[Scaled]:
    """The shipped specs scaled to ``robot``, overridden by ``overrides`` (``KEY=VALUE``) and
    validated with it.

    Raises:
        SpecError: A scaled or overridden value is invalid (naming the spec and field).
        ArgumentError: An override is not ``KEY=VALUE``.
    """
    from hsrwalk.spec.base import validate

    found = []
    for name, source in (sources or SOURCES).items():
        spec = _loader(name)(source)
        ref = spec.robot
        s = similarity(robot.nominal.com_height, robot.mass, ref.nominal.com_height, ref.mass)
        data = scale_mapping(spec.model_dump(mode="json", exclude={"robot"}), s)
        found.append(Scaled(name, source, s, data))
    data = apply_overrides({f.name: f.data for f in found}, overrides)
    out = [Scaled(f.name, f.source, f.similarity, data[f.name]) for f in found]
    for f in out:
        validate(model_of(f.name), {**f.data, "robot": robot.model_dump(mode="json")}, f.name)
    return out


def load_scaled(
    name: str, source: Path, robot_file: Path, overrides: dict[str, Any] | None = None
) -> Any:
    """The spec file ``source`` (a ``walk``, ``experiment`` or ``optimize`` spec, by ``name``)
    scaled to the robot of ``robot_file`` by the rule, that robot in it (either kind) and the
    dotted ``overrides`` set after scaling: ``hsrwalk optimize --quick --robot ROBOT``.

    Raises:
        SpecError: The robot, a scaled or an overridden value is invalid.
        RobotImportError: An imported robot's file cannot be read or stood.
    """
    from hsrwalk.robot.inputs import robot_spec
    from hsrwalk.spec.base import set_path, validate
    from hsrwalk.spec.imported import load_any_robot

    robot = load_any_robot(robot_file)
    [scaled] = scaled_specs(robot_spec(robot), sources={name: source})
    data = {**scaled.data, "robot": robot.model_dump(mode="json")}
    for key, value in (overrides or {}).items():
        set_path(data, key.split("."), value)
    return validate(model_of(name), data)


def model_of(name: str) -> Any:
    """The spec model of a scaled spec's name."""
    from hsrwalk.spec.experiment import ExperimentSpec
    from hsrwalk.spec.optimize import OptimizeSpec
    from hsrwalk.spec.walk import WalkSpec

    models = {"walk": WalkSpec, "experiment": ExperimentSpec, "optimize": OptimizeSpec}
    return models[name.split("-")[0]]


def _loader(name: str) -> Any:
    from hsrwalk.spec.experiment import load_experiment
    from hsrwalk.spec.optimize import load_optimize
    from hsrwalk.spec.walk import load_walk

    loaders = {"walk": load_walk, "experiment": load_experiment, "optimize": load_optimize}
    return loaders[name.split("-")[0]]


def write_scaled(
    robot_file: Path,
    out: Path,
    overrides: tuple[str, ...] = (),
    sources: dict[str, Path] | None = None,
) -> list[Path]:
    """Write ``walk.yaml``, ``experiment.yaml``, ``optimize.yaml`` and ``optimize-quick.yaml`` for
    ``robot_file`` into the directory ``out`` (created; its parent must exist). Nothing is written
    on an error.

    Returns:
        The written files.

    Raises:
        ArgumentError: ``out``'s parent directory does not exist, or ``out`` is a file.
        SpecError, RobotImportError: The robot or a scaled spec is invalid.
    """
    out = Path(out)
    if not out.parent.is_dir():
        raise ArgumentError(f"--out: no directory {out.parent} for {out.name}")
    if out.exists() and not out.is_dir():
        raise ArgumentError(f"--out: {out} is a file, not a directory")
    specs = scaled_specs(target_robot(Path(robot_file)), overrides, sources)
    out.mkdir(exist_ok=True)
    rel = os.path.relpath(Path(robot_file).resolve(), out.resolve())
    return [
        atomic_write_text(out / f"{f.name}.yaml", render(f, rel, Path(robot_file).name, overrides))
        for f in specs
    ]


def render(f: Scaled, robot: str, robot_name: str, overrides: tuple[str, ...]) -> str:
    """A scaled spec's YAML: the header (lambda, mu, the rule), ``robot:``, then the values."""
    s = f.similarity
    head = [
        f"# {f.name} spec for {robot_name}, scaled from {f.source.relative_to(ROOT)} by Froude "
        "similarity (hsrwalk robot scale; rule: hsrwalk.robot.scaling.similarity, README 'Your own robot').",
        f"# lambda = {s.length:.6g} (nominal COM height ratio), mu = {s.mass:.6g} (mass ratio):",
        f"# lengths x lambda, times x sqrt(lambda) = {s.time:.6g}, forces x mu, gains [1/N] x "
        "1/mu, pad E x mu/lambda, pad viscosity x mu/sqrt(lambda). A starting point: edit freely.",
    ]
    if overrides:
        head.append(f"# Overridden after scaling: {', '.join(overrides)}")
    body = yaml.safe_dump({"robot": robot, **f.data}, sort_keys=False, width=100)
    return "\n".join(head) + "\n" + body
