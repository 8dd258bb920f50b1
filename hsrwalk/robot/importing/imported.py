"""An imported biped (:class:`~hsrwalk.spec.imported.ImportedRobotSpec`) read into pinocchio and
reduced to its 12 leg joints.

:func:`import_robot` loads the description (URDF, or MJCF through ``pin.buildModelFromMJCF``) with a
free-flyer root, adds the sole frames, checks the legs (six revolute joints each, in a chain from
the base to the sole: :func:`~hsrwalk.robot.kinematics.chain.leg_chain`), sets the standing posture (an SRDF
group state and/or joint angles), checks it against the joint limits, locks every other joint at it
with ``pin.buildReducedModel`` (which fuses each locked body's inertia into its parent's, at the
posture) and checks that the robot can stand there: the two soles on one plane, the whole-body COM
above their support polygon. Every failure is one :class:`~hsrwalk.errors.RobotImportError` line
naming the spec field and the joint, link or frame. :mod:`hsrwalk.robot.importing.cleaned` writes the
reduced model as the cleaned 12-joint URDF that both engines load.
"""

from __future__ import annotations

import importlib.util
import math
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hsrwalk.errors import LegChainError, RobotImportError
from hsrwalk.geometry import convex_hull, distance_outside
from hsrwalk.robot.importing.physics import check_body, check_physics
from hsrwalk.robot.kinematics.chain import LegChain, leg_chain
from hsrwalk.robot.sides import SIDES, Side, prefix
from hsrwalk.spec.imported import PACKAGE_URL, ImportedLeg, ImportedRobotSpec

Vec = NDArray[np.float64]

#: Joint-limit slack of the posture check [rad] (SRDF states are often written at a limit).
LIMIT_TOL = 1e-9
#: The soles stand on one plane when their heights differ by less than this [m] ...
PLANE_HEIGHT_TOL = 5e-3
#: ... and their normals by less than this [rad].
PLANE_ANGLE_TOL = 0.05
#: The soles' forward axis within this of the base's x needs no walking turn [rad].
TURN_TOL = 1e-9


@dataclass(frozen=True)
class ImportedRobot:
    """A biped read from its file and reduced to the 12 leg joints.

    Attributes:
        spec: The spec (paths absolute).
        full: The file's model, free-flyer root, sole frames added.
        reduced: ``full`` with every joint but the legs' locked at the posture.
        joints: Per leg, its six joints' names in the file, hip to ankle.
        soles: Per leg, the pinocchio frame name of its sole frame (in both models).
        q_full: The posture as ``full``'s configuration (free flyer at the identity).
        q_stand: The leg joints' posture angles [rad], hsrwalk's order (left leg, then right).
        base: The walking frame in the root body's frame: the base link's frame turned about its z
            so that x is the soles' forward direction (:func:`walking_turn`).
        chains: Per leg, its chain in ``reduced`` (:func:`~hsrwalk.robot.kinematics.chain.leg_chain`).
    """

    spec: ImportedRobotSpec
    full: pin.Model
    reduced: pin.Model
    joints: dict[Side, tuple[str, ...]]
    soles: dict[Side, str]
    q_full: Vec
    q_stand: Vec
    base: pin.SE3
    chains: dict[Side, LegChain]

    @property
    def mass(self) -> float:
        """Total mass [kg]."""
        return float(sum(inertia.mass for inertia in self.reduced.inertias))

    def q_reduced(self, q: Vec) -> Vec:
        """``reduced``'s configuration (free flyer at the identity) of leg angles ``q`` [rad] in
        hsrwalk's order."""
        out = pin.neutral(self.reduced)
        names = [n for side in SIDES for n in self.joints[side]]
        for name, angle in zip(names, q, strict=True):
            out[self.reduced.joints[self.reduced.getJointId(name)].idx_q] = angle
        return np.asarray(out, dtype=np.float64)


def import_robot(spec: ImportedRobotSpec) -> ImportedRobot:
    """Read, check and reduce the robot of ``spec`` (its paths absolute: ``spec.resolved``).

    Raises:
        RobotImportError: The file does not parse, the base link, a sole frame or a joint is
            missing, a leg is not a 6-DoF chain, a posture angle is outside its joint's limits,
            or the robot cannot stand at the posture.
    """
    full = load_description(spec)
    base = _base_placement(full, spec.base_link)
    soles = {side: add_sole(full, side, _leg(spec, side)) for side in SIDES}
    joints = {
        side: _leg_joints(full, side, _leg(spec, side), soles[side], spec.legs.root)
        for side in SIDES
    }
    q_full = posture(full, spec)
    base = base * walking_turn(full, q_full, soles, base)
    legs = {name for side in SIDES for name in joints[side]}
    locked = [j for j in range(2, full.njoints) if full.names[j] not in legs]
    reduced = pin.buildReducedModel(full, locked, q_full)
    _shift_base_com(reduced, base, spec.base_com_offset)
    _scale_masses(reduced, joints, spec.link_mass_scale)
    check_bodies(reduced)
    chains = {side: _chain(reduced, side, joints[side], soles[side], spec) for side in SIDES}
    q_stand = np.array(
        [q_full[full.joints[full.getJointId(n)].idx_q] for side in SIDES for n in joints[side]]
    )
    robot = ImportedRobot(spec, full, reduced, joints, soles, q_full, q_stand, base, chains)
    check_stands(robot)
    return robot


def check_bodies(reduced: pin.Model) -> None:
    """Every body the engines simulate (:func:`~hsrwalk.robot.importing.physics.check_body`),
    named by its link.

    Raises:
        RobotImportError: A body's mass or inertia is impossible.
    """
    names = {
        f.parentJoint: str(f.name) for f in reversed(reduced.frames) if f.type == pin.FrameType.BODY
    }
    for j in range(1, reduced.njoints):
        inertia = reduced.inertias[j]
        check_body(names.get(j, reduced.names[j]), float(inertia.mass), np.asarray(inertia.inertia))


def walking_turn(model: pin.Model, q: Vec, soles: dict[Side, str], base: pin.SE3) -> pin.SE3:
    """The turn about the base link's z that takes its x to the walking direction: the soles' mean
    forward axis (their frames' x) at the posture ``q``, projected on the base's x-y plane; the
    identity where the base's x is that direction already (to :data:`TURN_TOL`).

    A base whose x points backwards (or sideways) thus walks forward: the cleaned URDF and the
    equivalent spec are written in the turned frame (:attr:`ImportedRobot.base`).
    """
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    forward = sum(data.oMf[model.getFrameId(soles[s])].rotation[:, 0] for s in SIDES)
    x, y, _ = base.rotation.T @ forward
    yaw = math.atan2(float(y), float(x))
    if abs(yaw) <= TURN_TOL:
        return pin.SE3.Identity()
    return pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw), np.zeros(3))


def _shift_base_com(reduced: pin.Model, base: pin.SE3, offset: tuple[float, float]) -> None:
    """Move the COM of the base body (the base and all locked to it) by ``offset`` [m] along the
    base link's x and y."""
    if not any(offset):
        return
    body = reduced.inertias[1]
    lever = body.lever + base.rotation @ np.array([offset[0], offset[1], 0.0])
    reduced.inertias[1] = pin.Inertia(body.mass, lever, body.inertia)


def _scale_masses(
    reduced: pin.Model, joints: dict[Side, tuple[str, ...]], scale: tuple[float, ...]
) -> None:
    """Multiply the mass and the rotational inertia of the base body and of each leg link by its
    factor of ``scale`` (a model replicate's draw: the base, then the left leg's links from the hip
    down, then the right's; empty: none), each link keeping its COM and its inertia's shape."""
    if not scale:
        return
    bodies = [1, *(reduced.getJointId(n) for side in SIDES for n in joints[side])]
    for j, s in zip(bodies, scale, strict=True):
        body = reduced.inertias[j]
        reduced.inertias[j] = pin.Inertia(body.mass * s, body.lever, body.inertia * s)


def _leg(spec: ImportedRobotSpec, side: Side) -> ImportedLeg:
    leg: ImportedLeg = getattr(spec.legs, side)
    return leg


