"""Walk scoring: eq. 8's f from the GRF errors, ZMP deviation statistics, the outcome's precedence."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.gait.kernels import SAMPLE
from hsrwalk.gait.mwpg import PHASES
from hsrwalk.sim.engines.sensors import NO_CONTACT
from hsrwalk.sim.walk.scoring import WalkEnd, WalkScorer
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

SPEC = load_walk(ROOT / "experiments" / "walk.yaml")


def _sample(phase: str, zmp: tuple[float, float]) -> np.void:
    """A pattern record in ``phase`` with its planned ZMP, both soles at the origin on the floor."""
    row = np.zeros(1, SAMPLE)[0]
    row["phase"], row["zmp"], row["support"], row["swing"] = PHASES.index(phase), zmp, 2, 2
    return row


def _sensing(force: float, zmp: tuple[float, float]):
    left = NO_CONTACT._replace(force=force)
    return type("S", (), {"left": left, "right": NO_CONTACT, "zmp": np.array([*zmp, 0.0])})()


class _Pattern:
    step, phase = 6, "rest"


@given(
    st.lists(
        st.tuples(st.floats(0, 100), st.sampled_from(["init", "single", "double"])),
        min_size=2,
        max_size=30,
    )
)
def test_f_sums_the_scored_grf_errors(rows):
    """f = sum of |F - m g| over the samples in single or double support (the default window)."""
    mg = 50.0
    scorer = WalkScorer(SPEC, len(rows), mg)
    for force, phase in rows:
        scorer.add(_sample(phase, (0.0, 0.0)), _sensing(force, (0.0, 0.0)))  # type: ignore[arg-type]
    m = scorer.metrics(_Pattern(), WalkEnd())  # type: ignore[arg-type]
    expected = sum(abs(f - mg) for f, p in rows if p != "init")
    assert m.f_N == pytest.approx(expected, rel=1e-12, abs=1e-9)
    assert m.samples_scored == sum(p != "init" for _, p in rows)


def test_zmp_variance_is_of_measured_minus_planned_in_cm2():
    """The ZMP variances are the population variances of measured - planned ZMP in cm^2."""
    rng = np.random.default_rng(1)
    dev = rng.normal(0.0, 0.002, (40, 2))
    scorer = WalkScorer(SPEC, 40, 0.0)
    for d in dev:
        scorer.add(_sample("single", (0.01, 0.02)), _sensing(1.0, (0.01 + d[0], 0.02 + d[1])))  # type: ignore[arg-type]
    m = scorer.metrics(_Pattern(), WalkEnd())  # type: ignore[arg-type]
    assert m.zmp_var_x_cm2 == pytest.approx(np.var(dev[:, 0] * 100), rel=1e-9)
    assert m.zmp_var_y_cm2 == pytest.approx(np.var(dev[:, 1] * 100), rel=1e-9)
    assert m.zmp_rms_cm == pytest.approx(math.sqrt(np.mean(np.sum((dev * 100) ** 2, axis=1))))


def test_outcome_precedence():
    """A fall outranks a singularity, which outranks an infeasible command; none is completed."""
    assert WalkEnd().status == "completed"
    assert WalkEnd(error="x").status == "infeasible"
    assert WalkEnd(singular={"leg": "left"}, error="x").status == "singularity"
    assert WalkEnd(outcome="fall", singular={"leg": "left"}).status == "fall"


def test_metrics_record_keeps_the_field_order():
    """The metrics mapping lists f_N before the ZMP fields, the ZMP excursion next, f by gait
    phase and the CPG's lag, the torso's advance, then the disturbances' (the terrain's seed and
    heights under the planned soles, the first push's point, start and support, and its capture
    point and bound), then the DCM stabilizer's errors last."""
    scorer = WalkScorer(SPEC, 2, 0.0)
    keys = list(scorer.metrics(_Pattern(), WalkEnd()).to_dict())  # type: ignore[arg-type]
    assert keys[:6] == ["condition", "step_length_cm", "outcome", "fell", "fall_time_s", "f_N"]
    assert keys[-31:-29] == ["zmp_outside_frac", "zmp_max_outside_cm"]
    assert keys[-29:-20] == [
        "f_touchdown_N", "f_liftoff_N", "f_single_N", "f_double_N", "f_other_N",
        "cpg_lag_mean_ms", "cpg_lag_max_ms", "cpg_lag_drift_ms", "advance_m",
    ]  # fmt: skip
    assert keys[-20:] == [
        "terrain_seed", "foothold_max_abs_m", "foothold_rms_m", "push_point_x_m",
        "push_point_y_m", "push_point_z_m", "push_start_s", "push_support",
        "push_com_vel_x_mps", "push_com_vel_y_mps", "push_omega_per_s", "push_capture_x_m",
        "push_capture_y_m", "push_capture_margin_m", "push_capture_bound_ns",
        "dcm_error_rms_mm", "com_shift_max_mm", "est_com_rms_mm", "est_vel_rms_mps",
        "est_dcm_rms_mm",
    ]  # fmt: skip
