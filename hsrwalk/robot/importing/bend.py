"""A bent-knee standing posture for an imported biped whose file names none.

:func:`bent_posture` raises each sole (foot flat, as at the file's zero configuration) until the
leg's hip-ankle distance is :data:`BEND_REACH` of its reach, and moves both soles horizontally
under the whole-body COM, the base fixed: the numeric leg IK
(:func:`~hsrwalk.robot.kinematics.numeric_ik.leg_ik_numeric`) solves each leg, a few fixed-point iterations
centre the COM over the middle of the soles. The knee bends the way its limits let it bend most
(:func:`~hsrwalk.robot.kinematics.chain.rest_posture`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from hsrwalk.errors import RobotImportError
from hsrwalk.robot.kinematics.chain import LegChain, leg_chain, pack, rest_posture
from hsrwalk.robot.kinematics.numeric_ik import leg_ik_numeric
from hsrwalk.robot.kinematics.status import OK
from hsrwalk.robot.sides import SIDES, Side
from hsrwalk.spec.imported import ImportedRobotSpec

Vec = NDArray[np.float64]

#: The bent posture's hip-ankle distance as a fraction of the leg's reach.
BEND_REACH = 0.92
#: COM-centring iterations.
ITERATIONS = 8
#: Decimals of the returned angles [rad].
DECIMALS = 4


def bent_posture(spec: ImportedRobotSpec) -> dict[str, float]:
    """The twelve leg joints' angles [rad] of a bent-knee stance with the COM over the soles.

    Args:
        spec: The robot (its paths absolute), legs' joints named; its posture sets the other
            joints (they stay where it puts them).

    Raises:
        RobotImportError: A leg's IK finds no solution at :data:`BEND_REACH` of its reach.
    """
    from hsrwalk.robot.importing.imported import add_sole, load_description, posture

    full = load_description(spec)
    soles = {side: add_sole(full, side, getattr(spec.legs, side)) for side in SIDES}
    joints = {side: tuple(getattr(spec.legs, side).joints) for side in SIDES}
    legs = {n for side in SIDES for n in joints[side]}
    locked = [j for j in range(2, full.njoints) if full.names[j] not in legs]
    model = pin.buildReducedModel(full, locked, posture(full, spec))
    chains = {s: leg_chain(model, joints[s], soles[s], spec.knee_margin) for s in SIDES}
    data = model.createData()
    q = pin.neutral(model)
    pin.framesForwardKinematics(model, data, q)
    start = {s: data.oMf[model.getFrameId(soles[s])].copy() for s in SIDES}
    lift = {s: chains[s].extension * (1.0 - BEND_REACH) for s in SIDES}
    shift = np.zeros(3)
    angles = {s: rest_posture(chains[s]) for s in SIDES}
    for _ in range(ITERATIONS):
        for s in SIDES:
            target = start[s].translation + shift + np.array([0.0, 0.0, lift[s]])
            distance = _solve(chains[s], target, start[s].rotation, angles[s], s)
            lift[s] += distance - BEND_REACH * chains[s].reach
        q = _configuration(model, joints, angles)
        com = pin.centerOfMass(model, data, q)
        pin.framesForwardKinematics(model, data, q)
        middle = sum(data.oMf[model.getFrameId(soles[s])].translation for s in SIDES) / 2
        shift[:2] += (com - middle)[:2]
    return {
        name: round(float(a), DECIMALS) + 0.0
        for s in SIDES
        for name, a in zip(joints[s], angles[s], strict=True)
    }


def _solve(chain: LegChain, target: Vec, rotation: Vec, q: Vec, side: Side) -> float:
    """Solve one leg into ``q`` in place; its hip-ankle distance [m]."""
    status, distance, _ = leg_ik_numeric(
        np.zeros(3), np.eye(3), np.asarray(target, dtype=np.float64),
        np.asarray(rotation, dtype=np.float64), pack(chain), q,
    )  # fmt: skip
    if status != OK:
        raise RobotImportError(
            f"robot.posture: no bent-knee stance of the {side} leg at {BEND_REACH:.0%} of its "
            f"reach (leg IK status {status}): give --srdf/--state or posture.joints"
        )
    return float(distance)


def _configuration(model: pin.Model, joints: dict[Side, tuple[str, ...]], angles: dict) -> Vec:
    q = pin.neutral(model)
    for s in SIDES:
        for name, a in zip(joints[s], angles[s], strict=True):
            q[model.joints[model.getJointId(name)].idx_q] = a
    return np.asarray(q, dtype=np.float64)
