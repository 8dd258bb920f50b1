"""Scalar (BLAS-free) hot-path algebra: the same numbers as numpy's, to rounding."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.gait.swing import eval_quintic, quintic
from hsrwalk.scalar import mat_t_vec, mat_vec

finite = st.floats(-10.0, 10.0)


@given(st.lists(finite, min_size=9, max_size=9), st.lists(finite, min_size=3, max_size=3))
def test_mat_vec_is_the_product(entries, v):
    """mat_vec and mat_t_vec equal R @ v and R.T @ v to rounding."""
    R = np.array(entries).reshape(3, 3)
    assert np.allclose(mat_vec(R, v), R @ np.array(v), atol=1e-12)
    assert np.allclose(mat_t_vec(R, v), R.T @ np.array(v), atol=1e-12)


@given(st.lists(finite, min_size=6, max_size=6), st.floats(0.05, 5.0))
def test_quintic_meets_its_boundary_conditions(b, T):
    """The closed-form quintic has the given position, velocity and acceleration at 0 and T, and
    equals the 6x6 boundary-value solve."""
    p0, v0, a0, p1, v1, a1 = b
    c = quintic(p0, v0, a0, p1, v1, a1, T)
    scale = 1.0 + max(map(abs, b))
    assert np.allclose(eval_quintic(c, 0.0), (p0, v0, a0), atol=1e-9 * scale)
    assert np.allclose(eval_quintic(c, T), (p1, v1, a1), atol=1e-7 * scale / min(T, 1.0) ** 2)
    A = np.array([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 2, 0, 0, 0],
                  [1, T, T**2, T**3, T**4, T**5], [0, 1, 2 * T, 3 * T**2, 4 * T**3, 5 * T**4],
                  [0, 0, 2, 6 * T, 12 * T**2, 20 * T**3]], dtype=float)  # fmt: skip
    ref = np.linalg.solve(A, np.array(b))
    assert np.allclose(c, ref, rtol=1e-7, atol=1e-7 * scale / min(T, 1.0) ** 5)
