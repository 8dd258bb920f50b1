"""Signal analysis on synthetic signals with known answers, and the constraints' edge cases."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.cpg.analysis import analyze, constraints, oscillator_stats


def _asym(tp: float, tn: float, amp_p: float, amp_n: float, periods: int, dt: float = 0.001):
    """Half-sines: positive half of length tp, negative of length tn."""
    t = np.arange(0, periods * (tp + tn), dt) + dt / 2
    ph = np.mod(t, tp + tn)
    o = np.where(ph < tp, amp_p * np.sin(np.pi * ph / tp), -amp_n * np.sin(np.pi * (ph - tp) / tn))
    return t, o


@given(st.floats(0.3, 1.5), st.floats(0.2, 1.0), st.floats(0.2, 2.0))
def test_half_sines_known_answers(tp, tn, amp):
    """Halves, times to extrema (half of each half) and amplitude of a half-sine train."""
    t, o = _asym(tp, tn, amp, 0.7 * amp, 6)
    s = oscillator_stats(t, o)
    assert s.positive_half_s == pytest.approx(tp, abs=2e-3)
    assert s.negative_half_s == pytest.approx(tn, abs=2e-3)
    assert s.time_to_max_s == pytest.approx(tp / 2, abs=2e-3)
    assert s.time_to_min_s == pytest.approx(tn / 2, abs=2e-3)
    assert s.amplitude_final == pytest.approx(amp, rel=1e-4)
    assert len(s.periods) >= 4


def test_growing_amplitude_first_versus_final():
    """A signal whose amplitude grows shows amplitude_first < amplitude_final."""
    t, o = _asym(0.8, 0.4, 1.0, 1.0, 6)
    o = o * (0.5 + t / t[-1])
    s = oscillator_stats(t, o)
    assert s.amplitude_first < s.amplitude_final


def test_designed_signal_has_zero_constraints():
    """Halves 0.8/0.4, unit amplitude: every constraint is ~0."""
    t, o = _asym(0.8, 0.4, 1.0, 1.0, 7, dt=0.0005)
    trace = np.column_stack([t, o, o])
    c = analyze(trace, 0.8, 0.4).constraints
    assert np.max(np.abs(c)) < 2e-3


@pytest.mark.parametrize("signal", [np.zeros(500), np.ones(500), np.linspace(-1, 1, 500)])
def test_non_oscillating_gives_large_finite_violations(signal):
    """No complete period: finite violations, the timing ones large (>= 1), never NaN."""
    t = np.arange(500) * 0.005
    a = analyze(np.column_stack([t, signal, signal]), 0.8, 0.4)
    assert np.all(np.isfinite(a.constraints))
    assert np.all(np.abs(a.constraints[:4]) >= 1.0)
    assert a.constraints[10] == -1.0


def test_nan_signal_is_finite():
    """A NaN trace (a diverged CPG) still gives finite constraints."""
    t = np.arange(300) * 0.005
    o = np.full(300, np.nan)
    s = oscillator_stats(t, o)
    c = constraints(s, s, 0.8, 0.4)
    assert np.all(np.isfinite(c))
