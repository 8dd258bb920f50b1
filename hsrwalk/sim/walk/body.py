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

from hsrwalk.robot.kinematics import kernels
from hsrwalk.robot.kinematics.ik import BodySolution, IkArgs
from hsrwalk.robot.kinematics.rotations import rot_z_into
from hsrwalk.robot.sides import SIDES
from hsrwalk.sim.engines.engine import Engine

Vec = NDArray[np.float64]

#: The tracker's state between samples: the last torso origin [m] and COM target [m]; for numeric
#: legs also the torso's offset from the COM target [m] and the joint angles [rad] a sample before.
TRACKER = np.dtype(
    [
        ("p_torso", np.float64, 3),
        ("com_prev", np.float64, 3),
        ("offset_prev", np.float64, 3),
        ("q_prev", np.float64, 12),
    ]
)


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
        ik: :class:`~hsrwalk.robot.kinematics.ik.IkArgs`.
        tracker: The :data:`TRACKER` record, moved on when the IK succeeds.
        b: :class:`IkBuffers`.

    Returns:
        (status, side of a failing leg, its hip-ankle distance [m], passes, stretch ratio [1]), as
        :func:`~hsrwalk.robot.kinematics.kernels.track_com`.
    """
    left, right = row.feet[0], row.feet[1]
    b.p_left[:], b.p_right[:] = left.pos, right.pos
    rot_z_into(left.yaw, b.R_left)
    rot_z_into(right.yaw, b.R_right)
    rot_z_into((left.yaw + right.yaw) / 2, b.R_torso)
    for i in range(3):
        b.guess[i] = tracker.p_torso[i] + (com[i] - tracker.com_prev[i])
    if ik.numeric:
        _extrapolate(com, tracker, b)
    status, it, side, distance, stretch = kernels.track_com(
        com, b.R_torso, b.p_left, b.R_left, b.p_right, b.R_right, b.guess, ik.gain, ik.tol,
        ik.max_iter, ik.leg, ik.parent, ik.axis, ik.axis_vec, ik.place_R, ik.place_p, ik.mass,
        ik.lever, ik.numeric, ik.legs, b.q, b.p_torso, b.com,
    )  # fmt: skip
    if status == kernels.OK:
        for i in range(3):
            tracker.offset_prev[i] = tracker.p_torso[i] - tracker.com_prev[i]
        tracker.p_torso[:], tracker.com_prev[:] = b.p_torso, com
    return status, side, distance, it, stretch


#: The shares of a COM shift the legs cannot reach that :func:`track_reachable` tries, largest
#: first (0: the unshifted reference, the plan's own).
REACH_SHARES = (0.75, 0.5, 0.25, 0.0)


@njit(cache=True)
def track_reachable(row, com, shift, shift_rate, ik, tracker, b):
    """:func:`track_sample` of a COM target ``com`` [m] that holds a stabilizer's ``shift``
    (x, y) [m]; where it puts a leg at the knee-stretch singularity, the shift shrinks to the
    largest of :data:`REACH_SHARES` the legs reach, each try from the same start. On success
    ``com`` and ``shift`` hold the share taken, and ``shift_rate`` [m/s] is zeroed (the shift
    saturates, as :func:`~hsrwalk.balance.dcm.com_shift` does at its limit).

    Returns:
        As :func:`track_sample`: the last try's on failure.
    """
    q0 = b.q.copy()
    result = track_sample(row, com, ik, tracker, b)
    if result[0] != kernels.STRETCHED:
        return result
    full = com.copy()
    for k in REACH_SHARES:
        b.q[:] = q0
        for i in range(2):
            com[i] = full[i] - (1.0 - k) * shift[i]
        result = track_sample(row, com, ik, tracker, b)
        if result[0] == kernels.OK:
            for i in range(2):
                shift[i] *= k
                shift_rate[i] = 0.0
            return result
        if result[0] != kernels.STRETCHED:
            break
    com[:] = full
    return result


@njit(cache=True)
def _extrapolate(com: Vec, tracker, b) -> None:
    """Numeric legs start from the last two samples extrapolated linearly: the angles ``b.q`` [rad]
    and the torso's offset from the COM target [m] (into ``b.guess``). Each pass of their tracking
    takes one LM step per leg (:mod:`hsrwalk.robot.kinematics.numeric_track`), so a start closer to the
    solution saves passes (3.7 against 4.9 a sample on JVRC-1's walk). The closed form solves the
    legs from any start; its passes keep the first-order guess."""
    for i in range(3):
        offset = tracker.p_torso[i] - tracker.com_prev[i]
        b.guess[i] = com[i] + (2.0 * offset - tracker.offset_prev[i])
    for j in range(b.q.shape[0]):
        q = b.q[j]
        b.q[j] = 2.0 * q - tracker.q_prev[j]
        tracker.q_prev[j] = q


def new_tracker(world: Engine) -> tuple[np.void, IkBuffers]:
    """A :data:`TRACKER` record and :class:`IkBuffers` at the world's nominal posture: both samples
    of the history are the nominal one, so the first extrapolation is the nominal posture itself."""
    state = np.zeros(1, TRACKER)[0]
    nominal = world.nominal
    state["p_torso"], state["com_prev"] = nominal.p_torso, nominal.com
    state["offset_prev"], state["q_prev"] = nominal.p_torso - nominal.com, nominal.q
    return state, ik_buffers(nominal.q)


class BodyTracker:
    """The COM-tracking IK along the walk (:func:`track_sample`).

    Args:
        world: The engine (its IK and nominal posture).
    """

    def __init__(self, world: Engine) -> None:
        self.ik = world.ik
        self.args: IkArgs = world.ik.args
        self.state, self.buffers = new_tracker(world)

    def solve(self, row: np.void, com: Vec, balance: np.void | None = None) -> BodySolution:
        """Joint angles that put the COM at ``com`` [m] with the soles where ``row`` plans them;
        with a stabilizer's record ``balance`` whose shift ``com`` holds, the shift saturates at
        the legs' reach (:func:`track_reachable`; ``com`` and the record then hold the share
        taken).

        Raises:
            WorkspaceBoundaryError: A leg reaches the knee-stretch singularity.
            FoldLimitError: A leg folds beyond its reach.
        """
        com = np.ascontiguousarray(com, dtype=np.float64)  # the caller's own when it is one
        if balance is None:
            status, side, distance, it, stretch = track_sample(
                row, com, self.args, self.state, self.buffers
            )
        else:
            status, side, distance, it, stretch = track_reachable(
                row, com, balance["offset"], balance["offset_vel"], self.args, self.state,
                self.buffers,
            )  # fmt: skip
        if status != kernels.OK:
            raise self.ik.leg.error(status, SIDES[side], distance)
        b = self.buffers
        return BodySolution(b.q.copy(), b.p_torso.copy(), b.com.copy(), stretch, it)
