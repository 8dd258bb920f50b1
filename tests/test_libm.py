"""libm's pow from numba: the value CPython's ``**`` gives, where LLVM's ``x * x`` would differ."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st
from numba import njit

from hsrwalk.libm import POW, call_pow


@njit(cache=False)
def _powers(xs: np.ndarray, y: float, fn: int) -> np.ndarray:
    out = np.empty_like(xs)
    for i in range(xs.shape[0]):
        out[i] = call_pow(fn, xs[i], y)
    return out


@njit(cache=False)
def _squares(xs: np.ndarray) -> np.ndarray:
    out = np.empty_like(xs)
    for i in range(xs.shape[0]):
        out[i] = xs[i] ** 2.0
    return out


def test_pow_is_cpythons_power_where_llvm_squares_differ():
    """On 100000 numbers in [0, 1), call_pow(x, 2) and (x, 3) equal Python's x**2 and x**3 exactly,
    while numba's own ``x ** 2.0`` (an ``x * x``) differs from x**2 on some of them (so the
    indirection is needed)."""
    xs = np.random.default_rng(0).random(100_000)
    ref = xs.tolist()
    assert _powers(xs, 2.0, POW).tolist() == [x**2 for x in ref]
    assert _powers(xs, 3.0, POW).tolist() == [x**3 for x in ref]
    assert _squares(xs).tolist() != [x**2 for x in ref]


@given(st.floats(-1e6, 1e6), st.floats(-8.0, 8.0))
def test_pow_equals_python_power(x, y):
    """For any finite base and exponent, call_pow gives Python's float power (NaN where it would
    raise: a negative base to a fractional power)."""
    got = float(_powers(np.array([x]), y, POW)[0])
    try:
        want = float(x) ** float(y)
    except (OverflowError, ZeroDivisionError):
        return
    if isinstance(want, complex):
        assert np.isnan(got)
    else:
        assert got == want or (np.isnan(got) and np.isnan(want))
