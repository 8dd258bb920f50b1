"""A walk's score: the paper's f (eq. 8), the ZMP deviation statistics, and how the walk ended.

:class:`WalkScorer` takes each control sample's plan and sensing; :meth:`WalkScorer.metrics` turns
them into a :class:`WalkMetrics` once the walk ends.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any, NamedTuple, Protocol

import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.gait.kernels import DOUBLE_SUPPORT, FINAL, INIT, SINGLE_SUPPORT
from hsrwalk.geometry import support_distance
from hsrwalk.robot.inputs import robot_spec
from hsrwalk.sim.engines.engine import Sensing
from hsrwalk.sim.walk import phases as gait_phases
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]
#: A planned sole this close to the ground counts as support (FSRs touch before the plan lands) [m].
GROUND_TOL = 1e-3
#: A measured ZMP further than this outside the planned support polygon counts as outside [m].
ZMP_TOL = 5e-4


@dataclass
class WalkEnd:
    """Why a walk stopped early; all None for a walk that ran to its end.

    Attributes:
        outcome: ``"fall"`` or ``"blowup"`` from the engine's test of the sensing.
        singular: Where the IK met the knee-stretch singularity: time_s, step, leg, phase.
        error: The message of an infeasible command or an IK failure.
    """

    outcome: str | None = None
    singular: dict[str, object] | None = None
    error: str | None = None

    @property
    def status(self) -> str:
        """``fall``, ``blowup``, ``singularity``, ``infeasible`` or ``completed``."""
        if self.outcome:
            return self.outcome
        if self.singular:
            return "singularity"
        return "infeasible" if self.error else "completed"


@dataclass(frozen=True)
class WalkMetrics:
    """The walk's scalar results.

    Attributes:
        condition: ``constant``, ``cpg`` or ``cpg-feedback``.
        step_length_cm: The commanded step length S [cm].
        outcome: ``completed``, ``fall``, ``blowup``, ``singularity`` or ``infeasible``.
        fell: Whether it fell or blew up.
        fall_time_s: When it fell [s], else None.
        f_N: Paper eq. 8's sum over the scored samples of |F_l + F_r - m g| [N].
        zmp_var_x_cm2: Variance of the measured minus planned ZMP in x over the scored samples
            with a ZMP [cm^2].
        zmp_var_y_cm2: The same in y [cm^2].
        zmp_rms_cm: RMS of that deviation's norm [cm].
        n_steps: Single supports completed.
        singularity: Whether the IK met the knee-stretch singularity.
        singularity_at: Where (time_s, step, leg, phase), else None.
        error: An infeasible command's or an IK failure's message, else None.
        samples_scored: Samples in the metrics window.
        duration_s: Walk time simulated [s].
        zmp_outside_frac: Fraction of scored samples with a ZMP whose measured ZMP lies more than
            :data:`ZMP_TOL` outside the planned support polygon (NaN without any).
        zmp_max_outside_cm: The largest such distance [cm].
        f_touchdown_N: f's part in the touchdown windows (:mod:`hsrwalk.sim.walk.phases`) [N].
        f_liftoff_N: Its part in the lift-off windows [N].
        f_single_N: Its part in the rest of the single supports [N].
        f_double_N: Its part in the rest of the double supports [N].
        f_other_N: Its part in the weight shift and the closing phase (window ``walk``) [N].
        cpg_lag_mean_ms: Mean lag of o1's downward zero crossing behind the touchdown it should
            meet (NaN without a CPG) [ms].
        cpg_lag_max_ms: The largest |lag| [ms].
        cpg_lag_drift_ms: The lag's change per step (least-squares slope) [ms].
        advance_m: How far the torso went along x, from where it was put down to the walk's end
            [m] (NaN until the rollout sets it; a walk blocked by an obstacle completes its
            pattern but does not advance).
        terrain_seed: The rough ground's seed (-1 for any other ground).
        foothold_max_abs_m: The largest |h| of the ground's grid nodes under the soles the MWPG
            plans (:mod:`hsrwalk.sim.walk.footholds`) [m] (NaN on flat ground).
        foothold_rms_m: The rms of h over those nodes [m] (NaN on flat ground).
        push_point_x_m: Where the walk's first push acted (its point: the body's or the torso's
            COM) at its first sample, x [m] (NaN without a push).
        push_point_y_m: Its y [m].
        push_point_z_m: Its z [m].
        push_start_s: The time of its first sample [s] (NaN without a push).
        push_support: The support foot then: ``left``, ``right`` or ``double`` ('' without).
        push_com_vel_x_mps: The body's COM velocity before that sample, x [m/s] (NaN without).
        push_com_vel_y_mps: Its y [m/s].
        push_omega_per_s: The LIPM's ω = √(g / z) then, z the COM above the support [1/s].
        push_capture_x_m: The capture point ξ = c + ċ / ω then, x [m]
            (:mod:`hsrwalk.sim.disturb.capture`).
        push_capture_y_m: Its y [m].
        push_capture_margin_m: ξ's distance to the support polygon's edge along the push [m].
        push_capture_bound_ns: J₀ = m ω margin: the largest impulse along the push after which
            ξ still lies in the support polygon (the ankle-only bound) [N s].
        dcm_error_rms_mm: The DCM stabilizer's rms DCM error |ξ - ξ_ref| [mm] (NaN open loop;
            :mod:`hsrwalk.balance.stabilizer`).
        com_shift_max_mm: Its largest shift of the COM reference per axis [mm].
        est_com_rms_mm: Its estimator's rms COM error against the engine's state [mm].
        est_vel_rms_mps: The rms COM velocity error [m/s].
        est_dcm_rms_mm: The rms DCM error of the estimate [mm].
    """

    condition: str
    step_length_cm: float
    outcome: str
    fell: bool
    fall_time_s: float | None
    f_N: float  # noqa: N815 (the paper's f, in N: the column name everywhere)
    zmp_var_x_cm2: float
    zmp_var_y_cm2: float
    zmp_rms_cm: float
    n_steps: int
    singularity: bool
    singularity_at: dict[str, object] | None
    error: str | None
    samples_scored: int
    duration_s: float
    zmp_outside_frac: float
    zmp_max_outside_cm: float
    f_touchdown_N: float  # noqa: N815
    f_liftoff_N: float  # noqa: N815
    f_single_N: float  # noqa: N815
    f_double_N: float  # noqa: N815
    f_other_N: float  # noqa: N815
    cpg_lag_mean_ms: float
    cpg_lag_max_ms: float
    cpg_lag_drift_ms: float
    advance_m: float = math.nan
    terrain_seed: int = -1
    foothold_max_abs_m: float = math.nan
    foothold_rms_m: float = math.nan
    push_point_x_m: float = math.nan
    push_point_y_m: float = math.nan
    push_point_z_m: float = math.nan
    push_start_s: float = math.nan
    push_support: str = ""
    push_com_vel_x_mps: float = math.nan
    push_com_vel_y_mps: float = math.nan
    push_omega_per_s: float = math.nan
    push_capture_x_m: float = math.nan
    push_capture_y_m: float = math.nan
    push_capture_margin_m: float = math.nan
    push_capture_bound_ns: float = math.nan
    dcm_error_rms_mm: float = math.nan
    com_shift_max_mm: float = math.nan
    est_com_rms_mm: float = math.nan
    est_vel_rms_mps: float = math.nan
    est_dcm_rms_mm: float = math.nan

    def to_dict(self) -> dict[str, Any]:
        """The metrics as a JSON-ready mapping, in field order."""
        return asdict(self)


class PatternState(Protocol):
    """What the scoring reads of the pattern at the end: its phase and step (an :class:`~hsrwalk.gait.mwpg.Mwpg`)."""

    @property
    def phase(self) -> str: ...

    @property
    def step(self) -> int: ...


def completed_steps(pattern: PatternState, end: WalkEnd) -> int:
    """Single supports completed when the walk stopped (a running one that ends cleanly counts)."""
    steps = pattern.step + (1 if pattern.phase not in ("init", "single") else 0)
    clean = end.outcome is None and end.singular is None and end.error is None
    if pattern.phase == "single" and clean:
        steps += 1
    return max(steps, 0)


class ScoreConstants(NamedTuple):
    """What :func:`score_sample` reads of the walk.

    Attributes:
        mg: The robot's weight in the engine [N].
        window_walk: ``metrics.window: walk`` (every phase but the rest is scored; else the single
            and double supports).
        length: Sole length [m].
        width: Sole width [m].
    """

    mg: float
    window_walk: bool
    length: float
    width: float


@njit(cache=True)
def score_sample(k, row, force, zmp_x, zmp_y, c, grf, dev, outside, scored, phase) -> float:
    """Score sample ``k``: its GRF error, ZMP deviation and ZMP excursion.

    Args:
        k: The sample's index.
        row: Its pattern sample, a :data:`~hsrwalk.gait.kernels.SAMPLE` record (swing sole lifted).
        force: F_l + F_r sensed after it [N].
        zmp_x: The measured ZMP's x (NaN when neither foot touches) [m].
        zmp_y: Its y [m].
        c: :class:`ScoreConstants`.
        grf: Out: F_l + F_r - m g per sample [N].
        dev: Out: measured minus planned ZMP per sample (NaN without a ZMP) [m].
        outside: Out: the ZMP's distance outside the planned soles on the ground (within
            :data:`GROUND_TOL` of it) per scored sample [m].
        scored: Out: whether each sample is in the metrics window.
        phase: Out: each sample's phase code.

    Returns:
        The GRF error F_l + F_r - m g [N].
    """
    grf[k] = force - c.mg
    code = phase[k] = row.phase
    sc = code in (SINGLE_SUPPORT, DOUBLE_SUPPORT)
    sc = sc or (c.window_walk and code in (INIT, FINAL))
    scored[k] = sc
    if math.isfinite(zmp_x) and math.isfinite(zmp_y):
        dev[k, 0], dev[k, 1] = zmp_x - row.zmp[0], zmp_y - row.zmp[1]
        if sc:
            feet, on = np.empty((2, 3)), np.empty(2)
            for i in range(2):
                f = row.feet[i]
                feet[i, 0], feet[i, 1], feet[i, 2] = f.pos[0], f.pos[1], f.yaw
                on[i] = f.pos[2] <= GROUND_TOL
            outside[k] = support_distance(zmp_x, zmp_y, feet, on, c.length, c.width)
    return grf[k]


@dataclass
class WalkScorer:
    """Per-sample GRF error, ZMP deviation and ZMP excursion, for :class:`WalkMetrics`.

    Args:
        spec: The walk.
        n_max: The most samples the walk can have.
        mg: The robot's weight in the engine [N].
    """

    spec: WalkSpec
    n_max: int
    mg: float
    grf: Vec = field(init=False)
    dev: Vec = field(init=False)
    outside: Vec = field(init=False)
    scored: NDArray[np.bool_] = field(init=False)
    phase: NDArray[np.int64] = field(init=False)
    k: int = 0
    #: More metrics the walk sets (its pushes', :meth:`~hsrwalk.sim.disturb.pushes.PushPlacer.metrics`).
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        self.grf = np.zeros(self.n_max)
        self.dev = np.full((self.n_max, 2), np.nan)
        self.outside = np.zeros(self.n_max)
        self.scored = np.zeros(self.n_max, dtype=bool)
        self.phase = np.zeros(self.n_max, dtype=np.int64)
        foot = robot_spec(self.spec.robot).legs.foot
        self.constants = ScoreConstants(
            self.mg, self.spec.metrics.window == "walk", foot.length, foot.width
        )

    @property
    def arrays(self) -> tuple[Vec, Vec, Vec, NDArray[np.bool_], NDArray[np.int64]]:
        """(grf, dev, outside, scored, phase): what :func:`score_sample` writes."""
        return self.grf, self.dev, self.outside, self.scored, self.phase

    def add(self, row: np.void, s: Sensing) -> float:
        """Score one sample (:func:`score_sample`) from its pattern row (a
        :data:`~hsrwalk.gait.kernels.SAMPLE` record); returns its GRF error F_l + F_r - m g [N]."""
        zx, zy, _ = s.zmp.tolist()
        force = s.left.force + s.right.force
        err = score_sample(self.k, row, force, zx, zy, self.constants, *self.arrays)
        self.k += 1
        return float(err)

    def parts(self) -> dict[str, float]:
        """f's part in each window of :data:`hsrwalk.sim.walk.phases.F_PARTS` [N], so far."""
        k, dt = self.k, self.spec.sim.control_period
        window = round(self.spec.metrics.transition_window / dt)
        return gait_phases.f_parts(self.grf[:k], self.phase[:k], self.scored[:k], window)

    def metrics(self, pattern: PatternState, end: WalkEnd, cpg: Vec | None = None) -> WalkMetrics:
        """The walk's :class:`WalkMetrics` from the samples scored so far (``cpg``: the CPG's
        rows (t [s], o1, o2), for its lag behind the gait)."""
        k, dt = self.k, self.spec.sim.control_period
        parts = self.parts()
        rows = cpg if cpg is not None else np.zeros((0, 3))
        lag = gait_phases.cpg_lag(rows, self.phase[:k], dt)
        scored, dev = self.scored[:k], self.dev[:k]
        d = dev[scored]
        d = d[np.all(np.isfinite(d), axis=1)]
        var = (d * 100.0).var(axis=0) if len(d) > 1 else np.array([math.nan, math.nan])
        rms = float(np.sqrt(np.mean(np.sum((d * 100.0) ** 2, axis=1)))) if len(d) else math.nan
        fell = end.outcome in ("fall", "blowup")
        n_zmp = int(np.sum(scored & np.all(np.isfinite(dev), axis=1)))
        n_out = int(np.sum(self.outside[:k] > ZMP_TOL))
        f_parts: dict[str, Any] = {f"f_{name}_N": value for name, value in parts.items()}
        return WalkMetrics(
            condition=self.spec.condition,
            step_length_cm=100.0 * self.spec.gait.command.step_length,
            outcome=end.status,
            fell=bool(fell),
            fall_time_s=float(k * dt) if fell else None,
            f_N=gait_phases.f_total(parts),
            zmp_var_x_cm2=float(var[0]),
            zmp_var_y_cm2=float(var[1]),
            zmp_rms_cm=rms,
            n_steps=completed_steps(pattern, end),
            singularity=end.singular is not None,
            singularity_at=end.singular,
            error=end.error,
            samples_scored=int(np.sum(scored)),
            duration_s=float(k * dt),
            zmp_outside_frac=float(n_out / n_zmp) if n_zmp else float("nan"),
            zmp_max_outside_cm=float(100 * np.max(self.outside[:k])) if k else 0.0,
            **f_parts,
            cpg_lag_mean_ms=lag[0],
            cpg_lag_max_ms=lag[1],
            cpg_lag_drift_ms=lag[2],
            **self.extra,
        )
