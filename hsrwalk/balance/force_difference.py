"""Foot force difference control: the soles' heights moved apart to split the weight as the
desired ZMP needs.

After Kajita et al. 2010 (their foot force difference control) and Caron et al. 2019 (its
admittance form). A robot whose legs are not where its model puts them (an encoder's zero, a
pad's give) lands a sole early or late and splits its weight between the soles as the plan does
not: in double support the ZMP then sits where the forces put it, whatever the soles' CoPs do.
The law moves the difference of the soles' commanded heights Δz = z_left - z_right at

    Δż = K √(g Zc) ((F_l - F_r) - (2 α - 1)(F_l + F_r)) / (F_l + F_r) - λ Δz,

F the soles' FSR forces, α the left sole's share of the weight that puts the ZMP at p_d
(:func:`left_share`), K the gain and λ the leak; a sole that carries more than its share rises
(z_left += Δz / 2, z_right -= Δz / 2). The desired split is of the measured total, not of m g,
so the vertical motion's own force (the CPG's) moves nothing. Reading taken here: the split is
the projection of p_d on the segment between the soles' points nearest it (Kajita's ZMP
distribution), α = 1 or 0 while only one sole is planned on the ground.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from hsrwalk.balance.dcm import GROUND_TOL
from hsrwalk.geometry import corners_into, nearest_in_polygon


@njit(cache=True)
def left_share(row, c, p_d) -> float:
    """The left sole's share α of the vertical force that puts the ZMP at ``p_d`` (x, y) [m]
    for pattern sample ``row``: 1 or 0 while one sole is planned on the ground, else p_d's
    projection on the segment from the right sole's point nearest it to the left's (in [0, 1];
    1/2 where the two points meet)."""
    on_l = row.feet[0].pos[2] <= GROUND_TOL
    on_r = row.feet[1].pos[2] <= GROUND_TOL
    if on_l != on_r:
        return 1.0 if on_l else 0.0
    hull, foot = np.empty((4, 2)), np.empty(3)
    near = np.empty((2, 2))
    for s in range(2):
        f = row.feet[s]
        foot[0], foot[1], foot[2] = f.pos[0], f.pos[1], f.yaw
        corners_into(foot, c.length, c.width, hull)
        nearest_in_polygon(p_d[0], p_d[1], hull, 4, near[s])
    dx, dy = near[0, 0] - near[1, 0], near[0, 1] - near[1, 1]
    d2 = dx * dx + dy * dy
    if d2 < 1e-12:
        return 0.5
    a = ((p_d[0] - near[1, 0]) * dx + (p_d[1] - near[1, 1]) * dy) / d2
    return min(max(a, 0.0), 1.0)


@njit(cache=True)
def force_difference(row, forces, c, b) -> None:
    """Move the soles' height difference ``b.dz`` [m] on by one control sample (limited to
    ``c.height_limit``) from their FSR ``forces`` [N] (2,), toward the split of :func:`left_share`
    at ``b.p_d``; with no force on the soles it only leaks."""
    rate = -c.force_leak * b.dz
    total = forces[0] + forces[1]
    if c.force_gain > 0.0 and total > 0.0:
        a = left_share(row, c, b.p_d)
        err = ((forces[0] - forces[1]) - (2.0 * a - 1.0) * total) / total
        rate += c.force_gain * err
    dz = b.dz + c.dt * rate
    b.dz = min(max(dz, -c.height_limit), c.height_limit)


@njit(cache=True)
def raise_soles(row, b, saved) -> None:
    """Add ± ``b.dz`` / 2 to the planned soles' heights of ``row`` (left up by half, right down
    by half), their planned heights kept in ``saved`` (2,) for :func:`restore_soles`."""
    for s in range(2):
        saved[s] = row.feet[s].pos[2]
    if b.dz != 0.0:
        row.feet[0].pos[2] = saved[0] + 0.5 * b.dz
        row.feet[1].pos[2] = saved[1] - 0.5 * b.dz


@njit(cache=True)
def restore_soles(row, saved) -> None:
    """Put back the planned soles' heights ``saved`` by :func:`raise_soles`."""
    for s in range(2):
        row.feet[s].pos[2] = saved[s]
