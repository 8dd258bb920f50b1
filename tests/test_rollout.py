"""Walking in PyBullet: seven steps in all three conditions, determinism, outcomes as results."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.sim.walk.scoring import GROUND_TOL, ZMP_TOL
from hsrwalk.sim.walk.tracing import TRACE_COLUMNS
from hsrwalk.sim.walk.vertical import cpg_start_state
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

WALK = ROOT / "experiments" / "walk.yaml"


@pytest.fixture(scope="module")
def walks():
    return {
        c: rollout(load_walk(WALK, {"condition": c})) for c in ("constant", "cpg", "cpg-feedback")
    }


@pytest.mark.parametrize("condition", ["constant", "cpg", "cpg-feedback"])
def test_seven_steps_without_falling(walks, condition):
    """At S = 4 cm the robot walks seven steps, its measured ZMP inside the planned support polygon."""
    m = walks[condition].metrics
    assert m.outcome == "completed"
    assert m.fell is False
    assert m.n_steps == 7
    assert m.zmp_outside_frac == 0.0
    # recomputed from the trace, independently of the scorer: the same excursion, within ZMP_TOL
    assert m.zmp_max_outside_cm == pytest.approx(100 * _max_outside(walks[condition].trace))
    assert m.zmp_max_outside_cm <= 100 * ZMP_TOL


def _max_outside(tr) -> float:
    """The largest distance of the measured ZMP outside the planned soles on the ground [m], over
    the single and double supports."""
    from hsrwalk.geometry import outside_support

    foot = load_walk(WALK).robot.legs.foot
    worst = 0.0
    for row in tr[tr["phase"].isin([1, 2])].itertuples():
        feet = [
            (
                getattr(row, f"foot_{s}_x"),
                getattr(row, f"foot_{s}_y"),
                getattr(row, f"foot_{s}_yaw"),
            )
            for s in "lr"
            if getattr(row, f"foot_{s}_z") <= GROUND_TOL
        ]
        if np.isfinite(row.zmp_x):
            d = outside_support((row.zmp_x, row.zmp_y), feet, foot.length, foot.width)
            worst = max(worst, d)
    return worst


def test_robot_advances_seven_steps(walks):
    """The torso ends about 6 S ahead: the walk really moved the robot, not just its feet."""
    tr = walks["constant"].trace
    assert tr["base_x"].iloc[-1] - tr["base_x"].iloc[0] == pytest.approx(0.24, abs=0.03)


def test_f_is_sum_of_grf_error(walks):
    """f_N is the sum over the scored samples (single and double support) of |F_l + F_r - m g|."""
    r = walks["cpg"]
    tr = r.trace
    scored = tr["phase"].isin([1, 2])
    assert r.metrics.f_N == pytest.approx(float(np.abs(tr.loc[scored, "grf_error"]).sum()))
    assert r.metrics.samples_scored == int(scored.sum()) == 7 * 160 + 6 * 80


def test_cpg_sets_the_com_height(walks):
    """In the CPG conditions the planned COM height is Zc + A (o1 - 1): Zc at most, Zc - 2 cm at least."""
    tr = walks["cpg"].trace
    walk = tr[tr["phase"].isin([1, 2])]
    assert np.allclose(walk["z_com_plan"], 0.2395 + 0.01 * (walk["o1"] - 1.0))
    assert walk["z_com_plan"].max() <= 0.2395 + 1e-12
    assert walk["z_com_plan"].min() < 0.2395 - 0.019
    const = walks["constant"].trace
    assert np.allclose(const["com_plan_z"], 0.2395)


def test_feedback_signals(walks):
    """With feedback, feed1 = k_com |F_l + F_r - m g| from the previous sample; without, zero."""
    tr = walks["cpg-feedback"].trace
    walk = tr[tr["phase"].isin([1, 2])]
    assert np.allclose(walk["feed1"] / walk["feed2"], -0.001959 / -0.000165)
    prev = np.abs(tr["grf_error"].shift(1))
    rows = walk.index[1:]
    assert np.allclose(tr.loc[rows, "feed1"], -0.001959 * prev[rows])
    assert np.all(walks["cpg"].trace["feed1"] == 0.0)


def test_walks_start_at_single_support_phase(walks):
    """The CPG's o1 crosses zero upwards at the first single support's start (within a sample)."""
    tr = walks["cpg"].trace
    first = tr.index[tr["phase"] == 1][0]
    assert tr.loc[first - 1, "o1"] <= 0.02
    assert tr.loc[first + 1, "o1"] > 0


def test_bit_identical(walks):
    """The same spec gives a bit-identical trace."""
    again = rollout(load_walk(WALK, {"condition": "cpg-feedback"}))
    a, b = walks["cpg-feedback"].trace, again.trace
    assert list(a.columns) == list(TRACE_COLUMNS)
    assert a.equals(b)


def test_singularity_is_an_outcome():
    """A 12 cm step reaches the knee-stretch singularity: reported in the metrics, not raised."""
    m = rollout(load_walk(WALK, {"gait.command.step_length": 0.12}), keep_trace=False).metrics
    assert m.outcome == "singularity"
    assert m.singularity is True
    assert m.singularity_at["leg"] in ("left", "right")
    assert m.fell is False


def test_blowup_is_an_outcome():
    """An absurd position gain makes PyBullet diverge or the robot fall: a scored outcome, no crash."""
    spec = load_walk(WALK, {"sim.position_gain": 50.0, "gait.n_steps": 2})
    m = rollout(spec, keep_trace=False).metrics
    assert m.outcome in ("fall", "blowup")
    assert m.fell is True
    assert m.fall_time_s is not None


def test_cpg_start_state_is_upward_crossing():
    """The start state lies right after an upward zero crossing of o1."""
    spec = load_walk(WALK, {"condition": "cpg"})
    from hsrwalk.cpg.matsuoka import MatsuokaCpg

    st = cpg_start_state(spec.cpg, 3.6, 0.005)
    o1 = MatsuokaCpg(spec.cpg, 0.005, st).outputs[0]
    assert 0.0 < o1 < 0.05


def test_turning_walk_in_pybullet():
    """A walk turning 0.1 rad per step completes; the torso ends turned by about 0.6 rad."""
    import math

    r = rollout(load_walk(WALK, {"gait.command.turn": 0.1, "gait.command.step_length": 0.03}))
    assert r.metrics.outcome == "completed" and r.metrics.zmp_outside_frac == 0.0
    qx, qy, qz, qw = r.trace[["base_qx", "base_qy", "base_qz", "base_qw"]].iloc[-1]
    yaw = math.atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz))
    assert yaw == pytest.approx(0.6, abs=0.05)


def test_eased_touchdown_lands_at_zero_speed():
    """With ``gait.foot_touchdown: eased`` the CPG's swing foot reaches z = 0 at the end of every
    single support with a vanishing last height change; eq. (6) as it is keeps the CPG's own
    descent (the smoothstep's last sample is 3 (dt / T)^2 of the height T before)."""
    spec = load_walk(WALK, {"condition": "cpg", "gait.n_steps": 2, "gait.foot_touchdown": "eased"})
    tr = rollout(spec).trace
    single = (tr["phase"] == 1).to_numpy()
    ends = np.flatnonzero(single[:-1] & ~single[1:])  # last sample of each single support
    assert len(ends) == 2
    z = tr["z_foot_plan"].to_numpy()
    for k in ends:
        assert z[k] == pytest.approx(0.0, abs=1e-12)
        assert abs(z[k - 1]) <= 3 * (0.005 / 0.1) ** 2 * 0.01 + 1e-12
    assert tr["z_foot_plan"].max() > 0.005  # the foot still lifts
