"""What the engines need of an imported biped: a parametric spec of its numbers and its model.

The engines, the IK and the sensors read a :class:`~hsrwalk.spec.robot.RobotSpec` (the sole
rectangle and its place in the foot link, the hip spacing, the nominal COM height, torque limits per
joint role) and a :class:`~hsrwalk.robot.model.RobotModel` (whose URDF text they load).
:func:`engine_inputs` gives both for an imported robot: the spec's numbers read from the reduced
model, the model built on the cleaned URDF (:func:`hsrwalk.robot.importing.cleaned.cleaned_urdf`), so the
engines simulate the file's bodies and the parametric spec only says where the soles are.

The sensors and the pads put a sole at ``(ankle_x_offset, 0, -ankle_height)`` in the foot link, turned
as the link: a sole frame turned in its foot link, or off its axis sideways, is refused. Thigh and
shank lengths are the chain's (hip centre to knee origin, knee origin to ankle centre); they matter
only where the chain is the closed form's layout, elsewhere the numeric IK reads the chain.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from hsrwalk.errors import RobotImportError
from hsrwalk.robot.importing.cleaned import cleaned_urdf, torso_box
from hsrwalk.robot.importing.imported import ImportedRobot
from hsrwalk.robot.kinematics.chain import GEOMETRY_TOL, KNEE, LegChain
from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.sides import SIDES, Side
from hsrwalk.spec.base import validate
from hsrwalk.spec.robot import JOINT_ORDER, RobotSpec

#: Link masses of the parametric spec's leg, by joint role (the link below each joint).
_MASS_KEYS = ("hip_yaw", "hip_roll", "thigh", "shank", "ankle", "foot")


def engine_inputs(robot: ImportedRobot) -> tuple[RobotSpec, RobotModel]:
    """The parametric spec of ``robot``'s numbers and its model on the cleaned URDF.

    Raises:
        RobotImportError: A sole frame is turned in its foot link or off its axis, the two soles
            differ, or a leg joint has no torque limit in the file.
    """
    spec = validate(RobotSpec, equivalent_data(robot), prefix="robot")
    return spec, RobotModel(spec, urdf=cleaned_urdf(robot))


def equivalent_data(robot: ImportedRobot) -> dict[str, object]:
    """The parametric spec's mapping (see the module's docstring)."""
    chain = robot.chains["left"]
    foot = _foot(robot)
    ankle_height = -float(chain.sole_p[2])
    thigh, shank = _lengths(chain)
    box, (depth, width, tall) = torso_box(robot.base.actInv(robot.reduced.inertias[1]))
    lever = robot.base.actInv(robot.reduced.inertias[1]).lever
    top = max(float(box.translation[2]) + tall / 2, 0.01)
    return {
        "name": robot.spec.name,
        "height": thigh + shank + ankle_height + top,
        "mass": robot.mass,
        "legs": {
            "thigh_length": thigh,
            "shank_length": shank,
            "ankle_height": ankle_height,
            "hip_spacing": 2.0 * abs(float(robot.base.actInv(chain.hip_base)[1])),
            "masses": _masses(robot, "left"),
            "right_masses": _masses(robot, "right"),
            "foot": foot,
        },
        "torso": {
            "width": width,
            "depth": depth,
            "com_height": max(float(lever[2]), 1e-6),
            "com_x": float(lever[0]),
            "com_y": float(lever[1]),
        },
        "joints": _limits(robot),
        "nominal": _nominal(robot),
        "knee_margin": robot.spec.knee_margin,
    }


def _foot(robot: ImportedRobot) -> dict[str, float]:
    """The sole box as the parametric spec places it; both soles alike, aligned, on the axis."""
    soles = []
    for side in SIDES:
        chain, sole = robot.chains[side], getattr(robot.spec.legs, side).sole
        turned = float(np.max(np.abs(chain.sole_R - np.eye(3))))
        if turned > GEOMETRY_TOL or abs(float(chain.sole_p[1])) > GEOMETRY_TOL:
            raise RobotImportError(
                f"robot.legs.{side}.sole: the engines need the sole frame aligned with the ankle "
                f"roll link and on its x-z plane, got a turn of {turned:.3g}, y "
                f"{float(chain.sole_p[1]):.3g} m"
            )
        soles.append((sole.length, sole.width, sole.thickness, *chain.sole_p[[0, 2]]))
    if np.max(np.abs(np.subtract(*soles))) > GEOMETRY_TOL:
        raise RobotImportError("robot.legs: the engines need the two soles alike, got two sizes")
    length, width, thickness, x, _ = soles[0]
    return {"length": length, "width": width, "thickness": thickness, "ankle_x_offset": float(x)}


def _lengths(chain: LegChain) -> tuple[float, float]:
    """(hip centre to knee origin, knee origin to ankle centre) [m], all joints at zero."""
    R, p = np.eye(3), np.zeros(3)
    origins = []
    for R_j, p_j in zip(chain.place_R, chain.place_p, strict=True):
        p = p + R @ p_j
        R = R @ R_j
        origins.append((R.copy(), p.copy()))
    knee = origins[KNEE][1]
    R4, p4 = origins[4]
    ankle = p4 + R4 @ chain.ankle
    return float(np.linalg.norm(knee - chain.hip_base)), float(np.linalg.norm(ankle - knee))


def _masses(robot: ImportedRobot, side: Side) -> dict[str, float]:
    """The leg's link masses [kg] (each joint's body in the reduced model)."""
    model = robot.reduced
    names = robot.joints[side]
    return {
        key: float(model.inertias[model.getJointId(n)].mass)
        for key, n in zip(_MASS_KEYS, names, strict=True)
    }


def _limits(robot: ImportedRobot) -> dict[str, dict[str, float]]:
    """Per joint role, the limits both legs admit (the tighter of the two)."""
    model = robot.reduced
    out: dict[str, dict[str, float]] = {}
    for k, role in enumerate(JOINT_ORDER):
        ids = [model.getJointId(robot.joints[side][k]) for side in SIDES]
        iv = [model.joints[j].idx_v for j in ids]
        torque = min(float(model.effortLimit[i]) for i in iv)
        if not 0.0 < torque < np.inf:
            raise RobotImportError(
                f"robot.legs: joint {robot.joints['left'][k]} ({role}) has no torque limit in "
                "the file; the engines need one"
            )
        velocity = min(float(model.velocityLimit[i]) for i in iv)
        out[role] = {
            "lower": max(float(robot.chains[side].lower[k]) for side in SIDES),
            "upper": min(float(robot.chains[side].upper[k]) for side in SIDES),
            "velocity": velocity if 0.0 < velocity < np.inf else 1e3,
            "torque": torque,
        }
    return out


def _nominal(robot: ImportedRobot) -> dict[str, float]:
    """The nominal COM height (the spec's, else the posture's above the soles) and foot spacing."""
    model, data = robot.reduced, robot.reduced.createData()
    q = robot.q_reduced(robot.q_stand)
    com = pin.centerOfMass(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    left, right = (data.oMf[model.getFrameId(robot.soles[s])] for s in SIDES)
    height = robot.spec.posture.com_height or float(left.actInv(com)[2])
    spacing = float(np.linalg.norm(left.actInv(right.translation)[:2]))
    return {"com_height": height, "foot_spacing": spacing}


def check_walkable(spec: RobotSpec, model: RobotModel) -> None:
    """The checks the walk's set-up runs, before any walk: the COM-tracking IK's start-up probe
    (the hips at :data:`~hsrwalk.robot.kinematics.ik.PROBE_REACH` of the leg length above the
    soles) and its solution at the nominal COM in the nominal stance.

    Raises:
        RobotImportError: One line naming the step, the leg and what to edit.
    """
    from hsrwalk.errors import HsrwalkError
    from hsrwalk.robot.kinematics.ik import ComTrackingIK, standing_feet

    fix = "edit posture.joints (or posture.srdf/state) or the leg joints' limits in the file"
    try:
        ik = ComTrackingIK(spec, model)
    except HsrwalkError as exc:
        raise RobotImportError(
            f"robot: the walk's IK probe (hips at 92% of the leg length) fails: {exc}: {fix}"
        ) from None
    com = np.array([0.0, 0.0, spec.nominal.com_height])
    try:
        ik.solve(com, np.eye(3), standing_feet(spec))
    except HsrwalkError as exc:
        raise RobotImportError(
            f"robot.posture.com_height: the walk's IK cannot hold the COM at "
            f"{spec.nominal.com_height:.4f} m in the nominal stance: {exc}: edit "
            "posture.com_height or posture.joints"
        ) from None
