"""Finding an imported robot's spec in its URDF or MJCF file alone (``hsrwalk robot import``).

:func:`discover` reads the file (:func:`~hsrwalk.robot.importing.imported.load_description`) and finds

* the legs: the two chains of six revolute joints from the root to a leaf joint (fixed joints in
  between are fused by pinocchio); where more than two such chains exist, the two whose last joints
  are lowest;
* the base: the link both hips hang on;
* each sole: a frame of the file with a sole name (REP-120 ``l_sole``/``r_sole``, ``*_sole_link``,
  placo's ``left_foot``/``right_foot``), else the bottom face of the last leg link's collision
  geometry (boxes, or meshes through their bounding boxes, which pinocchio's coal reads); the sole
  rectangle is that geometry's footprint;
* forward: the sole frames' x axes where the file has sole frames, else the feet's geometry (the
  longer footprint axis, toward the side farther from the ankle), never the base's axes;
* left: the foot on the left of forward (z up), checked against the sole frames' names;
* the posture: an SRDF state or an MJCF keyframe where given (else
  :func:`hsrwalk.robot.importing.bend.bent_posture` bends the knees).

Each guessed value comes with a note of how it was guessed; :mod:`hsrwalk.robot.importing.import_file`
writes them as YAML comments. Every failure is one :class:`~hsrwalk.errors.RobotImportError` line.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hsrwalk.errors import RobotImportError
from hsrwalk.robot.sides import SIDES, Side
from hsrwalk.spec.imported import PACKAGE_URL, ImportedRobotSpec

Vec = NDArray[np.float64]
Forward = Literal["x", "-x", "y", "-y"]

#: Sole frame names per side, in order of preference (REP-120, TALOS-like, placo).
SOLE_NAMES: dict[Side, tuple[str, ...]] = {
    "left": ("l_sole", "left_sole", "left_sole_link", "left_foot"),
    "right": ("r_sole", "right_sole", "right_sole_link", "right_foot"),
}
#: Unit vectors of the ``--forward`` choices, in the file's world frame (z up).
FORWARD_AXES: dict[str, tuple[float, float, float]] = {
    "x": (1.0, 0.0, 0.0),
    "-x": (-1.0, 0.0, 0.0),
    "y": (0.0, 1.0, 0.0),
    "-y": (0.0, -1.0, 0.0),
}
#: The feet must lie at least this far apart across forward to tell left from right [m].
SIDE_TOL = 0.01
#: COM-centring iterations of the bent-knee posture.
CENTRE_ITERATIONS = 6
#: How the legs' joints are found.
JOINTS_NOTE = "the chain of six revolute joints from the root to a leaf joint, hip to ankle"
#: Decimals of the written lengths [m] and angles [rad].
DECIMALS = 4


@dataclass(frozen=True)
class Discovered:
    """An imported robot's spec as found in its file, and a note on every guessed value.

    Attributes:
        data: The spec mapping (``ImportedRobotSpec``'s fields).
        notes: Dotted spec key -> how its value was found.
    """

    data: dict[str, object]
    notes: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class _Leg:
    joints: tuple[str, ...]
    sole: dict[str, object]
    note: str
    centre: Vec
    forward: Vec | None
    named: Side | None


def discover(
    description: str,
    *,
    package_dirs: tuple[str, ...] = (),
    forward: Forward | None = None,
    left_leg: str | None = None,
    srdf: str | None = None,
    state: str | None = None,
    keyframe: str | None = None,
    name: str | None = None,
) -> Discovered:
    """The imported spec of the biped in ``description`` (a path or ``package://``).

    Args:
        description: The URDF or MJCF file.
        package_dirs: Directories holding the packages of package:// paths.
        forward: Override of the walking direction in the file's world frame.
        left_leg: Override of the left leg: a joint or link of it.
        srdf: An SRDF file holding the standing state ``state``.
        state: The SRDF group state (e.g. half_sitting).
        keyframe: An MJCF keyframe; none: the file's first keyframe, if any.
        name: The robot's name; none: the file's stem.

    Raises:
        RobotImportError: The file does not parse, two legs are not found, a foot has no sole
            frame and no collision geometry, left and right cannot be told apart.
    """
    from hsrwalk.robot.importing.imported import load_description

    draft = _draft(description, package_dirs)
    model = load_description(draft)
    chains, top = _leg_chains(model, description)
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    geometry = _geometry(model, draft)
    legs = [_find_leg(model, data, geometry, chain) for chain in chains]
    axis, axis_note = _forward(legs, forward)
    left, side_note = _sides(model, legs, axis, left_leg)
    notes = {"base_link": "the link both hips hang on", "legs.*.joints": JOINTS_NOTE,
             "forward": axis_note, "legs.left": side_note}  # fmt: skip
    out: dict[str, object] = {
        "kind": "imported",
        "name": name or Path(description.removeprefix(PACKAGE_URL)).stem,
        "description": description,
        "base_link": _base_link(model, chains) if top == 1 else _link(model, 1),
        "legs": {} if top == 1 else {"root": _link(model, top)},
    }
    if top > 1:
        notes["legs.root"] = (
            f"the link both legs' last six revolute joints hang on, below a waist: the chains "
            f"from the root are longer than six; joints above {_link(model, top)} locked"
        )
        notes["base_link"] = "the root link (the legs hang below a waist)"
    if package_dirs:
        out["package_dirs"] = list(package_dirs)
    for side, leg in zip(SIDES, (legs[left], legs[1 - left]), strict=True):
        sole = leg.sole if leg.named else _oriented(leg.sole, model, axis)
        out["legs"][side] = {"joints": list(leg.joints), "sole": sole}  # type: ignore[index]
        notes[f"legs.{side}.sole"] = leg.note
    out["posture"], notes["posture"] = _posture_source(draft, srdf, state, keyframe)
    return Discovered(out, notes)


def _draft(description: str, package_dirs: tuple[str, ...]) -> ImportedRobotSpec:
    """A spec that only names the file (what loading it needs); its other fields placeholders."""
    sole = {"frame": "-", "length": 1.0, "width": 1.0}
    return ImportedRobotSpec.model_validate(
        {"kind": "imported", "description": description, "package_dirs": package_dirs,
         "base_link": "-", "legs": {s: {"sole": sole} for s in SIDES}}
    )  # fmt: skip


def _leg_chains(model: pin.Model, description: str) -> tuple[list[list[int]], int]:
    """The joint ids of each leg, hip to ankle, and the joint the hips hang on (1: the root):
    six revolute joints from the root to a leaf; where fewer than two such chains exist, the last
    six revolute joints above two leaves that hang on one joint below the root (a waist)."""
    leaves = _leaf_paths(model)
    chains = [p for p in leaves if len(p) == 6 and all(_revolute(model, i) for i in p)]
    top = 1
    if len(chains) < 2:
        tails = [p[-6:] for p in leaves if len(p) > 6 and all(_revolute(model, i) for i in p[-6:])]
        by_top: dict[int, list[list[int]]] = {}
        for tail in tails:
            by_top.setdefault(int(model.parents[tail[0]]), []).append(tail)
        shared = [t for t, group in by_top.items() if len(group) >= 2]
        if shared:
            top = min(shared, key=lambda t: _height(model, by_top[t][0][-1]))
            chains = by_top[top]
    if len(chains) < 2:
        composite = any(
            model.joints[j].shortname() == "JointModelComposite" for j in range(model.njoints)
        )
        hint = (
            " (its bodies of several joints are composite joints: give each leg joint a body)"
            if composite
            else ""
        )
        raise RobotImportError(
            f"robot.legs: {len(chains)} chains of six revolute joints from the root (or a waist) "
            f"to a foot in {description}, a biped needs 2{hint}"
        )
    if len(chains) > 2:  # the two lowest (arms, tails and such hang higher)
        chains.sort(key=lambda c: _height(model, c[-1]))
    return chains[:2], top


def _leaf_paths(model: pin.Model) -> list[list[int]]:
    """Each leaf joint's path of joints from the root, root side first."""
    children = {model.parents[j] for j in range(2, model.njoints)}
    paths = []
    for j in range(2, model.njoints):
        if j in children:
            continue
        path: list[int] = []
        k = j
        while k > 1:
            path.insert(0, k)
            k = model.parents[k]
        paths.append(path)
    return paths


def _height(model: pin.Model, joint: int) -> float:
    """A joint's height at the neutral configuration [m]."""
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    return float(data.oMi[joint].translation[2])


def _revolute(model: pin.Model, j: int) -> bool:
    short = model.joints[j].shortname()
    return short.startswith("JointModelR") and "Unbounded" not in short and model.joints[j].nq == 1


def _base_link(model: pin.Model, chains: list[list[int]]) -> str:
    """The link both hips hang on (the first leg's hip's parent frame)."""
    frame = model.frames[model.getFrameId(model.names[chains[0][0]], pin.FrameType.JOINT)]
    parent = model.frames[frame.parentFrame]
    while parent.type != pin.FrameType.BODY and parent.parentFrame != 0:
        parent = model.frames[parent.parentFrame]
    return str(parent.name)


def _geometry(model: pin.Model, spec: ImportedRobotSpec) -> dict[int, list[Vec]]:
    """Per joint, the corners of the collision shapes it moves, in its frame [m]: every link fused
    into it (fixed joints followed down) counts. A URDF is read link by link
    (:func:`~hsrwalk.robot.importing.links.link_points`: an unreadable mesh costs its own link
    only); an MJCF by pinocchio, whole (none where it cannot be read)."""
    from hsrwalk.robot.importing.imported import description_file
    from hsrwalk.robot.importing.links import link_points

    path = description_file(spec)
    out: dict[int, list[Vec]] = {}
    if not spec.is_mjcf:
        dirs = list(spec.package_dirs) + _package_dirs(path, spec.package_dirs)
        for link, points in link_points(path, dirs).items():
            if model.existBodyName(link):
                frame = model.frames[model.getBodyId(link)]
                out.setdefault(frame.parentJoint, []).extend(frame.placement.act(p) for p in points)
        return out
    try:
        geometry = pin.buildGeomFromMJCF(model, str(path), pin.GeometryType.COLLISION)
    except (RuntimeError, ValueError, IndexError):
        return out
    for obj in geometry.geometryObjects:
        shape = obj.geometry
        shape.computeLocalAABB()
        lo, hi = np.asarray(shape.aabb_local.min_), np.asarray(shape.aabb_local.max_)
        scale = np.asarray(getattr(obj, "meshScale", np.ones(3)))
        out.setdefault(obj.parentJoint, []).extend(
            obj.placement.act(c * scale) for c in _corners(lo, hi)
        )
    return out


def _package_dirs(path: Path, given: tuple[str, ...]) -> list[str]:
    """Directories that hold the packages the file's package:// paths name (for coal)."""
    from hsrwalk.robot.importing.imported import locate

    dirs = []
    for package in sorted(set(re.findall(r"package://([^/\"']+)/", path.read_text("utf-8")))):
        try:
            root = locate(f"{PACKAGE_URL}{package}/", given, "robot.description")
        except RobotImportError:
            continue
        dirs.append(str(root.parent if root.name == package else root))
    return dirs


def _find_leg(
    model: pin.Model, data: pin.Data, geometry: dict[int, list[Vec]], chain: list[int]
) -> _Leg:
    """One leg's joints and sole (a named frame, else the foot geometry's bottom face)."""
    last = chain[-1]
    joints = tuple(model.names[j] for j in chain)
    box = _foot_box(model, data, geometry, last)
    for side in SIDES:
        for candidate in SOLE_NAMES[side]:
            if (
                model.existFrame(candidate)
                and model.frames[model.getFrameId(candidate)].parentJoint == last
            ):
                return _named_sole(model, data, candidate, side, box, joints)
    if box is None:
        raise RobotImportError(
            f"robot.legs: the foot of joint {joints[-1]} has no sole frame "
            f"({', '.join(SOLE_NAMES['left'][:1] + SOLE_NAMES['right'][:1])}) and no collision "
            "geometry hsrwalk can read to find its sole from"
        )
    lo, hi = box
    centre = np.array([(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2]])
    ext = hi - lo
    k = 0 if ext[0] >= ext[1] else 1
    ankle = data.oMi[last].translation
    toward = np.zeros(3)
    toward[k] = 1.0 if centre[k] - ankle[k] >= 0 else -1.0
    link = _link(model, last)
    sole: dict[str, object] = {"parent": link, "centre": centre, "extent": ext}
    note = (
        f"the bottom face of {link}'s collision geometry's bounding box "
        f"({1e3 * ext[k]:.0f} x {1e3 * ext[1 - k]:.0f} mm footprint)"
    )
    return _Leg(joints, sole, note, centre, toward, None)


def _named_sole(
    model: pin.Model,
    data: pin.Data,
    frame: str,
    side: Side,
    box: tuple[Vec, Vec] | None,
    joints: tuple[str, ...],
) -> _Leg:
    """A sole at a named frame of the file; its rectangle from the foot geometry (in that frame)."""
    placement = data.oMf[model.getFrameId(frame)]
    if box is None:
        raise RobotImportError(
            f"robot.legs.{side}.sole: frame {frame} found, but its foot has no collision geometry hsrwalk "
            "can read to size the sole from"
        )
    corners = _corners(*box)
    local = np.array([placement.actInv(c) for c in corners])
    half = np.minimum(np.abs(local.min(axis=0)), np.abs(local.max(axis=0)))
    sole = {
        "frame": frame,
        "length": round(float(2 * half[0]), DECIMALS),
        "width": round(float(2 * half[1]), DECIMALS),
    }
    note = (
        f"the file's sole frame {frame} (by its name); the rectangle: the foot geometry's "
        "footprint, centred on it"
    )
    return _Leg(joints, sole, note, placement.translation.copy(), placement.rotation[:, 0], side)


def _link(model: pin.Model, joint: int) -> str:
    """The link (body frame) a joint moves."""
    for frame in model.frames:
        if frame.type == pin.FrameType.BODY and frame.parentJoint == joint:
            return str(frame.name)
    raise RobotImportError(f"robot.legs: joint {model.names[joint]} moves no link")


def _foot_box(
    model: pin.Model, data: pin.Data, geometry: dict[int, list[Vec]], joint: int
) -> tuple[Vec, Vec] | None:
    """The world-axis bounding box (at the neutral configuration) of the collision geometry on
    ``joint`` (every link fused into it), or None where it has none."""
    points = [data.oMi[joint].act(p) for p in geometry.get(joint, [])]
    if not points:
        return None
    stacked = np.array(points)
    return stacked.min(axis=0), stacked.max(axis=0)


def _corners(lo: Vec, hi: Vec) -> list[Vec]:
    return [
        np.array([x, y, z]) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])
    ]


