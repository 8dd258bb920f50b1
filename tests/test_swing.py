"""Swing-foot trajectories: the quintic's and the Hermite spline's boundary conditions, the cycloid's
start, end and peak."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.gait.swing import Cycloid, eval_quintic, hermite, quintic

#: Positions [m], velocities [m/s], accelerations [m/s^2] of the size a walk uses (no subnormals:
#: the quintic stores a0 / 2, which rounds a0 = 5e-324 to 0).
pos = st.floats(-0.5, 0.5, allow_subnormal=False)
vel = st.floats(-2.0, 2.0, allow_subnormal=False)
acc = st.floats(-20.0, 20.0, allow_subnormal=False)
duration = st.floats(0.05, 2.0)


@given(pos, vel, acc, pos, vel, acc, duration)
def test_quintic_meets_its_boundary_conditions(p0, v0, a0, p1, v1, a1, T):
    """The quintic starts exactly at (p0, v0, a0) and ends at (p1, v1, a1) after T."""
    c = quintic(p0, v0, a0, p1, v1, a1, T)
    assert eval_quintic(c, 0.0) == (p0, v0, a0)
    p, v, a = eval_quintic(c, T)
    assert p == pytest.approx(p1, abs=1e-12)
    assert v == pytest.approx(v1, abs=1e-11 / T)
    assert a == pytest.approx(a1, abs=1e-10 / T**2)


@given(pos, pos, duration, st.floats(0.0, 1.0))
def test_quintic_rest_to_rest_stays_between_its_ends(p0, p1, T, s):
    """From rest to rest the quintic moves monotonically: it never leaves [min, max] of its ends."""
    c = quintic(p0, 0.0, 0.0, p1, 0.0, 0.0, T)
    p, _, _ = eval_quintic(c, s * T)
    assert min(p0, p1) - 1e-12 <= p <= max(p0, p1) + 1e-12


@given(pos, vel, pos, vel, pos, vel, pos, vel, duration)
def test_hermite_meets_its_end_states(x0, vx0, y0, vy0, x1, vx1, y1, vy1, T):
    """The spline is exactly at p0 at t = 0 and at p1 at t = T, with the end velocities; outside
    [0, T] it stays at its ends."""
    p0, v0, p1, v1 = (x0, y0), (vx0, vy0), (x1, y1), (vx1, vy1)
    start, start_v = hermite(p0, v0, p1, v1, T, 0.0)
    end, end_v = hermite(p0, v0, p1, v1, T, T)
    assert start == p0 and end == p1
    assert start_v == pytest.approx(v0, abs=1e-12)
    assert end_v == pytest.approx(v1, abs=1e-12)
    assert hermite(p0, v0, p1, v1, T, -1.0) == (start, start_v)
    assert hermite(p0, v0, p1, v1, T, T + 1.0) == (end, end_v)


def test_hermite_velocity_is_the_derivative_of_its_position():
    """The velocity returned is the time derivative of the position (central difference)."""
    args = ((0.0, 0.1), (0.2, -0.1), (0.08, 0.07), (0.0, 0.3), 0.8)
    h = 1e-6
    for t in (0.1, 0.4, 0.7):
        (xa, ya), _ = hermite(*args, t - h)
        (xb, yb), _ = hermite(*args, t + h)
        _, (vx, vy) = hermite(*args, t)
        assert (xb - xa) / (2 * h) == pytest.approx(vx, abs=1e-6)
        assert (yb - ya) / (2 * h) == pytest.approx(vy, abs=1e-6)


@given(st.floats(0.001, 0.1))
def test_cycloid_starts_and_ends_on_the_ground_and_peaks_at_mid_swing(H):
    """z(0) = z(1) = 0 exactly, z(1/2) = H exactly, 0 <= z <= H, zero height outside [0, 1]."""
    z = Cycloid(H)
    assert z(0.0) == 0.0 and z(1.0) == 0.0
    assert z(0.5) == H
    assert z(-0.3) == 0.0 and z(1.7) == 0.0
    for k in range(101):
        assert 0.0 <= z(k / 100) <= H


@given(st.floats(0.001, 0.1), st.floats(0.0, 0.5))
def test_cycloid_is_symmetric_and_lands_softly(H, s):
    """The lift is symmetric about mid-swing, and its vertical speed vanishes at both ends
    (z grows as s^2 near lift-off)."""
    z = Cycloid(H)
    assert z(s) == pytest.approx(z(1.0 - s), abs=1e-15)
    eps = 1e-4
    assert z(eps) / eps == pytest.approx(0.0, abs=H * 2 * math.pi**2 * eps * 1.01)
    assert z(1.0 - eps) / eps == pytest.approx(0.0, abs=H * 2 * math.pi**2 * eps * 1.01)
