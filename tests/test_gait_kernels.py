"""The compiled pattern kernels: the plain-Python arithmetic of the LIPM pieces, the Hermite swing,
the quintic and the swing yaw, bit for bit."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.gait import kernels as gk
from hsrwalk.gait.lipm import PiecewiseZmp, propagate
from hsrwalk.gait.swing import eval_quintic, hermite

x = st.floats(-0.2, 0.2)
v = st.floats(-1.0, 1.0)
T = st.floats(0.05, 2.0)
TC = 0.1562


def _hermite_reference(p0, v0, p1, v1, duration, t):
    """The Hermite spline in plain Python floats (powers as products, as the kernel has them)."""
    s = min(max(t / duration, 0.0), 1.0)
    s2 = s * s
    s3 = s2 * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    d00, d10, d01, d11 = 6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s
    pos = tuple(h00 * a + h10 * duration * va + h01 * b + h11 * duration * vb
                for a, va, b, vb in zip(p0, v0, p1, v1, strict=True))  # fmt: skip
    vel = tuple((d00 * a + d10 * duration * va + d01 * b + d11 * duration * vb) / duration
                for a, va, b, vb in zip(p0, v0, p1, v1, strict=True))  # fmt: skip
    return pos, vel


@given(x, x, v, v, x, x, v, v, T, st.floats(-0.1, 2.1))
def test_hermite_is_the_plain_python_spline(a, b, va, vb, c, d, vc, vd, duration, t):
    """hermite (the compiled hermite_into) equals the plain-Python spline bit for bit, t clamped."""
    args = ((a, b), (va, vb), (c, d), (vc, vd), duration, t)
    assert hermite(*args) == _hermite_reference(*args)


@given(st.lists(st.floats(-10.0, 10.0), min_size=6, max_size=6), st.floats(0.0, 2.0))
def test_quintic_is_horners_rule(c, t):
    """eval_quintic is Horner's rule for the position, velocity and acceleration, bit for bit."""
    pos = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))))
    vel = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))
    acc = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]))
    assert eval_quintic(np.array(c), t) == (pos, vel, acc)


@given(x, v, st.floats(0.0, 0.8), x, x, st.floats(0.05, 0.75), st.floats(-0.1, 0.9))
def test_piecewise_zmp_propagates_piece_by_piece(x0, v0, split, p1, p2, total, t):
    """A two-piece ZMP's state is propagate() over each piece up to t and its value the level of
    the last break at or before t, bit for bit as the plain-Python loop."""
    zmp = PiecewiseZmp((0.0, split * total), (p1, p2))
    xs, vs = x0, v0
    edges = (*zmp.breaks[1:], math.inf)
    for start, end, p in zip(zmp.breaks, edges, zmp.levels, strict=True):
        if t <= start:
            break
        xs, vs = propagate(xs, vs, min(t, end) - start, p, TC)
    assert zmp.state(x0, v0, t, TC) == (xs, vs)
    assert zmp(t) == (p2 if t >= split * total else p1)


@given(x, v, T, x)
def test_propagate_is_the_closed_form(x0, v0, t, p):
    """propagate is eq. (1)'s closed form: p + (x0 - p) cosh + Tc v0 sinh, and its derivative."""
    c, s = math.cosh(t / TC), math.sinh(t / TC)
    assert propagate(x0, v0, t, p, TC) == (
        p + (x0 - p) * c + TC * v0 * s,
        (x0 - p) * s / TC + v0 * c,
    )


@given(st.floats(-1.0, 1.0), st.floats(-1.0, 1.0), st.floats(0.0, 0.8))
def test_single_support_yaw_is_the_smoothstep(yaw0, yaw1, tau):
    """A single support's swing yaw is yaw0 + (3 u^2 - 2 u^3)(yaw1 - yaw0), u = tau / T clamped,
    and its progress tau / duration."""
    plan = np.zeros(1, gk.SINGLE)[0]
    plan["duration"], plan["yaw_from"], plan["yaw_to"] = 0.8, yaw0, yaw1
    plan["zmp_x"]["pieces"] = plan["zmp_y"]["pieces"] = 1
    out = np.zeros(1, gk.SINGLE_STATE)[0]
    gk.single_into(plan, tau, TC, out)
    u = min(max(tau / 0.8, 0.0), 1.0)
    assert out["swing_yaw"] == yaw0 + (3 * (u * u) - 2 * (u * u * u)) * (yaw1 - yaw0)
    assert out["progress"] == tau / 0.8
