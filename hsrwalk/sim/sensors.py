"""FSR-like sole sensing: four force-sensing resistors per sole, CoP per foot and the total ZMP.

HSR-IX measures the GRF and ZMP with four FSRs per sole (paper, section 3). The simulated FSRs sit at
the sole's corners; every contact point's normal force is shared among them bilinearly, which keeps
the force sum and the first moments, so the CoP computed from the four readings is the contact CoP.
:func:`fsr_split` and :func:`cop_from_fsr` are the reference in numpy; :func:`foot_reading`, which
the world calls every sample, does the same arithmetic on plain floats for speed, and a test holds the
two equal.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from hsrwalk.spec.robot import FootSpec

Vec = NDArray[np.float64]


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


def foot_reading(
    contacts: Sequence[tuple[Sequence[float], float]],
    link_pos: Sequence[float],
    R: Sequence[float],
    foot: FootSpec,
    ankle_height: float,
) -> FootReading:
    """One sole's FSR readings and CoP from its contact points.

    Args:
        contacts: (world position [m], normal force [N]) of each contact point.
        link_pos: Foot link (ankle) origin in the world [m].
        R: Foot link orientation, row-major 3x3 (as PyBullet's getMatrixFromQuaternion).
        foot: The sole's geometry.
        ankle_height: Ankle axis to the sole [m].
    """
    ox, oz = foot.ankle_x_offset, -ankle_height
    centre = [link_pos[i] + R[3 * i] * ox + R[3 * i + 2] * oz for i in range(3)]
    # plain floats: a sole has a handful of contact points, numpy costs more than it saves
    L, W = foot.length, foot.width
    fl = fr = bl = br = 0.0
    for w, f in contacts:
        dx, dy, dz = w[0] - centre[0], w[1] - centre[1], w[2] - centre[2]
        u = dx * R[0] + dy * R[3] + dz * R[6]
        v = dx * R[1] + dy * R[4] + dz * R[7]
        a = min(max(0.5 + u / L, 0.0), 1.0)
        b = min(max(0.5 + v / W, 0.0), 1.0)
        fl += f * a * b
        fr += f * a * (1 - b)
        bl += f * (1 - a) * b
        br += f * (1 - a) * (1 - b)
    total = fl + fr + bl + br
    if total <= 0.0:
        return NO_CONTACT
    cu = L / 2 * (fl + fr - bl - br) / total
    cv = W / 2 * (fl - fr + bl - br) / total
    cop = np.array([centre[i] + R[3 * i] * cu + R[3 * i + 1] * cv for i in range(3)])
    return FootReading(total, np.array([fl, fr, bl, br]), cop, True)


def zmp(left: FootReading, right: FootReading) -> Vec:
    """Total ZMP from the two feet's CoPs, weighted by their normal forces [m]; NaN in flight."""
    total = left.force + right.force
    if total <= 0.0:
        return np.full(3, np.nan)
    if right.force <= 0.0:
        return left.force * left.cop / total
    if left.force <= 0.0:
        return right.force * right.cop / total
    return (left.force * left.cop + right.force * right.cop) / total
