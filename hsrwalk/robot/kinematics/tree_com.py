"""Whole-body COM of a tree of revolute joints (pinocchio's reduced model as arrays), compiled.

:func:`chain_com` runs in every pass of the COM tracking (:func:`hsrwalk.robot.kinematics.kernels.track_com`);
the arrays come from :meth:`hsrwalk.robot.model.RobotModel.chain`, and a test holds it equal to
pinocchio's ``centerOfMass``. Plain IEEE double precision, no fastmath: deterministic.
"""

from __future__ import annotations

import math

from numba import njit

from hsrwalk.robot.kinematics.rotations import turn_about


@njit(cache=True)
def rotate_columns(R, axis, t):
    """R <- R @ (rotation by ``t`` [rad] about x (0), y (1) or z (2)), in place."""
    c, s = math.cos(t), math.sin(t)
    i, j = (1, 2) if axis == 0 else (2, 0) if axis == 1 else (0, 1)
    for r in range(3):
        a, b = R[r, i], R[r, j]
        R[r, i] = a * c + b * s
        R[r, j] = b * c - a * s


@njit(cache=True)
def chain_com(q, parent, axis, axis_vec, place_R, place_p, mass, lever, Rw, pw, out):
    """Whole-body COM in the root (torso) frame of a tree of revolute joints, into ``out`` [m].

    Body 0 is the root, fixed at the identity; body ``j >= 1`` hangs on revolute joint ``j - 1`` with
    angle ``q[j - 1]``, whose frame is ``parent frame * placement * rotation about its axis``.

    Args:
        q: Joint angles [rad], (n,).
        parent: Parent body of each joint's body (0 is the root), (n,), parents before children.
        axis: Joint axis, 0/1/2 for x/y/z (turned by :func:`rotate_columns`), 3 for any other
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
            rotate_columns(Rw[b], axis[j], q[j])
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
def world_com(p, R, local, com, out):
    """out <- p + R @ local, the world COM of a root at (p [m], R) from its root-frame COM ``local``
    [m]; returns the largest component of ``|com - out|`` [m], the error to the target ``com``."""
    worst = 0.0
    for i in range(3):
        out[i] = p[i] + R[i, 0] * local[0] + R[i, 1] * local[1] + R[i, 2] * local[2]
        worst = max(worst, abs(com[i] - out[i]))
    return worst
