"""f by gait phase: the windows partition the scored samples and add up to f exactly; the CPG's
lag behind the touchdowns on known signals."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.gait.kernels import DOUBLE_SUPPORT, FINAL, INIT, REST, SINGLE_SUPPORT
from hsrwalk.sim.walk import phases as gp
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.spec import load_robot
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

CODES = [INIT, SINGLE_SUPPORT, DOUBLE_SUPPORT, FINAL, REST]


@given(
    st.lists(st.tuples(st.sampled_from(CODES), st.integers(1, 30)), min_size=1, max_size=12),
    st.integers(1, 12),
    st.booleans(),
)
def test_windows_partition_the_scored_samples(runs, window, walk_window):
    """Every scored sample lies in exactly one window, no unscored one in any; touchdown is the
    first ``window`` samples of a double support or closing run, lift-off of a single support."""
    phases = np.array([c for c, n in runs for _ in range(n)], dtype=np.int64)
    scored = np.isin(phases, [SINGLE_SUPPORT, DOUBLE_SUPPORT] + ([INIT, FINAL] * walk_window))
    masks = gp.part_masks(phases, scored, window)
    count = sum(m.astype(int) for m in masks.values())
    assert np.array_equal(count, scored.astype(int))
    into = gp.samples_into_phase(phases)
    landing = np.isin(phases, [DOUBLE_SUPPORT, FINAL])
    assert np.array_equal(masks["touchdown"], scored & landing & (into < window))
    assert np.array_equal(masks["liftoff"], (phases == SINGLE_SUPPORT) & (into < window))


def test_samples_into_phase_counts_each_run():
    """The count restarts at every phase change."""
    phases = np.array([0, 0, 1, 1, 1, 2, 1, 1])
    assert gp.samples_into_phase(phases).tolist() == [0, 1, 0, 1, 2, 0, 0, 1]


@pytest.mark.parametrize("condition", ["constant", "cpg", "cpg-feedback"])
def test_f_is_the_sum_of_the_traced_grf_errors(condition):
    """On a whole MuJoCo walk, f (eq. 8) recomputed from the trace alone, without the scoring
    code: the sum over the single- and double-support samples (the default window) of
    |F_l + F_r - m g|, m the engine's total mass; the touchdown part likewise from the first
    0.05 s (10 samples) of each double support. Both agree with the metrics to 1e-9, and the
    parts are non-negative with nothing scored outside the two supports."""
    from hsrwalk.sim.engines.world import make_world

    spec = load_walk(ROOT / "experiments" / "walk.yaml", {"condition": condition,
                     "sim.engine": "mujoco", "gait.n_steps": 3})  # fmt: skip
    spec = spec.model_copy(update={"robot": load_robot(ROOT / "data/robots/hsrix-calibrated.yaml")})
    r = rollout(spec, keep_trace=True)
    with make_world(spec.robot, spec.sim) as w:
        mg = w.mass * spec.sim.gravity
    tr, m = r.trace, r.metrics
    err = (tr["F_l"] + tr["F_r"] - mg).abs().to_numpy()
    phase = tr["phase"].to_numpy()
    walking = np.isin(phase, (SINGLE_SUPPORT, DOUBLE_SUPPORT))
    assert m.outcome == "completed" and m.samples_scored == int(walking.sum())
    assert m.f_N == pytest.approx(float(err[walking].sum()), rel=1e-9)
    starts = np.flatnonzero((phase == DOUBLE_SUPPORT) & (np.roll(phase, 1) != DOUBLE_SUPPORT))
    touchdown = sum(
        float(err[k : k + 10][phase[k : k + 10] == DOUBLE_SUPPORT].sum()) for k in starts
    )
    assert m.f_touchdown_N == pytest.approx(touchdown, rel=1e-9)
    parts = [m.f_touchdown_N, m.f_liftoff_N, m.f_single_N, m.f_double_N, m.f_other_N]
    assert min(parts) >= 0.0 and m.f_other_N == 0.0


def test_the_lag_of_a_shifted_oscillation():
    """An o1 whose positive half is the single support shifted by delay + i drift at step i: the
    lag of step i is that shift, so its mean, largest and drift per step are recovered (to the
    linear interpolation's error); the touchdown after the CPG's last row is not counted."""
    dt, T = 0.005, 1.2
    phases = np.array([SINGLE_SUPPORT] * 160 + [DOUBLE_SUPPORT] * 80)
    phases = np.tile(phases, 4)
    t = (np.arange(len(phases)) + 1) * dt
    td = gp.touchdowns(phases, dt)
    assert np.allclose(td, [0.805, 2.005, 3.205, 4.405])
    delay, drift = 0.010, 0.004
    u = (t - 0.005 - delay - drift * np.floor(t / T)) % T  # time into the CPG's own cycle
    o1 = np.where(u < 0.8, np.sin(np.pi * u / 0.8), -np.sin(np.pi * (u - 0.8) / 0.8))
    rows = np.column_stack([t, o1, np.zeros_like(t)])[t <= 4.0]  # the CPG stops before the 4th
    mean, largest, slope = gp.cpg_lag(rows, phases, dt)
    lags = [1000 * (delay + drift * i) for i in range(3)]
    assert mean == pytest.approx(np.mean(lags), abs=0.2)
    assert largest == pytest.approx(max(lags), abs=0.2)
    assert slope == pytest.approx(1000 * drift, abs=0.2)


def test_no_cpg_no_lag():
    """Without CPG rows the lag is NaN."""
    phases = np.array([SINGLE_SUPPORT] * 10 + [DOUBLE_SUPPORT] * 10)
    assert all(math.isnan(v) for v in gp.cpg_lag(np.zeros((0, 3)), phases, 0.005))
