"""Compiled evaluation of the walking pattern: LIPM pieces, Hermite swing, quintics, a single support.

These are the arithmetic of :mod:`hsrwalk.gait.lipm`, :mod:`hsrwalk.gait.swing` and the MWPG's
per-sample evaluation, written once, here, and called from Python and from the compiled walk loop
alike. Powers are products (``s * s``, ``s * s * s``): the same bits compiled and as Python
(``NUMBA_DISABLE_JIT=1``), with nothing to keep equal to a second implementation.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

Vec = NDArray[np.float64]

#: The most pieces a piecewise ZMP holds.
MAX_PIECES = 4
F8, I8 = np.float64, np.int64
#: A piecewise-constant ZMP (:class:`~hsrwalk.gait.lipm.PiecewiseZmp`): its number of pieces,
#: their start times [s] and levels [m], padded to :data:`MAX_PIECES`.
ZMP = np.dtype([("pieces", I8), ("breaks", F8, MAX_PIECES), ("levels", F8, MAX_PIECES)])
#: A single support's plan (:func:`single_into`): the plan's start and the phase's duration,
#: both from the phase's start [s]; the support sole (x, y [m], yaw [rad]); the local LIPM state
#: at the plan's start, sagittal (x0 [m], v0 [m/s]) and lateral (y0 [m], w0 [m/s]); the two ZMP
#: functions; the swing sole's (x, y) [m] and velocity [m/s] at the plan's start, its target
#: (x, y) [m]; its yaw at the plan's start and at touchdown [rad].
SINGLE = np.dtype(
    [
        ("start", F8), ("duration", F8), ("support_x", F8), ("support_y", F8),
        ("support_yaw", F8), ("x0", F8), ("v0", F8), ("y0", F8), ("w0", F8), ("zmp_x", ZMP),
        ("zmp_y", ZMP), ("swing_from", F8, 2), ("swing_vel", F8, 2), ("swing_to", F8, 2),
        ("yaw_from", F8), ("yaw_to", F8),
    ]
)  # fmt: skip
#: A sole: position (x, y, z) [m] and yaw [rad].
FOOT = np.dtype([("pos", F8, 3), ("yaw", F8)])
#: One sample of the pattern (:func:`phase_row`): time [s]; phase code (:data:`INIT` ...
#: :data:`REST`); support and swing side (0 left, 1 right, 2 both or none); the current or last
#: single support's index; the phase's progress [1]; the COM (x, y) [m] and its velocity [m/s];
#: the planned ZMP (x, y) [m]; the soles, left then right.
SAMPLE = np.dtype(
    [
        ("t", F8), ("phase", I8), ("support", I8), ("step", I8), ("progress", F8),
        ("com", F8, 2), ("com_vel", F8, 2), ("zmp", F8, 2), ("feet", FOOT, 2), ("swing", I8),
    ]
)  # fmt: skip
#: The pattern before a sample: phase code, time into the phase [s], time [s], time left in the
#: phase after the sample [s].
BEFORE = np.dtype([("phase", I8), ("phase_time", F8), ("t", F8), ("time_left", F8)])
#: The MWPG's clock: the sample index, the time [s] and the time into the phase [s].
CLOCK = np.dtype([("sample", I8), ("t", F8), ("phase_time", F8)])
# phase codes, in the order of :data:`hsrwalk.gait.mwpg.PHASES`
INIT, SINGLE_SUPPORT, DOUBLE_SUPPORT, FINAL, REST = range(5)
#: A phase's parameters (:func:`phase_row`): its code and duration [s] (the rest: its rest time);
#: the soles at its start; init and final: the COM's quintics in x and y and Tc^2 [s^2]; single:
#: the plan, Tc [s] and the support side; double and rest: the COM (x, y) at its start [m] and
#: its velocity [m/s].
PHASE = np.dtype(
    [
        ("code", I8), ("duration", F8), ("feet", FOOT, 2), ("quintic_x", F8, 6),
        ("quintic_y", F8, 6), ("tc2", F8), ("plan", SINGLE), ("tc", F8), ("support", I8),
        ("com", F8, 2), ("com_vel", F8, 2),
    ]
)  # fmt: skip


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
def zmp_state(zmp, x0: float, v0: float, t: float, tc: float) -> tuple[float, float]:
    """The state at ``t`` under a piecewise ZMP (a :data:`ZMP` record) from (x0, v0)."""
    x, v = x0, v0
    n = zmp.pieces
    for i in range(n):
        start = zmp.breaks[i]
        end = zmp.breaks[i + 1] if i + 1 < n else math.inf
        if t <= start:
            break
        x, v = propagate(x, v, pymin(t, end) - start, zmp.levels[i], tc)
    return x, v


@njit(cache=True)
def zmp_at(zmp, t: float) -> float:
    """The piecewise ZMP's value at ``t`` (a :data:`ZMP` record): the level of the last break at
    or before it."""
    k = 0
    for i in range(zmp.pieces):
        if t >= zmp.breaks[i]:
            k = i
    return zmp.levels[k]


@njit(cache=True)
def hermite_into(p0, v0, p1, v1, duration, t, pos, vel) -> None:
    """Cubic Hermite spline per component at ``t`` (clamped): position into ``pos``, velocity into
    ``vel`` (see :func:`hsrwalk.gait.swing.hermite`)."""
    s = pymin(pymax(t / duration, 0.0), 1.0)
    s2 = s * s
    s3 = s2 * s
    h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
    d00, d10, d01, d11 = 6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s
    T = duration
    for i in range(p0.shape[0]):
        a, va, b, vb = p0[i], v0[i], p1[i], v1[i]
        pos[i] = h00 * a + h10 * T * va + h01 * b + h11 * T * vb
        vel[i] = (d00 * a + d10 * T * va + d01 * b + d11 * T * vb) / T


@njit(cache=True)
def cycloid(height: float, s: float) -> float:
    """Cycloid lift ``H (1 - cos(2 pi s)) / 2`` [m] at progress ``s`` clamped to [0, 1]."""
    return height * (1.0 - math.cos(2.0 * math.pi * pymin(pymax(s, 0.0), 1.0))) / 2.0


@njit(cache=True)
def quintic_at(c: Vec, t: float) -> tuple[float, float, float]:
    """(position, velocity, acceleration) of the quintic with coefficients ``c`` at ``t``."""
    pos = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))))
    vel = c[1] + t * (2 * c[2] + t * (3 * c[3] + t * (4 * c[4] + t * 5 * c[5])))
    acc = 2 * c[2] + t * (6 * c[3] + t * (12 * c[4] + t * 20 * c[5]))
    return pos, vel, acc


@njit(cache=True)
def quintics_into(cx: Vec, cy: Vec, tau: float, tc2: float, row) -> None:
    """COM (x, y) on two quintics at ``tau`` into a :data:`SAMPLE` ``row``: position, velocity,
    and the ZMP ``com - Tc^2 acc``."""
    px, vx, ax = quintic_at(cx, tau)
    py, vy, ay = quintic_at(cy, tau)
    row.com[0], row.com[1], row.com_vel[0], row.com_vel[1] = px, py, vx, vy
    row.zmp[0], row.zmp[1] = px - tc2 * ax, py - tc2 * ay


#: A single support's sample (:func:`single_into`): COM (x, y) [m], its velocity [m/s], the ZMP
#: [m], the swing sole (x, y) [m], its velocity [m/s] and yaw [rad], the phase's progress [1].
SINGLE_STATE = np.dtype(
    [
        ("com", F8, 2), ("com_vel", F8, 2), ("zmp", F8, 2), ("swing", F8, 2),
        ("swing_vel", F8, 2), ("swing_yaw", F8), ("progress", F8),
    ]
)  # fmt: skip


@njit(cache=True)
def single_into(plan, tau: float, tc: float, out) -> None:
    """A single support's sample at ``tau`` [s] into the phase, from its :data:`SINGLE` plan, into
    the :data:`SINGLE_STATE` record ``out``."""
    t = tau - plan.start
    x, v = zmp_state(plan.zmp_x, plan.x0, plan.v0, t, tc)
    y, w = zmp_state(plan.zmp_y, plan.y0, plan.w0, t, tc)
    zx, zy = zmp_at(plan.zmp_x, t), zmp_at(plan.zmp_y, t)
    c, s = math.cos(plan.support_yaw), math.sin(plan.support_yaw)
    px, py = plan.support_x, plan.support_y
    out.com[0], out.com[1] = px + (c * x - s * y), py + (s * x + c * y)
    out.com_vel[0], out.com_vel[1] = c * v - s * w, s * v + c * w
    out.zmp[0], out.zmp[1] = px + (c * zx - s * zy), py + (s * zx + c * zy)
    T = plan.duration - plan.start
    hermite_into(
        plan.swing_from, plan.swing_vel, plan.swing_to, np.zeros(2), T, t, out.swing,
        out.swing_vel,
    )  # fmt: skip
    u = pymin(pymax(t / T, 0.0), 1.0)
    ease = 3 * (u * u) - 2 * (u * u * u)
    out.swing_yaw = plan.yaw_from + ease * (plan.yaw_to - plan.yaw_from)
    out.progress = tau / plan.duration


@njit(cache=True)
def phase_row(P, tau: float, t: float, step: int, row) -> None:
    """One sample of the pattern into the :data:`SAMPLE` record ``row``.

    Args:
        P: The phase's parameters, a :data:`PHASE` record.
        tau: Time into the phase [s].
        t: Time since the walk began [s].
        step: The current or last single support's index.
        row: Out; a swing sole's z is 0 (the caller sets its lift).
    """
    code = P.code
    row.t, row.phase, row.support, row.step, row.swing = t, code, 2, step, 2
    for s in range(2):
        row.feet[s].pos[:] = P.feet[s].pos
        row.feet[s].yaw = P.feet[s].yaw
    if code in (INIT, FINAL):
        quintics_into(P.quintic_x, P.quintic_y, tau, P.tc2, row)
        row.progress = tau / P.duration
    elif code == SINGLE_SUPPORT:
        out = np.empty(1, SINGLE_STATE)[0]
        single_into(P.plan, tau, P.tc, out)
        row.com[:], row.com_vel[:], row.zmp[:] = out.com, out.com_vel, out.zmp
        swing = 1 - P.support
        row.support, row.swing = P.support, swing
        foot = row.feet[swing]
        foot.pos[0], foot.pos[1], foot.pos[2], foot.yaw = (
            out.swing[0],
            out.swing[1],
            0.0,
            out.swing_yaw,
        )
        row.progress = out.progress
    elif code == DOUBLE_SUPPORT:
        cx, cy = P.com[0] + P.com_vel[0] * tau, P.com[1] + P.com_vel[1] * tau
        row.com[0], row.com[1], row.com_vel[0], row.com_vel[1] = cx, cy, P.com_vel[0], P.com_vel[1]
        row.zmp[0], row.zmp[1] = cx, cy
        row.progress = tau / P.duration
    else:
        row.com[:], row.zmp[:] = P.com, P.com
        row.com_vel[:] = 0.0
        row.progress = pymin(tau / P.duration, 1.0) if P.duration > 0 else 1.0


@njit(cache=True)
def phase_rows(P, clock, dt, duration, step, upto, before, rows, n) -> int:
    """Samples of the current phase into ``rows`` from row ``n`` up to ``upto``, stopping before
    the one that ends the phase (and at the walk's end): the MWPG's clock, bit for bit.

    Args:
        P: The phase's :data:`PHASE` record (the rest's duration is its rest time).
        clock: The MWPG's :data:`CLOCK` record, advanced.
        duration: The phase's duration on the MWPG's clock [s] (infinite for the rest).
        before: Out: per sample the :data:`BEFORE` state.
        rows: Out: the :data:`SAMPLE` rows.

    Returns:
        The rows written so far.
    """
    rest = P.code == REST
    while n < upto:
        pt = clock.phase_time
        if rest and pt >= P.duration - 1e-9:
            break
        nxt = pt + dt
        if not rest and nxt >= duration - 1e-9:
            break
        b = before[n]
        b.phase, b.phase_time, b.t = P.code, pt, clock.t
        b.time_left = pymax(duration - pt - dt, 0.0)
        clock.sample += 1
        clock.t, clock.phase_time = clock.sample * dt, nxt
        phase_row(P, nxt, clock.t, step, rows[n])
        n += 1
    return n
