"""Elementary rotation matrices (right-handed, active)."""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

Mat3 = NDArray[np.float64]


def rot_x(a: float) -> Mat3:
    """Rotation by ``a`` [rad] about x."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a: float) -> Mat3:
    """Rotation by ``a`` [rad] about y."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@njit(cache=True)
def rot_z_into(a: float, R: Mat3) -> None:
    """Rotation by ``a`` [rad] about z into ``R`` (3, 3)."""
    c, s = math.cos(a), math.sin(a)
    R[0, 0], R[0, 1], R[0, 2] = c, -s, 0.0
    R[1, 0], R[1, 1], R[1, 2] = s, c, 0.0
    R[2, 0], R[2, 1], R[2, 2] = 0.0, 0.0, 1.0


@njit(cache=True)
def turn_about(R: Mat3, a: NDArray[np.float64], t: float) -> None:
    """R <- R @ (the rotation by ``t`` [rad] about the unit axis ``a``), in place (Rodrigues'
    formula: I + sin(t) [a]x + (1 - cos(t)) [a]x^2)."""
    c, s = math.cos(t), math.sin(t)
    v = 1.0 - c
    x, y, z = a[0], a[1], a[2]
    r00, r01, r02 = c + x * x * v, x * y * v - z * s, x * z * v + y * s
    r10, r11, r12 = y * x * v + z * s, c + y * y * v, y * z * v - x * s
    r20, r21, r22 = z * x * v - y * s, z * y * v + x * s, c + z * z * v
    for i in range(3):
        m0, m1, m2 = R[i, 0], R[i, 1], R[i, 2]
        R[i, 0] = m0 * r00 + m1 * r10 + m2 * r20
        R[i, 1] = m0 * r01 + m1 * r11 + m2 * r21
        R[i, 2] = m0 * r02 + m1 * r12 + m2 * r22


def rot_z(a: float) -> Mat3:
    """Rotation by ``a`` [rad] about z (:func:`rot_z_into`)."""
    R = np.empty((3, 3))
    rot_z_into(float(a), R)
    return R


def quat_matrix(q: NDArray[np.float64] | list[float]) -> Mat3:
    """Rotation matrix of the unit quaternion ``q`` = (x, y, z, w)."""
    x, y, z, w = (float(v) for v in q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def bullet_quat_matrix(q: NDArray[np.float64] | list[float]) -> list[float]:
    """Row-major rotation matrix of the quaternion ``q`` = (x, y, z, w), Bullet's arithmetic.

    The same operations in the same order as ``btMatrix3x3::setRotation`` (and so as
    ``pybullet.getMatrixFromQuaternion``), bit for bit, without a physics client; ``q`` need not be
    of unit norm.
    """
    x, y, z, w = (float(v) for v in q)
    s = 2.0 / (x * x + y * y + z * z + w * w)
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    return [
        1.0 - (yy + zz), xy - wz, xz + wy,
        xy + wz, 1.0 - (xx + zz), yz - wx,
        xz - wy, yz + wx, 1.0 - (xx + yy),
    ]  # fmt: skip
