"""The COM-tracking IK along a walk, warm-started from the last sample's torso.

:func:`track_sample` puts the whole-body COM on a sample's target with the soles where the
pattern plans them (the torso upright, at the mean of the two soles' yaws), starting the passes at
the last torso position moved by the COM target's change (the torso moves about as the COM target
does: predicting it so saves passes). :class:`BodyTracker` is its Python face for the rollout; the
compiled walk loop calls the kernel itself.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.robot import kernels
from hsrwalk.robot.ik import BodySolution, IkArgs
from hsrwalk.robot.rotations import rot_z_into
from hsrwalk.robot.sides import SIDES
from hsrwalk.sim.engine import Engine

Vec = NDArray[np.float64]

#: The tracker's state between samples: the last torso origin [m] and COM target [m].
TRACKER = np.dtype([("p_torso", np.float64, 3), ("com_prev", np.float64, 3)])


class IkBuffers(NamedTuple):
    """Work arrays of :func:`track_sample`: the soles' positions [m] and rotations, the torso's
    rotation and first guess [m], and the outputs: torso origin [m], COM reached [m], the 12 joint
    angles [rad]."""

    p_left: Vec
    p_right: Vec
    R_left: Vec
    R_right: Vec
    R_torso: Vec
    guess: Vec
    p_torso: Vec
    com: Vec
    q: Vec


def ik_buffers(q: Vec | None = None) -> IkBuffers:
    """Fresh :class:`IkBuffers`, the joint angles at ``q`` [rad] (e.g. the nominal posture's, where
    a numeric leg IK starts; default zeros)."""
    v, m = (lambda: np.zeros(3)), (lambda: np.zeros((3, 3)))
    angles = np.zeros(12) if q is None else np.array(q, dtype=np.float64)
    return IkBuffers(v(), v(), m(), m(), m(), v(), v(), v(), angles)


@njit(cache=True)
def track_sample(row, com: Vec, ik, tracker, b) -> tuple[int, int, float, int, float]:
    """Joint angles that put the COM at ``com`` [m] with the soles of the pattern's ``row`` (a
    :data:`~hsrwalk.gait.kernels.SAMPLE` record, the swing sole lifted), into ``b.q`` (where a
    numeric leg IK starts from: the last sample's angles).

    Args:
        row: The sample.
        com: The COM target [m].
        ik: :class:`~hsrwalk.robot.ik.IkArgs`.
        tracker: The :data:`TRACKER` record, moved on when the IK succeeds.
        b: :class:`IkBuffers`.

    Returns:
        (status, side of a failing leg, its hip-ankle distance [m], passes, stretch ratio [1]), as
        :func:`~hsrwalk.robot.kernels.track_com`.
    """
    left, right = row.feet[0], row.feet[1]
    b.p_left[:], b.p_right[:] = left.pos, right.pos
    rot_z_into(left.yaw, b.R_left)
    rot_z_into(right.yaw, b.R_right)
    rot_z_into((left.yaw + right.yaw) / 2, b.R_torso)
    for i in range(3):
        b.guess[i] = tracker.p_torso[i] + (com[i] - tracker.com_prev[i])
    status, it, side, distance, stretch = kernels.track_com(
        com, b.R_torso, b.p_left, b.R_left, b.p_right, b.R_right, b.guess, ik.gain, ik.tol,
        ik.max_iter, ik.leg, ik.parent, ik.axis, ik.axis_vec, ik.place_R, ik.place_p, ik.mass,
        ik.lever, ik.numeric, ik.legs, b.q, b.p_torso, b.com,
    )  # fmt: skip
    if status == kernels.OK:
        tracker.p_torso[:], tracker.com_prev[:] = b.p_torso, com
    return status, side, distance, it, stretch


class BodyTracker:
    """The COM-tracking IK along the walk (:func:`track_sample`).

    Args:
        world: The engine (its IK and nominal posture).
    """

    def __init__(self, world: Engine) -> None:
        self.ik = world.ik
        self.args: IkArgs = world.ik.args
        self.state = np.zeros(1, TRACKER)[0]
        self.state["p_torso"], self.state["com_prev"] = world.nominal.p_torso, world.nominal.com
        self.buffers = ik_buffers(world.nominal.q)

    def solve(self, row: np.void, com: Vec) -> BodySolution:
        """Joint angles that put the COM at ``com`` [m] with the soles where ``row`` plans them.

        Raises:
            WorkspaceBoundaryError: A leg reaches the knee-stretch singularity.
            FoldLimitError: A leg folds beyond its reach.
        """
        com = np.ascontiguousarray(com, dtype=np.float64)
        status, side, distance, it, stretch = track_sample(
            row, com, self.args, self.state, self.buffers
        )
        if status != kernels.OK:
            raise self.ik.leg.error(status, SIDES[side], distance)
        b = self.buffers
        return BodySolution(b.q.copy(), b.p_torso.copy(), b.com.copy(), stretch, it)