def load_description(spec: ImportedRobotSpec) -> pin.Model:
    """The file's pinocchio model with a free-flyer root (an MJCF's own free joint kept).

    Raises:
        RobotImportError: The file is missing or does not parse.
    """
    path = description_file(spec)
    what = "MJCF" if spec.is_mjcf else "URDF"
    if not path.is_file():
        raise RobotImportError(f"robot.description: no such file {path}")
    check_physics(path, spec.is_mjcf)
    try:
        if not spec.is_mjcf:
            return pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
        return mjcf_model(str(path))
    except (RuntimeError, ValueError, IndexError, TypeError) as exc:
        first = (str(exc).strip().splitlines() or ["no message"])[0]
        raise RobotImportError(
            f"robot.description: {path} does not parse as {what}: {first}"
        ) from None


def description_file(spec: ImportedRobotSpec) -> Path:
    """The file every reader parses: the description itself, or for an MJCF with ``<include>``s
    (which pinocchio's parser does not expand) MuJoCo's own flattening of it: includes expanded,
    ``<default>`` classes kept, the mesh and texture directories made absolute, written once per
    content under the temporary directory.

    Raises:
        RobotImportError: MuJoCo cannot load the MJCF (its message, one line).
    """
    path = locate(spec.description, spec.package_dirs, "robot.description")
    if not (spec.is_mjcf and path.is_file()) or "<include" not in path.read_text(errors="replace"):
        return path
    import hashlib
    import tempfile

    import mujoco

    try:
        mj = mujoco.MjSpec.from_file(str(path))
        for attr in ("meshdir", "texturedir"):
            setattr(mj, attr, str((path.parent / getattr(mj, attr)).resolve()))
        xml = mj.to_xml()
    except (ValueError, RuntimeError) as exc:
        first = (str(exc).strip().splitlines() or ["no message"])[0]
        raise RobotImportError(f"robot.description: MuJoCo cannot load {path}: {first}") from None
    flat = (
        Path(tempfile.gettempdir())
        / "hsrwalk-mjcf"
        / (f"{path.stem}-{hashlib.sha256(xml.encode()).hexdigest()[:16]}.xml")
    )
    if not flat.exists():
        from hsrwalk.io import atomic_write_text

        atomic_write_text(flat, xml)
    return flat


def mjcf_model(path: str) -> pin.Model:
    """An MJCF file's pinocchio model, its root a free flyer: the file's own (``<freejoint/>``,
    ``<joint type="free">``) or one added (pinocchio 4.1, the one the project admits, takes a root
    joint with its name and returns the model with the file's constraints).

    Raises:
        RuntimeError, ValueError: The file does not parse (pinocchio's message).
    """
    model = pin.buildModelFromMJCF(path)
    if model.njoints >= 2 and model.joints[1].shortname() == "JointModelFreeFlyer":
        return model
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", DeprecationWarning)
        built = pin.buildModelFromMJCF(path, pin.JointModelFreeFlyer(), "root_joint")
    return built[0] if isinstance(built, tuple) else built


def locate(path: str, package_dirs: tuple[str, ...], field: str) -> Path:
    """The file of ``path``: itself, or for ``package://<pkg>/<rest>`` the first of
    ``<dir>/<pkg>/<rest>`` (or ``<dir>/<rest>`` where the directory is named ``<pkg>``) over
    ``package_dirs``, else ``<rest>`` in the installed Python package ``<pkg>``, else in the share
    directory ``cmeel.prefix/share/<pkg>`` of a cmeel wheel (e.g. example-robot-data).

    Raises:
        RobotImportError: The package is nowhere (naming ``field``).
    """
    if not path.startswith(PACKAGE_URL):
        return Path(path)
    package, _, rest = path.removeprefix(PACKAGE_URL).partition("/")
    for d in map(Path, package_dirs):
        for candidate in (d / package / rest, d / rest if d.name == package else None):
            if candidate is not None and candidate.exists():
                return candidate
    try:
        found = importlib.util.find_spec(package)
    except (ImportError, ValueError):
        found = None
    if found is not None and found.submodule_search_locations:
        return Path(next(iter(found.submodule_search_locations))) / rest
    for site in map(Path, sys.path):
        shared = site / "cmeel.prefix" / "share" / package
        if shared.is_dir():
            return shared / rest
    raise RobotImportError(
        f"{field}: package {package} is neither in package_dirs nor an installed Python package"
    )


def _base_placement(model: pin.Model, name: str) -> pin.SE3:
    """The base link's frame in the root body's frame (the base must be fixed to the root)."""
    if not model.existBodyName(name):
        raise RobotImportError(f"robot.base_link: no link {name} in the file")
    frame = model.frames[model.getBodyId(name)]
    if frame.parentJoint != 1:
        raise RobotImportError(
            f"robot.base_link: link {name} moves with joint {model.names[frame.parentJoint]}, "
            "it must be the root link or fixed to it"
        )
    return frame.placement.copy()


