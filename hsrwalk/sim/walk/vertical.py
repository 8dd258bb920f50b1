"""The vertical motions of a walk: the COM height and the swing foot's lift, per condition.

:class:`ConstantHeight` keeps the COM at Zc and lifts the swing foot on the MWPG's cycloid (the
paper's first condition). :class:`CpgHeight` runs the Matsuoka CPG (paper eqs. 1-4) with or without
GRF feedback (eq. 7) [reconstructed, method notes sec. 3]:

- the CPG runs open loop from Table 1's initial states for ``cpg_warmup`` seconds, and the walk starts
  it at the last upward zero crossing of o1 found there, so that its positive half coincides with the
  first single support;
- during the weight shift the COM height moves by a quintic from Zc to the CPG's first z_com
  (matching its vertical velocity); after the closing step it returns to Zc the same way;
- z_foot (eq. 6) lifts the swing leg during single support only, optionally eased to land at zero
  speed (``gait.foot_touchdown: eased``).

Both have the same three calls per sample: :meth:`advance` before the pattern's next sample (the CPG
step, fed by the last sensed GRF), then :meth:`com_height` and :meth:`foot_lift` of that sample.
The arithmetic of a sample is in the compiled kernels :func:`cpg_advance`, :func:`height_at` and
:func:`swing_lift`, which the compiled walk loop (:mod:`hsrwalk.sim.walk.compiled`) calls too; the
classes keep the state (a :data:`HEIGHT_STATE` record) and the trace.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.cpg.matsuoka import MatsuokaCpg, com_of, cpg_step, foot_of
from hsrwalk.gait.kernels import DOUBLE_SUPPORT, INIT, SINGLE_SUPPORT, cycloid, pymin, quintic_at
from hsrwalk.gait.mwpg import PHASES, Mwpg, Sample
from hsrwalk.gait.swing import quintic
from hsrwalk.robot.inputs import robot_spec
from hsrwalk.sim.engines.engine import Sensing
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]

#: The vertical schedule's state between samples: the CPG's outputs o1, o2 [1] and feedback
#: inputs feed1, feed2 [1]; the swing sole's lift [m]; the last CPG COM height [m] and its rate
#: [m/s]; when the closing quintic's clock starts [s] (NaN until it is made).
HEIGHT_STATE = np.dtype(
    [
        ("o1", np.float64), ("o2", np.float64), ("feed1", np.float64), ("feed2", np.float64),
        ("lift", np.float64), ("z_last", np.float64), ("dz_last", np.float64),
        ("t_final0", np.float64),
    ]
)  # fmt: skip


class HeightConstants(NamedTuple):
    """What the height kernels read of the walk spec.

    Attributes:
        cpg: Whether the CPG runs (every condition but ``constant``).
        com: Whether the CPG makes the COM height (else Zc; the ``cpg-foot`` ablation keeps Zc).
        foot: Whether the CPG lifts the swing foot (else the cycloid; the ``cpg-com`` ablation
            keeps the cycloid).
        dt: Control period [s].
        zc: Nominal COM height Zc [m].
        start_time: Weight-shift duration [s].
        stop_time: Duration from the last single support to rest [s].
        touchdown_time: Easing window before touchdown [s].
        eased: Whether z_foot is eased to land at zero speed.
        k_com: Feedback gain into the COM oscillator (0 without feedback) [1/N].
        k_foot: Feedback gain into the foot oscillator (0 without feedback) [1/N].
        a_com: A_com of eq. (5) [m].
        a_foot: A_foot of eq. (6) [m].
        centred: Eq. (5)'s centred reading (else the dip reading).
        foot_height: The cycloid's lift in the constant-height condition [m].
        signed: Eq. (7)'s signed reading, feed = k (sum F - m g) (else k |sum F - m g|).
    """

    cpg: bool
    com: bool
    foot: bool
    dt: float
    zc: float
    start_time: float
    stop_time: float
    touchdown_time: float
    eased: bool
    k_com: float
    k_foot: float
    a_com: float
    a_foot: float
    centred: bool
    foot_height: float
    signed: bool


def height_constants(spec: WalkSpec) -> HeightConstants:
    """The :class:`HeightConstants` of ``spec``'s condition."""
    g, p = spec.gait, spec.cpg
    cpg = spec.condition != "constant"
    assert p is not None or not cpg, "the CPG conditions need spec.cpg"
    feedback = spec.condition == "cpg-feedback"
    return HeightConstants(
        cpg=cpg,
        com=cpg and spec.condition != "cpg-foot",
        foot=cpg and spec.condition != "cpg-com",
        dt=spec.sim.control_period,
        zc=robot_spec(spec.controller).nominal.com_height,
        start_time=g.start_time,
        stop_time=g.stop_time,
        touchdown_time=g.touchdown_time,
        eased=g.foot_touchdown == "eased",
        k_com=p.k_com if feedback and p is not None else 0.0,
        k_foot=p.k_foot if feedback and p is not None else 0.0,
        a_com=p.a_com if p is not None else 0.0,
        a_foot=p.a_foot if p is not None else 0.0,
        centred=p is not None and p.com_reading == "centred",
        foot_height=g.foot_height,
        signed=p is not None and p.feedback.law == "signed",
    )


