"""The cleaned 12-joint URDF of an imported biped: the one description both engines load.

From the reduced pinocchio model (:func:`hsrwalk.robot.importing.imported.import_robot`): a floating base link
``torso`` (the base link, with the inertia of every locked body fused into it), six links per leg
named as :func:`hsrwalk.robot.urdf.joint_names` names their joints (``l_hip_yaw`` ... ``r_ankle_roll``,
left leg first, by position in the chain whatever the axes), each with its pinocchio inertia, the
joint placements, unit axes, limits and ``<dynamics>`` (damping, friction; written only where the
file gives them, times the spec's factors) of the file; a joint's encoder zero offset
(``joint_zero_offsets``) turns its placement about its axis; a box collision on each foot (the spec's sole
rectangle, its bottom face on the sole frame) and one on the torso (the box of the torso's inertia
at its COM); no meshes, no visuals. A torque or velocity limit the file does not give is written 0.

The engines' traps are closed in the text itself: every link has an explicit ``<inertial>``
(PyBullet gives a link without one 1 kg), written in its principal axes (``origin rpy``, diagonal
tensor: PyBullet keeps only the diagonal), numbers in shortest round-trip form (``repr``), and a
``<mujoco><compiler>`` extension (ignored by pinocchio and PyBullet) keeps MuJoCo from fusing,
balancing or recomputing anything: ``fusestatic="false" balanceinertia="false"
inertiafromgeom="false" discardvisual="true"``. MuJoCo's URDF import fixes the root to the world:
its loader adds a free joint to body ``torso``.
"""

from __future__ import annotations

import math
from itertools import permutations
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hsrwalk.robot.importing.imported import ImportedRobot
from hsrwalk.robot.sides import SIDES, Side, prefix
from hsrwalk.spec.robot import JOINT_ORDER

Vec = NDArray[np.float64]

#: The child link of each joint role (as in the generated HSR-IX URDF).
CHILD = {
    "hip_yaw": "hip_yaw_link",
    "hip_roll": "hip_roll_link",
    "hip_pitch": "thigh",
    "knee": "shank",
    "ankle_pitch": "ankle",
    "ankle_roll": "foot",
}
#: The torso box's smallest side [m] (a flat or point-like fused inertia still gets a box).
MIN_BOX_SIDE = 0.01
#: The MuJoCo extension element: inertias from the ``<inertial>`` elements exactly as written.
MUJOCO_EXTENSION = (
    '  <mujoco><compiler discardvisual="true" fusestatic="false" balanceinertia="false" '
    'inertiafromgeom="false" boundmass="0" boundinertia="0"/></mujoco>\n'
)


#: Significant digits written of every number: the file's own values come back exactly (a number
#: a file writes with up to 12 digits), the arithmetic's last-bit noise of the reduction does not.
DIGITS = 12


def _n(x: float) -> str:
    """``x`` as the cleaned URDF writes it (:data:`DIGITS` significant digits, no signed zero)."""
    value = float(x)
    return "0" if value == 0.0 else format(value, f".{DIGITS}g")


def _v(values: Vec | tuple[float, ...]) -> str:
    return " ".join(_n(x) for x in values)


def principal(inertia: pin.Inertia) -> tuple[Vec, Vec, Vec]:
    """A body inertia in its principal axes: (COM [m], roll-pitch-yaw of the axes [rad], moments
    about the COM along them [kg*m^2]), all in the body's frame.

    The axes are the eigenvectors ordered and signed to lie nearest to the body's own axes (a
    diagonal tensor keeps the identity, and roll-pitch-yaw stays clear of its pitch singularity
    wherever the tensor is near diagonal).
    """
    moments, axes = np.linalg.eigh(np.asarray(inertia.inertia, dtype=np.float64))
    perm = max(permutations(range(3)), key=lambda c: sum(abs(axes[i, c[i]]) for i in range(3)))
    axes, moments = axes[:, list(perm)], moments[list(perm)]
    axes = axes * np.where(np.diag(axes) < 0, -1.0, 1.0)
    if np.linalg.det(axes) < 0:
        weakest = int(np.argmin(np.abs(np.diag(axes))))
        axes[:, weakest] = -axes[:, weakest]
    rpy = np.asarray(pin.rpy.matrixToRpy(axes), dtype=np.float64)
    return np.asarray(inertia.lever, dtype=np.float64), rpy, moments


def _given(limit: float) -> str:
    """A torque or velocity limit as URDF writes it: 0 where the file gives none (infinite: an MJCF
    without ``actuatorfrcrange``; URDF requires the attribute and refuses infinity)."""
    value = float(limit)
    return _n(value) if math.isfinite(value) else "0"


def _inertial(inertia: pin.Inertia) -> str:
    com, rpy, (ixx, iyy, izz) = principal(inertia)
    return (
        f'    <inertial><origin xyz="{_v(com)}" rpy="{_v(rpy)}"/>'
        f'<mass value="{_n(inertia.mass)}"/><inertia ixx="{_n(ixx)}" ixy="0" ixz="0" '
        f'iyy="{_n(iyy)}" iyz="0" izz="{_n(izz)}"/></inertial>\n'
    )


