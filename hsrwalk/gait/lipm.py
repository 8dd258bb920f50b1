"""The 3-D linear inverted pendulum in one plane, in closed form (paper eq. 1 and 2).

In single support, measured from the support foot, ``x'' = (x - p(t)) / Tc^2`` with
``Tc = sqrt(Zc / g)``. For a piecewise-constant ZMP the solution is closed form on every piece:

    x(t)    = p + (x0 - p) cosh(t/Tc) + Tc v0 sinh(t/Tc)
    Tc v(t) = (x0 - p) sinh(t/Tc) + Tc v0 cosh(t/Tc)

which is eq. (1)'s homogeneous term plus its particular term evaluated for that ZMP. The same holds in
the lateral plane with (y, w, q) (eq. 2). Units: m, s, m/s.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hsrwalk.gait._infeasible import InfeasiblePlanError
from hsrwalk.gait.kernels import MAX_PIECES, ZMP, zmp_at, zmp_state
from hsrwalk.gait.kernels import propagate as propagate


def time_constant(com_height: float, gravity: float = 9.81) -> float:
    """Tc = sqrt(Zc / g) [s]. For Zc = 0.2395 m, Tc = 0.1562 s (method notes, section 1)."""
    return math.sqrt(com_height / gravity)


@dataclass(frozen=True)
class PiecewiseZmp:
    """A piecewise-constant ZMP function of the single-support time.

    Attributes:
        breaks: Start times of the pieces, increasing, the first 0 [s].
        levels: ZMP on each piece, relative to the support foot [m].
    """

    breaks: tuple[float, ...]
    levels: tuple[float, ...]

    @functools.cached_property
    def packed(self) -> np.void:
        """The function as a :data:`~hsrwalk.gait.kernels.ZMP` record for the compiled kernels."""
        n = len(self.levels)
        assert len(self.breaks) == n <= MAX_PIECES
        out = np.zeros(1, ZMP)[0]
        out["pieces"] = n
        out["breaks"][:n] = self.breaks
        out["levels"][:n] = self.levels
        return out

    def __call__(self, t: float) -> float:
        """ZMP at time ``t`` [m]: the level of the last break at or before it."""
        return zmp_at(self.packed, t)

    def state(self, x0: float, v0: float, t: float, tc: float) -> tuple[float, float]:
        """Closed-form state at time ``t`` from (x0, v0) at time 0 (:func:`propagate` piece by piece)."""
        return zmp_state(self.packed, x0, v0, t, tc)


def periodic_sagittal(step: float, t_ss: float, t_ds: float, tc: float) -> tuple[float, float]:
    """Periodic sagittal walking state for step length ``step`` [reconstructed, method notes sec. 2].

    With x_i = -x_f, v_i = v_f and constant velocity in double support, ``S = 2 x_f + v_f Tds``.

    Returns:
        (x_f [m], v_f [m/s]): final position relative to the support foot and final velocity.
    """
    k = tc * math.tanh(t_ss / (2 * tc))
    x_f = step / (2 + t_ds / k)
    return x_f, x_f / k


def periodic_lateral(spacing: float, t_ss: float, t_ds: float, tc: float) -> tuple[float, float]:
    """Periodic lateral walking state for the lateral step length ``spacing`` [reconstructed].

    With y_i = y_f = y0 (towards the body midline), w_i = -w_f and ``L = 2 y0 + w_f Tds``.

    Returns:
        (y0 [m], w_f [m/s]): the lateral offset of the COM from the support foot at the start and
        end of single support, and the speed towards the other foot at the end.
    """
    th = math.tanh(t_ss / (2 * tc))
    y0 = spacing / (2 + t_ds * th / tc)
    return y0, y0 * th / tc


def solve_two_level(
    x0: float, v0: float, x_f: float, v_f: float, duration: float, tc: float, split: float = 0.5
) -> PiecewiseZmp:
    """ZMP variation reaching (x_f, v_f) from (x0, v0) after ``duration``: two constant levels.

    The ZMP is P1 on the first ``split`` fraction of the remaining time and P2 on the rest. The final
    state is linear in (P1, P2), so this is a 2x2 linear solve, exact whenever the time is non-zero.
    This is hsrwalk's default ZMP family (a documented alternative to the method notes' step ZMP,
    :func:`solve_step`, whose reachable set is narrow: only errors in the unstable mode).

    Args:
        x0: Initial position relative to the support foot [m].
        v0: Initial velocity [m/s].
        x_f: Desired final position [m].
        v_f: Desired final velocity [m/s].
        duration: Remaining single-support time T [s].
        tc: Time constant [s].
        split: Where the level changes, as a fraction of ``duration``.

    Raises:
        InfeasiblePlanError: The linear system is singular (e.g. no time left).
    """
    t1 = split * duration
    t2 = duration - t1
    c1, s1 = math.cosh(t1 / tc), math.sinh(t1 / tc)
    c2, s2 = math.cosh(t2 / tc), math.sinh(t2 / tc)
    ct, st = math.cosh(duration / tc), math.sinh(duration / tc)
    # Homogeneous final state [x; Tc v]
    h0, h1 = ct * x0 + tc * st * v0, st * x0 + tc * ct * v0
    # Effect of a unit P1 (on [0, t1]) and a unit P2 (on [t1, T]) on [x; Tc v] at T
    a0, a1 = c2 * (1 - c1) + s2 * (-s1), s2 * (1 - c1) + c2 * (-s1)
    b0, b1 = 1 - c2, -s2
    r0, r1 = x_f - h0, tc * v_f - h1
    # Cramer's rule in scalar arithmetic (LAPACK's result depends on the CPU's BLAS kernel)
    det = a0 * b1 - b0 * a1
    if det == 0.0 or not math.isfinite(det):
        raise InfeasiblePlanError("Singular matrix")
    p1, p2 = (r0 * b1 - b0 * r1) / det, (a0 * r1 - r0 * a1) / det
    return PiecewiseZmp((0.0, t1), (float(p1), float(p2)))


def solve_step(
    x0: float, v0: float, x_f: float, v_f: float, duration: float, tc: float
) -> PiecewiseZmp:
    """The method notes' closed-form step ZMP: P on the first t_p of the remaining time, then 0.

    ``t_p = 2T - 2Tc atanh(d1/d2)``, ``P = d2 / (2 cosh((2T - t_p)/(2Tc)) sinh(t_p/(2Tc)))``
    [reconstructed, method notes section 2].

    Raises:
        InfeasiblePlanError: No step ZMP reaches the state (|d1/d2| >= 1, or t_p outside (0, T]).
    """
    ct, st = math.cosh(duration / tc), math.sinh(duration / tc)
    d1 = ct * x0 + tc * st * v0 - x_f
    d2 = st * x0 + tc * ct * v0 - tc * v_f
    if abs(d1) < 1e-15 and abs(d2) < 1e-15:
        return PiecewiseZmp((0.0,), (0.0,))
    if d2 == 0 or abs(d1 / d2) >= 1:
        raise InfeasiblePlanError(
            f"no step ZMP reaches the state: d1/d2 = {d1 / d2 if d2 else math.inf}"
        )
    t_p = 2 * duration - 2 * tc * math.atanh(d1 / d2)
    if not 0 < t_p <= duration + 1e-12:
        raise InfeasiblePlanError(
            f"no step ZMP reaches the state: t_p = {t_p:.6f} s outside (0, {duration}]"
        )
    t_p = min(t_p, duration)
    P = d2 / (2 * math.cosh((2 * duration - t_p) / (2 * tc)) * math.sinh(t_p / (2 * tc)))
    if t_p >= duration:
        return PiecewiseZmp((0.0,), (P,))
    return PiecewiseZmp((0.0, t_p), (P, 0.0))


def integrate(
    x0: float, v0: float, zmp: Callable[[float], float], duration: float, tc: float, dt: float
) -> tuple[float, float]:
    """Fine RK4 integration of x'' = (x - p(t)) / Tc^2, for checking the closed form."""

    def f(t: float, y: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.array([y[1], (y[0] - zmp(t)) / tc**2])

    y = np.array([x0, v0])
    n = round(duration / dt)
    h = duration / n
    for i in range(n):
        t = i * h
        k1 = f(t, y)
        k2 = f(t + h / 2, y + h / 2 * k1)
        k3 = f(t + h / 2, y + h / 2 * k2)
        k4 = f(t + h, y + h * k3)
        y = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return float(y[0]), float(y[1])
