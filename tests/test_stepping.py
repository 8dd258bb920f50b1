"""Step adjustment (:mod:`hsrwalk.balance.stepping`): a DCM on its nominal course gives the
nominal step, the LIPM's touchdown relation u + b = ξ₀ e^(ωT) and the bounds always hold, a
timing held fixed gives the closed form of the foothold's split, and a push forward lengthens
or hastens the step."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hsrwalk.balance.stepping import (
    StepBounds,
    StepPlan,
    StepWeights,
    adjust_step,
    nominal_offset,
)

OMEGA = math.sqrt(9.81 / 0.2395)  # HSR-IX
STEP = np.array([0.04, -0.06])  # the next foothold from the support foot [m]
T_STEP = 1.2  # Tss + Tds [s]
BOUNDS = StepBounds(t_min=0.2, t_max=1.0, x_min=-0.08, x_max=0.08, y_min=-0.12, y_max=-0.04)


def _nominal(t: float = 0.6) -> tuple[StepPlan, np.ndarray]:
    """The nominal step ``t`` [s] before its touchdown and the DCM on its course there."""
    b = nominal_offset(STEP, T_STEP, OMEGA)
    plan = StepPlan(t, STEP.copy(), b)
    return plan, (STEP + b) / math.exp(OMEGA * t)


def test_the_nominal_course_gives_the_nominal_step():
    """ξ₀ = (u_n + b_n) e^(-ω T_n): the programme returns (T_n, u_n, b_n) to 1e-9."""
    plan, xi = _nominal()
    out = adjust_step(xi, plan, OMEGA, BOUNDS)
    assert out.t == pytest.approx(plan.t, abs=1e-9)
    assert out.foothold == pytest.approx(plan.foothold, abs=1e-9)
    assert out.offset == pytest.approx(plan.offset, abs=1e-9)


def test_nominal_offset_repeats_from_foot_to_foot():
    """The periodic offset b: ξ₀ = b at the support point grows to ξ_T = step + b_next in T,
    b_next = b sagittally (equal steps) and -b laterally (alternating steps)."""
    b = nominal_offset(STEP, T_STEP, OMEGA)
    grown = b * math.exp(OMEGA * T_STEP)
    assert grown[0] == pytest.approx(STEP[0] + b[0])
    assert grown[1] == pytest.approx(STEP[1] - b[1])


@settings(max_examples=50, deadline=None)
@given(st.floats(-0.1, 0.1), st.floats(-0.1, 0.1))
def test_touchdown_relation_and_bounds_always_hold(dx, dy):
    """Whatever the DCM, u + b = ξ₀ e^(ωT) (1e-9 m) and (T, u) lie within their bounds."""
    plan, xi = _nominal()
    xi = xi + np.array([dx, dy])
    out = adjust_step(xi, plan, OMEGA, BOUNDS)
    assert out.foothold + out.offset == pytest.approx(xi * math.exp(OMEGA * out.t), abs=1e-9)
    assert BOUNDS.t_min - 1e-9 <= out.t <= BOUNDS.t_max + 1e-9
    assert BOUNDS.x_min - 1e-9 <= out.foothold[0] <= BOUNDS.x_max + 1e-9
    assert BOUNDS.y_min - 1e-9 <= out.foothold[1] <= BOUNDS.y_max + 1e-9


def test_fixed_timing_splits_the_error_by_the_weights():
    """With T pinned to T_n (t_min = t_max), u + b = s = ξ₀ τ_n, and the foothold takes the share
    w_b / (w_u + w_b) of s - (u_n + b_n): the closed form of the programme."""
    plan, xi = _nominal()
    xi = xi + np.array([0.004, 0.0])
    w = StepWeights(foothold=1.0, timing=0.1, offset=3.0)
    pinned = StepBounds(plan.t, plan.t, -1.0, 1.0, -1.0, 1.0)
    out = adjust_step(xi, plan, OMEGA, pinned, w)
    s = xi * math.exp(OMEGA * plan.t)
    share = w.offset / (w.foothold + w.offset)
    assert out.foothold == pytest.approx(plan.foothold + share * (s - plan.foothold - plan.offset))


@settings(max_examples=30, deadline=None)
@given(st.floats(0.001, 0.05))
def test_a_push_forward_lengthens_or_hastens_the_step(d):
    """A DCM ahead of its course (pushed forward) moves the foothold forward and the touchdown
    earlier, never the other way."""
    plan, xi = _nominal()
    out = adjust_step(xi + np.array([d, 0.0]), plan, OMEGA, BOUNDS)
    assert out.foothold[0] >= plan.foothold[0] - 1e-9
    assert out.t <= plan.t + 1e-9
    assert out.foothold[0] > plan.foothold[0] + 1e-6 or out.t < plan.t - 1e-6
