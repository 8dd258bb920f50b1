"""The DCM stabilizer's law: measured DCM error to a desired ZMP, realised by the COM reference.

After Englsberger et al. 2015 (the DCM, ξ = c + ċ / ω, and its feedback) and Caron et al. 2019
(the DCM feedback to a desired ZMP clamped to the support, realised by the COM and by foot
damping). Per control sample, from the MWPG's plan (COM c_ref, its velocity ċ_ref and ZMP p_ref,
all (x, y)):

- the reference DCM ξ_ref = c_ref + ċ_ref / ω, so ξ̇_ref = ω (ξ_ref - p_ref) on the LIPM and
  ξ_ref - ξ̇_ref / ω = p_ref;
- the desired ZMP ``p_d = p_ref + k_p (ξ - ξ_ref) + k_i ∫(ξ - ξ_ref) dt``, the measured ξ from
  :mod:`hsrwalk.balance.estimator`, clamped to the planned support polygon (the soles the MWPG
  puts on the ground: the point of it nearest p_d);
- realised by the COM: the reference the IK tracks is shifted by Δ, which moves as the LIPM
  would under the ZMP's shift δp = p_d - p_ref, ``Δ̈ = ω² (Δ - δp)``, so that a robot that tracks
  c_ref + Δ puts its ZMP at p_d (p = c - c̈ / ω²). Δ's own divergent part Δ + Δ̇ / ω is held by
  the feedback: with the robot tracking, ξ - ξ_ref ≈ Δ + Δ̇ / ω + ε and its error decays at
  ω (k_p - 1). |Δ| is limited per axis (``com_limit``; its rate is zeroed at the limit).

The foot damping on each sole's CoP is :mod:`hsrwalk.balance.damping`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hsrwalk.geometry import nearest_in_polygon, support_hull

#: A sole counts as planned on the ground within this height of it [m] (as the scoring's).
GROUND_TOL = 1e-3


@njit(cache=True)
def planned_support(row, c, hull) -> int:
    """The planned support polygon of pattern sample ``row`` (its soles within
    :data:`GROUND_TOL` of the ground) into ``hull`` (at least (9, 2)); returns its corners."""
    feet, on = np.empty((2, 3)), np.empty(2)
    for i in range(2):
        f = row.feet[i]
        feet[i, 0], feet[i, 1], feet[i, 2] = f.pos[0], f.pos[1], f.yaw
        on[i] = 1.0 if f.pos[2] <= GROUND_TOL else 0.0
    return support_hull(feet, on, c.length, c.width, hull)


@njit(cache=True)
def dcm_law(row, c, b) -> None:
    """The desired ZMP of sample ``row`` (a :data:`~hsrwalk.gait.kernels.SAMPLE`) from the
    estimate in ``b`` (:data:`~hsrwalk.balance.state.BALANCE`), kept in ``b.p_d``; the DCMs in
    ``b.xi``, ``b.xi_ref``; the squared DCM error added to ``b.dcm_err``."""
    w = c.omega
    lim = c.integral_limit
    for i in range(2):
        b.xi[i] = b.c[i] + b.v[i] / w
        b.xi_ref[i] = row.com[i] + row.com_vel[i] / w
        e = b.xi[i] - b.xi_ref[i]
        b.integral[i] = min(max(b.integral[i] + c.dt * e, -lim), lim)
        b.p_d[i] = row.zmp[i] + c.k_p * e + c.k_i * b.integral[i]
    ex, ey = b.xi[0] - b.xi_ref[0], b.xi[1] - b.xi_ref[1]
    b.dcm_err += ex * ex + ey * ey
    hull = np.empty((9, 2))
    n = planned_support(row, c, hull)
    out = np.empty(2)
    nearest_in_polygon(b.p_d[0], b.p_d[1], hull, n, out)
    b.p_d[0], b.p_d[1] = out[0], out[1]


@njit(cache=True)
def com_shift(row, zmp, zmp_ok, c, b) -> None:
    """Move the COM reference's shift Δ (``b.offset``) on by one control sample (semi-implicit
    Euler), limited to ``com_limit`` per axis: the LIPM's share, the admittance on the measured
    ZMP ``zmp`` (when ``zmp_ok``) and the damping."""
    w2 = c.omega * c.omega
    for i in range(2):
        a = c.lipm * w2 * ((b.c[i] - row.com[i]) - (b.p_d[i] - row.zmp[i]))
        if zmp_ok:
            a += c.admittance * (zmp[i] - b.p_d[i])
        a -= c.com_damping * b.offset_vel[i]
        v = b.offset_vel[i] + c.dt * a
        x = b.offset[i] + c.dt * v
        if abs(x) > c.com_limit:
            x, v = math.copysign(c.com_limit, x), 0.0
        b.offset[i], b.offset_vel[i] = x, v
