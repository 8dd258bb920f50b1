"""The capture-point bound J₀ = m ω d of a push against the LIPM's closed form, and the N-step
bound (Koolen et al. 2012) against issue 39's figures."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.sim.disturb.capture import (
    capture_bound,
    n_step_bound,
    normalised_impulse,
    sole_poses,
)
from hsrwalk.spec.robot import FootSpec

M, G, Z = 5.5, 9.81, 0.2395
FOOT = FootSpec(length=0.10, width=0.06, thickness=0.01)
SOLE = np.array([[0.0, 0.0, 0.0, 0.0]])  # x, y, yaw, height


def test_bound_at_rest_over_the_sole_centre_is_m_omega_half_length():
    """A COM at rest over the sole's centre: ξ = c, and J₀ = m √(g/z) L/2 forward (HSR-IX's
    1.76 N s of issue 38), m √(g/z) W/2 sideways, the same backward."""
    omega = math.sqrt(G / Z)
    for direction, d in (((1, 0, 0), 0.05), ((-1, 0, 0), 0.05), ((0, 1, 0), 0.03)):
        b = capture_bound(M, G, [0, 0, Z], [0, 0, 0], SOLE, (True,), np.array(direction), FOOT)
        assert b.omega == pytest.approx(omega)
        assert b.margin == pytest.approx(d)
        assert b.bound == pytest.approx(M * omega * d)
    assert M * omega * 0.05 == pytest.approx(1.76, abs=0.005)


@given(st.floats(-0.3, 0.3), st.floats(-0.04, 0.04))
def test_velocity_shifts_the_bound_by_the_momentum(v, x):
    """A COM at x moving at v along the push: ξ = x + v/ω, so J₀ = m ω (L/2 - x) - m v: the
    robot's own momentum along the push uses up the bound, one for one."""
    omega = math.sqrt(G / Z)
    b = capture_bound(M, G, [x, 0, Z], [v, 0, 0], SOLE, (True,), np.array([1.0, 0, 0]), FOOT)
    assert b.capture[0] == pytest.approx(x + v / omega)
    assert b.bound == pytest.approx(M * omega * (0.05 - x) - M * v)


def test_double_support_and_a_slanted_push():
    """Two soles 10 cm apart side by side: the hull spans y in [-0.08, 0.08]; a push along
    (0, 1, 1) counts by its horizontal part (J₀ √2 along the full direction), and the height is
    taken above the soles."""
    soles = np.array([[0.0, 0.05, 0.0, 0.01], [0.0, -0.05, 0.0, 0.01]])
    omega = math.sqrt(G / Z)
    b = capture_bound(M, G, [0, 0, Z + 0.01], [0, 0, 0], soles, (True, True),
                      np.array([0.0, 1.0, 1.0]), FOOT)  # fmt: skip
    assert b.margin == pytest.approx(0.08)
    assert b.bound == pytest.approx(M * omega * 0.08 * math.sqrt(2))
    one = capture_bound(M, G, [0, 0, Z + 0.01], [0, 0, 0], soles, (True, False),
                        np.array([0.0, -1.0, 0.0]), FOOT)  # fmt: skip
    assert one.margin == pytest.approx(-0.02)  # the left sole alone: the COM is beyond it


def test_no_sole_on_the_ground_gives_no_bound():
    """In flight there is no support polygon: NaN, not a number that looks like a bound."""
    b = capture_bound(M, G, [0, 0, Z], [0, 0, 0], SOLE, (False,), np.array([1.0, 0, 0]), FOOT)
    assert math.isnan(b.margin) and math.isnan(b.bound)


def test_sole_poses_from_foot_frames():
    """A foot link turned 90° about z, its ankle 4 cm up and 1 cm behind the sole's centre: the
    sole's centre lies 1 cm along the foot's x (the world's y) and 4 cm down, yaw 90°."""
    foot = FootSpec(length=0.10, width=0.06, thickness=0.01, ankle_x_offset=0.01)
    s = math.sqrt(0.5)
    frames = np.array([[0.2, 0.1, 0.04, 0.0, 0.0, s, s]])
    ((x, y, yaw, z),) = sole_poses(frames, foot, 0.04)
    assert (x, y, z) == pytest.approx((0.2, 0.11, 0.0))
    assert yaw == pytest.approx(math.pi / 2)


def test_normalised_impulse_of_hsr_ix():
    """m √(g Zc) = 8.43 N s for HSR-IX (issue 38): 8.43 N s normalises to 1."""
    assert normalised_impulse(8.43, M, G, Z) == pytest.approx(1.0, abs=1e-3)


def test_n_step_bounds_of_hsr_ix_are_koolen_s():
    """HSR-IX (5.5 kg, Zc 23.95 cm, 8 cm steps) pushed sagittally from its sole's centre
    (J₀ = m ω 5 cm): the infinite-step bound is 2.00 N s with 0.4 s steps and 2.84 N s with
    0.2 s steps (issue 39's figures); zero steps leave J₀, one step adds m ω l e^(-ω Δt)."""
    m, w = 5.5, math.sqrt(9.81 / 0.2395)
    j0 = m * w * 0.05
    assert n_step_bound(j0, m, w, 0.08, 0.4, math.inf) == pytest.approx(2.00, abs=0.01)
    assert n_step_bound(j0, m, w, 0.08, 0.2, math.inf) == pytest.approx(2.84, abs=0.01)
    assert n_step_bound(j0, m, w, 0.08, 0.4, 0) == j0
    assert n_step_bound(j0, m, w, 0.08, 0.4, 1) == pytest.approx(
        j0 + m * w * 0.08 * math.exp(-w * 0.4)
    )


@given(st.integers(0, 30), st.floats(0.1, 1.0))
def test_n_step_bounds_grow_to_the_infinite_one(n, dt):
    """J_N grows with N and stays below J_∞ (the geometric series' limit)."""
    m, w = 5.5, math.sqrt(9.81 / 0.2395)
    jn, jn1 = (n_step_bound(1.0, m, w, 0.08, dt, k) for k in (n, n + 1))
    assert jn <= jn1 <= n_step_bound(1.0, m, w, 0.08, dt, math.inf) + 1e-12