def add_sole(model: pin.Model, side: Side, leg: ImportedLeg) -> str:
    """The name of the leg's sole frame, added to ``model`` where given as a pose on a link."""
    sole, field = leg.sole, f"robot.legs.{side}.sole"
    if sole.frame is not None:
        if not model.existFrame(sole.frame):
            raise RobotImportError(f"{field}.frame: no frame {sole.frame} in the file")
        return sole.frame
    assert sole.parent is not None  # the spec has one of frame, parent
    if not model.existBodyName(sole.parent):
        raise RobotImportError(f"{field}.parent: no link {sole.parent} in the file")
    link = model.frames[model.getBodyId(sole.parent)]
    pose = pin.SE3(pin.rpy.rpyToMatrix(*sole.rpy), np.array(sole.xyz, dtype=np.float64))
    name = f"{prefix(side)}_sole"
    if model.existFrame(name):
        raise RobotImportError(f"{field}.parent: the file has a frame {name} already, name a frame")
    frame = pin.Frame(
        name, link.parentJoint, model.getBodyId(sole.parent), link.placement * pose,
        pin.FrameType.OP_FRAME,
    )  # fmt: skip
    model.addFrame(frame)
    return name


def _root_joint(model: pin.Model, root: str) -> int:
    """The joint that moves the legs' root link ``root``."""
    if not model.existBodyName(root):
        raise RobotImportError(f"robot.legs.root: no link {root} in the file")
    return int(model.frames[model.getBodyId(root)].parentJoint)


def _leg_joints(
    model: pin.Model, side: Side, leg: ImportedLeg, sole: str, root: str | None
) -> tuple[str, ...]:
    """The leg's six joints: the spec's, or the joints from the legs' root (the base, else
    ``legs.root``) down to the sole frame."""
    field = f"robot.legs.{side}.joints"
    if leg.joints is not None:
        for name in leg.joints:
            if not model.existJointName(name) or model.getJointId(name) < 2:
                raise RobotImportError(f"{field}: no joint {name} in the file")
        return leg.joints
    top = 1 if root is None else _root_joint(model, root)
    path: list[str] = []
    j = model.frames[model.getFrameId(sole)].parentJoint
    while j > top:
        path.insert(0, model.names[j])
        j = model.parents[j]
    if len(path) != 6 or j != top:
        raise RobotImportError(
            f"{field}: {len(path)} joints from the legs' root to the sole ({', '.join(path)}), "
            "a 6-DoF leg needs 6: name them, or the link they hang on (legs.root)"
        )
    return tuple(path)


def _chain(
    reduced: pin.Model, side: Side, joints: tuple[str, ...], sole: str, spec: ImportedRobotSpec
) -> LegChain:
    """The leg's chain in the reduced model; its hip must hang on the base."""
    field = f"robot.legs.{side}.joints"
    try:
        chain = leg_chain(reduced, joints, sole, spec.knee_margin)
    except LegChainError as exc:
        raise RobotImportError(f"{field}: {str(exc).removeprefix('leg chain: ')}") from None
    hip = reduced.getJointId(joints[0])
    if reduced.parents[hip] != 1:
        raise RobotImportError(
            f"{field}: joint {joints[0]} hangs on leg joint {reduced.names[reduced.parents[hip]]}, "
            "not on the base"
        )
    return chain


def posture(model: pin.Model, spec: ImportedRobotSpec) -> Vec:
    """The standing configuration of ``model``: the spec's angles (:func:`_named_start` for the
    others), the free flyer at the identity; every single-coordinate joint within its limits.

    Raises:
        RobotImportError: The SRDF state, the keyframe or a named joint is missing, or an angle is
            outside its joint's limits.
    """
    q = _named_start(model, spec)
    for name, angle in spec.posture.joints.items():
        if not model.existJointName(name) or model.getJointId(name) < 2:
            raise RobotImportError(f"robot.posture.joints: no joint {name} in the file")
        joint = model.joints[model.getJointId(name)]
        if joint.nq != 1:
            raise RobotImportError(
                f"robot.posture.joints: joint {name} has {joint.nq} coordinates, not an angle"
            )
        q[joint.idx_q] = angle
    q[:7] = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)
    _check_limits(model, q)
    return q


