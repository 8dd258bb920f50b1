"""The vertical motions of a walk: the COM height and the swing foot's lift, per condition.

:class:`ConstantHeight` keeps the COM at Zc and lifts the swing foot on the MWPG's cycloid (the
paper's first condition). :class:`CpgHeight` runs the Matsuoka CPG (paper eqs. 1-4) with or without
GRF feedback (eq. 5) [reconstructed, method notes sec. 3]:

- the CPG runs open loop from Table 1's initial states for ``cpg_warmup`` seconds, and the walk starts
  it at the last upward zero crossing of o1 found there, so that its positive half coincides with the
  first single support;
- during the weight shift the COM height moves by a quintic from Zc to the CPG's first z_com
  (matching its vertical velocity); after the closing step it returns to Zc the same way;
- z_foot (eq. 6) lifts the swing leg during single support only, optionally eased to land at zero
  speed (``gait.foot_touchdown: eased``).

Both have the same three calls per sample: :meth:`advance` before the pattern's next sample (the CPG
step, fed by the last sensed GRF), then :meth:`com_height` and :meth:`foot_lift` of that sample.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hsrwalk.cpg.matsuoka import MatsuokaCpg, z_com, z_foot
from hsrwalk.gait.mwpg import Mwpg, Sample
from hsrwalk.gait.swing import Cycloid, eval_quintic, quintic
from hsrwalk.sim.engine import Sensing
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]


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


def touchdown_ease(spec: WalkSpec, pattern: Mwpg) -> float:
    """The factor on the CPG's z_foot for the next sample: 1, or with ``gait.foot_touchdown:
    eased`` in single support the smoothstep 3 u^2 - 2 u^3 of u = time left / touchdown_time
    (clipped to 1), which lands the foot at zero height and zero vertical speed."""
    g = spec.gait
    if g.foot_touchdown != "eased" or pattern.phase != "single":
        return 1.0
    u = min(pattern.time_left / g.touchdown_time, 1.0)
    return u * u * (3.0 - 2.0 * u)


@dataclass
class CpgOutputs:
    """The CPG's latest outputs and feedback inputs (zero in the constant-height condition).

    Attributes:
        o1: COM oscillator output [1].
        o2: Foot oscillator output [1].
        feed1: Feedback into the COM oscillator, k_com |sum F - m g| [1].
        feed2: Feedback into the foot oscillator, k_foot |sum F - m g| [1].
    """

    o1: float = 0.0
    o2: float = 0.0
    feed1: float = 0.0
    feed2: float = 0.0


class ConstantHeight:
    """The COM at Zc throughout; the swing foot on the MWPG's cycloid of ``gait.foot_height``."""

    def __init__(self, spec: WalkSpec) -> None:
        self.zc = spec.robot.nominal.com_height
        self.lift = Cycloid(spec.gait.foot_height)
        self.outputs = CpgOutputs()

    def advance(self, pattern: Mwpg, sensed: Sensing, mg: float) -> None:
        """Nothing moves before the sample: the height is fixed."""

    def com_height(self, smp: Sample) -> float:
        """Zc [m]."""
        return self.zc

    def foot_lift(self, smp: Sample) -> float:
        """The planned swing sole's height [m] (0 in double support)."""
        if smp.swing == "left":
            return float(smp.left.pos[2])
        if smp.swing == "right":
            return float(smp.right.pos[2])
        return 0.0

    def trace(self) -> Vec:
        """No CPG: an empty (0, 3) array of t [s], o1, o2."""
        return np.zeros((0, 3))


class _Lift:
    """Swing-foot height profile for the MWPG whose value the schedule sets each sample [m]."""

    def __init__(self) -> None:
        self.value = 0.0

    def __call__(self, s: float) -> float:
        return self.value


class CpgHeight:
    """z_com and z_foot from the Matsuoka CPG, with GRF feedback when ``feedback`` is set.

    Args:
        spec: The walk (its ``cpg`` must be set).
        feedback: Feed k |sum F - m g| into the oscillators (paper eq. 5).
    """

    def __init__(self, spec: WalkSpec, feedback: bool) -> None:
        params = spec.cpg
        assert params is not None
        self.spec, self.params = spec, params
        self.dt = spec.sim.control_period
        self.zc = spec.robot.nominal.com_height
        start = cpg_start_state(params, spec.cpg_warmup, self.dt)
        self.cpg = MatsuokaCpg(params, self.dt, start)
        self.k_com, self.k_foot = (params.k_com, params.k_foot) if feedback else (0.0, 0.0)
        self.lift = _Lift()
        self.outputs = CpgOutputs()
        self.z_init = self._weight_shift(start)
        self.z_final: Vec | None = None
        self.t_final0 = 0.0
        self.z_last = (self.zc, 0.0)  # last CPG height [m] and its rate [m/s]
        #: Rows (t [s], o1, o2) of every CPG step.
        self.rows: list[tuple[float, float, float]] = []

    def _weight_shift(self, start: Vec) -> Vec:
        """The quintic from Zc at rest to the CPG's first height and vertical speed."""
        probe = MatsuokaCpg(self.params, self.dt, start)
        o_start = probe.outputs[0]
        o_next = probe.step()[0]
        z0 = z_com(o_start, self.zc, self.params)
        dz0 = (z_com(o_next, self.zc, self.params) - z0) / self.dt
        return quintic(self.zc, 0.0, 0.0, z0, dz0, 0.0, self.spec.gait.start_time)

    def advance(self, pattern: Mwpg, sensed: Sensing, mg: float) -> None:
        """One CPG step, fed by the last sensed GRF error, from the last weight-shift sample on."""
        phase, dt = pattern.phase, self.dt
        in_walk = phase in ("single", "double") or (
            phase == "init" and pattern.phase_time + dt >= self.spec.gait.start_time - 1e-9
        )
        if not in_walk:
            return
        out = self.outputs
        err = abs(sensed.left.force + sensed.right.force - mg)
        out.feed1, out.feed2 = self.k_com * err, self.k_foot * err
        out.o1, out.o2 = self.cpg.step(out.feed1, out.feed2)
        self.lift.value = z_foot(out.o2, self.params) * touchdown_ease(self.spec, pattern)
        self.rows.append((pattern.t + dt, out.o1, out.o2))

    def com_height(self, smp: Sample) -> float:
        """The COM height of this sample [m]: weight-shift quintic, CPG z_com, or closing quintic."""
        if smp.phase == "init":
            return float(eval_quintic(self.z_init, smp.t)[0])
        if smp.phase in ("single", "double"):
            z = z_com(self.outputs.o1, self.zc, self.params)
            self.z_last = (z, (z - self.z_last[0]) / self.dt)
            return z
        stop = self.spec.gait.stop_time
        if self.z_final is None:
            self.z_final = quintic(self.z_last[0], self.z_last[1], 0.0, self.zc, 0.0, 0.0, stop)
            self.t_final0 = smp.t - self.dt
        return float(eval_quintic(self.z_final, min(smp.t - self.t_final0, stop))[0])

    def foot_lift(self, smp: Sample) -> float:
        """The CPG's z_foot of this sample [m]."""
        return self.lift.value

    def trace(self) -> Vec:
        """The CPG rows as an (n, 3) array: t [s], o1, o2."""
        return np.array(self.rows).reshape(-1, 3)


VerticalSchedule = ConstantHeight | CpgHeight


def vertical_schedule(spec: WalkSpec) -> VerticalSchedule:
    """The schedule of the spec's condition."""
    if spec.condition == "constant":
        return ConstantHeight(spec)
    return CpgHeight(spec, feedback=spec.condition == "cpg-feedback")
