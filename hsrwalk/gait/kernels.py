"""Compiled evaluation of the walking pattern: LIPM pieces, Hermite swing, quintics, a single support.

These are the arithmetic of :mod:`hsrwalk.gait.lipm`, :mod:`hsrwalk.gait.swing` and the MWPG's
per-sample evaluation, written once, here, and called from Python and from the compiled walk loop
alike; each keeps the operations and their order of the plain-Python code it replaced (powers go
through :func:`hsrwalk.libm.call_pow`, as CPython's ``**`` does), so the values are unchanged.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.libm import call_pow

Vec = NDArray[np.float64]

# the packed single-support plan (see :func:`single_into`)
START, DURATION, SUP_X, SUP_Y, SUP_YAW, X0, V0, Y0, W0 = range(9)
ZMP_X, ZMP_Y = 9, 18  # each: pieces n, then 4 breaks [s], then 4 levels [m]
FROM, VEL, TO, YAW_FROM, YAW_TO = 27, 29, 31, 33, 34
PLAN_SIZE = 35
#: The most pieces a packed ZMP function holds.
MAX_PIECES = 4


@njit(cache=True)
def pymin(a: float, b: float) -> float:
    """Python's ``min(a, b)``: a unless b < a."""
    return b if b < a else a


@njit(cache=True)
def pymax(a: float, b: float) -> float:
    """Python's ``max(a, b)``: a unless b > a."""
    return b if b > a else a


@njit(cache=True)
def propagate(x0: float, v0: float, t: float, p: float, tc: float) -> tuple[float, float]:
    """LIPM state after ``t`` [s] under a constant ZMP ``p`` [m] (see :func:`hsrwalk.gait.lipm.propagate`)."""
    c, s = math.cosh(t / tc), math.sinh(t / tc)
    return p + (x0 - p) * c + tc * v0 * s, (x0 - p) * s / tc + v0 * c


@njit(cache=True)
def zmp_state(zmp: Vec, x0: float, v0: float, t: float, tc: float) -> tuple[float, float]:
    """The state at ``t`` under a packed piecewise ZMP ``(n, breaks[4], levels[4])`` from (x0, v0)."""
    x, v = x0, v0
    n = int(zmp[0])
    for i in range(n):
        start = zmp[1 + i]
        end = zmp[2 + i] if i + 1 < n else math.inf
        if t <= start:
            break
        x, v = propagate(x, v, pymin(t, end) - start, zmp[1 + MAX_PIECES + i], tc)
    return x, v


@njit(cache=True)
def zmp_at(zmp: Vec, t: float) -> float:
    """The packed piecewise ZMP's value at ``t``: the level of the last break at or before it."""
    k = 0
    for i in range(int(zmp[0])):
        if t >= zmp[1 + i]:
            k = i
    return zmp[1 + MAX_PIECES + k]


@njit(cache=True)
def hermite_into(p0, v0, p1, v1, duration, t, pw, pos, vel) -> None:
    """Cubic Hermite spline per component at ``t`` (clamped): position into ``pos``, velocity into
    ``vel`` (see :func:`hsrwalk.gait.swing.hermite`); ``pw`` is :data:`hsrwalk.libm.POW`."""
    s = pymin(pymax(t / duration, 0.0), 1.0)
    s2: float = call_pow(pw, s, 2.0)  # type: ignore[call-arg]
    s3: float = call_pow(pw, s, 3.0)
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    d00, d10, d01, d11 = 6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s
    T = duration
    for i in range(p0.shape[0]):
        a, va, b, vb = p0[i], v0[i], p1[i], v1[i]
        pos[i] = h00 * a + h10 * T * va + h01 * b + h11 * T * vb
        vel[i] = (d00 * a + d10 * T * va + d01 * b + d11 * T * vb) / T


@njit(cache=True)
def cycloid(height: float, s: float) -> float:
    """Cycloid lift ``H (1 - cos(2 pi s)) / 2`` at progress ``s`` clamped to [0, 1] [m]."""
    return height * (1.0 - math.cos(2.0 * math.pi * pymin(pymax(s, 0.0), 1.0))) / 2.0


@njit(cache=True)
def quintic_at(c: Vec, t: float) -> tuple[float, float, float]:
    """(position, velocity, acceleration) of the quintic with coefficients ``c`` at ``t``."""
    pos = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))))
    vel = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))
    acc = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]))
    return pos, vel, acc


@njit(cache=True)
def quintics_into(cx: Vec, cy: Vec, tau: float, tc2: float, out: Vec) -> None:
    """COM (x, y) on two quintics at ``tau``: position, velocity, and the ZMP ``com - Tc^2 acc``
    into ``out[0:6]``."""
    px, vx, ax = quintic_at(cx, tau)
    py, vy, ay = quintic_at(cy, tau)
    out[0], out[1], out[2], out[3] = px, py, vx, vy
    out[4], out[5] = px - tc2 * ax, py - tc2 * ay


