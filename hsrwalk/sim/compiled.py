"""A MuJoCo walk in one compiled loop: the rollout's controller and MuJoCo's physics, bit for bit.

:func:`~hsrwalk.sim.rollout._walk`, the Python loop, spends a third of a MuJoCo walk outside the
physics: a 5 ms sample's five physics steps take about 63 us, the controller around them (pattern,
CPG, IK, sensing, scoring) about 30 us. When nothing needs Python per sample (no trace kept, ideal
FSRs, no command changes, the engine's compiled physics available: :func:`compiled_walk_possible`),
:func:`walk_compiled` runs the walk in numba instead:

- the pattern comes from a :class:`~hsrwalk.gait.tape.PatternRecorder` of the MWPG (it does not see
  the robot), recorded a chunk ahead; the swing sole's height is set per sample as the vertical
  schedule does;
- per sample, as :func:`~hsrwalk.sim.rollout._walk` and its parts do, in the same order and the same
  floating-point operations: the CPG step fed by the last sensed GRF (:class:`CpgHeight.advance
  <hsrwalk.sim.vertical.CpgHeight>`, through the same :func:`~hsrwalk.cpg.matsuoka.cpg_step`), the COM
  height, the COM-tracking IK (the same :func:`~hsrwalk.robot.kernels.track_com`), the physics steps
  (the same :func:`~hsrwalk.sim.mjnative.substeps`), the sensing (the same
  :func:`~hsrwalk.sim.mujoco_engine._read_state`), the scoring of :class:`~hsrwalk.sim.scoring.WalkScorer`
  and the engine's fall test.

A servo over its torque limit is re-solved inside the loop (:func:`~hsrwalk.sim.mjnative.limit_servos`,
the engine's active-set search compiled). The loop hands back to Python for what is rare or needs
Python: the next chunk of the pattern, the closing quintic of the COM height (once a walk), an IK failure or
a pattern that cannot be planned (their exceptions), and the ZMP-outside distances that need the
support hull (computed after the walk by :func:`~hsrwalk.geometry.outside_support`). Tests hold
the metrics, CPG rows, events and final engine state equal to the Python loop's, bit for bit, in
every condition, with the options the loop reads, with saturating servos, and for walks that fall,
blow up, hit the singularity or meet a command the pattern cannot plan. The result: a MuJoCo walk
about 1.3x faster than the Python loop's, 10.9x PyBullet's (``python -m bench --only mujoco``).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import mujoco
import numpy as np
from numba import njit
from numpy.typing import NDArray

from hsrwalk.cpg.matsuoka import _relu, cpg_step
from hsrwalk.errors import WorkspaceBoundaryError
from hsrwalk.gait.kernels import cycloid, pymin, quintic_at
from hsrwalk.gait.mwpg import PHASES
from hsrwalk.gait.tape import PatternRecorder
from hsrwalk.geometry import outside_support
from hsrwalk.robot import kernels
from hsrwalk.robot.sides import SIDES
from hsrwalk.sim import mujoco_engine
from hsrwalk.sim.engine import Engine
from hsrwalk.sim.mjnative import sample_steps
from hsrwalk.sim.mujoco_engine import MujocoEngine, _read_state
from hsrwalk.sim.scoring import GROUND_TOL, WalkEnd, WalkScorer
from hsrwalk.sim.vertical import CpgHeight, VerticalSchedule
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]

# what the loop returns
DONE, FELL, BLEW_UP, IK_FAILED, CLOSING, UNPLANNED, MORE = range(7)
#: Pattern samples recorded at a time.
CHUNK = 128
# where it resumes (ints[2])
START, HEIGHT, SENSE = range(3)
# cfg indices
(DT, MG, ZC, START_TIME, STOP_TIME, TOUCHDOWN, EASED, K_COM, K_FOOT, A_COM, A_FOOT, CENTRED,
 FOOT_HEIGHT, CPG, WINDOW_WALK, MAX_SPEED, MIN_HEIGHT, MAX_TILT, LENGTH, WIDTH, IK_TOL,
 INTERPOLATE) = range(22)  # fmt: skip
# sample columns (:data:`~hsrwalk.gait.mwpg.ROW`)
(S_T, S_PHASE, S_SUPPORT, S_STEP, S_PROGRESS, S_COM_X, S_COM_Y, S_VEL_X, S_VEL_Y, S_ZMP_X, S_ZMP_Y,
 S_LX, S_LY, S_LZ, S_LYAW, S_RX, S_RY, S_RZ, S_RYAW, S_SWING) = range(20)  # fmt: skip
# state indices
LIFT, O1, O2, Z_LAST, DZ_LAST, T_FINAL0, FORCE_L, FORCE_R, IK_DISTANCE = range(9)
P_TORSO, COM_PREV = 9, 12


class PatternEnd(NamedTuple):
    """The pattern's phase and step after the walk's last sample (what completed_steps reads)."""

    phase: str
    step: int


@njit(cache=True)
def _rot_z(a: float, R: Vec) -> None:
    """:func:`~hsrwalk.robot.rotations.rot_z` into ``R``."""
    c, s = math.cos(a), math.sin(a)
    R[0, 0], R[0, 1], R[0, 2] = c, -s, 0.0
    R[1, 0], R[1, 1], R[1, 2] = s, c, 0.0
    R[2, 0], R[2, 1], R[2, 2] = 0.0, 0.0, 1.0


@njit(cache=True)
def _in_sole(x: float, y: float, cx: float, cy: float, yaw: float, L: float, W: float) -> bool:
    """Whether :func:`~hsrwalk.geometry._outside_sole` is 0: (x, y) within the sole rectangle."""
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = x - cx, y - cy
    u, v = c * dx + s * dy, -s * dx + c * dy
    return abs(u) - L / 2 <= 0.0 and abs(v) - W / 2 <= 0.0


#: How far inside the two soles' hull a ZMP must lie for the loop to call its distance 0 [m]
#: (the hull Python computes rounds its corners to 1e-12 m: far less than this).
HULL_MARGIN = 1e-9


@njit(cache=True)
def _inside_hull(x: float, y: float, smp: Vec, L: float, W: float) -> bool:
    """Whether (x, y) lies more than :data:`HULL_MARGIN` inside the convex hull of both soles
    (Andrew's monotone chain on their eight corners), where
    :func:`~hsrwalk.geometry.outside_support` is 0."""
    pts = np.empty((8, 2))
    for f, (cx, cy, yaw) in enumerate(
        ((smp[S_LX], smp[S_LY], smp[S_LYAW]), (smp[S_RX], smp[S_RY], smp[S_RYAW]))
    ):
        c, s = math.cos(yaw), math.sin(yaw)
        for j, (lx, ly) in enumerate(
            ((L / 2, W / 2), (-L / 2, W / 2), (-L / 2, -W / 2), (L / 2, -W / 2))
        ):
            pts[4 * f + j, 0], pts[4 * f + j, 1] = lx * c - ly * s + cx, lx * s + ly * c + cy
    for i in range(1, 8):  # insertion sort by (x, y)
        j = i
        while j > 0 and (pts[j - 1, 0], pts[j - 1, 1]) > (pts[j, 0], pts[j, 1]):
            a0, a1 = pts[j - 1, 0], pts[j - 1, 1]
            pts[j - 1, 0], pts[j - 1, 1], pts[j, 0], pts[j, 1] = pts[j, 0], pts[j, 1], a0, a1
            j -= 1
    hull = np.empty((16, 2))
    n = 0
    for sweep in range(2):
        start = n
        for i in range(8):
            px, py = pts[i] if sweep == 0 else pts[7 - i]
            while (
                n - start >= 2
                and (hull[n - 1, 0] - hull[n - 2, 0]) * (py - hull[n - 2, 1])
                - (hull[n - 1, 1] - hull[n - 2, 1]) * (px - hull[n - 2, 0])
                <= 0
            ):
                n -= 1
            hull[n, 0], hull[n, 1] = px, py
            n += 1
        n -= 1  # each chain's last point starts the other
    for i in range(n):
        ax, ay = hull[i]
        bx, by = hull[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        if ((x - ax) * ey - (y - ay) * ex) / math.hypot(ex, ey) >= -HULL_MARGIN:
            return False
    return n >= 3


@njit(cache=True)
def _advance(before: Vec, cfg: Vec, coef: Vec, cpg: Vec, st: Vec, rows: Vec, ints: Vec) -> None:
    """:meth:`CpgHeight.advance <hsrwalk.sim.vertical.CpgHeight.advance>` before a sample."""
    phase, phase_time, dt = before[0], before[1], cfg[DT]
    in_walk = phase == 1 or phase == 2 or (phase == 0 and phase_time + dt >= cfg[START_TIME] - 1e-9)
    if not in_walk:
        return
    err = abs(st[FORCE_L] + st[FORCE_R] - cfg[MG])
    st[O1], st[O2] = cpg_step(cpg, coef, cfg[K_COM] * err, cfg[K_FOOT] * err)
    ease = 1.0
    if cfg[EASED] and phase == 1:
        u = pymin(before[3] / cfg[TOUCHDOWN], 1.0)
        ease = u * u * (3.0 - 2.0 * u)
    st[LIFT] = cfg[A_FOOT] * _relu(st[O2]) * ease
    n = ints[1]
    rows[n, 0], rows[n, 1], rows[n, 2] = before[2] + dt, st[O1], st[O2]
    ints[1] = n + 1


@njit(cache=True)
def _height(smp: Vec, cfg: Vec, st: Vec, z_init: Vec, z_final: Vec) -> float:
    """:meth:`CpgHeight.com_height <hsrwalk.sim.vertical.CpgHeight.com_height>`; NaN: the closing
    quintic is due (Python makes it)."""
    if not cfg[CPG]:
        return cfg[ZC]
    phase = smp[S_PHASE]
    if phase == 0:
        return quintic_at(z_init, smp[S_T])[0]
    if phase == 1 or phase == 2:
        o1 = st[O1]
        z = cfg[ZC] + cfg[A_COM] * o1 if cfg[CENTRED] else cfg[ZC] + cfg[A_COM] * (o1 - 1.0)
        st[DZ_LAST] = (z - st[Z_LAST]) / cfg[DT]
        st[Z_LAST] = z
        return z
    if math.isnan(st[T_FINAL0]):
        return math.nan
    return quintic_at(z_final, pymin(smp[S_T] - st[T_FINAL0], cfg[STOP_TIME]))[0]


@njit(cache=True)
def _lift(smp: Vec, cfg: Vec, st: Vec) -> float:
    """The swing sole's height: the CPG's z_foot, or the cycloid (:class:`~hsrwalk.gait.swing.Cycloid`)."""
    if cfg[CPG]:
        return st[LIFT]
    return cycloid(cfg[FOOT_HEIGHT], smp[S_PROGRESS])


@njit(cache=True)
def _solve(smp, cfg, st, com, ik, bufs, q) -> int:
    """:class:`~hsrwalk.sim.rollout.BodyTracker`'s IK for this sample's COM and feet."""
    gain, max_iter, leg, parent, axis, place_R, place_p, mass, lever = ik
    pl, pr, Rl, Rr, Rt, p0, p, c = bufs
    lift = _lift(smp, cfg, st)
    pl[0], pl[1], pl[2] = smp[S_LX], smp[S_LY], lift if smp[S_SWING] == 0 else smp[S_LZ]
    pr[0], pr[1], pr[2] = smp[S_RX], smp[S_RY], lift if smp[S_SWING] == 1 else smp[S_RZ]
    _rot_z(smp[S_LYAW], Rl)
    _rot_z(smp[S_RYAW], Rr)
    _rot_z((smp[S_LYAW] + smp[S_RYAW]) / 2, Rt)
    for i in range(3):
        p0[i] = st[P_TORSO + i] + (com[i] - st[COM_PREV + i])
    status, _, side, distance, _ = kernels.track_com(
        com, Rt, pl, Rl, pr, Rr, p0, gain, cfg[IK_TOL], max_iter, leg,
        parent, axis, place_R, place_p, mass, lever, q, p, c,
    )  # fmt: skip
    if status != kernels.OK:
        st[IK_DISTANCE] = distance
        return status * 2 + side
    for i in range(3):
        st[P_TORSO + i], st[COM_PREV + i] = p[i], com[i]
    return 0


@njit(cache=True)
def _score(k, smp, cfg, st, sense, feet_z, score) -> int:
    """Sense after the physics, score as :meth:`WalkScorer.add <hsrwalk.sim.scoring.WalkScorer.add>`,
    then the engine's fall test: DONE (go on), FELL or BLEW_UP."""
    views, pads, feet, qadr, dof, torso, rows, frames, qm, base, quat, soles = sense
    grf, dev, outside, scored, hull, zs = score
    tilt, speed, finite = _read_state(
        views, pads, feet, qadr, dof, torso, True, rows, frames, qm, base, quat, soles
    )
    out, zmp = soles[1], soles[2]
    fl = out[0, 0] if out[0, 0] > 0.0 else 0.0
    fr = out[1, 0] if out[1, 0] > 0.0 else 0.0
    st[FORCE_L], st[FORCE_R] = fl, fr
    grf[k] = fl + fr - cfg[MG]
    phase = smp[S_PHASE]
    sc = (phase == 1 or phase == 2) or (cfg[WINDOW_WALK] and (phase == 0 or phase == 3))
    scored[k] = sc
    zx, zy = zmp[0], zmp[1]
    if math.isfinite(zx) and math.isfinite(zy):
        dev[k, 0], dev[k, 1] = zx - smp[S_ZMP_X], zy - smp[S_ZMP_Y]
        if sc:
            gl, gr = feet_z[0] <= GROUND_TOL, feet_z[1] <= GROUND_TOL
            L, W = cfg[LENGTH], cfg[WIDTH]
            if (
                (gl and _in_sole(zx, zy, smp[S_LX], smp[S_LY], smp[S_LYAW], L, W))
                or (gr and _in_sole(zx, zy, smp[S_RX], smp[S_RY], smp[S_RYAW], L, W))
                or (gl and gr and _inside_hull(zx, zy, smp, L, W))
            ):
                outside[k] = 0.0
            else:  # the distance is Python's (the hull), after the walk
                hull[k] = 1 + gl + 2 * gr
                zs[k, 0], zs[k, 1] = zx, zy
    if not finite or speed > cfg[MAX_SPEED]:
        return BLEW_UP
    if base[2] < cfg[MIN_HEIGHT] or tilt > cfg[MAX_TILT]:
        return FELL
    return DONE


@njit(cache=True)
def walk_loop(tape, cfg, cpg_in, st, ints, ik, bufs, physics, sense, score) -> int:
    """Samples ``ints[0]`` on until the tape ends or Python is needed; returns why it stopped.

    ``ints``: (next sample, CPG rows written, where to resume: START, HEIGHT or SENSE, the last
    torque-limited physics step of the last sample (or -1), pattern samples recorded, whether the pattern has ended, whether
    its last sample failed). The arguments are grouped as :class:`_Walk` builds them.
    """
    before, samples = tape
    coef, cpg, rows, z_init, z_final = cpg_in
    fns, m, d, goal, target, fractions, limits, servo, torque = physics
    q, com, feet_z = bufs[8], bufs[9], bufs[10]
    while True:
        k, n = ints[0], ints[4]
        if k >= n:
            return DONE if ints[5] else MORE
        smp = samples[k]
        if ints[2] == START:
            if cfg[CPG]:
                _advance(before[k], cfg, coef, cpg, st, rows, ints)
            if ints[6] and k == n - 1:
                return UNPLANNED
            ints[2] = HEIGHT
        if ints[2] == HEIGHT:
            z = _height(smp, cfg, st, z_init, z_final)
            if math.isnan(z):
                return CLOSING
            com[0], com[1], com[2] = smp[S_COM_X], smp[S_COM_Y], z
            status = _solve(smp, cfg, st, com, ik, bufs[:8], q)
            if status:
                ints[3] = status
                return IK_FAILED
            feet_z[0], feet_z[1] = bufs[0][2], bufs[1][2]
            q0 = target if cfg[INTERPOLATE] else q
            ints[3] = sample_steps(fns, m, d, goal, (q0, q, fractions), limits, servo, torque)
            target[:] = q
            ints[2] = SENSE
        why = _score(k, smp, cfg, st, sense, feet_z, score)
        ints[0], ints[2] = k + 1, START
        if why != DONE:
            return why


def compiled_walk_possible(spec: WalkSpec, world: Engine, keep_trace: bool) -> bool:
    """Whether :func:`walk_compiled` can walk ``spec`` in ``world`` (else the Python loop does)."""
    return (
        not keep_trace
        and isinstance(world, MujocoEngine)
        and world._native is not None
        and world.physics_step is mujoco.mj_forward
        and mujoco.mj_Euler is mujoco_engine._EULER
        and world.fsr is None
        and world.mj.free
        and not spec.gait.changes
    )


def _config(spec: WalkSpec, world: MujocoEngine, height: VerticalSchedule) -> Vec:
    """The walk's constants as :func:`walk_loop` reads them (the ``cfg`` indices above)."""
    g, fall, foot = spec.gait, spec.sim.fall, spec.robot.legs.foot
    cpg = isinstance(height, CpgHeight)
    p = spec.cpg
    cfg = np.zeros(INTERPOLATE + 1)
    cfg[[DT, MG, ZC, START_TIME, STOP_TIME, TOUCHDOWN, EASED]] = [
        spec.sim.control_period, world.mass * spec.sim.gravity, spec.robot.nominal.com_height,
        g.start_time, g.stop_time, g.touchdown_time, g.foot_touchdown == "eased",
    ]  # fmt: skip
    if cpg and p is not None:
        assert isinstance(height, CpgHeight)
        cfg[[K_COM, K_FOOT, A_COM, A_FOOT, CENTRED, CPG]] = [
            height.k_com,
            height.k_foot,
            p.a_com,
            p.a_foot,
            p.com_reading == "centred",
            1.0,
        ]
    cfg[[FOOT_HEIGHT, WINDOW_WALK, MAX_SPEED, MIN_HEIGHT, MAX_TILT]] = [
        g.foot_height, spec.metrics.window == "walk", fall.max_speed, fall.min_torso_height,
        fall.max_tilt,
    ]  # fmt: skip
    cfg[[LENGTH, WIDTH, IK_TOL, INTERPOLATE]] = [
        foot.length,
        foot.width,
        world.ik.tol,
        spec.sim.interpolate_targets,
    ]
    return cfg


class _Walk:
    """The arrays :func:`walk_loop` works on, and the Python it hands back to."""

    def __init__(self, spec: WalkSpec, world: MujocoEngine, tape: PatternRecorder) -> None:
        from hsrwalk.sim.vertical import vertical_schedule

        self.spec, self.world, self.tape = spec, world, tape
        height = vertical_schedule(spec)
        self.cfg = _config(spec, world, height)
        n = tape.n_max
        self.scorer = WalkScorer(spec, n, world.mass * spec.sim.gravity)
        cpg = height.cpg if isinstance(height, CpgHeight) else None
        z_init = height.z_init if isinstance(height, CpgHeight) else np.zeros(6)
        self.rows = np.zeros((n, 3))
        self.cpg_in = (
            cpg.coef if cpg else np.zeros(11), cpg.state if cpg else np.zeros(8),
            self.rows, np.asarray(z_init, dtype=np.float64), np.zeros(6),
        )  # fmt: skip
        s = world.sense()
        self.st = np.zeros(15)
        self.st[[Z_LAST, T_FINAL0, FORCE_L, FORCE_R]] = [
            self.cfg[ZC],
            math.nan,
            s.left.force,
            s.right.force,
        ]
        self.st[P_TORSO : P_TORSO + 3] = world.nominal.p_torso
        self.st[COM_PREV : COM_PREV + 3] = world.nominal.com
        self.ints = np.zeros(7, dtype=np.int64)
        ik = world.ik
        self.ik = (ik._gain, ik.max_iter, ik.leg.params, *ik._chain)
        self.bufs = (
            *(np.zeros(3) for _ in range(2)), *(np.zeros((3, 3)) for _ in range(3)),
            *(np.zeros(3) for _ in range(3)), np.zeros(12), np.zeros(3), np.zeros(2),
        )  # fmt: skip
        w, mj = world, world.mj
        m, d = w._addresses
        w._target = np.array(w._target, dtype=np.float64)
        self.physics = (
            w._native,
            m,
            d,
            w._goal,
            w._target,
            w._fractions,
            w._limits,
            w._servo,
            w._torque,
        )
        self.sense = (
            w._views, mj.pads, w._feet, mj.qpos, mj.dof, mj.torso, w._rows, w._frames,
            np.empty(len(mj.qpos)), np.empty(3), np.empty(4), (w._foot, np.empty((2, 8)), np.empty(3)),
        )  # fmt: skip
        sc = self.scorer
        self.hull = np.zeros(len(sc.grf), dtype=np.int64)
        self.zs = np.zeros((len(sc.grf), 2))
        self.score = (sc.grf, sc.dev, sc.outside, sc.scored, self.hull, self.zs)

    def run(self) -> int:
        """The loop to its end, handing the limited servos and the closing quintic to Python."""
        while True:
            why = walk_loop(
                (self.tape.before, self.tape.samples),
                self.cfg, self.cpg_in, self.st, self.ints, self.ik, self.bufs, self.physics,
                self.sense, self.score,
            )  # fmt: skip
            if why == CLOSING:
                self._closing()
            elif why == MORE:
                self._more()
            else:
                return why

    def _more(self) -> None:
        """Record the next chunk of the pattern."""
        tape, ints = self.tape, self.ints
        tape.extend(tape.n + CHUNK)
        ints[4:7] = (tape.n, tape.complete, tape.failed is not None)

    def _closing(self) -> None:
        """The closing quintic of the COM height (:meth:`CpgHeight.com_height`)."""
        from hsrwalk.gait.swing import quintic

        st, g = self.st, self.spec.gait
        z0, dz0, zc = float(st[Z_LAST]), float(st[DZ_LAST]), float(self.cfg[ZC])
        z_final = quintic(z0, dz0, 0.0, zc, 0.0, 0.0, g.stop_time)
        self.cpg_in[4][:] = z_final
        st[T_FINAL0] = float(self.tape.samples[self.ints[0], S_T]) - self.spec.sim.control_period

    def end(self, why: int) -> tuple[WalkEnd, PatternEnd]:
        """How the walk ended and the pattern's state then."""
        end, tape, k = WalkEnd(), self.tape, int(self.ints[0])
        row = k - 1  # the last sample walked
        if why in (FELL, BLEW_UP):
            end.outcome = "fall" if why == FELL else "blowup"
        elif why == IK_FAILED:
            status, side = divmod(int(self.ints[3]), 2)
            exc = self.world.ik.leg.error(status, SIDES[side], float(self.st[IK_DISTANCE]))
            smp, row = tape.samples[k], k
            if isinstance(exc, WorkspaceBoundaryError):
                end.singular = {
                    "time_s": float(smp[S_T]), "step": int(smp[S_STEP]), "leg": exc.leg,
                    "phase": PHASES[int(smp[S_PHASE])],
                }  # fmt: skip
            else:
                end.error = str(exc)
        elif why == UNPLANNED:
            end.error = tape.failed
        if why in (DONE, UNPLANNED):
            return end, PatternEnd(PHASES[tape.end[0]], tape.end[1])
        smp = tape.samples[row]
        return end, PatternEnd(PHASES[int(smp[S_PHASE])], int(smp[S_STEP]))

    def finish(self, why: int) -> tuple[WalkScorer, WalkEnd, PatternEnd, Vec]:
        """The scorer with the hull distances filled in, the end, and the CPG rows."""
        sc, k = self.scorer, int(self.ints[0])
        sc.k = k
        L, W = self.spec.robot.legs.foot.length, self.spec.robot.legs.foot.width
        for i in np.flatnonzero(self.hull[:k]):
            smp, mask = self.tape.samples[i], int(self.hull[i]) - 1
            feet = [(smp[S_LX], smp[S_LY], smp[S_LYAW])] if mask & 1 else []
            feet += [(smp[S_RX], smp[S_RY], smp[S_RYAW])] if mask & 2 else []
            sc.outside[i] = outside_support(tuple(self.zs[i].tolist()), feet, L, W)
        w = self.world
        for _ in range(k):  # the engine's clock, added up as its step does
            w.time += len(w._fractions) * w.sim.time_step
        if k:
            w._limited_at(int(self.ints[3]))
        end, pattern = self.end(why)
        rows = self.rows[: int(self.ints[1])].copy() if self.cfg[CPG] else np.zeros((0, 3))
        return sc, end, pattern, rows


def walk_compiled(
    spec: WalkSpec, world: MujocoEngine
) -> tuple[WalkScorer, WalkEnd, PatternEnd, Vec]:
    """Settle, then walk ``spec`` in the compiled loop (see :func:`compiled_walk_possible`).

    Returns:
        The scorer (its metrics are the walk's), how it ended, the pattern's state at the end, and
        the CPG rows (t [s], o1, o2).
    """
    from hsrwalk.sim.rollout import make_pattern, settle

    settle(spec, world)
    pattern = make_pattern(spec, lambda s: 0.0)
    n_max = round(pattern.duration / spec.sim.control_period) + 10
    walk = _Walk(spec, world, PatternRecorder(pattern, n_max))
    return walk.finish(walk.run())
