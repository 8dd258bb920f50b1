"""3-D LIPM closed form (eq. 1-2): agreement with fine integration, periodic states, ZMP variation."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hsrwalk.gait._infeasible import InfeasiblePlanError
from hsrwalk.gait.lipm import (
    PiecewiseZmp,
    integrate,
    periodic_lateral,
    periodic_sagittal,
    solve_step,
    solve_two_level,
    time_constant,
)

TC = time_constant(0.2395)


def test_time_constant_matches_paper():
    """Zc = 23.95 cm gives Tc = sqrt(Zc/g) = 0.1562 s (method notes)."""
    assert pytest.approx(0.1562, abs=1e-4) == TC


@settings(max_examples=15)
@given(
    st.floats(-0.03, 0.03),
    st.floats(-0.2, 0.2),
    st.floats(-0.02, 0.02),
    st.floats(-0.02, 0.02),
    st.floats(0.1, 0.7),
)
def test_closed_form_matches_fine_integration(x0, v0, p1, p2, split):
    """Closed form under a two-level ZMP equals RK4 at 0.1 ms, piece by piece, to 1e-6 m and m/s."""
    T = 0.8
    t1 = round(split * T, 4)
    zmp = PiecewiseZmp((0.0, t1), (p1, p2))
    x, v = zmp.state(x0, v0, T, TC)
    xm, vm = integrate(x0, v0, lambda t: p1, t1, TC, 1e-4)
    xi, vi = integrate(xm, vm, lambda t: p2, T - t1, TC, 1e-4)
    assert abs(x - xi) < 1e-6
    assert abs(v - vi) < 1e-6


def test_periodic_sagittal_matches_method_notes():
    """S = 5.5 cm gives x_f = 1.20 cm and v_f = 7.76 cm/s, and S = 2 x_f + v_f Tds."""
    x_f, v_f = periodic_sagittal(0.055, 0.8, 0.4, TC)
    assert x_f == pytest.approx(0.0120, abs=5e-5)
    assert v_f == pytest.approx(0.0776, abs=5e-5)
    assert 2 * x_f + v_f * 0.4 == pytest.approx(0.055)


@given(st.floats(0.0, 0.1), st.floats(0.4, 1.2), st.floats(0.1, 0.6))
def test_periodic_state_repeats(step, t_ss, t_ds):
    """From (-x_f, v_f) a single support with the ZMP on the foot ends at (x_f, v_f)."""
    x_f, v_f = periodic_sagittal(step, t_ss, t_ds, TC)
    zmp = PiecewiseZmp((0.0,), (0.0,))
    x, v = zmp.state(-x_f, v_f, t_ss, TC)
    assert x == pytest.approx(x_f, abs=1e-9)
    assert v == pytest.approx(v_f, abs=1e-9)
    # double support at constant velocity lands at -x_f of the next foot, S ahead
    assert x + v * t_ds - step == pytest.approx(-x_f, abs=1e-9)


@given(st.floats(0.03, 0.12), st.floats(0.4, 1.2), st.floats(0.1, 0.6))
def test_periodic_lateral_repeats(spacing, t_ss, t_ds):
    """From (y0, -w_f) the lateral COM returns to (y0, w_f) (signs towards the midline)."""
    y0, w = periodic_lateral(spacing, t_ss, t_ds, TC)
    zmp = PiecewiseZmp((0.0,), (0.0,))
    y, v = zmp.state(y0, -w, t_ss, TC)
    assert y == pytest.approx(y0, abs=1e-9)
    assert v == pytest.approx(w, abs=1e-9)
    assert 2 * y0 + w * t_ds == pytest.approx(spacing)


@given(
    st.floats(-0.03, 0.03), st.floats(-0.2, 0.2), st.floats(-0.03, 0.03), st.floats(-0.2, 0.2),
    st.floats(0.2, 1.0),
)  # fmt: skip
def test_two_level_zmp_reaches_commanded_state(x0, v0, xf, vf, T):
    """The solved ZMP variation reaches the commanded final state exactly (1e-9)."""
    zmp = solve_two_level(x0, v0, xf, vf, T, TC)
    x, v = zmp.state(x0, v0, T, TC)
    assert x == pytest.approx(xf, abs=1e-9)
    assert v == pytest.approx(vf, abs=1e-9)


def test_step_zmp_reaches_state_when_it_can():
    """The method notes' step ZMP reaches a state in its reachable set, and refuses one outside."""
    x_f, v_f = periodic_sagittal(0.055, 0.8, 0.4, TC)
    zmp = solve_step(0.0, 0.0, x_f, v_f, 0.8, TC)
    x, v = zmp.state(0.0, 0.0, 0.8, TC)
    assert x == pytest.approx(x_f, abs=1e-12)
    assert v == pytest.approx(v_f, abs=1e-12)
    with pytest.raises(InfeasiblePlanError, match="no step ZMP reaches the state"):
        solve_step(0.0, 0.0, 0.01, -0.05, 0.8, TC)
    assert math.isfinite(zmp.levels[0])
