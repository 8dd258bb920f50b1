"""COM tracking with numeric legs: one Levenberg-Marquardt step per leg per pass, the torso moved
between them.

The closed-form tracking (:func:`hsrwalk.robot.kinematics.kernels.track_com`) solves both legs exactly in every
pass and then moves the torso by ``gain * COM error``. Solving a numeric leg exactly in every pass
would cost two or three LM steps each (:func:`~hsrwalk.robot.kinematics.numeric_ik.leg_ik_numeric`), most of
them spent converging to a torso position that the next pass moves again. Here the two iterations
run interleaved, towards the same fixed point: each pass takes the legs' forward kinematics, stops
once both soles are within :data:`~hsrwalk.robot.kinematics.numeric_ik.POSE_TOL` of their targets and the
COM within ``tol``, and otherwise moves the torso and takes one LM step per leg.

Moving the torso by ``dp`` translates every joint frame of a leg by ``dp``: the sole's position error
becomes ``e - dp`` exactly, its rotation error and the geometric Jacobian do not change. So the step
after the torso move needs no second forward kinematics.

The knee-stretch and fold checks are :func:`~hsrwalk.robot.kinematics.numeric_ik.leg_ik_numeric`'s, made in
every pass at that pass's torso (and, where the hip axes do not meet, on the solution too).
Plain IEEE double precision, no fastmath: deterministic.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from hsrwalk.robot.kinematics.chain import SIZES
from hsrwalk.robot.kinematics.numeric_ik import (
    MAX_ITER,
    POSE_TOL,
    at_limit,
    centred,
    hip_ankle_distance,
    leg_fk,
    lm_update,
    pose_error,
    reach_status,
    solution_distance,
)
from hsrwalk.robot.kinematics.status import LIMITED, OK, UNCONVERGED

#: The size of :func:`track_com_numeric`'s work space [float64s].
WORK = 263


@njit(cache=True)
def _work():
    """The work arrays of :func:`track_com_numeric`, views of one zeroed allocation (it costs a few
    percent of a sample otherwise): (Rw, pw, ps, Rs, e, J, A, C, dq, dp)."""
    w = np.zeros(WORK)
    Rw, pw = w[0:108].reshape((2, 6, 3, 3)), w[108:144].reshape((2, 6, 3))
    ps, Rs = w[144:150].reshape((2, 3)), w[150:168].reshape((2, 3, 3))
    e, J, A = w[168:180].reshape((2, 6)), w[180:216].reshape((6, 6)), w[216:252].reshape((6, 6))
    return Rw, pw, ps, Rs, e, J, A, w[252:254], w[254:260], w[260:263]


@njit(cache=True)
def _legs_state(legs, p, R, targets_p, targets_R, q, Rw, pw, ps, Rs, e, C):
    """Both legs' forward kinematics at torso (p [m], R) and angles ``q`` [rad]: the joint frames,
    soles, pose errors ``e`` and hip-ankle distances ``C`` [m] into the work arrays.

    Returns:
        (status, failing side, largest pose error [m or rad]).
    """
    worst = 0.0
    for s in range(2):
        chain, qs = legs[s], q[6 * s : 6 * s + 6]
        leg_fk(chain, qs, p, R, Rw[s], pw[s], ps[s], Rs[s])
        C[s] = hip_ankle_distance(chain, p, R, Rw[s], pw[s], targets_p[s], targets_R[s])
        status = reach_status(chain, C[s])
        if status != OK:
            return status, s, 0.0
        pose_error(targets_p[s], targets_R[s], ps[s], Rs[s], e[s])
        for i in range(6):
            worst = max(worst, abs(e[s, i]))
    return OK, 0, worst


@njit(cache=True)
def legs_com(p, R, Rw, pw, mass, lever, com, out):
    """out <- the world COM [m] of the torso at (p [m], R) and the legs' joint frames ``Rw``, ``pw``
    [m] (:func:`_legs_state`'s), body ``1 + 6 s + j`` on leg ``s``'s joint ``j`` as in
    :func:`~hsrwalk.robot.kinematics.tree_com.chain_com`'s tree (a tree of the two legs alone: the model's
    joints are the twelve, :meth:`~hsrwalk.robot.model.RobotModel.chain`); returns the largest
    component of ``|com - out|`` [m].

    The legs' frames are the pass's forward kinematics already, so this spares the tree's.
    """
    total = mass[0]
    for i in range(3):
        out[i] = mass[0] * (
            p[i] + R[i, 0] * lever[0, 0] + R[i, 1] * lever[0, 1] + R[i, 2] * lever[0, 2]
        )
    for s in range(2):
        for j in range(6):
            b = 1 + 6 * s + j
            m, F, o, c = mass[b], Rw[s, j], pw[s, j], lever[b]
            total += m
            for i in range(3):
                out[i] += m * (o[i] + F[i, 0] * c[0] + F[i, 1] * c[1] + F[i, 2] * c[2])
    worst = 0.0
    for i in range(3):
        out[i] /= total
        worst = max(worst, abs(com[i] - out[i]))
    return worst


@njit(cache=True)
def _solution_status(legs, Rw, pw, C):
    """Where the hip axes do not meet: the reach check on the solution's own hip-ankle distance
    (into ``C`` [m]). Returns (status, failing side)."""
    for s in range(2):
        if not centred(legs[s]):
            C[s] = solution_distance(legs[s], Rw[s], pw[s])
            status = reach_status(legs[s], C[s])
            if status != OK:
                return status, s
    return OK, 0


@njit(cache=True)
def track_com_numeric(
    com,
    R_torso,
    targets_p,
    targets_R,
    p_start,
    gain,
    tol,
    max_iter,
    mass,
    lever,
    legs,
    q_out,
    p_out,
    c_out,
):
    """COM tracking of a robot whose legs are solved numerically (the module's interleaved passes).

    Args:
        com: COM target in the world [m], (3,).
        R_torso: Torso orientation, (3, 3).
        targets_p: Sole targets, left then right, in the world [m], (2, 3).
        targets_R: Their orientations, (2, 3, 3).
        p_start: The torso's first position [m], (3,).
        gain: Torso move per COM error, per axis [1], (3,).
        tol: COM error at which the passes stop [m].
        max_iter: Passes that move the torso; after them the legs alone converge, in at most
            :data:`~hsrwalk.robot.kinematics.numeric_ik.MAX_ITER` more.
        mass: The bodies' masses, torso first [kg], (13,) (:func:`legs_com`).
        lever: Their COMs in their joint frames [m], (13, 3).
        legs: The packed chains, left then right, (2, CHAIN_ROWS, 3).
        q_out: The warm start on entry, the 12 joint angles on return [rad].
        p_out: The torso origin reached [m], (3,).
        c_out: The COM reached [m], (3,).

    Returns:
        As :func:`hsrwalk.robot.kinematics.kernels.track_com`: (status, passes that moved the torso, failing
        side, its hip-ankle distance [m], largest stretch ratio C / the leg's full extension [1]).
    """
    Rw, pw, ps, Rs, e, J, A, C, dq, dp = _work()
    extension = (legs[0, SIZES, 0], legs[1, SIZES, 0])
    p_out[:] = p_start
    for it in range(1, max_iter + MAX_ITER + 1):
        status, side, worst = _legs_state(
            legs, p_out, R_torso, targets_p, targets_R, q_out, Rw, pw, ps, Rs, e, C
        )
        if status != OK:
            return status, min(it, max_iter), side, C[side], C[side] / extension[side]
        off = legs_com(p_out, R_torso, Rw, pw, mass, lever, com, c_out)
        moving = it <= max_iter
        if worst < POSE_TOL and (off < tol or not moving):
            status, side = _solution_status(legs, Rw, pw, C)
            if status != OK:
                return status, min(it, max_iter), side, C[side], C[side] / extension[side]
            return OK, min(it, max_iter), 0, 0.0, max(C[0] / extension[0], C[1] / extension[1])
        for i in range(3):
            dp[i] = gain[i] * (com[i] - c_out[i]) if moving else 0.0
        for s in range(2):
            for i in range(3):
                e[s, i] -= dp[i]
            lm_update(legs[s], Rw[s], pw[s], ps[s], e[s], J, dq, A, q_out[6 * s : 6 * s + 6])
        for i in range(3):
            p_out[i] += dp[i]
    side = 0 if np.abs(e[0]).max() >= np.abs(e[1]).max() else 1
    limited = at_limit(legs[side], q_out[6 * side : 6 * side + 6])
    status = LIMITED if limited else UNCONVERGED
    return status, max_iter, side, C[side], C[side] / extension[side]