def _box(placement: pin.SE3, size: tuple[float, float, float]) -> str:
    rpy = pin.rpy.matrixToRpy(placement.rotation)
    return (
        f'    <collision><origin xyz="{_v(placement.translation)}" rpy="{_v(rpy)}"/>'
        f'<geometry><box size="{_v(size)}"/></geometry></collision>\n'
    )


def torso_box(inertia: pin.Inertia) -> tuple[pin.SE3, tuple[float, float, float]]:
    """The uniform box of the torso's mass and principal moments, at its COM along its principal
    axes: (its placement in the torso frame, its sides [m], each at least :data:`MIN_BOX_SIDE`)."""
    com, rpy, moments = principal(inertia)
    m, total = max(float(inertia.mass), 1e-12), float(np.sum(moments))
    sides = [
        max(MIN_BOX_SIDE, float(np.sqrt(max(6.0 * (total - 2.0 * i) / m, 0.0)))) for i in moments
    ]
    return pin.SE3(pin.rpy.rpyToMatrix(rpy), com), (sides[0], sides[1], sides[2])


def cleaned_urdf(robot: ImportedRobot) -> str:
    """The cleaned 12-joint URDF text of ``robot`` (deterministic)."""
    model = robot.reduced
    torso = robot.base.actInv(model.inertias[1])
    out = [
        '<?xml version="1.0"?>\n',
        f"<!-- Cleaned by hsrwalk from {robot.spec.description}; do not edit. -->\n",
        f"<robot name={quoteattr(robot.spec.name)}>\n",
        MUJOCO_EXTENSION,
        '  <link name="torso">\n',
        _inertial(torso),
        _box(*torso_box(torso)),
        "  </link>\n",
    ]
    for side in SIDES:
        out.extend(_leg(robot, side))
    out.append("</robot>\n")
    return "".join(out)


def _leg(robot: ImportedRobot, side: Side) -> list[str]:
    """One leg's six joints and links, hip down, renamed to hsrwalk's names."""
    model, chain, p = robot.reduced, robot.chains[side], prefix(side)
    out: list[str] = []
    parent = "torso"
    for k, (role, name) in enumerate(zip(JOINT_ORDER, robot.joints[side], strict=True)):
        j = model.getJointId(name)
        place = model.jointPlacements[j]
        if k == 0:
            place = robot.base.actInv(place)
        child = f"{p}_{CHILD[role]}"
        iv = model.joints[j].idx_v
        i = k + (0 if side == SIDES[0] else len(JOINT_ORDER))
        if robot.spec.joint_zero_offsets and robot.spec.joint_zero_offsets[i] != 0.0:
            turn = pin.exp3(np.asarray(chain.axis[k]) * robot.spec.joint_zero_offsets[i])
            place = pin.SE3(place.rotation @ turn, place.translation)
        out.append(
            f'  <joint name="{p}_{role}" type="revolute"><parent link="{parent}"/>'
            f'<child link="{child}"/><origin xyz="{_v(place.translation)}" '
            f'rpy="{_v(pin.rpy.matrixToRpy(place.rotation))}"/><axis xyz="{_v(chain.axis[k])}"/>'
            f'<limit lower="{_n(chain.lower[k])}" upper="{_n(chain.upper[k])}" '
            f'effort="{_given(model.effortLimit[iv])}" '
            f'velocity="{_given(model.velocityLimit[iv])}"/>{_dynamics(robot, iv, i)}</joint>\n'
        )
        out.append(f'  <link name="{child}">\n')
        out.append(_inertial(model.inertias[j]))
        if role == "ankle_roll":
            out.append(_sole_box(robot, side))
        out.append("  </link>\n")
        parent = child
    return out


def _dynamics(robot: ImportedRobot, iv: int, i: int) -> str:
    """Leg joint ``i``'s ``<dynamics>`` element: the file's damping and friction (velocity index
    ``iv`` of the reduced model) times the spec's factors; none when the file gives neither (the
    text of a cleaned URDF before joint dynamics were kept, to the byte)."""
    spec, model = robot.spec, robot.reduced
    damping = float(model.damping[iv]) * (spec.joint_damping_scale or (1.0,) * 12)[i]
    friction = float(model.friction[iv]) * (spec.joint_friction_scale or (1.0,) * 12)[i]
    if damping == 0.0 and friction == 0.0:
        return ""
    return f'<dynamics damping="{_n(damping)}" friction="{_n(friction)}"/>'


def _sole_box(robot: ImportedRobot, side: Side) -> str:
    """The sole box in the foot link: the spec's rectangle, its bottom face on the sole frame."""
    sole = getattr(robot.spec.legs, side).sole
    frame = pin.SE3(robot.chains[side].sole_R, robot.chains[side].sole_p)
    centre = frame * pin.SE3(np.eye(3), np.array([0.0, 0.0, sole.thickness / 2]))
    return _box(centre, (sole.length, sole.width, sole.thickness))


def write_cleaned_urdf(robot: ImportedRobot, path: str | Path) -> Path:
    """Write the cleaned URDF of ``robot`` atomically to ``path`` and return it."""
    from hsrwalk.io import atomic_write_text

    return atomic_write_text(Path(path), cleaned_urdf(robot))


def sole_placement(robot: ImportedRobot, side: Side) -> pin.SE3:
    """The sole frame in the cleaned URDF's foot link (the ``ankle_roll`` joint's frame)."""
    return pin.SE3(robot.chains[side].sole_R, robot.chains[side].sole_p)
