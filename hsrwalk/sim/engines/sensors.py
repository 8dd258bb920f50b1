"""FSR-like sole sensing: four force-sensing resistors per sole, CoP per foot and the total ZMP.

HSR-IX measures the GRF and ZMP with four FSRs per sole (paper, section 3). The simulated FSRs sit at
the sole's corners; every contact point's normal force is shared among them bilinearly, which keeps
the force sum and the first moments, so the CoP computed from the four readings is the contact CoP.
:func:`fsr_split` and :func:`cop_from_fsr` are the reference in numpy. The same arithmetic is compiled
(numba) for speed: :func:`foot_reading` for one sole, and :func:`sole_readings`, which the world calls
every sample, for both soles and the total ZMP in one call; a test holds the world's readings equal to
the reference.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.spec.robot import FootSpec

Vec = NDArray[np.float64]
#: Numbers given as a sequence or an array.
Floats = Sequence[float] | NDArray[np.float64]


class FootReading(NamedTuple):
    """One sole's sensing at one sample.

    Attributes:
        force: Total normal force F [N].
        fsr: The four FSR readings, order (front-left, front-right, back-left, back-right) [N].
        cop: Centre of pressure in the world (z on the ground) [m]; NaN while not in contact.
        contact: Whether the sole touches the ground.
    """

    force: float
    fsr: Vec
    cop: Vec
    contact: bool


def _frozen(a: Vec) -> Vec:
    a.flags.writeable = False
    return a


#: The reading of a sole off the ground (shared, so its arrays are read-only).
NO_CONTACT = FootReading(0.0, _frozen(np.zeros(4)), _frozen(np.full(3, np.nan)), False)


def fsr_split(u: Vec, v: Vec, f: Vec, length: float, width: float) -> Vec:
    """Share normal forces ``f`` at sole coordinates (u, v) among the four corner FSRs.

    Args:
        u: Contact x in the sole frame [m].
        v: Contact y in the sole frame [m].
        f: Normal forces [N].
        length: Sole length [m].
        width: Sole width [m].

    Returns:
        Readings (front-left, front-right, back-left, back-right) [N].
    """
    a = np.clip(0.5 + u / length, 0.0, 1.0)  # towards the front
    b = np.clip(0.5 + v / width, 0.0, 1.0)  # towards the left
    return np.array(
        [
            np.sum(f * a * b),
            np.sum(f * a * (1 - b)),
            np.sum(f * (1 - a) * b),
            np.sum(f * (1 - a) * (1 - b)),
        ]
    )


def cop_from_fsr(fsr: Vec, centre: Vec, R: NDArray[np.float64], length: float, width: float) -> Vec:
    """CoP in the world from the four corner readings of a sole centred at ``centre`` [m]."""
    total = float(np.sum(fsr))
    if total <= 0.0:
        return np.full(3, np.nan)
    u = length / 2 * (fsr[0] + fsr[1] - fsr[2] - fsr[3]) / total
    v = width / 2 * (fsr[0] - fsr[1] + fsr[2] - fsr[3]) / total
    return centre + R @ np.array([u, v, 0.0])


@njit(cache=True)
def _fsr_kernel(contacts, link_pos, R, ox, oz, L, W, out):
    """Corner readings into out[0:4], CoP into out[4:7]; returns the total force [N]."""
    c0 = link_pos[0] + R[0] * ox + R[2] * oz
    c1 = link_pos[1] + R[3] * ox + R[5] * oz
    c2 = link_pos[2] + R[6] * ox + R[8] * oz
    fl = fr = bl = br = 0.0
    for k in range(contacts.shape[0]):
        dx, dy, dz = contacts[k, 0] - c0, contacts[k, 1] - c1, contacts[k, 2] - c2
        f = contacts[k, 3]
        u = dx * R[0] + dy * R[3] + dz * R[6]
        v = dx * R[1] + dy * R[4] + dz * R[7]
        a = min(max(0.5 + u / L, 0.0), 1.0)
        b = min(max(0.5 + v / W, 0.0), 1.0)
        fl += f * a * b
        fr += f * a * (1 - b)
        bl += f * (1 - a) * b
        br += f * (1 - a) * (1 - b)
    total = fl + fr + bl + br
    out[0], out[1], out[2], out[3] = fl, fr, bl, br
    if total > 0.0:
        cu = L / 2 * (fl + fr - bl - br) / total
        cv = W / 2 * (fl - fr + bl - br) / total
        out[4] = c0 + R[0] * cu + R[1] * cv
        out[5] = c1 + R[3] * cu + R[4] * cv
        out[6] = c2 + R[6] * cu + R[7] * cv
    else:
        out[4] = out[5] = out[6] = np.nan
    return total


def foot_reading(
    contacts: Vec | Sequence[float],
    link_pos: Sequence[float],
    R: Sequence[float],
    foot: FootSpec,
    ankle_height: float,
) -> FootReading:
    """One sole's FSR readings and CoP from its contact points (compiled; same arithmetic as
    :func:`fsr_split` and :func:`cop_from_fsr`, which a test holds it equal to).

    Args:
        contacts: One row (x, y, z [m] in the world, normal force [N]) per contact point, (m, 4),
            or the same flattened.
        link_pos: Foot link (ankle) origin in the world [m].
        R: Foot link orientation, row-major 3x3 (as PyBullet's getMatrixFromQuaternion).
        foot: The sole's geometry.
        ankle_height: Ankle axis to the sole [m].
    """
    out = np.empty(7)
    total = _fsr_kernel(
        np.asarray(contacts, dtype=np.float64).reshape(-1, 4),
        np.asarray(link_pos, dtype=np.float64),
        np.asarray(R, dtype=np.float64),
        foot.ankle_x_offset,
        -ankle_height,
        foot.length,
        foot.width,
        out,
    )
    if total <= 0.0:
        return NO_CONTACT
    return FootReading(total, out[:4], out[4:], True)


@njit(cache=True)
def _zmp_kernel(lf, lc, rf, rc, out):
    total = lf + rf
    if total <= 0.0:
        out[0] = out[1] = out[2] = np.nan
    elif rf <= 0.0:
        for i in range(3):
            out[i] = lf * lc[i] / total
    elif lf <= 0.0:
        for i in range(3):
            out[i] = rf * rc[i] / total
    else:
        for i in range(3):
            out[i] = (lf * lc[i] + rf * rc[i]) / total


def zmp(left: FootReading, right: FootReading) -> Vec:
    """Total ZMP from the two feet's CoPs, weighted by their normal forces [m]; NaN in flight."""
    out = np.empty(3)
    _zmp_kernel(left.force, left.cop, right.force, right.cop, out)
    return out


@njit(cache=True)
def quat_matrix(q, R):
    """Row-major rotation matrix of quaternion (x, y, z, w), as Bullet's btMatrix3x3::setRotation."""
    x, y, z, w = q[0], q[1], q[2], q[3]
    s = 2.0 / (x * x + y * y + z * z + w * w)
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    R[0], R[1], R[2] = 1.0 - (yy + zz), xy - wz, xz + wy
    R[3], R[4], R[5] = xy + wz, 1.0 - (xx + zz), yz - wx
    R[6], R[7], R[8] = xz - wy, yz + wx, 1.0 - (xx + yy)


@njit(cache=True)
def soles_kernel(left, right, frames, ox, oz, L, W, out, zmp_out):
    """Both soles: out[side] = (force, 4 corner readings, CoP), and the total ZMP into zmp_out."""
    R = np.empty(9)
    for side in range(2):
        quat_matrix(frames[side, 3:7], R)
        rows = left if side == 0 else right
        out[side, 0] = _fsr_kernel(rows, frames[side, 0:3], R, ox, oz, L, W, out[side, 1:8])
    _zmp_kernel(out[0, 0], out[0, 5:8], out[1, 0], out[1, 5:8], zmp_out)


def sole_readings(
    left: Floats,
    right: Floats,
    frames: Floats,
    foot: FootSpec,
    ankle_height: float,
) -> tuple[FootReading, FootReading, Vec]:
    """Both soles' readings and the total ZMP in one compiled call (what the world senses with).

    Args:
        left: The left sole's contacts, rows (x, y, z [m], normal force [N]) flattened.
        right: The right sole's, the same.
        frames: Left then right foot link (ankle) pose: position [m] and quaternion (x, y, z, w).
        foot: The sole's geometry.
        ankle_height: Ankle axis to the sole [m].

    Returns:
        (left reading, right reading, total ZMP [m]); as :func:`foot_reading` and :func:`zmp`.
    """
    out = np.empty((2, 8))
    z = np.empty(3)
    soles_kernel(
        np.array(left, dtype=np.float64).reshape(-1, 4),
        np.array(right, dtype=np.float64).reshape(-1, 4),
        np.array(frames, dtype=np.float64).reshape(2, 7),
        foot.ankle_x_offset,
        -ankle_height,
        foot.length,
        foot.width,
        out,
        z,
    )
    return soles_of(out, z)


def soles_of(out: Vec, z: Vec) -> tuple[FootReading, FootReading, Vec]:
    """The two readings and the ZMP of :func:`sole_readings` from its kernel's outputs.

    Args:
        out: Per sole (force [N], 4 corner readings [N], CoP [m]), (2, 8).
        z: Total ZMP [m].
    """
    fl, fr = out[0, 0], out[1, 0]
    return (
        FootReading(float(fl), out[0, 1:5], out[0, 5:8], True) if fl > 0.0 else NO_CONTACT,
        FootReading(float(fr), out[1, 1:5], out[1, 5:8], True) if fr > 0.0 else NO_CONTACT,
        z,
    )
