"""Compiled (numba) kernels of the per-sample kinematics: leg IK, chain COM and COM tracking.

These run several times per 5 ms control sample, thousands of samples per walk and thousands of walks
per optimisation, so they are compiled: a COM-tracking solve costs a few microseconds instead of the
~150 us of the same arithmetic in Python. The arithmetic is plain IEEE double precision (no fastmath),
so it is deterministic. :mod:`hsrwalk.robot.kinematics.ik` wraps them in the public API; the chain data come from
the pinocchio model (:meth:`hsrwalk.robot.model.RobotModel.chain`), and a test holds
:func:`chain_com` equal to pinocchio's ``centerOfMass``.

Set ``NUMBA_DISABLE_JIT=1`` to run them as plain Python (for debugging; much slower).

Status codes returned by :func:`leg_ik` and :func:`track_com` (:mod:`hsrwalk.robot.kinematics.status`, here
too): :data:`OK`, :data:`STRETCHED` (the hip-ankle distance reached the knee-stretch limit) and
:data:`FOLDED` (closer than |thigh - shank|); the numeric IK of any leg adds :data:`LIMITED` and
:data:`UNCONVERGED`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hsrwalk.robot.kinematics.numeric_track import track_com_numeric
from hsrwalk.robot.kinematics.status import FOLDED, LIMITED, OK, STRETCHED, UNCONVERGED  # noqa: F401 (here too)
from hsrwalk.robot.kinematics.tree_com import chain_com, world_com

# Leg parameters, in this order, in the ``leg`` array the kernels take.
LEG_A, LEG_B, LEG_HALF_SPACING, LEG_ANKLE_X, LEG_ANKLE_HEIGHT, LEG_LIMIT, LEG_MIN = range(7)


@njit(cache=True)
def leg_ik(sign, p_torso, R_torso, p_sole, R_sole, leg, q_out):
    """Closed-form IK of one leg (Kajita et al. 2014, sec. 2.5), written into ``q_out[0:6]``.

    Args:
        sign: +1 for the left leg (hip at +y), -1 for the right.
        p_torso: Torso origin in the world [m], shape (3,).
        R_torso: Torso orientation, (3, 3).
        p_sole: Sole frame origin (sole centre, bottom face) in the world [m], (3,).
        R_sole: Sole frame orientation, (3, 3).
        leg: Leg parameters in the ``LEG_*`` order [m].
        q_out: Output, hip yaw, hip roll, hip pitch, knee, ankle pitch, ankle roll [rad].

    Returns:
        (status, hip-ankle distance C [m]).
    """
    A, B = leg[LEG_A], leg[LEG_B]
    hy = sign * leg[LEG_HALF_SPACING]
    ax, ah = -leg[LEG_ANKLE_X], leg[LEG_ANKLE_HEIGHT]
    d0 = p_torso[0] + R_torso[0, 1] * hy - (p_sole[0] + R_sole[0, 0] * ax + R_sole[0, 2] * ah)
    d1 = p_torso[1] + R_torso[1, 1] * hy - (p_sole[1] + R_sole[1, 0] * ax + R_sole[1, 2] * ah)
    d2 = p_torso[2] + R_torso[2, 1] * hy - (p_sole[2] + R_sole[2, 0] * ax + R_sole[2, 2] * ah)
    # the hip seen from the ankle, in the sole frame
    r0 = R_sole[0, 0] * d0 + R_sole[1, 0] * d1 + R_sole[2, 0] * d2
    r1 = R_sole[0, 1] * d0 + R_sole[1, 1] * d1 + R_sole[2, 1] * d2
    r2 = R_sole[0, 2] * d0 + R_sole[1, 2] * d1 + R_sole[2, 2] * d2
    C = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
    if leg[LEG_LIMIT] <= C:
        return STRETCHED, C
    if leg[LEG_MIN] >= C:
        return FOLDED, C
    cos_knee = (C * C - A * A - B * B) / (2 * A * B)
    q4 = math.acos(max(-1.0, min(1.0, cos_knee)))
    q6 = math.atan2(r1, r2)
    alpha = math.atan2(A * math.sin(q4), A * math.cos(q4) + B)
    q5 = -math.atan2(r0, math.copysign(math.hypot(r1, r2), r2)) - alpha
    # R = R_torso^T R_sole Rx(-q6) Ry(-(q4 + q5)) is the hip's yaw-roll-pitch rotation; only the
    # entries that the hip angles need are formed
    cx, sx = math.cos(-q6), math.sin(-q6)
    cy, sy = math.cos(-(q4 + q5)), math.sin(-(q4 + q5))
    R01 = R11 = R20 = R21 = R22 = 0.0
    for i in range(3):
        m0 = (
            R_torso[0, i] * R_sole[0, 0]
            + R_torso[1, i] * R_sole[1, 0]
            + R_torso[2, i] * R_sole[2, 0]
        )
        m1 = (
            R_torso[0, i] * R_sole[0, 1]
            + R_torso[1, i] * R_sole[1, 1]
            + R_torso[2, i] * R_sole[2, 1]
        )
        m2 = (
            R_torso[0, i] * R_sole[0, 2]
            + R_torso[1, i] * R_sole[1, 2]
            + R_torso[2, i] * R_sole[2, 2]
        )
        t1 = m1 * cx + m2 * sx  # column 1 of M Rx(-q6)
        t2 = m2 * cx - m1 * sx  # column 2
        if i == 0:
            R01 = t1
        elif i == 1:
            R11 = t1
        else:
            R21 = t1
            R20 = m0 * cy - t2 * sy
            R22 = m0 * sy + t2 * cy
    q1 = math.atan2(-R01, R11)
    s1, c1 = math.sin(q1), math.cos(q1)
    q_out[0] = q1
    q_out[1] = math.atan2(R21, -s1 * R01 + c1 * R11)
    q_out[2] = math.atan2(-R20, R22)
    q_out[3] = q4
    q_out[4] = q5
    q_out[5] = q6
    return OK, C


@njit(cache=True)
def track_com(
    com,
    R_torso,
    p_left,
    R_left,
    p_right,
    R_right,
    p_start,
    gain,
    tol,
    max_iter,
    leg,
    parent,
    axis,
    axis_vec,
    place_R,
    place_p,
    mass,
    lever,
    numeric,
    legs,
    q_out,
    p_out,
    c_out,
):
    """Fixed-point COM tracking: legs in closed form or numerically, torso moved by ``gain * COM error``.

    Each pass solves both legs (left into ``q_out[0:6]``, right into ``q_out[6:12]``) for the torso at
    ``p_out``, computes the world COM ``p + R_torso @ com_local(q)`` into ``c_out`` and stops once every
    component of the error is below ``tol`` [m]; after ``max_iter`` passes the last torso correction
    is applied and the legs solved once more; the legs by :func:`leg_ik` with ``leg`` (``q_out`` is
    only written). With ``numeric``, the legs are the packed chains ``legs[0]`` (left) and
    ``legs[1]`` (:func:`~hsrwalk.robot.kinematics.chain.pack`), warm-started from ``q_out`` as it comes in, and
    the passes are :func:`~hsrwalk.robot.kinematics.numeric_track.track_com_numeric`'s, one LM step per leg
    each, towards the same fixed point.

    Returns:
        (status, passes, side of a failing leg (0 left, 1 right), its hip-ankle distance [m],
        largest stretch ratio C / (A + B) [1], A + B the leg's full extension).
    """
    if numeric:
        targets_p, targets_R = np.empty((2, 3)), np.empty((2, 3, 3))
        targets_p[0], targets_p[1], targets_R[0], targets_R[1] = p_left, p_right, R_left, R_right
        return track_com_numeric(
            com, R_torso, targets_p, targets_R, p_start, gain, tol, max_iter, mass, lever, legs,
            q_out, p_out, c_out,
        )  # fmt: skip
    local = np.empty(3)
    n = q_out.shape[0]
    Rw = np.empty((n + 1, 3, 3))
    pw = np.empty((n + 1, 3))
    reach = leg[LEG_A] + leg[LEG_B]
    for i in range(3):
        p_out[i] = p_start[i]
    for it in range(1, max_iter + 2):
        status, c_l = leg_ik(1.0, p_out, R_torso, p_left, R_left, leg, q_out[0:6])
        if status != OK:
            return status, it, 0, c_l, c_l / reach
        status, c_r = leg_ik(-1.0, p_out, R_torso, p_right, R_right, leg, q_out[6:12])
        if status != OK:
            return status, it, 1, c_r, c_r / reach
        chain_com(q_out, parent, axis, axis_vec, place_R, place_p, mass, lever, Rw, pw, local)
        worst = world_com(p_out, R_torso, local, com, c_out)
        stretch = max(c_l / reach, c_r / reach)
        if worst < tol or it > max_iter:
            return OK, min(it, max_iter), 0, 0.0, stretch
        for i in range(3):
            p_out[i] = p_out[i] + gain[i] * (com[i] - c_out[i])
    return OK, max_iter, 0, 0.0, 0.0
