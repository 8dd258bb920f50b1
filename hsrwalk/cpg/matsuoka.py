"""Two coupled Matsuoka neural oscillators (paper eq. 3 and 4), integrated once per control sample.

For oscillator i with extensor e, flexor f and the other oscillator j::

    tau u_i^e' = c - u_i^e - beta v_i^e - w_fe [u_i^f]+ - (w_ee [u_j^e]+ + w_fe' [u_j^f]+) + feed_i^e
    tau u_i^f' = c - u_i^f - beta v_i^f - w_fe [u_i^e]+ - (w_ef [u_j^e]+ + w_ff [u_j^f]+) + feed_i^f
    tau' v'    = [u]+ - v
    o_i        = [u_i^e]+ - [u_i^f]+

While o_i < 0 the oscillator uses a*tau and a*tau' (the asymmetric time constants). The robot runs the
CPG as a discrete-time system at its 5 ms sample (forward Euler); the method notes show that this is
what gives Table 3 its 0.8 s / 0.4 s halves with a constant amplitude, while a fine integrator of the
continuous system decays [reconstructed, checked]. ``dt`` is therefore part of the model.
"""

from __future__ import annotations

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.spec.cpg import CpgParams

Vec = NDArray[np.float64]


@njit(cache=True)
def relu(x: float) -> float:
    """Python's ``max(x, 0.0)``, NaN and -0.0 included (x unless 0.0 > x)."""
    return 0.0 if x < 0.0 else x


@njit(cache=True)
def cpg_step(s: Vec, coef: Vec, feed1: float, feed2: float) -> tuple[float, float]:
    """One forward-Euler step of eqs. (3)-(4) on the state ``s`` in place; returns (o1, o2) after it.

    Args:
        s: State (u1e, u1f, v1e, v1f, u2e, u2f, v2e, v2f), updated.
        coef: (dt [s], tau [s], tau' [s], a, c, beta, w_fe, w_ee', w_fe', w_ef', w_ff').
        feed1: feed_1^e (the flexor gets the negative).
        feed2: feed_2^e.
    """
    dt, tau, tau_p, a, c, b, w, ee, fe, ef, ff = coef
    u1e, u1f, v1e, v1f, u2e, u2f, v2e, v2f = s[0], s[1], s[2], s[3], s[4], s[5], s[6], s[7]
    r1e, r1f, r2e, r2f = relu(u1e), relu(u1f), relu(u2e), relu(u2f)
    k1 = dt / (tau * (a if r1e - r1f < 0 else 1.0))
    k1p = dt / (tau_p * (a if r1e - r1f < 0 else 1.0))
    k2 = dt / (tau * (a if r2e - r2f < 0 else 1.0))
    k2p = dt / (tau_p * (a if r2e - r2f < 0 else 1.0))
    du1e = c - u1e - b * v1e - w * r1f - (ee * r2e + fe * r2f) + feed1
    du1f = c - u1f - b * v1f - w * r1e - (ef * r2e + ff * r2f) - feed1
    du2e = c - u2e - b * v2e - w * r2f - (ee * r1e + fe * r1f) + feed2
    du2f = c - u2f - b * v2f - w * r2e - (ef * r1e + ff * r1f) - feed2
    s[0], s[1] = u1e + k1 * du1e, u1f + k1 * du1f
    s[2], s[3] = v1e + k1p * (r1e - v1e), v1f + k1p * (r1f - v1f)
    s[4], s[5] = u2e + k2 * du2e, u2f + k2 * du2f
    s[6], s[7] = v2e + k2p * (r2e - v2e), v2f + k2p * (r2f - v2f)
    return relu(s[0]) - relu(s[1]), relu(s[4]) - relu(s[5])


@njit(cache=True)
def _open_loop(s: Vec, n: int, coef: Vec) -> tuple[Vec, Vec]:
    """``n`` steps of :func:`cpg_step` without feedback from ``s`` (not changed).

    Returns:
        The state after each step (n, 8) and the outputs (o1, o2) after it (n, 2).
    """
    state = s.copy()
    states, outs = np.empty((n, 8)), np.empty((n, 2))
    for k in range(n):
        outs[k, 0], outs[k, 1] = cpg_step(state, coef, 0.0, 0.0)
        states[k] = state
    return states, outs