@njit(cache=True)
def single_into(plan: Vec, tau: float, tc: float, pw: int, out: Vec) -> None:
    """A single support's sample at ``tau`` [s] into the phase, from its packed plan.

    ``out``: COM (x, y) [m], COM velocity [m/s], ZMP [m], swing sole (x, y) [m] and velocity
    [m/s], swing yaw [rad] and the phase's progress [1], (12,).
    """
    t = tau - plan[START]
    x, v = zmp_state(plan[ZMP_X:ZMP_Y], plan[X0], plan[V0], t, tc)
    y, w = zmp_state(plan[ZMP_Y:FROM], plan[Y0], plan[W0], t, tc)
    zx, zy = zmp_at(plan[ZMP_X:ZMP_Y], t), zmp_at(plan[ZMP_Y:FROM], t)
    c, s = math.cos(plan[SUP_YAW]), math.sin(plan[SUP_YAW])
    px, py = plan[SUP_X], plan[SUP_Y]
    out[0], out[1] = px + (c * x - s * y), py + (s * x + c * y)
    out[2], out[3] = c * v - s * w, s * v + c * w
    out[4], out[5] = px + (c * zx - s * zy), py + (s * zx + c * zy)
    T = plan[DURATION] - plan[START]
    hermite_into(
        plan[FROM:VEL], plan[VEL:TO], plan[TO:YAW_FROM], np.zeros(2), T, t, pw, out[6:8], out[8:10]
    )
    u = pymin(pymax(t / T, 0.0), 1.0)
    ease = 3 * call_pow(pw, u, 2.0) - 2 * call_pow(pw, u, 3.0)  # type: ignore[call-arg]
    out[10] = plan[YAW_FROM] + ease * (plan[YAW_TO] - plan[YAW_FROM])
    out[11] = tau / plan[DURATION]


# the phase parameters of :func:`phase_row` (``P[0]`` the phase code, init 0 ... rest 4):
#   init, final: quintic x (6), quintic y (6), Tc^2 [s^2], phase duration [s]
#   single: the packed plan (PLAN_SIZE), Tc [s], support (0 left, 1 right)
#   double: COM (x, y) at its start [m], COM velocity [m/s], duration [s]
#   rest: COM (x, y) [m], rest time [s]
INIT, SINGLE, DOUBLE, FINAL, REST = range(5)


@njit(cache=True)
def phase_row(P: Vec, F: Vec, tau: float, t: float, step: float, pw: int, row: Vec) -> None:
    """One sample of the pattern into ``row`` (the columns of :data:`hsrwalk.gait.mwpg.ROW`).

    Args:
        P: The phase's parameters (above).
        F: The soles at the phase's start: left (x, y, z [m], yaw [rad]), then right.
        tau: Time into the phase [s].
        t: Time since the walk began [s].
        step: The current or last single support's index.
        pw: :data:`hsrwalk.libm.POW`.
        row: Out; a swing sole's z is 0 (the caller sets its lift).
    """
    code = P[0]
    row[0], row[1], row[2], row[3], row[19] = t, code, 2.0, step, 2.0
    for i in range(8):
        row[11 + i] = F[i]
    if code in (INIT, FINAL):
        quintics_into(P[1:7], P[7:13], tau, P[13], row[5:11])
        row[4] = tau / P[14]
    elif code == SINGLE:
        out = np.empty(12)
        single_into(P[1 : 1 + PLAN_SIZE], tau, P[1 + PLAN_SIZE], pw, out)
        row[5:11] = out[0:6]
        support = P[2 + PLAN_SIZE]
        swing = 1 - int(support)
        row[2], row[19] = support, swing
        foot = 11 + 4 * swing
        row[foot], row[foot + 1], row[foot + 2], row[foot + 3] = out[6], out[7], 0.0, out[10]
        row[4] = out[11]
    elif code == DOUBLE:
        cx, cy = P[1] + P[3] * tau, P[2] + P[4] * tau
        row[5], row[6], row[7], row[8], row[9], row[10] = cx, cy, P[3], P[4], cx, cy
        row[4] = tau / P[5]
    else:
        row[5], row[6], row[7], row[8], row[9], row[10] = P[1], P[2], 0.0, 0.0, P[1], P[2]
        row[4] = pymin(tau / P[3], 1.0) if P[3] > 0 else 1.0


@njit(cache=True)
def phase_rows(P, F, clock, dt, duration, rest_time, step, upto, pw, before, rows, n) -> int:
    """Samples of the current phase into ``rows`` from row ``n`` up to ``upto``, stopping before
    the one that ends the phase (and at the walk's end): the MWPG's clock, bit for bit.

    Args:
        clock: (sample index, time [s], phase time [s]), advanced.
        duration: The phase's duration [s] (infinite for the rest).
        rest_time: Standing still at the end [s].
        before: Out: per sample the state before it (phase code, phase time, time, time left).

    Returns:
        The rows written so far.
    """
    rest = P[0] == REST
    while n < upto:
        pt = clock[2]
        if rest and pt >= rest_time - 1e-9:
            break
        nxt = pt + dt
        if not rest and nxt >= duration - 1e-9:
            break
        before[n, 0], before[n, 1], before[n, 2] = P[0], pt, clock[1]
        before[n, 3] = pymax(duration - pt - dt, 0.0)
        clock[0] += 1.0
        clock[1], clock[2] = clock[0] * dt, nxt
        phase_row(P, F, nxt, clock[1], step, pw, rows[n])
        n += 1
    return n
