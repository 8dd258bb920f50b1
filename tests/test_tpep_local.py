"""TPEP's issue-28 additions: the SQP pieces, growing runs and the local refinement."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.errors import OptionsError
from hsrwalk.optim import sqp
from hsrwalk.optim.benchmarks import G05, G15, HS071
from hsrwalk.optim.problem import Evaluation
from hsrwalk.optim.scoring import FEAS_TOL, Observed
from hsrwalk.optim.tpep import OPTIONS_ISSUE15, minimize, minimize_problem


def test_qp_active_set_matches_the_analytic_solution():
    """min 1/2 |d|^2 - (1, 1).d subject to d1 + d2 = 1 and d1 <= 0.2: d = (0.2, 0.8), with
    multipliers from stationarity d - c + nu_e (1, 1) + nu_i (1, 0) = 0: nu_e = 0.2, nu_i = 0.6."""
    d, nu_e, nu_i = sqp.solve_qp(
        np.eye(2), np.array([-1.0, -1.0]), np.array([[1.0, 1.0]]), np.array([1.0]),
        np.array([[1.0, 0.0], [0.0, 1.0]]), np.array([0.2, 5.0]),
    )  # fmt: skip
    assert np.allclose(d, [0.2, 0.8])
    assert np.allclose(nu_e, [0.2]) and np.allclose(nu_i, [0.6, 0.0])


def test_qp_drops_an_inactive_start_constraint():
    """An inequality active at d = 0 (bi = 0) whose multiplier would be negative leaves the working
    set: min 1/2 |d|^2 + (1, 0).d with d1 <= 0 gives the unconstrained d = (-1, 0)."""
    d, _, nu_i = sqp.solve_qp(
        np.eye(2), np.array([1.0, 0.0]), np.zeros((0, 2)), np.zeros(0),
        np.array([[1.0, 0.0]]), np.array([0.0]),
    )  # fmt: skip
    assert np.allclose(d, [-1.0, 0.0]) and nu_i[0] == 0.0


def test_damped_bfgs_keeps_b_positive_definite():
    """With negative curvature along s (s'y < 0) the damped update stays positive definite and
    satisfies the secant equation B+ s = y_damped, y_damped = theta y + (1 - theta) B s."""
    B = np.diag([2.0, 1.0])
    s, y = np.array([1.0, 0.5]), np.array([-1.0, 0.2])
    out = sqp.damped_bfgs(B, s, y)
    assert np.all(np.linalg.eigvalsh(out) > 0)
    sBs = s @ B @ s
    theta = 0.8 * sBs / (sBs - s @ y)
    assert np.allclose(out @ s, theta * y + (1 - theta) * B @ s)


def test_forward_differences_of_a_linear_problem_are_exact():
    """f = 3 z1 - 2 z2, h = z1 + z2 - 1, g = z2 - 0.5: the gradient and Jacobians to rounding, the
    step turned back at the upper bound."""

    def ev(z):
        return Evaluation(3 * z[0] - 2 * z[1], (z[0] + z[1] - 1,), (z[1] - 0.5,))

    z = np.array([0.3, 1.0])
    Z, h = sqp.fd_points(z, 1e-6)
    assert h[1] < 0 and np.all(Z <= 1.0)
    grad, jh, jg = sqp.derivatives(ev(z), [ev(p) for p in Z], h)
    assert np.allclose(grad, [3, -2]) and np.allclose(jh, [[1, 1]]) and np.allclose(jg, [[0, 1]])


@pytest.mark.parametrize("problem", [G05, G15], ids=lambda b: b.name)
def test_local_refinement_reaches_optimum_within_3000(problem):
    """With the defaults, an evaluation within the scoring's tolerances of the optimum comes within
    3000 evaluations on problems with equalities (seed 0); issue 15's scheme needs more than that."""
    first = []
    for opts in ({}, OPTIONS_ISSUE15):
        obs = Observed(problem)
        minimize_problem(
            obs, problem.bounds, seed=0, max_evals=3000, feasibility_tol=FEAS_TOL, **opts
        )
        first.append(obs.first_success)
    assert first[0] is not None and first[0] <= 3000, first
    assert first[1] is None, first


def test_local_refinement_uses_the_tolerance():
    """The refinement meets |h| <= local_tolerance feasibility_tol: on g03 (f* -1.0005 within
    |h| <= 1e-4, -1 at h = 0) it goes below -1.0004, as only a point with h near 1e-4 can."""
    from hsrwalk.optim.benchmarks import G03

    r = minimize_problem(G03, G03.bounds, seed=0, max_evals=3000, feasibility_tol=1e-4)
    assert r.max_violation <= 1e-4
    assert r.fun < -1.0004


def test_runs_grow_on_schedule():
    """Run k spends 600 2^k evaluations (the last all the rest) from a population of
    round(30 1.5^k): its first row counts the runs before it and its first population."""
    centre = np.array([0.3, -0.2, 0.1])
    r = minimize(lambda x: float(np.sum((x - centre) ** 2)), [(-1.0, 1.0)] * 3, max_evals=8000)
    firsts = {h["run"]: h["n_evals"] for h in reversed(r.history)}
    assert sorted(firsts) == [0, 1, 2]  # 600, 1200, then the last 6200 (its 2400 + 3800 < 4800)
    for k, n in firsts.items():
        assert n == 600 * (2**k - 1) + round(30 * 1.5**k), (k, n)
    assert r.n_evals == 8000 and r.fun < 1e-12


def test_resume_inside_a_later_runs_refinement(tmp_path):
    """A run interrupted in run 1's local refinement resumes to the uninterrupted result."""
    from tests.test_tpep import _same

    bm = HS071
    full = minimize_problem(bm, bm.bounds, seed=9, max_evals=5000)
    ck = tmp_path / "tpep.ckpt"

    class StopError(Exception):
        pass

    def interrupt(row):
        if row["run"] == 1 and row["stage"] == "local":
            raise StopError

    with pytest.raises(StopError):
        minimize_problem(bm, bm.bounds, seed=9, max_evals=5000, checkpoint=ck, callback=interrupt)
    resumed = minimize_problem(bm, bm.bounds, seed=9, max_evals=5000, checkpoint=ck, resume=True)
    _same(full, resumed)


def test_bad_new_options():
    """The new options are checked."""
    for bad in (
        {"run_budget": 10},
        {"run_growth": 0.5},
        {"local_step": 0.0},
        {"local_tolerance": 1.0},
    ):
        with pytest.raises(OptionsError):
            minimize(lambda x: 0.0, [(0, 1)], **bad)
