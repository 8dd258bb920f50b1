"""The walk trace: one row per sample, integer codes, and a measured COM that obeys statics."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.sim.walk.tracing import BALANCE_TRACE, PHASES, TRACE_COLUMNS
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT


@pytest.fixture(scope="module")
def trace():
    spec = load_walk(ROOT / "experiments" / "walk.yaml", {"gait.n_steps": 1})
    r = rollout(spec)
    assert r.trace is not None
    return r.trace


def test_columns_and_codes(trace):
    """Columns are TRACE_COLUMNS; phase, support and step are integers; every phase appears in
    order; time advances by the 5 ms sample; only a swinging sole's CoP is ever missing (and,
    open loop, the stabilizer's columns, all NaN)."""
    assert list(trace.columns) == list(TRACE_COLUMNS)
    assert [str(trace[c].dtype) for c in ("phase", "support", "step")] == ["int8", "int8", "int16"]
    seen = list(dict.fromkeys(trace["phase"].tolist()))
    assert [PHASES[i] for i in seen] == ["init", "single", "final", "rest"]
    assert np.allclose(np.diff(trace["t"]), 0.005)
    with_nan = set(trace.columns[trace.isna().any()]) - set(BALANCE_TRACE)
    assert with_nan == {"cop_r_x", "cop_r_y"}  # the right sole's CoP while it swings, only
    assert trace[list(BALANCE_TRACE)].isna().all().all()


def test_measured_com_is_above_the_zmp_at_rest(trace):
    """Standing still at the end, the measured whole-body COM projects onto the measured ZMP
    (statics) within 1 mm, and stands at the planned height within 2 mm."""
    rest = trace[trace["phase"] == PHASES.index("rest")].tail(20)
    assert np.allclose(rest["com_x"], rest["zmp_x"], atol=1e-3)
    assert np.allclose(rest["com_y"], rest["zmp_y"], atol=1e-3)
    assert np.allclose(rest["com_z"], rest["com_plan_z"], atol=2e-3)
