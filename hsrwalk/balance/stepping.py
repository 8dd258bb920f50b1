"""Step adjustment: when and where the swing foot lands, from the measured DCM (issue 39).

After Khadiv et al. 2016 ("Step timing adjustment: a step toward generating robust gaits"). In
the support foot's frame, with the CoP held at the support point u₀ (the origin), the DCM at the
touchdown T from now is ξ_T = ξ₀ e^(ωT) (LIPM), and the DCM offset from the next foothold u is
b = ξ_T - u. With τ = e^(ωT) the relation is linear,

    u + b = ξ₀ τ,

so choosing (u, τ, b) is a small quadratic programme: the nominal step's foothold u_n, timing
τ_n = e^(ω T_n) and offset b_n (the periodic gait's, :func:`nominal_offset`) weighed against
each other,

    min  w_u |u - u_n|² + w_τ (τ - τ_n)² + w_b |b - b_n|²,   u in the reach box, τ in
         [e^(ω T_min), e^(ω T_max)],

solved by qpsolvers with DAQP (:func:`adjust_step`). b is free, so the programme is always
feasible; a DCM on its nominal course (ξ₀ τ_n = u_n + b_n) gives the nominal step back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hsrwalk.errors import StepAdjustmentError

Vec = NDArray[np.float64]


@dataclass(frozen=True)
class StepBounds:
    """Where and when the next foothold may be, in the support foot's frame.

    Attributes:
        t_min: Shortest time to the touchdown from now [s].
        t_max: Longest [s].
        x_min: Nearest foothold behind or ahead of the support foot [m] (x forward).
        x_max: Farthest ahead [m].
        y_min: Lowest lateral foothold [m] (y to the left).
        y_max: Highest [m].
    """

    t_min: float
    t_max: float
    x_min: float
    x_max: float
    y_min: float
    y_max: float


@dataclass(frozen=True)
class StepWeights:
    """The programme's weights: the foothold's deviation [1/m²], the timing's (of τ = e^(ωT),
    [1]) and the DCM offset's [1/m²]."""

    foothold: float = 1.0
    timing: float = 0.1
    offset: float = 10.0


@dataclass(frozen=True)
class StepPlan:
    """An adjusted step: the time to its touchdown ``t`` [s], the foothold ``foothold`` (x, y)
    [m] and the DCM offset ``offset`` (x, y) [m] there, in the support foot's frame."""

    t: float
    foothold: Vec
    offset: Vec


def nominal_offset(step: Vec, period: float, omega: float) -> Vec:
    """The DCM offset at touchdown b of a periodic walk whose steps go ``step`` (x, y) [m] from
    one foothold to the next, one every ``period`` [s] (the stance's whole cycle, single and
    double support), with the ZMP held at each foothold: ξ grows from b (relative to the support
    point) to b e^(ωT) = step + b_next. Sagittally every step is the same, b_next = b, so
    b_x = step_x / (e^(ωT) - 1); laterally the steps alternate, b_next = -b, so
    b_y = step_y / (e^(ωT) + 1) (x, y) [m]."""
    s = np.asarray(step, dtype=np.float64)
    e = math.exp(omega * period)
    return np.array([s[0] / (e - 1.0), s[1] / (e + 1.0)])


def adjust_step(
    xi: Vec,
    nominal: StepPlan,
    omega: float,
    bounds: StepBounds,
    weights: StepWeights = StepWeights(),
) -> StepPlan:
    """The step that the DCM ``xi`` (x, y) [m] (support foot's frame) asks for (see the module).

    Args:
        xi: The measured DCM relative to the support point [m].
        nominal: The planned step (its time to touchdown, foothold and offset).
        omega: ω = √(g / Zc) [1/s].
        bounds: Reach and timing limits.
        weights: The programme's weights.

    Raises:
        StepAdjustmentError: The solver found no solution.
    """
    from qpsolvers import solve_qp

    xi = np.asarray(xi, dtype=np.float64)
    w = np.array([weights.foothold] * 2 + [weights.timing] + [weights.offset] * 2)
    tau_n = math.exp(omega * nominal.t)
    target = np.array([*nominal.foothold, tau_n, *nominal.offset], dtype=np.float64)
    P, q = np.diag(2.0 * w), -2.0 * w * target
    A = np.array([[1.0, 0.0, -xi[0], 1.0, 0.0], [0.0, 1.0, -xi[1], 0.0, 1.0]])
    lb = np.array([bounds.x_min, bounds.y_min, math.exp(omega * bounds.t_min), -np.inf, -np.inf])
    ub = np.array([bounds.x_max, bounds.y_max, math.exp(omega * bounds.t_max), np.inf, np.inf])
    z = solve_qp(P, q, A=A, b=np.zeros(2), lb=lb, ub=ub, solver="daqp")
    if z is None:
        raise StepAdjustmentError(f"step adjustment: no solution for the DCM {xi.tolist()} m")
    return StepPlan(math.log(z[2]) / omega, z[:2].copy(), z[3:].copy())
