"""Swing-foot trajectories: cubic horizontal motion and pluggable vertical profiles (paper sec. 2.4).

The sagittal and lateral motion of the swing foot is a cubic (Hermite) spline from lift-off to
touch-down; its vertical motion is a cycloid in the constant-COM-height condition, and the CPG's
z_foot = A_foot [o2]^+ in the CPG conditions (eq. 6), which plugs in through :class:`VerticalProfile`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from numpy.typing import NDArray

from hsrwalk.gait.kernels import cycloid, hermite_into, quintic_at

Vec = NDArray[np.float64]


def hermite(
    p0: Sequence[float],
    v0: Sequence[float],
    p1: Sequence[float],
    v1: Sequence[float],
    duration: float,
    t: float,
) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Cubic Hermite spline from (p0, v0) to (p1, v1) over ``duration``: (position, velocity) at t.

    Per component; ``t`` is clamped to [0, duration] (:func:`~hsrwalk.gait.kernels.hermite_into`).
    """
    arrays = [np.asarray(a, dtype=np.float64) for a in (p0, v0, p1, v1)]
    pos, vel = np.empty(len(arrays[0])), np.empty(len(arrays[0]))
    hermite_into(*arrays, float(duration), float(t), pos, vel)  # type: ignore[call-arg]
    return tuple(pos.tolist()), tuple(vel.tolist())


class VerticalProfile(Protocol):
    """Height of the swing foot above the ground as a function of the swing progress."""

    def __call__(self, s: float) -> float:
        """Height [m] at progress ``s`` in [0, 1] of the single support."""
        ...


@dataclass(frozen=True)
class Cycloid:
    """Cycloid lift z = H (1 - cos(2 pi s)) / 2: zero height and zero vertical speed at both ends.

    Attributes:
        height: Peak lift H [m].
    """

    height: float

    def __call__(self, s: float) -> float:
        return cycloid(self.height, s)


def quintic(
    p0: float, v0: float, a0: float, p1: float, v1: float, a1: float, T: float
) -> np.ndarray:
    """Coefficients c0..c5 of the quintic with the given end positions, velocities, accelerations."""
    # the closed form of the 6x6 boundary-value solve, in scalar arithmetic (LAPACK's result
    # depends on the CPU's BLAS kernel)
    h = p1 - p0
    c3 = (20 * h - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T * T) / (2 * T**3)
    c4 = (-30 * h + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T * T) / (2 * T**4)
    c5 = (12 * h - 6 * (v1 + v0) * T - (a0 - a1) * T * T) / (2 * T**5)
    return np.array([p0, v0, a0 / 2, c3, c4, c5])


def eval_quintic(c: np.ndarray, t: float) -> tuple[float, float, float]:
    """(position, velocity, acceleration) of the quintic ``c`` at time t."""
    return quintic_at(np.asarray(c, dtype=np.float64), float(t))
