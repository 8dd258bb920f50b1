"""Compiled (numba) kernels of the per-sample kinematics: leg IK, chain COM and COM tracking.

These run several times per 5 ms control sample, thousands of samples per walk and thousands of walks
per optimisation, so they are compiled: a COM-tracking solve costs a few microseconds instead of the
~150 us of the same arithmetic in Python. The arithmetic is plain IEEE double precision (no fastmath),
so it is deterministic. :mod:`hsrwalk.robot.ik` wraps them in the public API; the chain data come from
the pinocchio model (:meth:`hsrwalk.robot.model.RobotModel.chain`), and a test holds
:func:`chain_com` equal to pinocchio's ``centerOfMass``.

Set ``NUMBA_DISABLE_JIT=1`` to run them as plain Python (for debugging; much slower).

Status codes returned by :func:`leg_ik` and :func:`track_com` (:mod:`hsrwalk.robot.status`, here
too): :data:`OK`, :data:`STRETCHED` (the hip-ankle distance reached the knee-stretch limit) and
:data:`FOLDED` (closer than |thigh - shank|); the numeric IK of any leg adds :data:`LIMITED` and
:data:`UNCONVERGED`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hsrwalk.robot.chain import SIZES
from hsrwalk.robot.numeric_ik import leg_ik_numeric
from hsrwalk.robot.rotations import turn_about
from hsrwalk.robot.status import FOLDED, LIMITED, OK, STRETCHED, UNCONVERGED  # noqa: F401 (here too)

# Leg parameters, in this order, in the ``leg`` array the kernels take.
LEG_A, LEG_B, LEG_HALF_SPACING, LEG_ANKLE_X, LEG_ANKLE_HEIGHT, LEG_LIMIT, LEG_MIN = range(7)


@njit(cache=True)
def _rotate_columns(R, axis, t):
    """R <- R @ (rotation by ``t`` [rad] about x (0), y (1) or z (2)), in place."""
    c, s = math.cos(t), math.sin(t)
    i, j = (1, 2) if axis == 0 else (2, 0) if axis == 1 else (0, 1)
    for r in range(3):
        a, b = R[r, i], R[r, j]
        R[r, i] = a * c + b * s
        R[r, j] = b * c - a * s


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
def chain_com(q, parent, axis, axis_vec, place_R, place_p, mass, lever, Rw, pw, out):
    """Whole-body COM in the root (torso) frame of a tree of revolute joints, into ``out`` [m].

    Body 0 is the root, fixed at the identity; body ``j >= 1`` hangs on revolute joint ``j - 1`` with
    angle ``q[j - 1]``, whose frame is ``parent frame * placement * rotation about its axis``.

    Args:
        q: Joint angles [rad], (n,).
        parent: Parent body of each joint's body (0 is the root), (n,), parents before children.
        axis: Joint axis, 0/1/2 for x/y/z (turned by :func:`_rotate_columns`), 3 for any other
            (``axis_vec``, turned by Rodrigues' formula), (n,).
        axis_vec: Joint axes as unit vectors in their joint frames, (n, 3).
        place_R: Joint placement rotations in the parent frame, (n, 3, 3).
        place_p: Joint placement translations in the parent frame [m], (n, 3).
        mass: Body masses, root first [kg], (n + 1,).
        lever: Body COMs in their joint frames, root first [m], (n + 1, 3).
        Rw: Work space, the body rotations (n + 1, 3, 3).
        pw: Work space, the body origins [m], (n + 1, 3).
        out: Output (3,).
    """
    n = q.shape[0]
    total = mass[0]
    for i in range(3):
        for k in range(3):
            Rw[0, i, k] = 1.0 if i == k else 0.0
        pw[0, i] = 0.0
        out[i] = mass[0] * lever[0, i]
    for j in range(n):
        b = j + 1
        a = parent[j]
        for i in range(3):
            pw[b, i] = (
                pw[a, i]
                + Rw[a, i, 0] * place_p[j, 0]
                + Rw[a, i, 1] * place_p[j, 1]
                + Rw[a, i, 2] * place_p[j, 2]
            )
            for k in range(3):
                Rw[b, i, k] = (
                    Rw[a, i, 0] * place_R[j, 0, k]
                    + Rw[a, i, 1] * place_R[j, 1, k]
                    + Rw[a, i, 2] * place_R[j, 2, k]
                )
        if axis[j] < 3:
            _rotate_columns(Rw[b], axis[j], q[j])
        else:
            turn_about(Rw[b], axis_vec[j], q[j])
        m = mass[b]
        total += m
        for i in range(3):
            c = (
                pw[b, i]
                + Rw[b, i, 0] * lever[b, 0]
                + Rw[b, i, 1] * lever[b, 1]
                + Rw[b, i, 2] * lever[b, 2]
            )
            out[i] += m * c
    for i in range(3):
        out[i] /= total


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
    is applied and the legs solved once more. With ``numeric``, the legs are the packed chains
    ``legs[0]`` (left) and ``legs[1]`` (:func:`~hsrwalk.robot.chain.pack`) solved by
    :func:`~hsrwalk.robot.numeric_ik.leg_ik_numeric`, warm-started from ``q_out`` as it comes in;
    without, :func:`leg_ik` with ``leg`` (and ``q_out`` is only written).

    Returns:
        (status, passes, side of a failing leg (0 left, 1 right), its hip-ankle distance [m],
        largest stretch ratio C / (A + B) [1], A + B the leg's full extension).
    """
    local = np.empty(3)
    n = q_out.shape[0]
    Rw = np.empty((n + 1, 3, 3))
    pw = np.empty((n + 1, 3))
    reach_l = legs[0, SIZES, 0] if numeric else leg[LEG_A] + leg[LEG_B]
    reach_r = legs[1, SIZES, 0] if numeric else reach_l
    for i in range(3):
        p_out[i] = p_start[i]
    for it in range(1, max_iter + 2):
        if numeric:
            status, c_l, _ = leg_ik_numeric(p_out, R_torso, p_left, R_left, legs[0], q_out[0:6])
        else:
            status, c_l = leg_ik(1.0, p_out, R_torso, p_left, R_left, leg, q_out[0:6])
        if status != OK:
            return status, it, 0, c_l, c_l / reach_l
        if numeric:
            status, c_r, _ = leg_ik_numeric(p_out, R_torso, p_right, R_right, legs[1], q_out[6:12])
        else:
            status, c_r = leg_ik(-1.0, p_out, R_torso, p_right, R_right, leg, q_out[6:12])
        if status != OK:
            return status, it, 1, c_r, c_r / reach_r
        chain_com(q_out, parent, axis, axis_vec, place_R, place_p, mass, lever, Rw, pw, local)
        worst = 0.0
        for i in range(3):
            c_out[i] = (
                p_out[i]
                + R_torso[i, 0] * local[0]
                + R_torso[i, 1] * local[1]
                + R_torso[i, 2] * local[2]
            )
            worst = max(worst, abs(com[i] - c_out[i]))
        stretch = max(c_l / reach_l, c_r / reach_r)
        if worst < tol or it > max_iter:
            return OK, min(it, max_iter), 0, 0.0, stretch
        for i in range(3):
            p_out[i] = p_out[i] + gain[i] * (com[i] - c_out[i])
    return OK, max_iter, 0, 0.0, 0.0