def _forward(legs: list[_Leg], override: Forward | None) -> tuple[Vec, str]:
    """The walking direction (a horizontal unit vector) and how it was found."""
    if override is not None:
        return np.array(FORWARD_AXES[override]), f"--forward {override}"
    both = legs[0].forward + legs[1].forward  # type: ignore[operator]
    both[2] = 0.0
    k = int(np.argmax(np.abs(both)))
    axis = np.zeros(3)
    axis[k] = float(np.sign(both[k]))
    named = legs[0].named is not None
    how = "the sole frames' x axes" if named else "the feet's longer axis, toward the toes"
    label = ("-" if axis[k] < 0 else "") + "xy"[k]
    return axis, f"{label} of the file's world frame: {how}"


def _sides(
    model: pin.Model, legs: list[_Leg], forward: Vec, left_leg: str | None
) -> tuple[int, str]:
    """Which of ``legs`` is the left one (its index) and how that was found."""
    if left_leg is not None:
        for i, leg in enumerate(legs):
            if left_leg in leg.joints or left_leg in _leg_links(model, leg):
                return i, f"--left-leg {left_leg}"
        raise RobotImportError(f"--left-leg: {left_leg} is no joint or link of either leg")
    lateral = np.cross(np.array([0.0, 0.0, 1.0]), forward)
    offsets = [float(lateral @ leg.centre) for leg in legs]
    if abs(offsets[0] - offsets[1]) < SIDE_TOL:
        raise RobotImportError(
            f"robot.legs: cannot tell left from right: the feet of {legs[0].joints[-1]} and "
            f"{legs[1].joints[-1]} are {1e3 * abs(offsets[0] - offsets[1]):.1f} mm apart across "
            "forward: give --left-leg (and --forward)"
        )
    left = 0 if offsets[0] > offsets[1] else 1
    named = legs[left].named
    if named is not None and named != "left":
        raise RobotImportError(
            f"robot.legs: cannot tell left from right: the foot on the left of forward has the "
            f"sole frame of the {named} side: give --left-leg (and --forward)"
        )
    return left, "the leg on the left of forward (z up)"


