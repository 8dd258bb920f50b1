"""One walk in PyBullet at the paper's 5 ms sample: pattern -> CPG -> COM-tracking IK -> physics -> sensors.

:func:`rollout` is pure apart from its own PyBullet client: given a :class:`~hsrwalk.spec.walk.WalkSpec`
it returns the per-sample trace and the metrics, the same in a worker process or a Ray task. A fall,
a numerical blow-up or the knee-stretch singularity ends the walk and is reported in the metrics,
never raised. Joint targets come only from the pattern and the IK: there is no stabiliser that the
paper does not have.

The CPG conditions [reconstructed, method notes sec. 3]: the CPG is run open loop from Table 1's
initial states for ``cpg_warmup`` seconds, and the walk starts it at the last upward zero crossing of
o1 found there, so that its positive half coincides with the first single support. During the weight
shift the COM height moves by a quintic from Zc to the CPG's first z_com (matching its vertical
velocity); after the closing step it returns to Zc the same way. z_foot lifts the swing leg during
single support only. The sagittal and lateral COM still come from the MWPG at the constant Zc: the
mismatch is the disturbance that the feedback compensates, and it is not hidden.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from hsrwalk.cpg.matsuoka import MatsuokaCpg, z_com, z_foot
from hsrwalk.errors import HsrwalkError, InfeasibleCommandError, WorkspaceBoundaryError
from hsrwalk.gait.mwpg import Command, CommandEvent, Mwpg
from hsrwalk.gait.swing import Cycloid, eval_quintic, quintic
from hsrwalk.geometry import outside_support
from hsrwalk.robot.rotations import rot_z
from hsrwalk.robot.urdf import joint_names
from hsrwalk.sim.world import World
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]
#: A planned sole this close to the ground counts as support (FSRs touch before the plan lands) [m].
GROUND_TOL = 1e-3
#: A measured ZMP further than this outside the planned support polygon counts as outside [m].
ZMP_TOL = 5e-4
PHASES = ("init", "single", "double", "final", "rest")
SUPPORTS = ("both", "left", "right")


@dataclass
class Rollout:
    """The result of one walk.

    Attributes:
        metrics: Scalar results (see :func:`metrics_of`).
        trace: Per-sample columns (see :data:`TRACE_COLUMNS`), or None when not kept.
        events: Command changes and what became of them.
        cpg_trace: Rows (t [s], o1, o2) of the CPG while it runs (single and double support), for
            the constraint analysis; empty in the constant-height condition.
    """

    metrics: dict[str, object]
    trace: pd.DataFrame | None
    events: list[CommandEvent] = field(default_factory=list)
    cpg_trace: Vec = field(default_factory=lambda: np.zeros((0, 3)))


class _Lift:
    """Swing-foot height profile whose value the rollout sets each sample (the CPG's z_foot)."""

    def __init__(self) -> None:
        self.value = 0.0

    def __call__(self, s: float) -> float:
        return self.value


def cpg_start_state(params: CpgParams, warmup: float, dt: float) -> Vec:
    """The CPG state at the last upward zero crossing of o1 within ``warmup`` seconds of open loop.

    Falls back to Table 1's initial state when o1 never crosses zero upwards.
    """
    cpg = MatsuokaCpg(params, dt)
    best = cpg.state.copy()
    prev = cpg.outputs[0]
    for _ in range(round(warmup / dt)):
        o1, _ = cpg.step()
        if prev <= 0 < o1:
            best = cpg.state.copy()
        prev = o1
    return best


def touchdown_ease(spec: WalkSpec, pattern: Mwpg) -> float:
    """The factor on the CPG's z_foot for the next sample: 1, or with ``gait.foot_touchdown:
    eased`` in single support the smoothstep 3 u^2 - 2 u^3 of u = time left / touchdown_time
    (clipped to 1), which lands the foot at zero height and zero vertical speed."""
    g = spec.gait
    if g.foot_touchdown != "eased" or pattern.phase != "single":
        return 1.0
    u = min(pattern.time_left / g.touchdown_time, 1.0)
    return u * u * (3.0 - 2.0 * u)


def command_of(spec: WalkSpec) -> Command:
    """The initial MWPG command from the gait spec (L defaults to the robot's foot spacing)."""
    c = spec.gait.command
    lateral = c.lateral_step if c.lateral_step is not None else spec.robot.foot_spacing
    return Command(c.step_length, lateral, c.turn, c.single_support, c.double_support)


def make_pattern(spec: WalkSpec, vertical: Callable[[float], float] | None = None) -> Mwpg:
    """The MWPG for a walk spec."""
    g = spec.gait
    foot = spec.robot.legs.foot
    return Mwpg(
        command_of(spec),
        spec.robot.nominal.com_height,
        foot.length,
        foot.width,
        n_steps=g.n_steps,
        dt=spec.sim.control_period,
        gravity=spec.sim.gravity,
        start_time=g.start_time,
        stop_time=g.stop_time,
        rest_time=g.rest_time,
        first_swing=g.first_swing,
        zmp_margin=g.zmp_margin,
        zmp_family=g.zmp_family,
        min_replan_time=g.min_replan_time,
        vertical=vertical or Cycloid(g.foot_height),
    )


_SCALARS = (
    "t", "phase", "support", "step",
    "com_plan_x", "com_plan_y", "com_plan_z", "com_x", "com_y", "com_z",
    "zmp_plan_x", "zmp_plan_y", "zmp_x", "zmp_y",
    "cop_l_x", "cop_l_y", "cop_r_x", "cop_r_y",
    "F_l", "F_r", "grf_error",
    "o1", "o2", "feed1", "feed2", "z_com_plan", "z_foot_plan",
    "foot_l_x", "foot_l_y", "foot_l_z", "foot_l_yaw", "foot_r_x", "foot_r_y", "foot_r_z", "foot_r_yaw",
    "base_x", "base_y", "base_z", "base_qx", "base_qy", "base_qz", "base_qw",
    "stretch",
)  # fmt: skip
_I_COM = _SCALARS.index("com_x")  # the measured COM's columns
_I_REST = _SCALARS.index("zmp_plan_x")  # the scalars after it
_I_ARRAYS = len(_SCALARS)  # fsr_l, fsr_r, qref, q
#: Columns of a rollout trace, SI units (phase and support as integer codes into PHASES/SUPPORTS).
TRACE_COLUMNS: tuple[str, ...] = (
    *_SCALARS,
    *(f"fsr_l_{i}" for i in range(4)),
    *(f"fsr_r_{i}" for i in range(4)),
    *(f"qref_{n}" for n in joint_names()),
    *(f"q_{n}" for n in joint_names()),
)


@functools.lru_cache(maxsize=256)
def _yaw_matrix(yaw: float) -> NDArray[np.float64]:
    """rot_z, cached and read-only: the feet keep their yaw for a whole step."""
    R = rot_z(yaw)
    R.flags.writeable = False
    return R


def rollout(spec: WalkSpec, keep_trace: bool = True, world: World | None = None) -> Rollout:
    """Walk once and score it.

    Args:
        spec: The walk.
        keep_trace: Build the per-sample trace (the metrics need only a few columns).
        world: An existing world for this robot and sim spec to reuse (it is reset); default a new one.

    Returns:
        The metrics, trace and command events.
    """
    own = world is None
    w = world or World(spec.robot, spec.sim)
    try:
        return _walk(spec, w, keep_trace)
    finally:
        if own:
            w.close()


def _walk(spec: WalkSpec, w: World, keep_trace: bool) -> Rollout:
    sim = spec.sim
    dt = sim.control_period
    q0 = w.nominal.q + np.asarray(spec.posture_offsets) if spec.posture_offsets else None
    w.reset(q0, fsr_seed=(spec.seed, spec.replicate))
    settle = round(sim.settle_time / dt)
    for _ in range(settle):
        w.step(w.nominal.q)
    mg = w.mass * sim.gravity
    zc = spec.robot.nominal.com_height
    use_cpg = spec.condition != "constant"
    lift = _Lift()
    pattern = make_pattern(spec, lift if use_cpg else None)
    changes = sorted(spec.gait.changes, key=lambda c: c.time)
    cpg: MatsuokaCpg | None = None
    params = spec.cpg
    k_com = k_foot = 0.0
    z_init = z_final = None
    if use_cpg:
        assert params is not None
        start = cpg_start_state(params, spec.cpg_warmup, dt)
        cpg = MatsuokaCpg(params, dt, start)
        if spec.condition == "cpg-feedback":
            k_com, k_foot = params.k_com, params.k_foot
        probe = MatsuokaCpg(params, dt, start)
        o_start = probe.outputs[0]
        o_next = probe.step()[0]
        z0 = z_com(o_start, zc, params)
        dz0 = (z_com(o_next, zc, params) - z0) / dt
        z_init = quintic(zc, 0.0, 0.0, z0, dz0, 0.0, spec.gait.start_time)

    n_max = round(pattern.duration / dt) + 10
    buf = np.full((n_max, len(TRACE_COLUMNS)), np.nan) if keep_trace else None
    grf = np.zeros(n_max)
    osc = np.zeros((n_max, 3))
    n_osc = 0
    dev = np.full((n_max, 2), np.nan)
    outside = np.zeros(n_max)
    foot = spec.robot.legs.foot
    scored = np.zeros(n_max, dtype=bool)
    # metrics.window "walk": every sample but the rest; "steps": single and double supports
    scored_phases = {"walk": ("init", "single", "double", "final")}.get(
        spec.metrics.window, ("single", "double")
    )
    outcome: str | None = None
    singular: dict[str, object] | None = None
    p_guess = w.nominal.p_torso
    com_prev = w.nominal.com
    s_prev = w.sense()
    o1 = o2 = feed1 = feed2 = 0.0
    z_last = (zc, 0.0)
    k = 0
    error: str | None = None
    while not pattern.done and k < n_max:
        while changes and changes[0].time <= pattern.t + 1e-12:
            ch = changes.pop(0)
            cur = pattern.command
            pattern.set_command(
                Command(
                    cur.step_length if ch.step_length is None else ch.step_length,
                    cur.lateral_step if ch.lateral_step is None else ch.lateral_step,
                    cur.turn if ch.turn is None else ch.turn,
                    cur.t_ss if ch.single_support is None else ch.single_support,
                    cur.t_ds if ch.double_support is None else ch.double_support,
                )
            )
        phase_before = pattern.phase
        in_walk = phase_before in ("single", "double") or (
            phase_before == "init" and pattern.phase_time + dt >= spec.gait.start_time - 1e-9
        )
        if cpg is not None and in_walk:
            err = abs(s_prev.left.force + s_prev.right.force - mg)
            feed1, feed2 = k_com * err, k_foot * err
            o1, o2 = cpg.step(feed1, feed2)
            lift.value = (
                z_foot(o2, params) * touchdown_ease(spec, pattern) if params is not None else 0.0
            )
            osc[n_osc] = (pattern.t + dt, o1, o2)
            n_osc += 1
        try:
            smp = pattern.next()
        except InfeasibleCommandError as exc:
            error = str(exc)
            break
        if cpg is not None and params is not None:
            if smp.phase == "init":
                zc_t = eval_quintic(z_init, smp.t)[0] if z_init is not None else zc
            elif smp.phase in ("single", "double"):
                zc_t = z_com(o1, zc, params)
                z_last = (zc_t, (zc_t - z_last[0]) / dt)
            else:
                if z_final is None:
                    z_final = quintic(z_last[0], z_last[1], 0.0, zc, 0.0, 0.0, spec.gait.stop_time)
                    t_final0 = smp.t - dt
                tau = min(smp.t - t_final0, spec.gait.stop_time)
                zc_t = eval_quintic(z_final, tau)[0]
        else:
            zc_t = zc
        com = np.array([smp.com[0], smp.com[1], zc_t])
        feet = {
            "l": (smp.left.pos, _yaw_matrix(smp.left.yaw)),
            "r": (smp.right.pos, _yaw_matrix(smp.right.yaw)),
        }
        R_torso = _yaw_matrix((smp.left.yaw + smp.right.yaw) / 2)
        try:
            # the torso moves about as the COM target does: a predictor that saves IK passes
            sol = w.ik.solve(com, R_torso, feet, p_guess + (com - com_prev))
        except WorkspaceBoundaryError as exc:
            singular = {"time_s": smp.t, "step": smp.step, "leg": exc.leg, "phase": smp.phase}
            break
        except HsrwalkError as exc:
            error = str(exc)
            break
        p_guess, com_prev = sol.p_torso, com
        w.step(sol.q)
        s = w.sense()
        s_prev = s
        grf[k] = s.left.force + s.right.force - mg
        scored_k = smp.phase in scored_phases
        scored[k] = scored_k
        zx, zy, _ = s.zmp.tolist()
        if math.isfinite(zx) and math.isfinite(zy):
            px, py, _ = smp.zmp.tolist()
            dev[k, 0], dev[k, 1] = zx - px, zy - py
            if scored_k:
                ground = [
                    (f.pos[0], f.pos[1], f.yaw)
                    for f in (smp.left, smp.right)
                    if f.pos[2] <= GROUND_TOL
                ]
                outside[k] = outside_support((zx, zy), ground, foot.length, foot.width)
        if buf is not None:
            # scalars up to the measured COM, which is filled in after the walk from the pose columns
            buf[k, :_I_COM] = (
                smp.t,
                PHASES.index(smp.phase),
                SUPPORTS.index(smp.support),
                smp.step,
                *com,
            )
            buf[k, _I_REST:_I_ARRAYS] = (
                smp.zmp[0], smp.zmp[1], s.zmp[0], s.zmp[1],
                s.left.cop[0], s.left.cop[1], s.right.cop[0], s.right.cop[1],
                s.left.force, s.right.force, grf[k],
                o1, o2, feed1, feed2, zc_t, lift.value if use_cpg else (
                    smp.left.pos[2] if smp.swing == "left" else smp.right.pos[2] if smp.swing == "right" else 0.0
                ),
                *smp.left.pos, smp.left.yaw, *smp.right.pos, smp.right.yaw,
                *s.base_pos, *s.base_quat, sol.stretch,
            )  # fmt: skip
            row = buf[k]
            row[_I_ARRAYS : _I_ARRAYS + 4] = s.left.fsr
            row[_I_ARRAYS + 4 : _I_ARRAYS + 8] = s.right.fsr
            row[_I_ARRAYS + 8 : _I_ARRAYS + 20] = sol.q
            row[_I_ARRAYS + 20 : _I_ARRAYS + 32] = s.q
        k += 1
        outcome = w.outcome(s)
        if outcome is not None:
            break
    metrics = metrics_of(
        grf[:k], dev[:k], scored[:k], outcome, singular, error, pattern, spec, dt, k
    )
    n_zmp = int(np.sum(scored[:k] & np.all(np.isfinite(dev[:k]), axis=1)))
    n_out = int(np.sum(outside[:k] > ZMP_TOL))
    metrics["zmp_outside_frac"] = float(n_out / n_zmp) if n_zmp else float("nan")
    metrics["zmp_max_outside_cm"] = float(100 * np.max(outside[:k])) if k else 0.0
    trace = None
    if buf is not None:
        _fill_measured_com(w, buf[:k])
        trace = pd.DataFrame(buf[:k], columns=list(TRACE_COLUMNS))
        for col in ("phase", "support", "step"):
            trace[col] = trace[col].astype("int8" if col != "step" else "int16")
    return Rollout(metrics, trace, list(pattern.events), osc[:n_osc].copy())


def _fill_measured_com(w: World, rows: Vec) -> None:
    """Whole-body COM from the measured joint angles and torso pose [m], into the trace rows."""
    cols = {name: i for i, name in enumerate(TRACE_COLUMNS)}
    base = rows[:, [cols["base_x"], cols["base_y"], cols["base_z"]]]
    quat = rows[:, [cols["base_qx"], cols["base_qy"], cols["base_qz"], cols["base_qw"]]]
    q = rows[:, _I_ARRAYS + 20 : _I_ARRAYS + 32]
    for k in range(len(rows)):
        R = np.array(w.client.getMatrixFromQuaternion(quat[k].tolist())).reshape(3, 3)
        rows[k, _I_COM:_I_REST] = base[k] + R @ w.model.com_local(q[k])


def metrics_of(
    grf: Vec,
    dev: Vec,
    scored: NDArray[np.bool_],
    outcome: str | None,
    singular: dict[str, object] | None,
    error: str | None,
    pattern: Mwpg,
    spec: WalkSpec,
    dt: float,
    k: int,
) -> dict[str, object]:
    """The walk's scalar results.

    Keys: ``fell`` (fall or blow-up), ``fall_time_s``, ``outcome`` (``completed``, ``fall``,
    ``blowup``, ``singularity``, ``infeasible``), ``f_N`` (paper eq. 8's sum over the scored samples
    of |F_l + F_r - m g|), ``zmp_var_x_cm2``/``zmp_var_y_cm2`` (variance of measured minus planned
    ZMP over the scored samples with a ZMP, cm^2), ``zmp_rms_cm``, ``n_steps`` (single supports
    completed), ``singularity`` and where, ``samples_scored``, ``step_length_cm``; the rollout adds
    ``zmp_outside_frac`` (fraction of scored samples whose measured ZMP lies more than ZMP_TOL outside
    the planned support polygon) and ``zmp_max_outside_cm``.
    """
    d = dev[scored]
    d = d[np.all(np.isfinite(d), axis=1)]
    var = (d * 100.0).var(axis=0) if len(d) > 1 else np.array([math.nan, math.nan])
    rms = float(np.sqrt(np.mean(np.sum((d * 100.0) ** 2, axis=1)))) if len(d) else math.nan
    fell = outcome in ("fall", "blowup")
    completed_steps = pattern.step + (1 if pattern.phase not in ("init", "single") else 0)
    if pattern.phase == "single" and outcome is None and singular is None and error is None:
        completed_steps += 1
    status = (
        outcome
        if outcome
        else "singularity"
        if singular
        else "infeasible"
        if error
        else "completed"
    )
    return {
        "condition": spec.condition,
        "step_length_cm": 100.0 * spec.gait.command.step_length,
        "outcome": status,
        "fell": bool(fell),
        "fall_time_s": float(k * dt) if fell else None,
        "f_N": float(np.sum(np.abs(grf[scored]))),
        "zmp_var_x_cm2": float(var[0]),
        "zmp_var_y_cm2": float(var[1]),
        "zmp_rms_cm": rms,
        "n_steps": int(max(completed_steps, 0)),
        "singularity": singular is not None,
        "singularity_at": singular,
        "error": error,
        "samples_scored": int(np.sum(scored)),
        "duration_s": float(k * dt),
    }
