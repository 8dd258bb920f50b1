"""The longest step a robot's legs reach in the double-support stance: what ``robot scale`` caps
the Froude-scaled step by where a robot's joint limits are tighter than HSR-IX's (Romeo's ankle
pitch, 30 degrees of dorsiflexion).

The stance is the walk's own reachability check's (:func:`hsrwalk.experiment.walk.check_reachable`):
the rear sole at x = 0, the front one at x = S, the soles the lateral step apart, the COM midway at
a height the walk plans in double support, solved by the walk's COM-tracking IK.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from hsrwalk.errors import HsrwalkError
from hsrwalk.robot.kinematics.ik import ComTrackingIK
from hsrwalk.robot.kinematics.rotations import Mat3
from hsrwalk.robot.model import RobotModel
from hsrwalk.robot.sides import Side
from hsrwalk.spec.robot import RobotSpec

Vec = NDArray[np.float64]

#: The bisection's resolution on the step length [m].
RESOLUTION = 1e-4


def stance_error(ik: ComTrackingIK, step: float, lateral: float, height: float) -> str | None:
    """Why the legs cannot stand with the soles ``step`` [m] apart along x and ``lateral`` [m]
    across, the COM midway at ``height`` [m]; None where they can."""
    feet: dict[Side, tuple[Vec, Mat3]] = {
        "left": (np.array([0.0, lateral / 2, 0.0]), np.eye(3)),
        "right": (np.array([step, -lateral / 2, 0.0]), np.eye(3)),
    }
    try:
        ik.solve(np.array([step / 2, 0.0, height]), np.eye(3), feet)
    except HsrwalkError as exc:
        return str(exc)
    return None


def longest_step(
    robot: RobotSpec, model: RobotModel, high: float, lateral: float, heights: tuple[float, ...]
) -> float:
    """The longest step [m] in 0 to ``high`` that the stance admits at every COM height of
    ``heights`` [m] (``high`` itself where it passes; 0 where no step does), to
    :data:`RESOLUTION`."""
    ik = ComTrackingIK(robot, model)

    def ok(step: float) -> bool:
        return all(stance_error(ik, step, lateral, z) is None for z in heights)

    if ok(high):
        return high
    lo, hi = 0.0, high
    if not ok(lo):
        return 0.0
    while hi - lo > RESOLUTION:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


#: The fraction of the largest reachable gait fraction ``robot scale`` writes (the stance check is
#: static: a walk sways, so it keeps this margin; Romeo's 11.1 cm scaled step passes the stance but
#: fails mid-walk on its ankle pitch limit).
REACH_MARGIN = 0.9
#: The gait fraction's bisection resolution [1].
FRACTION_RESOLUTION = 1e-3


def gait_fraction(
    robot: RobotSpec, model: RobotModel, step: float, lateral: float, dip: float
) -> float:
    """The largest fraction k in (0, 1] of the step ``step`` [m] and of the CPG's double-support
    COM dip ``dip`` [m] at which the legs stand both at the nominal COM height (constant height)
    and ``k dip`` below it (the CPG's lowest), soles ``k step`` along and ``lateral`` [m] across
    apart; 1 where the scaled gait passes, 0 where none does."""
    ik = ComTrackingIK(robot, model)
    zc = robot.nominal.com_height

    def ok(k: float) -> bool:
        return all(stance_error(ik, k * step, lateral, z) is None for z in (zc, zc - k * dip))

    if ok(1.0):
        return 1.0
    lo, hi = 0.0, 1.0
    while hi - lo > FRACTION_RESOLUTION:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo
