"""The COM the stabilizer believes: kinematic leg odometry blended with the LIPM (numba kernels).

What a real humanoid senses: joint encoders, the torso IMU's orientation, the soles' FSRs.
:func:`kinematic_com` puts the whole-body COM in the world through the controller's model (its
kinematic tree, :func:`~hsrwalk.robot.kinematics.tree_com.chain_com`, whose body frames give
the soles too), turned by the IMU's orientation and placed
by the soles in contact: each sole is anchored where the kinematics put it when it touched down
(from the sole that was already on the ground; the first anchors are the pattern's initial
soles), and the soles' estimates are blended by their FSR forces (leg odometry; no slip
modelled). :func:`estimate` filters it with an alpha-beta filter whose prediction is the LIPM
driven by the FSRs' ZMP, ``c̈ = ω² (c - p)`` (the horizontal force a point mass at constant
height gets from a ZMP at p), propagated exactly over the sample with p held, which gives the
velocity the encoders alone give only by differencing. Readings: the IMU's angular velocity and acceleration are not used (the LIPM
prediction stands in for the accelerometer); the estimate is horizontal (x, y).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hsrwalk.robot.kinematics.chain import SOLE_P
from hsrwalk.robot.kinematics.tree_com import chain_com
from hsrwalk.sim.engines.sensors import quat_matrix


@njit(cache=True)
def torso_rotation(quat, R) -> None:
    """The rotation (3, 3) of the torso's orientation ``quat`` (x, y, z, w) into ``R``."""
    flat = np.empty(9)
    quat_matrix(quat, flat)
    for i in range(3):
        for j in range(3):
            R[i, j] = flat[3 * i + j]


@njit(cache=True)
def sole_offsets(R, Rt, pt, legs, soles_rel, Rw) -> None:
    """Each sole frame's position relative to the torso origin, world-aligned [m], into
    ``soles_rel`` (2, 3), from the kinematic tree's body frames in the torso frame ``Rt`` (n + 1,
    3, 3) and ``pt`` (n + 1, 3) [m] (:func:`~hsrwalk.robot.kinematics.tree_com.chain_com`'s; leg
    ``s``'s joint ``j`` moves body 6 s + j + 1) turned by the torso's rotation ``R``; the ankles'
    two joint frames (j = 4, 5), world-aligned, into ``Rw`` (2, 6, 3, 3) (foot damping reads
    their axes there; the other frames are left as they are)."""
    for s in range(2):
        for j in (4, 5):
            body = 6 * s + j + 1
            for i in range(3):
                for k in range(3):
                    Rw[s, j, i, k] = (
                        R[i, 0] * Rt[body, 0, k]
                        + R[i, 1] * Rt[body, 1, k]
                        + R[i, 2] * Rt[body, 2, k]
                    )
        body, sp = 6 * s + 6, legs[s, SOLE_P]
        for i in range(3):
            local = (
                pt[body, i]
                + Rt[body, i, 0] * sp[0]
                + Rt[body, i, 1] * sp[1]
                + Rt[body, i, 2] * sp[2]
            )
            soles_rel[s, i] = local
        x, y, z = soles_rel[s, 0], soles_rel[s, 1], soles_rel[s, 2]
        for i in range(3):
            soles_rel[s, i] = R[i, 0] * x + R[i, 1] * y + R[i, 2] * z


