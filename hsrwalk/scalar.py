"""Small matrix products in scalar arithmetic, for the hot path.

numpy's ``@`` and ``linalg.solve`` go through BLAS and LAPACK, whose kernels are chosen per CPU and
round differently: on this machine, forcing OpenBLAS's Haswell kernel instead of its SkylakeX one
changed a walk's f by 0.3 %. The walk's per-step planning and kinematics multiply with these
instead, so that a result does not depend on which kernel the CPU gets.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray


def mat_vec(R: NDArray[np.float64], v: NDArray[np.float64] | list[float]) -> NDArray[np.float64]:
    """``R @ v`` in scalar arithmetic, row by row in index order."""
    rows = np.asarray(R, dtype=float).tolist()
    x = [float(a) for a in v]
    return np.array([sum_products(row, x) for row in rows])


def mat_t_vec(R: NDArray[np.float64], v: NDArray[np.float64] | list[float]) -> NDArray[np.float64]:
    """``R.T @ v`` in scalar arithmetic (see :func:`mat_vec`)."""
    return mat_vec(np.asarray(R).T, v)


def sum_products(a: list[float], b: list[float]) -> float:
    """a[0] b[0] + a[1] b[1] + ..., added left to right."""
    total = 0.0
    for x, y in zip(a, b, strict=True):
        total += x * y
    return total
