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

import copy
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml

from hsrwalk.errors import ArgumentError
from hsrwalk.io import atomic_write_text
from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.scaling.reach import REACH_MARGIN, gait_fraction
from hsrwalk.robot.scaling.similarity import Similarity, apply_overrides, scale_mapping, similarity
from hsrwalk.spec.robot import RobotSpec

#: The source tree (the shipped experiments/ live here).
ROOT = Path(__file__).resolve().parents[3]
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
        reach: The fraction of the Froude-scaled step and CPG COM amplitude written, where the
            legs' reach or joint limits do not admit the whole (:func:`reach_fraction`) [1].
    """

    name: str
    source: Path
    similarity: Similarity
    data: dict[str, Any]
    reach: float = 1.0


def target_robot(robot_file: Path) -> RobotSpec:
    """The robot of ``robot_file`` as a parametric spec (an imported one: its equivalent)."""
    return target_inputs(robot_file)[0]


def target_inputs(robot_file: Path) -> tuple[RobotSpec, RobotModel]:
    """The robot of ``robot_file`` as a parametric spec and its model (an imported one: its
    equivalent and cleaned model)."""
    from hsrwalk.robot.inputs import robot_inputs
    from hsrwalk.spec.imported import load_any_robot

    return robot_inputs(load_any_robot(robot_file))


#: The keys :func:`reach_fraction` scales down (the step and the CPG's COM amplitude).
REACH_KEYS = (("gait", "command", "step_length"), ("cpg", "a_com"))


def reach_fraction(robot: RobotSpec, model: RobotModel, data: dict[str, Any]) -> float:
    """The fraction of a scaled spec's step and CPG COM amplitude to write: 1 where the legs stand
    the scaled gait's double-support stance at every height it plans
    (:func:`~hsrwalk.robot.scaling.reach.gait_fraction`), else :data:`REACH_MARGIN` of the largest
    fraction they stand [1]."""
    command, cpg = data["gait"]["command"], data.get("cpg") or {}
    lateral = command.get("lateral_step") or robot.foot_spacing
    dip = float(cpg.get("a_com", 0.0)) * (2.0 if cpg.get("com_reading", "dip") == "dip" else 1.0)
    k = gait_fraction(robot, model, float(command["step_length"]), lateral, dip)
    return 1.0 if k >= 1.0 else REACH_MARGIN * k


def _reached(data: dict[str, Any], k: float) -> dict[str, Any]:
    """``data`` with the :data:`REACH_KEYS` it has multiplied by ``k``."""
    if k == 1.0:
        return data
    out = copy.deepcopy(data)
    for path in REACH_KEYS:
        node = out
        for key in path[:-1]:
            node = node.get(key) or {}
        if isinstance(node.get(path[-1]), int | float):
            node[path[-1]] = round(float(node[path[-1]]) * k, 9)
    return out


def scaled_specs(
    robot: RobotSpec,
    overrides: tuple[str, ...] = (),
    sources: dict[str, Path] | None = None,
    model: RobotModel | None = None,
) -> list[Scaled]:
    """The shipped specs scaled to ``robot``, overridden by ``overrides`` (``KEY=VALUE``) and
    validated with it; with ``model``, the step and the CPG's COM amplitude cut to what the legs
    reach (:func:`reach_fraction`, found on the first spec, applied to all).

    Raises:
        SpecError: A scaled or overridden value is invalid (naming the spec and field).
        ArgumentError: An override is not ``KEY=VALUE``.
    """
    from hsrwalk.spec.base import validate

    found = []
    k = None
    for name, source in (sources or SOURCES).items():
        spec = _loader(name)(source)
        ref = spec.robot
        s = similarity(robot.nominal.com_height, robot.mass, ref.nominal.com_height, ref.mass)
        data = scale_mapping(spec.model_dump(mode="json", exclude={"robot"}), s)
        if k is None:
            k = 1.0 if model is None else reach_fraction(robot, model, data)
        found.append(Scaled(name, source, s, _reached(data, k), k))
    data = apply_overrides({f.name: f.data for f in found}, overrides)
    out = [Scaled(f.name, f.source, f.similarity, data[f.name], f.reach) for f in found]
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
    from hsrwalk.robot.inputs import robot_inputs
    from hsrwalk.spec.base import set_path, validate
    from hsrwalk.spec.imported import load_any_robot

    robot = load_any_robot(robot_file)
    spec, model = robot_inputs(robot)
    [scaled] = scaled_specs(spec, sources={name: source}, model=model)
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
    spec, model = target_inputs(Path(robot_file))
    specs = scaled_specs(spec, overrides, sources, model)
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
    if f.reach < 1.0:
        head.append(
            f"# The legs do not stand the scaled gait's double-support stance (joint limits or "
            f"reach): step_length and cpg.a_com x {f.reach:.3g} (hsrwalk.robot.scaling.reach)."
        )
    if overrides:
        head.append(f"# Overridden after scaling: {', '.join(overrides)}")
    body = yaml.safe_dump({"robot": robot, **f.data}, sort_keys=False, width=100)
    return "\n".join(head) + "\n" + body
