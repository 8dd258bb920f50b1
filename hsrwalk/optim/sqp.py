"""The pieces of TPEP's local refinement: a sequential quadratic programming (SQP) step on
finite-difference derivatives.

The method is Wilson-Han-Powell SQP (M. J. D. Powell, "A fast algorithm for nonlinearly constrained
optimization calculations", Numerical Analysis, Lecture Notes in Mathematics 630, Springer 1978;
J. Nocedal and S. J. Wright, *Numerical Optimization*, 2nd ed., Springer 2006, chapter 18): at a point
z the objective is modelled by a quadratic with a BFGS approximation B of the Lagrangian's Hessian and
the constraints by their linearisations; the step solves that quadratic programme (QP) and is
accepted along an l1 merit function. Where the linearised equalities are all there is, the step's
normal part is the Newton projection onto the equality manifold that Chootinan & Chen use to repair
infeasible individuals (P. Chootinan and A. Chen, "Constraint handling in genetic algorithms using a
gradient-based repair method", Computers & Operations Research 33, 2006).

Everything works in the box scaled to [0, 1]^n. Derivatives are forward differences, all n points of
one gradient evaluated as one batch (so that an expensive problem evaluates them in parallel).
"""

from __future__ import annotations

import math

import numpy as np

from hsrwalk.optim.problem import Evaluation, Vec


def fd_points(z: Vec, step: float) -> tuple[Vec, Vec]:
    """The n forward-difference points z + s_i step e_i in [0, 1]^n (s_i = -1 where z_i + step > 1).

    Args:
        z: Point in the unit box.
        step: Difference step, a fraction of each variable's range.

    Returns:
        The points (one a row) and the signed steps s_i step.
    """
    h = np.where(z + step <= 1.0, step, -step)
    return z[None, :] + np.diag(h), h


def derivatives(e0: Evaluation, E: list[Evaluation], h: Vec) -> tuple[Vec, Vec, Vec]:
    """Forward-difference gradient of f and Jacobians of h and g from :func:`fd_points`' evaluations.

    Returns:
        grad f (n), J_h (n_eq x n), J_g (n_ineq x n), each in the unit box's coordinates.
    """
    f = np.array([e.f for e in E])
    H = np.array([e.h for e in E], dtype=float).reshape(len(E), len(e0.h))
    G = np.array([e.g for e in E], dtype=float).reshape(len(E), len(e0.g))
    grad = (f - e0.f) / h
    jh = ((H - np.asarray(e0.h, dtype=float)) / h[:, None]).T
    jg = ((G - np.asarray(e0.g, dtype=float)) / h[:, None]).T
    return grad, jh, jg


def solve_qp(B: Vec, c: Vec, Ae: Vec, be: Vec, Ai: Vec, bi: Vec) -> tuple[Vec, Vec, Vec]:
    """min 1/2 d'Bd + c'd subject to Ae d = be and Ai d <= bi, by a primal active-set search.

    The working set starts with the inequalities active or violated at d = 0 (bi <= 0); each
    iteration solves the equality-constrained QP on it (least squares on the KKT system, so a
    rank-deficient set still gives a step), then adds the most violated inequality or drops the one
    of most negative multiplier, for at most 3 (rows + n) iterations.

    Returns:
        The step d and the multipliers of the equalities and of every inequality (0 off the set).
    """
    n, m_e = len(c), len(be)
    work = [j for j in range(len(bi)) if bi[j] <= 0.0]
    nu = np.zeros(m_e)
    d = np.zeros(n)
    solved: list[int] = []
    for _ in range(3 * (len(bi) + n)):
        solved = list(work)
        A = np.vstack([Ae, Ai[work]])
        K = np.block([[B, A.T], [A, np.zeros((len(A), len(A)))]])
        sol = np.linalg.lstsq(K, np.concatenate([-c, be, bi[work]]), rcond=None)[0]
        d, nu = sol[:n], sol[n:]
        r = Ai @ d - bi
        r[work] = -np.inf
        if len(r) and r.max() > 1e-9 * (1.0 + abs(bi[int(np.argmax(r))])):
            work.append(int(np.argmax(r)))
            continue
        if work and nu[m_e:].min() < -1e-12:
            work.pop(int(np.argmin(nu[m_e:])))
            continue
        break
    lam_in = np.zeros(len(bi))
    lam_in[solved] = nu[m_e:]
    return d, nu[:m_e], lam_in


def damped_bfgs(B: Vec, s: Vec, y: Vec) -> Vec:
    """Powell's damped BFGS update of B for the step s and the change y of the Lagrangian's
    gradient: y is blended with Bs so that s'y >= 0.2 s'Bs, which keeps B positive definite."""
    Bs = B @ s
    sBs = float(s @ Bs)
    if sBs <= 0.0 or not np.all(np.isfinite(y)):
        return B
    sy = float(s @ y)
    if sy < 0.2 * sBs:
        theta = 0.8 * sBs / (sBs - sy)
        y = theta * y + (1.0 - theta) * Bs
        sy = float(s @ y)
    return B - np.outer(Bs, Bs) / sBs + np.outer(y, y) / sy


def merit(e: Evaluation, mu: float, tol: float = 0.0) -> float:
    """The l1 merit f + mu (sum max(0, |h_i| - tol) + sum max(0, g_j - tol)); infinite for a failed
    evaluation."""
    if e.failed is not None or not math.isfinite(e.f):
        return math.inf
    v = sum(max(0.0, abs(h) - tol) for h in e.h) + sum(max(0.0, g - tol) for g in e.g)
    out = e.f + mu * v
    return out if math.isfinite(out) else math.inf


def linearised(e: Evaluation, jh: Vec, jg: Vec, z: Vec, tol: float) -> tuple[Vec, Vec, Vec, Vec]:
    """The QP's constraints at z: |h + J_h d| <= tol (as two inequalities; h + J_h d = 0 when tol is
    0), g + J_g d <= tol and the unit box 0 <= z + d <= 1.

    Returns:
        Ae, be, Ai, bi of Ae d = be, Ai d <= bi; the first rows of Ai are g's, then h's pairs.
    """
    h, g = np.asarray(e.h, dtype=float), np.asarray(e.g, dtype=float)
    n = len(z)
    box_a, box_b = np.vstack([np.eye(n), -np.eye(n)]), np.concatenate([1.0 - z, z])
    if tol > 0.0:
        Ai = np.vstack([jg, jh, -jh, box_a])
        bi = np.concatenate([tol - g, tol - h, tol + h, box_b])
        return np.zeros((0, n)), np.zeros(0), Ai, bi
    return jh, -h, np.vstack([jg, box_a]), np.concatenate([tol - g, box_b])


def multipliers(lam_e: Vec, lam_in: Vec, n_eq: int, n_ineq: int, tol: float) -> tuple[Vec, Vec]:
    """The multipliers of h and g from :func:`solve_qp`'s on :func:`linearised`'s rows."""
    lam_g = lam_in[:n_ineq]
    if tol > 0.0:
        return lam_in[n_ineq : n_ineq + n_eq] - lam_in[n_ineq + n_eq : n_ineq + 2 * n_eq], lam_g
    return lam_e, lam_g