@njit(cache=True)
def cpg_advance(c, before, force: float, mg: float, coef: Vec, cpg: Vec, h) -> bool:
    """One CPG step before a sample, fed by the last sensed GRF error (eq. 7: k |sum F - m g|, or
    k (sum F - m g) in the signed reading), from the last weight-shift sample on; sets the swing
    sole's lift z_foot (eq. 6).

    Args:
        c: :class:`HeightConstants`.
        before: The pattern before the sample, a :data:`~hsrwalk.gait.kernels.BEFORE` record.
        force: F_l + F_r sensed after the last sample [N].
        mg: The robot's weight m g [N].
        coef: The CPG's coefficients (:attr:`MatsuokaCpg.coef`).
        cpg: The CPG's state, advanced.
        h: The :data:`HEIGHT_STATE` record, updated.

    Returns:
        Whether the CPG stepped.
    """
    phase = before.phase
    in_walk = phase in (SINGLE_SUPPORT, DOUBLE_SUPPORT) or (
        phase == INIT and before.phase_time + c.dt >= c.start_time - 1e-9
    )
    if not in_walk:
        return False
    err = force - mg if c.signed else abs(force - mg)
    h.feed1, h.feed2 = c.k_com * err, c.k_foot * err
    h.o1, h.o2 = cpg_step(cpg, coef, h.feed1, h.feed2)
    ease = 1.0
    if c.eased and phase == SINGLE_SUPPORT:  # smoothstep 3 u^2 - 2 u^3, u = time left / window
        u = pymin(before.time_left / c.touchdown_time, 1.0)
        ease = u * u * (3.0 - 2.0 * u)
    h.lift = foot_of(h.o2, c.a_foot) * ease
    return True


@njit(cache=True)
def height_at(c, phase: int, t: float, h, z_init: Vec, z_final: Vec) -> float:
    """The COM height of a sample [m]: Zc, or the weight-shift quintic, the CPG's z_com (eq. 5)
    or the closing quintic; NaN when the closing quintic is due but not made
    (:func:`closing_quintic`)."""
    if not c.com:
        return c.zc
    if phase == INIT:
        return quintic_at(z_init, t)[0]
    if phase in (SINGLE_SUPPORT, DOUBLE_SUPPORT):
        z = com_of(h.o1, c.zc, c.a_com, c.centred)
        h.dz_last = (z - h.z_last) / c.dt
        h.z_last = z
        return z
    if math.isnan(h.t_final0):
        return math.nan
    return quintic_at(z_final, pymin(t - h.t_final0, c.stop_time))[0]


@njit(cache=True)
def swing_lift(c, progress: float, h) -> float:
    """The swing sole's height [m]: the CPG's z_foot, or the cycloid at the phase's progress."""
    if c.foot:
        return h.lift
    return cycloid(c.foot_height, progress)


def closing_quintic(c: HeightConstants, t: float, h: np.void, z_final: Vec) -> None:
    """Make the closing quintic into ``z_final`` at the first closing sample (time ``t`` [s]): from
    the last CPG height and rate back to Zc at rest over ``stop_time``."""
    z0, dz0 = float(h["z_last"]), float(h["dz_last"])
    z_final[:] = quintic(z0, dz0, 0.0, c.zc, 0.0, 0.0, c.stop_time)
    h["t_final0"] = t - c.dt


def cpg_start_state(params: CpgParams, warmup: float, dt: float) -> Vec:
    """The CPG state at the last upward zero crossing of o1 within ``warmup`` seconds of open loop.

    Falls back to Table 1's initial state when o1 never crosses zero upwards.
    """
    cpg = MatsuokaCpg(params, dt)
    first, start = cpg.outputs[0], cpg.state
    states, outs = cpg.run(round(warmup / dt))
    o1 = outs[:, 0]
    prev = np.concatenate([[first], o1[:-1]])
    up = np.flatnonzero((prev <= 0) & (o1 > 0))
    return states[up[-1]].copy() if len(up) else start


@dataclass
class CpgOutputs:
    """The CPG's latest outputs and feedback inputs (zero in the constant-height condition).

    Attributes:
        o1: COM oscillator output [1].
        o2: Foot oscillator output [1].
        feed1: Feedback into the COM oscillator, k_com |sum F - m g| (or signed) [1].
        feed2: Feedback into the foot oscillator, k_foot |sum F - m g| (or signed) [1].
    """

    o1: float = 0.0
    o2: float = 0.0
    feed1: float = 0.0
    feed2: float = 0.0


