"""The first-order sensitivity of model replicates: which drawn factor a finding's spread comes from."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from hsrwalk.experiment.findings import FACTORS, SENSITIVITY_COLUMNS, sensitivity
from hsrwalk.experiment.replicates import draws_table, replicates
from hsrwalk.spec import load_robot
from hsrwalk.spec.replicate import ReplicateSpec

from .conftest import ROBOT_YAML

N = 16


def _runs(ratio_of) -> tuple[pd.DataFrame, pd.DataFrame]:
    """A results table whose cpg/constant f ratio of replicate r is ``ratio_of(draws row r)``, and
    the model draws of those replicates."""
    draws = draws_table(replicates(ReplicateSpec(n=N, kind="model")), load_robot(ROBOT_YAML))
    rows = []
    for _, d in draws.iterrows():
        for cond, f in (("constant", 100.0), ("cpg", 100.0 * ratio_of(d)), ("cpg-feedback", 90.0)):
            rows.append({"perturbation": "nominal", "replicate": int(d["replicate"]),
                         "condition": cond, "protocol": "paper", "f_N": f, "zmp_var_x_cm2": 1.0,
                         "zmp_var_y_cm2": 1.0, "replicate_max_step_cm": 5.0,
                         "outcome": "completed"})  # fmt: skip
    return pd.DataFrame(rows), draws


def _shares(sens: pd.DataFrame, finding: str) -> pd.Series:
    return sens[sens["finding"] == finding].set_index("factor")["share"]


def test_a_ratio_made_of_one_factor_is_all_that_factor():
    """A ratio that is a linear function of the pad stiffness draw gets share 1 for it, and the
    other drawn factors only the chance share of a few per cent."""
    table, draws = _runs(lambda d: 5.0 + 2.0 * d["pad_stiffness"])
    sens = sensitivity(table, draws)
    assert list(sens.columns) == list(SENSITIVITY_COLUMNS)
    s = _shares(sens, "f cpg/constant > 1")
    assert list(s.index) == list(FACTORS)
    assert s["pad_stiffness"] == pytest.approx(1.0)
    others = s.drop(["pad_stiffness", "fsr_noise_N"])
    assert others.max() < 0.4 and others.mean() < 0.15
    row = sens[(sens["finding"] == "f cpg/constant > 1") & (sens["factor"] == "servo_gain")].iloc[0]
    assert row["n"] == N
    assert row["ratio_sd"] == pytest.approx(np.std(5 + 2 * draws["pad_stiffness"], ddof=1))


def test_two_factors_share_the_variance_by_their_contributions():
    """With ratio = a + b (independent draws), each factor's share is its part of the variance."""
    table, draws = _runs(lambda d: 5.0 + d["servo_gain"] + 100.0 * d["com_dy_m"])
    s = _shares(sensitivity(table, draws), "f cpg/constant > 1")
    va, vb = np.var(draws["servo_gain"]), np.var(100.0 * draws["com_dy_m"])
    assert s["servo_gain"] + s["com_dy_m"] == pytest.approx(1.0, abs=0.15)
    assert s["servo_gain"] == pytest.approx(va / (va + vb), abs=0.15)


def test_no_spread_no_share():
    """A factor that was not drawn (FSR noise 0) and a ratio without spread have share NaN."""
    table, draws = _runs(lambda d: 3.0)
    sens = sensitivity(table, draws)
    assert sens["share"].isna().all()
    assert math.isnan(_shares(sensitivity(*_runs(lambda d: d["friction"])), "f cpg/constant > 1")[
        "fsr_noise_N"])  # fmt: skip


def test_max_step_bounds_count_what_ended_each_search():
    """Per condition, the replicates whose maximum step ended at the singularity, at a fall or
    at the grid's end are counted from the paper protocol's rows, once per replicate."""
    import pandas as pd

    from hsrwalk.experiment.findings import max_step_bounds

    rows = [
        {"perturbation": "nominal", "condition": c, "replicate": r, "protocol": p,
         "max_step_bound_by": why}
        for c, whys in {"constant": ["singularity"] * 3, "cpg": ["fall", "capped", ""]}.items()
        for r, why in enumerate(whys)
        for p in ("paper", "common")
    ]  # fmt: skip
    b = max_step_bounds(pd.DataFrame(rows)).set_index("condition")
    assert b.loc["constant", ["n", "singularity", "fall", "capped", "other"]].tolist() == [
        3,
        3,
        0,
        0,
        0,
    ]
    assert b.loc["cpg", ["n", "singularity", "fall", "capped", "other"]].tolist() == [3, 0, 1, 1, 1]
