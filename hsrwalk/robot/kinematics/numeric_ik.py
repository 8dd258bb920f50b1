"""Numeric IK of any 6-DoF leg (a :class:`~hsrwalk.robot.kinematics.chain.LegChain`, packed by
:func:`~hsrwalk.robot.kinematics.chain.pack`), compiled with numba.

Levenberg-Marquardt on the sole's 6-D pose error, with Sugihara's damping (T. Sugihara, "Solvability-
unconcerned inverse kinematics by the Levenberg-Marquardt method", IEEE T-RO 27(5), 2011): the step
``dq`` solves ``(J^T J + lambda I) dq = J^T e`` with ``lambda = |e|^2 + LM_BIAS``, so that far from the
target it is a short gradient step and near it a Newton step (quadratic convergence; the damped least
squares of Buss 2004 with a vanishing damping). ``e`` is the position error [m] and the rotation
error's log map [rad], both in the world frame; ``J`` is the chain's geometric Jacobian at the sole
origin (world-aligned), formed in the kernel from the joints' axes and origins. Every iterate is
clamped into the joint limits. Warm-started from the previous sample's angles, a solve takes one
to three steps; along a walk the COM tracking takes one step per leg per pass instead
(:mod:`hsrwalk.robot.kinematics.numeric_track`).

The knee-stretch check is the closed form's, on the chain's geometry: the hip-ankle distance C (hip
centre to ankle centre, :mod:`hsrwalk.robot.kinematics.chain`) of the target, against the chain's reach and fold
limits, before any iteration. Where the hip axes meet and the ankle axes meet (HSR-IX, JVRC-1), C
follows from the target alone, with the same arithmetic as :func:`hsrwalk.robot.kinematics.kernels.leg_ik`, so
both report STRETCHED and FOLDED at the same distances, to the bit. Where they do not, the hip centre
is taken at the warm start's hip angles, and C is checked again on the solution.

Plain IEEE double precision, no fastmath: deterministic.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hsrwalk.robot.kinematics.chain import (
    ANKLE,
    ANKLE_SOLE,
    AXIS,
    FLAGS,
    HIP,
    HIP_BASE,
    LOWER,
    PLACE_P,
    PLACE_R,
    SIZES,
    SOLE_P,
    SOLE_R,
    UPPER,
)
from hsrwalk.robot.kinematics.rotations import turn_about
from hsrwalk.robot.kinematics.status import FOLDED, LIMITED, OK, STRETCHED, UNCONVERGED
from hsrwalk.robot.kinematics.tree_com import rotate_columns

#: Convergence: every component of the pose error below this [m for positions, rad for angles].
POSE_TOL = 1e-12
#: Most Levenberg-Marquardt steps per solve.
MAX_ITER = 60
#: Sugihara's bias of the damping [m^2, the unit of J^T J's position rows]: keeps the step finite
#: at a singular Jacobian.
LM_BIAS = 1e-14


@njit(cache=True)
def _compose(Ra, pa, Rb, pb, R_out, p_out):
    """(R_out, p_out) <- (Ra, pa) * (Rb, pb), rigid transforms."""
    for i in range(3):
        p_out[i] = pa[i] + Ra[i, 0] * pb[0] + Ra[i, 1] * pb[1] + Ra[i, 2] * pb[2]
        for k in range(3):
            R_out[i, k] = Ra[i, 0] * Rb[0, k] + Ra[i, 1] * Rb[1, k] + Ra[i, 2] * Rb[2, k]


@njit(cache=True)
def _turn(R, a, t):
    """R <- R @ (the rotation by ``t`` [rad] about the unit axis ``a``): about a principal axis of
    either sign by :func:`~hsrwalk.robot.kinematics.tree_com.rotate_columns` (a third of the arithmetic),
    else by :func:`~hsrwalk.robot.kinematics.rotations.turn_about`."""
    for k in range(3):
        if a[(k + 1) % 3] == 0.0 and a[(k + 2) % 3] == 0.0:
            rotate_columns(R, k, t if a[k] > 0.0 else -t)
            return
    turn_about(R, a, t)


@njit(cache=True)
def leg_fk(chain, q, p_base, R_base, Rw, pw, p_sole, R_sole):
    """Forward kinematics of the packed ``chain`` at angles ``q`` [rad] under the base pose (p_base
    [m], R_base).

    Writes the joint frames in the world (after their rotations) into ``Rw`` (6, 3, 3) and ``pw``
    (6, 3) [m], and the sole frame into ``p_sole`` [m] and ``R_sole``.
    """
    for j in range(6):
        R, p = chain[PLACE_R + 3 * j : PLACE_R + 3 * j + 3], chain[PLACE_P + j]
        if j == 0:
            _compose(R_base, p_base, R, p, Rw[0], pw[0])
        else:
            _compose(Rw[j - 1], pw[j - 1], R, p, Rw[j], pw[j])
        _turn(Rw[j], chain[AXIS + j], q[j])
    _compose(Rw[5], pw[5], chain[SOLE_R : SOLE_R + 3], chain[SOLE_P], R_sole, p_sole)


@njit(cache=True)
def _row_dot(A, B, i, k):
    """(A B^T)[i, k]."""
    return A[i, 0] * B[k, 0] + A[i, 1] * B[k, 1] + A[i, 2] * B[k, 2]


@njit(cache=True)
def pose_error(p_t, R_t, p, R, e):
    """e <- (p_t - p [m], log(R_t R^T) [rad]), the rotation error as an angle-axis in the world.

    The angle is atan2(sin, cos) of the skew and trace parts, well conditioned at any angle; only at
    exactly 180 deg (never between samples of a walk) is the axis undetermined.
    """
    for i in range(3):
        e[i] = p_t[i] - p[i]
    w0 = _row_dot(R_t, R, 2, 1) - _row_dot(R_t, R, 1, 2)  # of E = R_t R^T
    w1 = _row_dot(R_t, R, 0, 2) - _row_dot(R_t, R, 2, 0)
    w2 = _row_dot(R_t, R, 1, 0) - _row_dot(R_t, R, 0, 1)
    trace = _row_dot(R_t, R, 0, 0) + _row_dot(R_t, R, 1, 1) + _row_dot(R_t, R, 2, 2)
    s = 0.5 * math.sqrt(w0 * w0 + w1 * w1 + w2 * w2)  # sin(angle)
    c = 0.5 * (trace - 1.0)  # cos(angle)
    angle = math.atan2(s, c)
    # angle / (2 sin(angle)), by its series where sin(angle) is tiny
    f = 0.5 + angle * angle / 12.0 if s < 1e-8 else 0.5 * angle / s
    e[3], e[4], e[5] = f * w0, f * w1, f * w2


@njit(cache=True)
def _jacobian(chain, Rw, pw, p_sole, J):
    """J <- the geometric Jacobian (6, 6) of the sole origin: rows linear [m/rad] then angular."""
    for j in range(6):
        x, y, z = chain[AXIS + j, 0], chain[AXIS + j, 1], chain[AXIS + j, 2]
        a0 = Rw[j, 0, 0] * x + Rw[j, 0, 1] * y + Rw[j, 0, 2] * z
        a1 = Rw[j, 1, 0] * x + Rw[j, 1, 1] * y + Rw[j, 1, 2] * z
        a2 = Rw[j, 2, 0] * x + Rw[j, 2, 1] * y + Rw[j, 2, 2] * z
        r0, r1, r2 = p_sole[0] - pw[j, 0], p_sole[1] - pw[j, 1], p_sole[2] - pw[j, 2]
        J[0, j], J[1, j], J[2, j] = a1 * r2 - a2 * r1, a2 * r0 - a0 * r2, a0 * r1 - a1 * r0
        J[3, j], J[4, j], J[5, j] = a0, a1, a2


@njit(cache=True)
def _lm_step(J, e, dq, A):
    """dq <- (J^T J + lambda I)^-1 J^T e, lambda = |e|^2 + LM_BIAS (Cholesky, no pivoting needed);
    ``A`` (6, 6) is work space."""
    lam = LM_BIAS
    for i in range(6):
        lam += e[i] * e[i]
    for i in range(6):
        dq[i] = 0.0
        for r in range(6):
            dq[i] += J[r, i] * e[r]
        for k in range(i + 1):
            v = 0.0
            for r in range(6):
                v += J[r, i] * J[r, k]
            A[i, k] = v + lam if i == k else v
    for i in range(6):  # A = L L^T, L in the lower triangle
        for k in range(i + 1):
            v = A[i, k]
            for m in range(k):
                v -= A[i, m] * A[k, m]
            A[i, k] = math.sqrt(v) if i == k else v / A[k, k]
    for i in range(6):  # L y = b
        for m in range(i):
            dq[i] -= A[i, m] * dq[m]
        dq[i] /= A[i, i]
    for i in range(5, -1, -1):  # L^T x = y
        for m in range(i + 1, 6):
            dq[i] -= A[m, i] * dq[m]
        dq[i] /= A[i, i]


@njit(cache=True)
def _distance(h0, h1, h2, p_sole, R_sole, k):
    """|H - K| [m] for H = (h0, h1, h2) [m] and K = ``k`` in the sole frame (p_sole [m], R_sole),
    the closed form's way."""
    d0 = h0 - (p_sole[0] + R_sole[0, 0] * k[0] + R_sole[0, 1] * k[1] + R_sole[0, 2] * k[2])
    d1 = h1 - (p_sole[1] + R_sole[1, 0] * k[0] + R_sole[1, 1] * k[1] + R_sole[1, 2] * k[2])
    d2 = h2 - (p_sole[2] + R_sole[2, 0] * k[0] + R_sole[2, 1] * k[1] + R_sole[2, 2] * k[2])
    r0 = R_sole[0, 0] * d0 + R_sole[1, 0] * d1 + R_sole[2, 0] * d2
    r1 = R_sole[0, 1] * d0 + R_sole[1, 1] * d1 + R_sole[2, 1] * d2
    r2 = R_sole[0, 2] * d0 + R_sole[1, 2] * d1 + R_sole[2, 2] * d2
    return math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)