def _before(pattern: Mwpg) -> np.void:
    """The pattern's state before its next sample, a :data:`~hsrwalk.gait.kernels.BEFORE` record."""
    from hsrwalk.gait.kernels import BEFORE

    b = np.zeros(1, BEFORE)[0]
    b["phase"], b["phase_time"] = PHASES.index(pattern.phase), pattern.phase_time
    b["t"], b["time_left"] = pattern.t, pattern.time_left
    return b


class _Lift:
    """Swing-foot height profile for the MWPG: :func:`swing_lift` of the schedule's state [m]."""

    def __init__(self, c: HeightConstants, h: np.void) -> None:
        self.c, self.h = c, h

    def __call__(self, s: float) -> float:
        return float(swing_lift(self.c, float(s), self.h))


class VerticalSchedule:
    """The vertical schedule of a walk (see the module docstring); :func:`vertical_schedule`
    makes the one of the spec's condition.

    Attributes:
        constants: What the kernels read (:class:`HeightConstants`).
        state: The :data:`HEIGHT_STATE` record between samples.
        lift: The swing-foot profile to give the MWPG.
        coef: The CPG's coefficients (zeros in the constant condition).
        cpg: The CPG's state (zeros in the constant condition).
        z_init: The weight-shift quintic's coefficients (zeros in the constant condition).
        z_final: The closing quintic's coefficients once made (zeros before).
        rows: Rows (t [s], o1, o2) of every CPG step.
    """

    def __init__(self, spec: WalkSpec) -> None:
        self.constants = c = height_constants(spec)
        self.state = np.zeros(1, HEIGHT_STATE)[0]
        self.state["z_last"], self.state["t_final0"] = c.zc, math.nan
        self.lift = _Lift(c, self.state)
        self.coef, self.cpg, self.z_init = np.zeros(11), np.zeros(8), np.zeros(6)
        self.z_final = np.zeros(6)
        self.rows: list[tuple[float, float, float]] = []
        if c.cpg:
            assert spec.cpg is not None
            start = cpg_start_state(spec.cpg, spec.cpg_warmup, c.dt)
            probe = MatsuokaCpg(spec.cpg, c.dt, start)
            self.coef, self.cpg = probe.coef, probe.state
            if c.com:
                self.z_init = self._weight_shift(probe)

    def _weight_shift(self, probe: MatsuokaCpg) -> Vec:
        """The quintic from Zc at rest to the CPG's first height and vertical speed."""
        c = self.constants
        o_start = probe.outputs[0]
        o_next = probe.step()[0]
        z0 = com_of(o_start, c.zc, c.a_com, c.centred)
        dz0 = (com_of(o_next, c.zc, c.a_com, c.centred) - z0) / c.dt
        return quintic(c.zc, 0.0, 0.0, z0, dz0, 0.0, c.start_time)

    @property
    def outputs(self) -> CpgOutputs:
        """The CPG's latest outputs and feedback inputs."""
        h = self.state
        return CpgOutputs(*(float(h[f]) for f in ("o1", "o2", "feed1", "feed2")))

    def advance(self, pattern: Mwpg, sensed: Sensing, mg: float) -> None:
        """One CPG step before the pattern's next sample (:func:`cpg_advance`), if any."""
        self.step(pattern, sensed.left.force + sensed.right.force, mg)

    def step(self, pattern: Mwpg, force: float, mg: float) -> None:
        """One CPG step before the pattern's next sample, fed by ``force`` = F_l + F_r [N]
        against the weight ``mg`` [N] (eq. 7), if the CPG runs."""
        if not self.constants.cpg:
            return
        if cpg_advance(
            self.constants, _before(pattern), force, mg, self.coef, self.cpg, self.state
        ):
            self.rows.append((pattern.t + self.constants.dt, *self.outputs_pair()))

    def outputs_pair(self) -> tuple[float, float]:
        """(o1, o2) after the last CPG step."""
        return float(self.state["o1"]), float(self.state["o2"])

    def com_height(self, smp: Sample) -> float:
        """The COM height of this sample [m] (:func:`height_at`)."""
        c, h, phase = self.constants, self.state, PHASES.index(smp.phase)
        z = height_at(c, phase, smp.t, h, self.z_init, self.z_final)
        if math.isnan(z) and math.isnan(h["t_final0"]):
            closing_quintic(c, smp.t, h, self.z_final)
            z = height_at(c, phase, smp.t, h, self.z_init, self.z_final)
        return float(z)

    def foot_lift(self, smp: Sample) -> float:
        """The swing sole's height of this sample [m] (0 in double support)."""
        if self.constants.foot:
            return float(self.state["lift"])
        if smp.swing is None:
            return 0.0
        return float((smp.left if smp.swing == "left" else smp.right).pos[2])

    def trace(self) -> Vec:
        """The CPG rows as an (n, 3) array: t [s], o1, o2 (empty without a CPG)."""
        return np.array(self.rows).reshape(-1, 3)


def vertical_schedule(spec: WalkSpec) -> VerticalSchedule:
    """The schedule of the spec's condition: Zc and the cycloid, or the CPG with or without
    feedback."""
    return VerticalSchedule(spec)
