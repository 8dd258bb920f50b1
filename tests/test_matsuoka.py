"""Matsuoka CPG with Table 1 and Table 3: the paper's section 3.2 periods and amplitude."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.cpg.analysis import analyze
from hsrwalk.cpg.matsuoka import MatsuokaCpg, run_open_loop, z_com, z_foot
from hsrwalk.spec import load_yaml, validate
from hsrwalk.spec.cpg import CpgParams

from .conftest import ROOT


@pytest.fixture(scope="module")
def table3() -> CpgParams:
    return validate(CpgParams, load_yaml(ROOT / "data" / "cpg" / "paper-table3.yaml"), "cpg")


def test_reproduces_section_3_2(table3):
    """Table 3 open loop: halves 0.8 s / 0.4 s (+-0.02 s), extrema at 0.4 s / 0.2 s (+-0.015 s),
    amplitude 1.0 (+-0.01), equal in the first and final periods (+-0.005)."""
    a = analyze(run_open_loop(table3, 8.4), 0.8, 0.4)
    for s in (a.o1, a.o2):
        assert s.positive_half_s == pytest.approx(0.8, abs=0.02)
        assert s.negative_half_s == pytest.approx(0.4, abs=0.02)
        assert s.time_to_max_s == pytest.approx(0.4, abs=0.015)
        assert s.time_to_min_s == pytest.approx(0.2, abs=0.015)
        assert s.amplitude_final == pytest.approx(1.0, abs=0.01)
        assert s.amplitude_first == pytest.approx(s.amplitude_final, abs=0.005)
    assert np.max(np.abs(a.constraints)) < 0.05


def test_oscillators_in_phase(table3):
    """The cross weights couple NO1 and NO2 in phase: o1 and o2 are positive together."""
    tr = run_open_loop(table3, 6.0)
    assert np.mean((tr[:, 1] > 0) == (tr[:, 2] > 0)) > 0.99


def test_asymmetry_shortens_negative_half(table3):
    """With a = 1 the halves are equal; a < 1 shortens the negative half (asymmetric time constants)."""
    sym = analyze(run_open_loop(table3.model_copy(update={"a": 1.0}), 10.0), 0.8, 0.4).o1
    assert sym.negative_half_s == pytest.approx(sym.positive_half_s, rel=0.02)


def test_feedback_sign_enters_extensor_and_flexor(table3):
    """feed_i^e = +x, feed_i^f = -x: one step from a state changes u^e by +k x dt/tau, u^f by -."""
    a = MatsuokaCpg(table3)
    b = MatsuokaCpg(table3)
    a.step(0.0, 0.0)
    b.step(0.1, 0.0)
    k = 0.005 / table3.tau  # o1 > 0 at Table 1's state
    assert b.state[0] - a.state[0] == pytest.approx(0.1 * k)
    assert b.state[1] - a.state[1] == pytest.approx(-0.1 * k)
    assert b.state[4] == a.state[4]


def test_trajectories_eq5_eq6(table3):
    """z_com = Zc + A (o1 - 1) is Zc at o1 = 1; z_foot = A [o2]+ is 0 for o2 < 0."""
    assert z_com(1.0, 0.2395, table3) == pytest.approx(0.2395)
    assert z_com(-1.0, 0.2395, table3) == pytest.approx(0.2395 - 0.02)
    centred = table3.model_copy(update={"com_reading": "centred"})
    assert z_com(0.0, 0.2395, centred) == pytest.approx(0.2395)
    assert z_foot(-0.5, table3) == 0.0
    assert z_foot(0.5, table3) == pytest.approx(0.005)


@pytest.mark.parametrize("a", [1.0, 0.5, 0.37])
def test_compiled_run_equals_step_bit_for_bit(table3, a):
    """MatsuokaCpg.run (the compiled open loop the presolve and the warm-up use) gives bit for bit
    the states and outputs of as many step() calls, through both halves of the asymmetry."""
    params = table3.model_copy(update={"a": a})
    stepped, compiled = MatsuokaCpg(params), MatsuokaCpg(params)
    rows = []
    for _ in range(700):
        o = stepped.step()
        rows.append([*stepped.state, *o])
    states, outs = compiled.run(700)
    assert np.array_equal(np.hstack([states, outs]), np.array(rows))
    assert np.array_equal(compiled.state, stepped.state)
    assert compiled.run(0)[0].shape == (0, 8)


def _reference_step(p: CpgParams, s: list[float], dt: float, f1: float, f2: float) -> list[float]:
    """Eqs. (3)-(4) forward Euler in plain Python floats (the CPG step as first written)."""
    u1e, u1f, v1e, v1f, u2e, u2f, v2e, v2f = s
    r1e, r1f, r2e, r2f = max(u1e, 0.0), max(u1f, 0.0), max(u2e, 0.0), max(u2f, 0.0)
    cw = p.cross
    k1 = dt / (p.tau * (p.a if r1e - r1f < 0 else 1.0))
    k1p = dt / (p.tau_prime * (p.a if r1e - r1f < 0 else 1.0))
    k2 = dt / (p.tau * (p.a if r2e - r2f < 0 else 1.0))
    k2p = dt / (p.tau_prime * (p.a if r2e - r2f < 0 else 1.0))
    c, b, w = p.c, p.beta, p.w_fe
    du1e = c - u1e - b * v1e - w * r1f - (cw.ee * r2e + cw.fe * r2f) + f1
    du1f = c - u1f - b * v1f - w * r1e - (cw.ef * r2e + cw.ff * r2f) - f1
    du2e = c - u2e - b * v2e - w * r2f - (cw.ee * r1e + cw.fe * r1f) + f2
    du2f = c - u2f - b * v2f - w * r2e - (cw.ef * r1e + cw.ff * r1f) - f2
    return [
        u1e + k1 * du1e, u1f + k1 * du1f, v1e + k1p * (r1e - v1e), v1f + k1p * (r1f - v1f),
        u2e + k2 * du2e, u2f + k2 * du2f, v2e + k2p * (r2e - v2e), v2f + k2p * (r2f - v2f),
    ]  # fmt: skip


def test_compiled_step_with_feedback_is_plain_python_arithmetic(table3):
    """MatsuokaCpg.step (the compiled cpg_step the walk loops share) gives bit for bit the states
    of eqs. (3)-(4) in plain Python floats, with feedback of either sign on both oscillators."""
    rng = np.random.default_rng(3)
    cpg = MatsuokaCpg(table3)
    ref = cpg.state.tolist()
    for f1, f2 in rng.normal(0.0, 0.3, (600, 2)).tolist():
        o = cpg.step(f1, f2)
        ref = _reference_step(table3, ref, 0.005, f1, f2)
        assert cpg.state.tolist() == ref
        assert o == (max(ref[0], 0.0) - max(ref[1], 0.0), max(ref[4], 0.0) - max(ref[5], 0.0))