class MatsuokaCpg:
    """The two-oscillator CPG as a stateful discrete-time system.

    Args:
        params: CPG parameters.
        dt: Sample time [s] (the paper's 5 ms).
        state: Initial state (u1e, u1f, v1e, v1f, u2e, u2f, v2e, v2f); default Table 1's.

    Attributes:
        state: The current state vector.
    """

    def __init__(self, params: CpgParams, dt: float = 0.005, state: Vec | None = None) -> None:
        self.p = params
        self.dt = dt
        if state is None:
            i1, i2 = params.init1, params.init2
            state = np.array([i1.u_e, i1.u_f, i1.v_e, i1.v_f, i2.u_e, i2.u_f, i2.v_e, i2.v_f])
        self.state = np.array(state, dtype=float)
        cw = params.cross
        #: The coefficients of :func:`cpg_step`.
        p = params
        self.coef = np.array(
            [dt, p.tau, p.tau_prime, p.a, p.c, p.beta, p.w_fe, cw.ee, cw.fe, cw.ef, cw.ff],
            dtype=np.float64,
        )

    @property
    def state(self) -> Vec:
        """The current state vector (a copy)."""
        return np.array(self._s)

    @state.setter
    def state(self, value: Vec) -> None:
        self._s = np.array(value, dtype=np.float64)

    @property
    def outputs(self) -> tuple[float, float]:
        """(o1, o2) at the current state."""
        s = self._s.tolist()
        return max(s[0], 0.0) - max(s[1], 0.0), max(s[4], 0.0) - max(s[5], 0.0)

    def step(self, feed1: float = 0.0, feed2: float = 0.0) -> tuple[float, float]:
        """Advance one sample with extensor feedback ``feed1``/``feed2`` (flexors get the negative).

        Args:
            feed1: feed_1^e, eq. (7) (k_com |F_l + F_r - m g|).
            feed2: feed_2^e, eq. (7) (k_foot |F_l + F_r - m g|).

        Returns:
            (o1, o2) after the step.
        """
        return cpg_step(self._s, self.coef, feed1, feed2)

    def run(self, n: int) -> tuple[Vec, Vec]:
        """Advance ``n`` samples without feedback in one compiled loop (bit for bit :meth:`step`).

        Returns:
            The state after each sample (n, 8) and the outputs (o1, o2) after it (n, 2).
        """
        states, outs = _open_loop(self._s, n, self.coef)
        if n:
            self.state = states[-1]
        return states, outs


def run_open_loop(
    params: CpgParams, duration: float, dt: float = 0.005, state: Vec | None = None
) -> Vec:
    """Outputs of the CPG without feedback: array (n, 3) of (t [s], o1, o2), t = dt, 2 dt, ..."""
    cpg = MatsuokaCpg(params, dt, state)
    n = round(duration / dt)
    _, outs = cpg.run(n)
    out = np.empty((n, 3))
    out[:, 0] = np.arange(1, n + 1) * dt
    out[:, 1:] = outs
    return out


@njit(cache=True)
def com_of(o1: float, com_height: float, a_com: float, centred: bool) -> float:
    """Vertical COM, eq. (5) [m]: Zc + A_com o1 (``centred``) or Zc + A_com (o1 - 1)."""
    if centred:
        return com_height + a_com * o1
    return com_height + a_com * (o1 - 1.0)


@njit(cache=True)
def foot_of(o2: float, a_foot: float) -> float:
    """Swing-foot height, eq. (6): A_foot [o2]+ [m]."""
    return a_foot * relu(o2)


def z_com(o1: float, com_height: float, params: CpgParams) -> float:
    """Vertical COM, eq. (5) in the chosen reading (:func:`com_of`) [m]."""
    return com_of(float(o1), float(com_height), params.a_com, params.com_reading == "centred")


def z_foot(o2: float, params: CpgParams) -> float:
    """Swing-foot height, eq. (6): A_foot [o2]+ (:func:`foot_of`) [m]."""
    return foot_of(float(o2), params.a_foot)
