"""``hsrwalk robot import``: write an imported robot's spec YAML found in its URDF or MJCF alone.

:func:`import_file` finds the spec (:func:`~hsrwalk.robot.importing.discover.discover`), bends the knees
where the file names no posture (:func:`~hsrwalk.robot.importing.bend.bent_posture`), checks the result with
:func:`~hsrwalk.robot.importing.imported.import_robot` (legs, limits, standing) and writes it atomically, a
YAML comment on each guessed value saying how it was guessed. Nothing is written on an error.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import NamedTuple

import yaml

from hsrwalk.errors import ArgumentError
from hsrwalk.io import atomic_write_text
from hsrwalk.robot.importing.discover import Discovered, Forward, discover
from hsrwalk.robot.model import RobotModel
from hsrwalk.spec.imported import PACKAGE_URL, ImportedRobotSpec
from hsrwalk.spec.robot import RobotSpec

#: The imported spec's JSON Schema in the source tree (``hsrwalk schema imported``).
SCHEMA = Path(__file__).resolve().parents[3] / "docs" / "schemas" / "imported.json"


def import_file(
    description: str,
    out: Path,
    *,
    package_dirs: tuple[str, ...] = (),
    forward: Forward | None = None,
    left_leg: str | None = None,
    srdf: str | None = None,
    state: str | None = None,
    keyframe: str | None = None,
    name: str | None = None,
) -> Imported:
    """Find the robot in ``description`` (a path or ``package://``), check it, write its spec.

    Args are those of :func:`~hsrwalk.robot.importing.discover.discover`; relative paths are taken from the
    working directory and written relative to ``out``'s directory.

    Returns:
        The written spec (its paths absolute) and how each guessed value was found.

    Raises:
        ArgumentError: ``out``'s directory does not exist.
        RobotImportError: The file cannot be imported (see ``discover`` and ``import_robot``).
    """
    from hsrwalk.robot.importing.bend import bent_posture
    from hsrwalk.robot.importing.imported import import_robot

    out = Path(out)
    if not out.parent.is_dir():
        raise ArgumentError(f"--out: no directory {out.parent} for {out.name}")
    written = _relative(description, out)
    dirs = tuple(_relative(d, out) for d in package_dirs)
    found = discover(
        description,
        package_dirs=tuple(package_dirs), forward=forward, left_leg=left_leg, srdf=srdf,
        state=state, keyframe=keyframe, name=name,
    )  # fmt: skip
    data = dict(found.data) | {"description": written}
    if dirs:
        data["package_dirs"] = list(dirs)
    if srdf is not None:
        data["posture"] = {"srdf": _relative(srdf, out), "state": state}
    spec = ImportedRobotSpec.model_validate(data).resolved(out.resolve().parent)
    if not data["posture"]:
        angles = bent_posture(spec)
        data["posture"] = {"joints": angles}
        spec = ImportedRobotSpec.model_validate(data).resolved(out.resolve().parent)
    from hsrwalk.robot.importing.equivalent import check_walkable, engine_inputs

    inputs = engine_inputs(import_robot(spec))
    check_walkable(*inputs)
    schema = os.path.relpath(SCHEMA, out.resolve().parent)
    atomic_write_text(out, render(Discovered(data, found.notes), description, schema))
    return Imported(spec, dict(found.notes), inputs)


class Imported(NamedTuple):
    """What :func:`import_file` wrote.

    Attributes:
        spec: The robot spec (its paths absolute).
        notes: Dotted spec key -> how its value was guessed (the YAML's comments).
        inputs: What the engines simulate it by: its equivalent parametric spec and its model
            (:func:`~hsrwalk.robot.importing.equivalent.engine_inputs`).
    """

    spec: ImportedRobotSpec
    notes: dict[str, str]
    inputs: tuple[RobotSpec, RobotModel]


def import_summary(found: Imported, out: Path, width: int = 80) -> str:
    """The imported robot's numbers to check the guesses against, and each guessed value with how
    it was guessed, wrapped at ``width`` columns (below the line naming the file written)."""
    import textwrap

    robot, model = found.inputs
    chain, foot = model.leg_chains()["left"], robot.legs.foot
    lines = [
        f"mass {robot.mass:.3f} kg, COM {100 * robot.nominal.com_height:.1f} cm above the soles "
        f"at the posture",
        f"leg reach (hip-ankle) {100 * chain.reach:.1f} cm, hip spacing "
        f"{100 * robot.legs.hip_spacing:.1f} cm, foot spacing {100 * robot.foot_spacing:.1f} cm",
        f"soles {1e3 * foot.length:.0f} x {1e3 * foot.width:.0f} mm each, ankle "
        f"{1e3 * foot.ankle_x_offset:+.0f} mm from the sole centre along x",
        "guessed, and how:",
        *(f"  {key}: {note}" for key, note in sorted(found.notes.items())),
    ]
    wrap = textwrap.TextWrapper(width, subsequent_indent="      ")
    body = (wrap.fill(line) if len(line) > width else line for line in lines)
    return "\n".join([f"wrote {out}", *body])  # a path is not wrapped


def _relative(path: str, out: Path) -> str:
    """``path`` as written in a spec at ``out``: package:// as is, else relative to its directory."""
    if path.startswith(PACKAGE_URL):
        return path
    return os.path.relpath(Path(path).resolve(), out.resolve().parent)


def render(found: Discovered, source: str, schema: str) -> str:
    """The spec YAML: a header (``schema``: the JSON Schema's path), then each top-level key, a
    comment on each guessed value."""
    data, notes = found.data, found.notes
    lines = [
        f"# yaml-language-server: $schema={schema}",
        f"# Written by `hsrwalk robot import {source}`: every value the file does not state",
        "# is a guess, its comment says how it was guessed. Edit freely, then `hsrwalk robot check`.",
        f"# forward: {notes['forward']}.",
        f"# legs: {notes['legs.*.joints']}; left: {notes['legs.left']}.",
    ]
    for key in ("kind", "name", "description", "package_dirs", "base_link"):
        if key in data:
            note = notes.get(key)
            lines.append(_flow(key, data[key]) + (f"   # {note}" if note else ""))
    lines.append("legs:")
    if "root" in data["legs"]:  # type: ignore[operator]
        root = data["legs"]["root"]  # type: ignore[index]
        lines.append("  " + _flow("root", root) + f"   # {notes['legs.root']}")
    for side in ("left", "right"):
        leg = data["legs"][side]  # type: ignore[index]
        lines += [f"  {side}:", "    " + _flow("joints", leg["joints"])]
        lines.append("    " + _flow("sole", leg["sole"]) + f"   # {notes[f'legs.{side}.sole']}")
    lines.append(_flow("posture", data["posture"]) + f"   # {notes['posture']}")
    return "\n".join(lines) + "\n"


def _flow(key: str, value: object) -> str:
    """``key: value`` on one line (YAML flow style)."""
    text = yaml.safe_dump({key: value}, default_flow_style=True, sort_keys=False, width=10**6)
    return text.strip().removeprefix("{").removesuffix("}")