def _leg_links(model: pin.Model, leg: _Leg) -> set[str]:
    ids = {model.getJointId(n) for n in leg.joints}
    return {str(f.name) for f in model.frames if f.parentJoint in ids}


def _oriented(sole: dict[str, object], model: pin.Model, forward: Vec) -> dict[str, object]:
    """A geometric sole as ``parent`` + ``xyz``/``rpy``: the frame at the footprint's centre, x
    forward, z up, in the parent link's frame (at the neutral configuration)."""
    data = model.createData()
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    link = data.oMf[model.getFrameId(str(sole["parent"]))]
    rotation = np.column_stack([forward, np.cross([0.0, 0.0, 1.0], forward), [0.0, 0.0, 1.0]])
    local = link.actInv(pin.SE3(rotation, np.asarray(sole["centre"])))
    rpy = pin.rpy.matrixToRpy(local.rotation)
    extent = np.asarray(sole["extent"])
    return {
        "parent": sole["parent"],
        "xyz": [round(float(v), DECIMALS) + 0.0 for v in local.translation],
        "rpy": [round(float(v), DECIMALS) + 0.0 for v in rpy],
        "length": round(float(abs(extent @ rotation[:, 0])), DECIMALS),
        "width": round(float(abs(extent @ rotation[:, 1])), DECIMALS),
    }


def _posture_source(
    spec: ImportedRobotSpec,
    srdf: str | None,
    state: str | None,
    keyframe: str | None,
) -> tuple[dict[str, object], str]:
    """The posture's SRDF state or keyframe (none: to be bent by :func:`bent_posture`)."""
    if (srdf is None) != (state is None):
        raise RobotImportError(f"--srdf and --state go together, got srdf={srdf}, state={state}")
    if srdf is not None:
        return {"srdf": srdf, "state": state}, f"the SRDF state {state} (--srdf, --state)"
    if keyframe is None and spec.is_mjcf:
        keyframe = _first_keyframe(spec)
    if keyframe is not None:
        return {"keyframe": keyframe}, f"the MJCF keyframe {keyframe}"
    return {}, "bent knees"


def _first_keyframe(spec: ImportedRobotSpec) -> str | None:
    """The name of the MJCF file's first named keyframe, if any."""
    from hsrwalk.robot.importing.imported import description_file

    root = ET.parse(description_file(spec)).getroot()
    for key in root.iter("key"):
        if key.get("name"):
            return str(key.get("name"))
    return None