@njit(cache=True)
def _at(R, p, x, i):
    """(p + R x)[i]."""
    return p[i] + R[i, 0] * x[0] + R[i, 1] * x[1] + R[i, 2] * x[2]


@njit(cache=True)
def centred(chain):
    """Whether the chain's hip axes meet and its ankle axes meet (LegChain.centred)."""
    return chain[FLAGS, 0] != 0.0


@njit(cache=True)
def _lower(chain, j):
    """Joint ``j``'s lower limit [rad]."""
    return chain[LOWER + j // 3, j % 3]


@njit(cache=True)
def _upper(chain, j):
    """Joint ``j``'s upper limit [rad]."""
    return chain[UPPER + j // 3, j % 3]


@njit(cache=True)
def hip_ankle_distance(chain, p_base, R_base, Rw, pw, p_sole, R_sole):
    """The target's hip-ankle distance C [m]: H fixed in the base where the hip axes meet, else at
    the hip angles of the frames ``Rw``, ``pw``; K where the sole target puts it."""
    if centred(chain):
        R, p, x = R_base, p_base, chain[HIP_BASE]
    else:
        R, p, x = Rw[2], pw[2], chain[HIP]
    h0, h1, h2 = _at(R, p, x, 0), _at(R, p, x, 1), _at(R, p, x, 2)
    return _distance(h0, h1, h2, p_sole, R_sole, chain[ANKLE_SOLE])


@njit(cache=True)
def solution_distance(chain, Rw, pw):
    """The hip-ankle distance of the joint frames ``Rw``, ``pw`` [m] (H in joint 2, K in joint 4)."""
    d = 0.0
    for i in range(3):
        d += (_at(Rw[2], pw[2], chain[HIP], i) - _at(Rw[4], pw[4], chain[ANKLE], i)) ** 2
    return math.sqrt(d)


@njit(cache=True)
def reach_status(chain, C):
    """STRETCHED (``C`` at or beyond the chain's reach), FOLDED (at or below its fold limit) or OK,
    for the hip-ankle distance ``C`` [m]."""
    if chain[SIZES, 1] <= C:
        return STRETCHED
    if chain[SIZES, 2] >= C:
        return FOLDED
    return OK


@njit(cache=True)
def at_limit(chain, q):
    """Whether a joint angle of ``q`` is at one of its limits."""
    at = False
    for j in range(6):
        at = at or q[j] <= _lower(chain, j) or q[j] >= _upper(chain, j)
    return at


@njit(cache=True)
def lm_update(chain, Rw, pw, p_sole, e, J, dq, A, q):
    """One Levenberg-Marquardt step of ``q`` [rad] (in place, clamped into the joint limits) for the
    pose error ``e`` of the sole at ``p_sole`` [m], joint frames ``Rw``, ``pw``; ``J``, ``dq``, ``A``
    are work space."""
    _jacobian(chain, Rw, pw, p_sole, J)
    _lm_step(J, e, dq, A)
    for j in range(6):
        q[j] = min(max(q[j] + dq[j], _lower(chain, j)), _upper(chain, j))


@njit(cache=True)
def _iterate(chain, p_base, R_base, p_target, R_target, q, Rw, pw):
    """Levenberg-Marquardt steps from ``q`` (updated in place) until the pose error is below
    :data:`POSE_TOL`; returns (converged, steps taken)."""
    p, R = np.empty(3), np.empty((3, 3))
    e, dq, J, A = np.empty(6), np.empty(6), np.empty((6, 6)), np.empty((6, 6))
    for it in range(MAX_ITER + 1):
        leg_fk(chain, q, p_base, R_base, Rw, pw, p, R)
        pose_error(p_target, R_target, p, R, e)
        worst = 0.0
        for i in range(6):
            worst = max(worst, abs(e[i]))
        if worst < POSE_TOL:
            return True, it
        if it == MAX_ITER:
            break
        lm_update(chain, Rw, pw, p, e, J, dq, A, q)
    return False, MAX_ITER


@njit(cache=True)
def leg_ik_numeric(p_base, R_base, p_sole, R_sole, chain, q):
    """Joint angles [rad] that put the chain's sole frame at (p_sole, R_sole), into ``q`` in place.

    Args:
        p_base: Base (torso) origin in the world [m], (3,).
        R_base: Base orientation, (3, 3).
        p_sole: Target sole origin in the world [m], (3,).
        R_sole: Target sole orientation, (3, 3).
        chain: The leg, packed (:func:`~hsrwalk.robot.kinematics.chain.pack`), (CHAIN_ROWS, 3).
        q: The warm start (e.g. the previous sample's solution) on entry, the solution on return
            (unchanged when the target is beyond the reach or fold limit) [rad], (6,).

    Returns:
        (status, hip-ankle distance C [m], steps taken): :data:`~hsrwalk.robot.kinematics.kernels.OK`,
        ``STRETCHED`` (C >= the chain's reach), ``FOLDED`` (C <= its fold limit), ``LIMITED`` (no
        convergence, a joint at its limit) or ``UNCONVERGED``.
    """
    Rw, pw = np.empty((6, 3, 3)), np.empty((6, 3))
    hip_fixed = centred(chain)
    if not hip_fixed:
        leg_fk(chain, q, p_base, R_base, Rw, pw, np.empty(3), np.empty((3, 3)))
    C = hip_ankle_distance(chain, p_base, R_base, Rw, pw, p_sole, R_sole)
    status = reach_status(chain, C)
    if status != OK:
        return status, C, 0
    converged, steps = _iterate(chain, p_base, R_base, p_sole, R_sole, q, Rw, pw)
    if not converged:
        return (LIMITED if at_limit(chain, q) else UNCONVERGED), C, steps
    if hip_fixed:
        return OK, C, steps
    C = solution_distance(chain, Rw, pw)
    return reach_status(chain, C), C, steps