@njit(cache=True)
def kinematic_com(q, quat, forces, planned, ik, b, Rw, out) -> bool:
    """The kinematic COM (x, y) [m] into ``out``; False with no sole on the ground.

    Args:
        q: Measured joint angles [rad] (12,).
        quat: The IMU's torso orientation (x, y, z, w).
        forces: Each sole's FSR force [N] (2,).
        planned: Each sole frame's planned position [m] (2, 3) (the first anchors).
        ik: :class:`~hsrwalk.robot.kinematics.ik.IkArgs` of the controller's model.
        b: The :data:`~hsrwalk.balance.state.BALANCE` record (its anchors move on).
        Rw: Work space (2, 6, 3, 3).
        out: Out (2,).
    """
    R = np.empty((3, 3))
    torso_rotation(quat, R)
    n = q.shape[0]
    local = np.empty(3)
    Rt, pt = np.empty((n + 1, 3, 3)), np.empty((n + 1, 3))
    chain_com(q, ik.parent, ik.axis, ik.axis_vec, ik.place_R, ik.place_p, ik.mass, ik.lever, Rt,
              pt, local)  # fmt: skip
    com_rel = np.empty(3)
    for i in range(3):
        com_rel[i] = R[i, 0] * local[0] + R[i, 1] * local[1] + R[i, 2] * local[2]
    rel = np.empty((2, 3))
    sole_offsets(R, Rt, pt, ik.legs, rel, Rw)
    on = np.empty(2, np.bool_)
    on[0], on[1] = forces[0] > 0.0, forces[1] > 0.0
    for s in range(2):
        if not on[s]:
            b.anchored[s] = 0
        elif b.anchored[s] == 0:
            o = 1 - s
            if on[o] and b.anchored[o] == 1:  # touched down: placed from the sole on the ground
                for i in range(3):
                    b.anchor[s, i] = b.anchor[o, i] - rel[o, i] + rel[s, i]
            else:
                for i in range(3):
                    b.anchor[s, i] = planned[s, i]
            b.anchored[s] = 1
    total = 0.0
    out[0] = out[1] = 0.0
    for s in range(2):
        if on[s]:
            total += forces[s]
            for i in range(2):
                out[i] += forces[s] * (b.anchor[s, i] - rel[s, i] + com_rel[i])
    if total <= 0.0:
        return False
    out[0] /= total
    out[1] /= total
    return True


@njit(cache=True)
def estimate(c, have, measured, zmp, zmp_ok, truth, b) -> None:
    """Move the estimate ``b.c``, ``b.v`` on by one control sample.

    Args:
        c: :class:`~hsrwalk.balance.state.BalanceConstants`.
        have: Whether ``measured`` holds a kinematic COM.
        measured: The kinematic COM (x, y) [m].
        zmp: The FSRs' ZMP (x, y) [m].
        zmp_ok: Whether it is finite (a sole on the ground).
        truth: The engine's COM (x, y) and velocity (x, y), (4,) (read with ``ground_truth``).
        b: The :data:`~hsrwalk.balance.state.BALANCE` record.
    """
    if c.ground_truth:
        b.c[0], b.c[1], b.v[0], b.v[1] = truth[0], truth[1], truth[2], truth[3]
        b.started = True
        return
    if not b.started:
        if have:
            b.c[0], b.c[1] = measured[0], measured[1]
            b.v[0] = b.v[1] = 0.0
            b.started = True
        return
    w = c.omega
    ch, sh = math.cosh(w * c.dt), math.sinh(w * c.dt)
    for i in range(2):
        if zmp_ok:  # the LIPM over the ZMP held for the sample, exactly
            d = b.c[i] - zmp[i]
            x = zmp[i] + d * ch + b.v[i] / w * sh
            v = d * w * sh + b.v[i] * ch
        else:  # in flight: no horizontal force
            x, v = b.c[i] + c.dt * b.v[i], b.v[i]
        if have:
            r = measured[i] - x
            x += c.alpha * r
            v += c.beta * r / c.dt
        b.c[i], b.v[i] = x, v


@njit(cache=True)
def add_errors(c, truth, b) -> None:
    """Add the estimate's squared errors against the engine's ``truth`` (COM x, y [m], velocity
    x, y [m/s]) to ``b``'s sums: COM, velocity and DCM (c + v / ω)."""
    ex, ey = b.c[0] - truth[0], b.c[1] - truth[1]
    vx, vy = b.v[0] - truth[2], b.v[1] - truth[3]
    b.err_c += ex * ex + ey * ey
    b.err_v += vx * vx + vy * vy
    dx, dy = ex + vx / c.omega, ey + vy / c.omega
    b.err_xi += dx * dx + dy * dy
    b.n += 1


def rms(total: float, n: int) -> float:
    """√(total / n), NaN for n = 0."""
    return math.sqrt(total / n) if n else math.nan
