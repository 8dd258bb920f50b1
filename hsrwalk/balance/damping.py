"""Foot damping control: each sole's roll and pitch turned to bring its CoP to the desired one.

After Kajita et al. 2010 (their damping control of the ankle torques) and Caron et al. 2019
(the CoP admittance of each foot): the desired ZMP p_d (:mod:`hsrwalk.balance.dcm`) becomes each
sole's desired CoP, the point of its rectangle nearest p_d (the reading of the wrench split
taken here: in single support the support sole's CoP is p_d; in double support each sole aims
at its nearest point, so that a p_d between the soles presses both toward it). The sole's
damping angles about the world's x and y then move at

    θ̇_y = K (F / m g) (p_x - cop_x) - λ θ_y,    θ̇_x = -K (F / m g) (p_y - cop_y) - λ θ_x,

F its FSR force, cop its measured CoP, K the gain and λ the leak (a sole turned toe-down about
+y presses its toe and moves its CoP forward; turned about +x it lifts its left edge). A sole off
the ground only leaks. The angles (limited to ``ankle_limit``) are added to the IK's ankle
joints: the foot's rotation about the world's x and y from the chain's last two joints, whose
axes the leg's kinematics give (:func:`ankle_turn`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hsrwalk.geometry import corners_into, nearest_in_polygon
from hsrwalk.robot.kinematics.chain import AXIS


@njit(cache=True)
def damp_soles(row, forces, cops, mg, c, b) -> None:
    """Move each sole's damping angles (``b.ankle``) on by one control sample.

    Args:
        row: The pattern sample (its soles' planned poses).
        forces: Each sole's FSR force [N] (2,).
        cops: Each sole's measured CoP [m] (2, 3) (NaN off the ground).
        mg: The robot's weight as its FSRs read it [N].
        c: :class:`~hsrwalk.balance.state.BalanceConstants`.
        b: The :data:`~hsrwalk.balance.state.BALANCE` record.
    """
    hull = np.empty((4, 2))
    foot = np.empty(3)
    target = np.empty(2)
    rate = np.empty(2)
    for s in range(2):
        rate[0] = rate[1] = 0.0
        if forces[s] > 0.0 and math.isfinite(cops[s, 0]):
            f = row.feet[s]
            foot[0], foot[1], foot[2] = f.pos[0], f.pos[1], f.yaw
            corners_into(foot, c.length, c.width, hull)
            nearest_in_polygon(b.p_d[0], b.p_d[1], hull, 4, target)
            share = forces[s] / mg
            rate[1] = c.damping * share * (target[0] - cops[s, 0])
            rate[0] = -c.damping * share * (target[1] - cops[s, 1])
        for i in range(2):
            a = b.ankle[s, i] + c.dt * (rate[i] - c.leak * b.ankle[s, i])
            b.ankle[s, i] = min(max(a, -c.ankle_limit), c.ankle_limit)


@njit(cache=True)
def ankle_turn(legs, Rw, b, q) -> None:
    """Add the damping angles to each leg's last two joints (``q`` [rad], 12): the joint changes
    whose rotations about their axes (in the world, from the leg's joint frames ``Rw`` (2, 6, 3,
    3) as :func:`~hsrwalk.balance.estimator.sole_offsets` wrote them) turn the foot by
    ``b.ankle`` about the world's x and y (a 2 x 2 solve on the axes' horizontal parts)."""
    for s in range(2):
        if b.ankle[s, 0] == 0.0 and b.ankle[s, 1] == 0.0:
            continue
        a = np.empty((2, 2))
        for col in range(2):
            j = 4 + col
            axis = legs[s, AXIS + j]
            for i in range(2):
                r = Rw[s, j, i]
                a[i, col] = r[0] * axis[0] + r[1] * axis[1] + r[2] * axis[2]
        det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
        if abs(det) < 1e-6:
            continue
        tx, ty = b.ankle[s, 0], b.ankle[s, 1]
        q[6 * s + 4] += (a[1, 1] * tx - a[0, 1] * ty) / det
        q[6 * s + 5] += (-a[1, 0] * tx + a[0, 0] * ty) / det