def _named_start(model: pin.Model, spec: ImportedRobotSpec) -> Vec:
    """The SRDF state or the MJCF keyframe (pinocchio's MJCF parser reads keyframes into
    ``referenceConfigurations``) the posture names, else the neutral configuration."""
    p = spec.posture
    if p.srdf is not None:
        srdf = locate(p.srdf, spec.package_dirs, "robot.posture.srdf")
        return _srdf_state(model, str(srdf), str(p.state))
    if p.keyframe is not None:
        if p.keyframe not in model.referenceConfigurations:
            raise RobotImportError(f"robot.posture.keyframe: no keyframe {p.keyframe} in the file")
        return np.asarray(model.referenceConfigurations[p.keyframe], dtype=np.float64).copy()
    return np.asarray(pin.neutral(model), dtype=np.float64).copy()


def _srdf_state(model: pin.Model, srdf: str, state: str) -> Vec:
    """The SRDF group state ``state`` as a configuration of ``model``."""
    if not Path(srdf).is_file():
        raise RobotImportError(f"robot.posture.srdf: no such file {srdf}")
    try:
        pin.loadReferenceConfigurations(model, srdf, False)
    except (RuntimeError, ValueError) as exc:
        first = (str(exc).strip().splitlines() or ["no message"])[0]
        raise RobotImportError(f"robot.posture.srdf: {srdf} does not parse: {first}") from None
    if state not in model.referenceConfigurations:
        raise RobotImportError(f"robot.posture.state: no group_state {state} in {srdf}")
    return np.asarray(model.referenceConfigurations[state], dtype=np.float64).copy()


def _check_limits(model: pin.Model, q: Vec) -> None:
    """Every single-coordinate joint's posture angle within its limits (:data:`LIMIT_TOL`)."""
    for j in range(2, model.njoints):
        joint = model.joints[j]
        if joint.nq != 1:
            continue
        i = joint.idx_q
        lo, hi = float(model.lowerPositionLimit[i]), float(model.upperPositionLimit[i])
        if not lo - LIMIT_TOL <= q[i] <= hi + LIMIT_TOL:
            raise RobotImportError(
                f"robot.posture: joint {model.names[j]} at {q[i]:.6g} rad, outside its limits "
                f"[{lo:.6g}, {hi:.6g}] rad"
            )


def check_stands(robot: ImportedRobot) -> None:
    """The robot can stand at its posture: both soles on one plane, the whole-body COM's projection
    on it inside the soles' support polygon.

    Raises:
        RobotImportError: Naming how far apart the soles are or how far outside the COM lies.
    """
    model, data = robot.reduced, robot.reduced.createData()
    q = robot.q_reduced(robot.q_stand)
    com = pin.centerOfMass(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    left, right = (data.oMf[model.getFrameId(robot.soles[s])] for s in SIDES)
    rel = left.actInv(right)
    height = abs(float(rel.translation[2]))
    tilt = float(np.linalg.norm(pin.log3(rel.rotation)[:2]))
    if height > PLANE_HEIGHT_TOL or tilt > PLANE_ANGLE_TOL:
        raise RobotImportError(
            f"robot.posture: the soles are not on one plane ({1e3 * height:.1f} mm apart in "
            f"height, {tilt:.3f} rad in tilt): the robot cannot stand"
        )
    corners = []
    for side, sole in zip(SIDES, (pin.SE3.Identity(), rel), strict=True):
        s = _leg(robot.spec, side).sole
        for dx, dy in ((1, 1), (1, -1), (-1, -1), (-1, 1)):
            corners.append((sole * np.array([dx * s.length / 2, dy * s.width / 2, 0.0]))[:2])
    c = left.actInv(com)
    out = distance_outside(c[:2], convex_hull(np.array(corners)))
    if out > 0.0:
        raise RobotImportError(
            f"robot.posture: the COM lies {1e3 * out:.1f} mm outside the soles' support polygon: "
            "the robot cannot stand"
        )
    if not math.isfinite(float(c[2])) or c[2] <= 0.0:
        raise RobotImportError("robot.posture: the COM is not above the soles: cannot stand")
