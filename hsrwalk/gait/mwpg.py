"""The modifiable walking pattern generator (MWPG): command states, ZMP variation, footsteps.

Per 5 ms sample, :meth:`Mwpg.next` yields the planned COM, both feet's poses, the planned ZMP and the
phase. The walk is: weight shift from standing (a quintic that ends in the first single support's
walking state with the ZMP on the support foot), ``n_steps`` single supports each followed by a
double support in which the COM moves at constant velocity (paper sec. 2.4), the last single support a
closing step that puts the swing foot beside the support foot, then a quintic to standing at rest.

In each single support the desired final walking state follows from the command state (the periodic
state of :mod:`hsrwalk.gait.lipm`; a closing step ends at rest over the support foot), and the ZMP
variation that reaches it from the current planned state is solved in closed form. The solved ZMP
function is a fixed function of the step's time, so re-solving it at every sample from the planned
state gives back the same function; hsrwalk therefore re-solves only when the command changes, which
is the same result at a fraction of the cost. A command whose ZMP variation leaves the allowable foot
area is replaced by the nearest feasible one, found by bisection between the old and the new command
(as the paper's group does, ref. [9]), and the replacement is reported in :attr:`Mwpg.events`.

Frames: world x forward, y left, z up; each single support is solved in its support foot's frame.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, NamedTuple, Protocol

import numpy as np
from numpy.typing import NDArray

from hsrwalk.errors import InfeasibleCommandError
from hsrwalk.gait import kernels as gk
from hsrwalk.gait._infeasible import InfeasiblePlanError
from hsrwalk.gait.lipm import (
    PiecewiseZmp,
    periodic_lateral,
    periodic_sagittal,
    solve_step,
    solve_two_level,
    time_constant,
)
from hsrwalk.gait.swing import Cycloid, eval_quintic, quintic
from hsrwalk.scalar import mat_t_vec, mat_vec

Vec = NDArray[np.float64]
Phase = Literal["init", "single", "double", "final", "rest"]


@dataclass(frozen=True)
class Command:
    """Command state CS = [S, L, theta, Tss, Tds] (paper Definition 1), SI units.

    Attributes:
        step_length: S [m].
        lateral_step: L, distance between the feet [m].
        turn: theta, swing-foot direction relative to the support foot [rad].
        t_ss: Single-support time [s].
        t_ds: Double-support time [s].
    """

    step_length: float
    lateral_step: float
    turn: float
    t_ss: float
    t_ds: float

    def _fields(self) -> tuple[float, float, float, float, float]:
        return (self.step_length, self.lateral_step, self.turn, self.t_ss, self.t_ds)

    def blend(self, other: Command, lam: float) -> Command:
        """The command a fraction ``lam`` of the way from this one to ``other``."""
        pairs = zip(self._fields(), other._fields(), strict=True)
        return Command(*(a + lam * (b - a) for a, b in pairs))

    def updated(self, change: CommandFields) -> Command:
        """This command with every field that ``change`` sets (not None) replaced.

        Args:
            change: A command change or command spec: ``step_length`` [m], ``lateral_step`` [m],
                ``turn`` [rad], ``single_support`` [s], ``double_support`` [s], each None to keep.
        """
        new = (change.step_length, change.lateral_step, change.turn, change.single_support,
               change.double_support)  # fmt: skip
        pairs = zip(new, self._fields(), strict=True)
        return Command(*(old if value is None else value for value, old in pairs))


class CommandFields(Protocol):
    """What :meth:`Command.updated` reads: the spec's names of the command state, None to keep."""

    @property
    def step_length(self) -> float | None: ...
    @property
    def lateral_step(self) -> float | None: ...
    @property
    def turn(self) -> float | None: ...
    @property
    def single_support(self) -> float | None: ...
    @property
    def double_support(self) -> float | None: ...


@dataclass(frozen=True)
class CommandEvent:
    """What became of a command change.

    Attributes:
        time: When it was given [s].
        requested: The command asked for.
        applied: The command used (the nearest feasible one when ``status`` is ``"replaced"``).
        fraction: How far from the old to the requested command the applied one lies [1].
        status: ``"applied"``, ``"replaced"`` (nearest feasible), or ``"deferred"`` (to the next step).
        reason: Why it was replaced or deferred.
    """

    time: float
    requested: Command
    applied: Command
    fraction: float
    status: str
    reason: str = ""


class FootPose(NamedTuple):
    """A sole frame's pose: position [m] (z above the ground) and yaw [rad]."""

    pos: Vec
    yaw: float


class Sample(NamedTuple):
    """The pattern at one control sample.

    Attributes:
        t: Time since the walk began [s].
        phase: ``init``, ``single``, ``double``, ``final`` or ``rest``.
        support: ``"left"``, ``"right"`` or ``"both"``.
        step: Index of the current or last single support (-1 before the first).
        progress: Fraction of the current phase elapsed [1].
        com: Planned COM [m] (z = Zc, the constant LIPM height).
        com_vel: Planned COM velocity [m/s].
        zmp: Planned ZMP [m] (z = 0).
        left: Left sole pose.
        right: Right sole pose.
        swing: The swing leg, ``"left"``/``"right"``, or None.
    """

    t: float
    phase: Phase
    support: str
    step: int
    progress: float
    com: Vec
    com_vel: Vec
    zmp: Vec
    left: FootPose
    right: FootPose
    swing: str | None


def _rot(yaw: float) -> NDArray[np.float64]:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s], [s, c]])


@dataclass
class _SinglePlan:
    support: str
    sup_pos: Vec  # xy
    sup_yaw: float
    start: float  # plan start, time since phase start [s]
    x0: tuple[float, float]  # local sagittal (x, v) at plan start
    y0: tuple[float, float]  # local lateral (y, w)
    zmp_x: PiecewiseZmp
    zmp_y: PiecewiseZmp
    duration: float  # phase duration [s]
    swing_from: Vec  # xy at plan start
    swing_vel: Vec
    swing_yaw_from: float
    swing_to: Vec
    swing_yaw_to: float

    @functools.cached_property
    def packed(self) -> np.void:
        """The plan as a :data:`~hsrwalk.gait.kernels.SINGLE` record (what
        :func:`~hsrwalk.gait.kernels.single_into` reads)."""
        out = np.zeros(1, gk.SINGLE)[0]
        out["start"], out["duration"] = self.start, self.duration
        out["support_x"], out["support_y"] = self.sup_pos[0], self.sup_pos[1]
        out["support_yaw"] = self.sup_yaw
        (out["x0"], out["v0"]), (out["y0"], out["w0"]) = self.x0, self.y0
        out["zmp_x"], out["zmp_y"] = self.zmp_x.packed, self.zmp_y.packed
        out["swing_from"], out["swing_vel"] = self.swing_from, self.swing_vel
        out["swing_to"] = self.swing_to
        out["yaw_from"], out["yaw_to"] = self.swing_yaw_from, self.swing_yaw_to
        return out

    def at(self, tau: float, tc: float) -> np.void:
        """:func:`~hsrwalk.gait.kernels.single_into` at ``tau`` into the phase (a new
        :data:`~hsrwalk.gait.kernels.SINGLE_STATE` record)."""
        out = np.zeros(1, gk.SINGLE_STATE)[0]
        gk.single_into(self.packed, tau, tc, out)
        return out


#: Phase codes, in this order.
PHASES: tuple[Phase, ...] = ("init", "single", "double", "final", "rest")
_SIDE = {"left": 0, "right": 1}
_SIDE_NAMES = ("left", "right")


class Mwpg:
    """The online walking pattern generator.

    Args:
        command: Initial command state.
        com_height: Zc [m].
        foot_length: Sole length [m] (the allowable ZMP area is the sole less ``zmp_margin``).
        foot_width: Sole width [m].
        n_steps: Single supports, the closing step included.
        dt: Sample time [s].
        gravity: g [m/s^2].
        start_time: Weight-shift duration [s].
        stop_time: Duration from the last single support to rest [s].
        rest_time: Standing still at the end [s].
        first_swing: ``"left"`` or ``"right"``.
        zmp_margin: Margin of the allowable ZMP area [m].
        zmp_family: ``"two-level"`` or ``"step"`` (see :mod:`hsrwalk.gait.lipm`).
        min_replan_time: Less single-support time than this left: changes wait for the next step [s].
        vertical: Swing-foot height profile (default: a 1 cm cycloid).
    """

    def __init__(
        self,
        command: Command,
        com_height: float,
        foot_length: float,
        foot_width: float,
        n_steps: int = 7,
        dt: float = 0.005,
        gravity: float = 9.81,
        start_time: float = 1.0,
        stop_time: float = 1.0,
        rest_time: float = 0.5,
        first_swing: str = "right",
        zmp_margin: float = 0.005,
        zmp_family: str = "two-level",
        min_replan_time: float = 0.1,
        vertical: Callable[[float], float] | None = None,
    ) -> None:
        self.command = command
        self.zc = com_height
        self.tc = time_constant(com_height, gravity)
        self.limit_x = foot_length / 2 - zmp_margin
        self.limit_y = foot_width / 2 - zmp_margin
        self.n_steps = n_steps
        self.dt = dt
        self.start_time, self.stop_time, self.rest_time = start_time, stop_time, rest_time
        self.zmp_family = zmp_family
        self.min_replan_time = min_replan_time
        self.vertical: Callable[[float], float] = vertical or Cycloid(0.01)
        half = command.lateral_step / 2
        self.feet = {
            "left": FootPose(np.array([0.0, half, 0.0]), 0.0),
            "right": FootPose(np.array([0.0, -half, 0.0]), 0.0),
        }
        self.first_support = "left" if first_swing == "right" else "right"
        self.events: list[CommandEvent] = []
        self._pending: Command | None = None
        self._deferred: Command | None = None
        self._pending_time = 0.0
        self.t = 0.0
        self.k = 0  # sample index
        self.phase: Phase = "init"
        self.step = -1
        self.phase_time = 0.0
        self.com = np.array([0.0, 0.0])
        self.com_vel = np.array([0.0, 0.0])
        self._row = np.zeros(1, gk.SAMPLE)[0]
        self._phase_params: np.void | None = None
        self._plan_init()

    # ----- public -----------------------------------------------------------------------------------

    @property
    def duration(self) -> float:
        """Total planned duration with the current command [s]."""
        c = self.command
        return (
            self.start_time
            + self.n_steps * c.t_ss
            + (self.n_steps - 1) * c.t_ds
            + self.stop_time
            + self.rest_time
        )

    @property
    def done(self) -> bool:
        """Whether the walk (rest included) is over."""
        return self.phase == "rest" and self.phase_time >= self.rest_time - 1e-9

    def set_command(self, command: Command) -> None:
        """Give a new command state; it is taken up at the next sample."""
        self._pending = command
        self._pending_time = self.t

    @property
    def row(self) -> np.void:
        """The last sample :meth:`next` returned, as a :data:`~hsrwalk.gait.kernels.SAMPLE`
        record (what the compiled kernels read; overwritten by the next call)."""
        return self._row

    def next(self) -> Sample:
        """Advance one sample and return the pattern at the new time."""
        self._tick()
        return self._sample()

    def next_into(self, row: np.void) -> None:
        """Advance one sample and write it into ``row``, a :data:`~hsrwalk.gait.kernels.SAMPLE`
        record."""
        self._tick()
        self._fill(row)

    def _tick(self) -> None:
        if self._pending is not None:
            self._phase_params = None
            self._take_command(self._pending)
        self.k += 1
        self.t = self.k * self.dt
        self.phase_time += self.dt
        while self.phase != "rest" and self.phase_time >= self._phase_duration() - 1e-9:
            self.phase_time -= self._phase_duration()
            self._phase_params = None
            self._advance_phase()

    @property
    def time_left(self) -> float:
        """Time left in the current phase after the next sample [s] (0 when it ends there)."""
        return max(self._phase_duration() - self.phase_time - self.dt, 0.0)

    def samples(self) -> list[Sample]:
        """All remaining samples of the walk, with no command changes."""
        out = []
        while not self.done:
            out.append(self.next())
        return out

    # ----- phases -----------------------------------------------------------------------------------

    def _phase_duration(self) -> float:
        c = self.command
        if self.phase == "init":
            return self.start_time
        if self.phase == "single":
            return self._ss.duration
        if self.phase == "double":
            return c.t_ds
        if self.phase == "final":
            return self.stop_time
        return math.inf

    def _support(self, step: int) -> str:
        other = "right" if self.first_support == "left" else "left"
        return self.first_support if step % 2 == 0 else other

    def _sigma(self, support: str) -> float:
        return 1.0 if support == "left" else -1.0

    def _plan_init(self) -> None:
        sup = self._support(0)
        sig = self._sigma(sup)
        c = self.command
        y0, w = periodic_lateral(c.lateral_step, c.t_ss, c.t_ds, self.tc)
        foot = self.feet[sup].pos
        y_end = foot[1] - sig * y0
        acc_end = (y_end - foot[1]) / self.tc**2
        self._init_y = quintic(0.0, 0.0, 0.0, y_end, sig * w, acc_end, self.start_time)
        self._init_x = quintic(0.0, 0.0, 0.0, foot[0], 0.0, 0.0, self.start_time)

    def _advance_phase(self) -> None:
        # state at the end of the phase that ends
        if self.phase == "init":
            self.com = np.array(
                [
                    eval_quintic(self._init_x, self.start_time)[0],
                    eval_quintic(self._init_y, self.start_time)[0],
                ]
            )
            self.com_vel = np.array(
                [
                    eval_quintic(self._init_x, self.start_time)[1],
                    eval_quintic(self._init_y, self.start_time)[1],
                ]
            )
            self._enter_single(0)
        elif self.phase == "single":
            pos, vel, _ = self._single_state(self._ss.duration)
            self.com, self.com_vel = np.array(pos), np.array(vel)
            swing = "right" if self._ss.support == "left" else "left"
            self.feet[swing] = FootPose(np.array([*self._ss.swing_to, 0.0]), self._ss.swing_yaw_to)
            if self.step == self.n_steps - 1:
                self._enter_final()
            else:
                self.phase = "double"
        elif self.phase == "double":
            self.com = self.com + self.com_vel * self.command.t_ds
            self._enter_single(self.step + 1)
        elif self.phase == "final":
            self.com = np.array([eval_quintic(c, self.stop_time)[0] for c in self._final])
            self.com_vel = np.zeros(2)
            self.phase = "rest"

    def _targets(
        self, cmd: Command, step: int, support: str
    ) -> tuple[tuple[float, float], tuple[float, float], float]:
        """Desired local final (x, v), (y, w) and the swing foot's step length for ``step``."""
        sig = self._sigma(support)
        y0, w = periodic_lateral(cmd.lateral_step, cmd.t_ss, cmd.t_ds, self.tc)
        if step == self.n_steps - 1:  # closing step: at rest over the support foot, foot beside
            return (0.0, 0.0), (-sig * y0, -sig * w), 0.0
        xf, vf = periodic_sagittal(cmd.step_length, cmd.t_ss, cmd.t_ds, self.tc)
        return (xf, vf), (-sig * y0, -sig * w), cmd.step_length

    def _solve(
        self, x0: tuple[float, float], target: tuple[float, float], T: float
    ) -> PiecewiseZmp:
        if self.zmp_family == "step":
            return solve_step(x0[0], x0[1], target[0], target[1], T, self.tc)
        return solve_two_level(x0[0], x0[1], target[0], target[1], T, self.tc)

    def _feasible(self, zx: PiecewiseZmp, zy: PiecewiseZmp) -> bool:
        return (
            max(abs(p) for p in zx.levels) <= self.limit_x
            and max(abs(p) for p in zy.levels) <= self.limit_y
        )

    def _plan_single(
        self,
        cmd: Command,
        step: int,
        support: str,
        start: float,
        com: Vec,
        vel: Vec,
        swing_from: Vec,
        swing_vel: Vec,
        swing_yaw: float,
        duration: float,
    ) -> _SinglePlan:
        """Plan (or re-plan from ``start``) a single support; raises InfeasiblePlanError when infeasible."""
        sup = self.feet[support]
        R = _rot(sup.yaw)
        local = mat_t_vec(R, com - sup.pos[:2])
        lvel = mat_t_vec(R, vel)
        tx, ty, s_len = self._targets(cmd, step, support)
        T = duration - start
        zx = self._solve((local[0], lvel[0]), tx, T)
        zy = self._solve((local[1], lvel[1]), ty, T)
        if not self._feasible(zx, zy):
            raise InfeasiblePlanError(
                f"ZMP variation leaves the allowable area: sagittal {max(abs(p) for p in zx.levels):.4f} m "
                f"(limit {self.limit_x:.4f}), lateral {max(abs(p) for p in zy.levels):.4f} m (limit {self.limit_y:.4f})"
            )
        sig = self._sigma(support)
        to = sup.pos[:2] + mat_vec(R, [s_len, -sig * cmd.lateral_step])
        return _SinglePlan(
            support,
            sup.pos[:2].copy(),
            sup.yaw,
            start,
            (local[0], lvel[0]),
            (local[1], lvel[1]),
            zx,
            zy,
            duration,
            swing_from.copy(),
            swing_vel.copy(),
            swing_yaw,
            to,
            sup.yaw + (0.0 if step == self.n_steps - 1 else cmd.turn),  # closing: feet side by side
        )

    def _enter_single(self, step: int) -> None:
        self.phase = "single"
        self.step = step
        support = self._support(step)
        swing = "right" if support == "left" else "left"
        sw = self.feet[swing]

        def attempt(cmd: Command) -> _SinglePlan:
            return self._plan_single(
                cmd,
                step,
                support,
                0.0,
                self.com,
                self.com_vel,
                sw.pos[:2],
                np.zeros(2),
                sw.yaw,
                cmd.t_ss,
            )

        try:
            self._ss = attempt(self.command)
        except InfeasiblePlanError as exc:
            raise InfeasibleCommandError(f"step {step}: {exc}") from None
        if self._deferred is not None:
            new, self._deferred = self._deferred, None
            self._apply(new, attempt, self.t)

    def _enter_final(self) -> None:
        self.phase = "final"
        mid = (self.feet["left"].pos[:2] + self.feet["right"].pos[:2]) / 2
        ss = self._ss
        zx = ss.zmp_x.levels[-1]
        zy = ss.zmp_y.levels[-1]
        R = _rot(ss.sup_yaw)
        zmp_end = ss.sup_pos + mat_vec(R, [zx, zy])
        acc = (self.com - zmp_end) / self.tc**2
        self._final = [
            quintic(self.com[i], self.com_vel[i], acc[i], mid[i], 0.0, 0.0, self.stop_time)
            for i in range(2)
        ]

    # ----- command changes --------------------------------------------------------------------------

    def _take_command(self, new: Command) -> None:
        self._pending = None
        if self.phase != "single":
            self._defer(new, "given outside single support")
            return
        if min(self._ss.duration, new.t_ss) - self.phase_time < self.min_replan_time:
            self._defer(new, "too little single-support time left")
            return
        pos_t, vel_t, _ = self._single_state(self.phase_time)
        pos, vel = np.array(pos_t), np.array(vel_t)
        sw_p, sw_v, sw_yaw = self._swing_state(self.phase_time)
        sw_pos, sw_vel = np.array(sw_p), np.array(sw_v)
        ss = self._ss

        def attempt(cmd: Command) -> _SinglePlan:
            return self._plan_single(
                cmd,
                self.step,
                ss.support,
                self.phase_time,
                pos,
                vel,
                sw_pos,
                sw_vel,
                sw_yaw,
                cmd.t_ss,
            )

        self._apply(new, attempt, self._pending_time)

    def _defer(self, new: Command, reason: str) -> None:
        self._deferred = new
        self.events.append(
            CommandEvent(self._pending_time, new, self.command, 0.0, "deferred", reason)
        )

    def _apply(self, new: Command, attempt: Callable[[Command], _SinglePlan], when: float) -> None:
        """Plan with ``new``, or with the nearest feasible command between the current one and it."""
        old = self.command
        try:
            self._ss, self.command = attempt(new), new
            self.events.append(CommandEvent(when, new, new, 1.0, "applied"))
            return
        except InfeasiblePlanError as exc:
            reason = str(exc)
        lo, hi = 0.0, 1.0
        plan = attempt(old)  # the command in force is feasible: the walk got here with it
        for _ in range(30):
            mid = (lo + hi) / 2
            try:
                plan, lo = attempt(old.blend(new, mid)), mid
            except InfeasiblePlanError:
                hi = mid
        applied = old.blend(new, lo)
        self._ss, self.command = plan, applied
        self.events.append(CommandEvent(when, new, applied, lo, "replaced", reason))

    # ----- evaluation -------------------------------------------------------------------------------

    def _single_state(
        self, tau: float
    ) -> tuple[tuple[float, float], tuple[float, float], tuple[float, float]]:
        """COM position, COM velocity and ZMP in the world (x, y) at ``tau`` into the single support."""
        v = self._ss.at(tau, self.tc)
        com, vel, zmp = (tuple(v[f].tolist()) for f in ("com", "com_vel", "zmp"))
        return com, vel, zmp

    def _swing_state(self, tau: float) -> tuple[tuple[float, ...], tuple[float, ...], float]:
        v = self._ss.at(tau, self.tc)
        return tuple(v["swing"].tolist()), tuple(v["swing_vel"].tolist()), float(v["swing_yaw"])

    def _params(self) -> np.void:
        """The current phase's :data:`~hsrwalk.gait.kernels.PHASE` record for
        :func:`~hsrwalk.gait.kernels.phase_row` (made once per phase or plan: :meth:`_tick` drops
        it when either changes)."""
        if self._phase_params is None:
            phase, P = self.phase, np.zeros(1, gk.PHASE)[0]
            P["code"] = PHASES.index(phase)
            if phase == "init" or phase == "final":
                cx, cy = (self._init_x, self._init_y) if phase == "init" else self._final
                P["quintic_x"], P["quintic_y"], P["tc2"] = cx, cy, self.tc**2
                P["duration"] = self.start_time if phase == "init" else self.stop_time
            elif phase == "single":
                P["plan"], P["tc"], P["support"] = self._ss.packed, self.tc, _SIDE[self._ss.support]
                P["duration"] = self._ss.duration
            else:
                P["com"] = self.com
                P["com_vel"] = self.com_vel if phase == "double" else 0.0
                P["duration"] = self.command.t_ds if phase == "double" else self.rest_time
            for i, side in enumerate(_SIDE_NAMES):
                P["feet"][i]["pos"], P["feet"][i]["yaw"] = self.feet[side].pos, self.feet[side].yaw
            self._phase_params = P
        return self._phase_params

    def _fill(self, row: np.void) -> None:
        """The sample at the current time into ``row`` (a :data:`~hsrwalk.gait.kernels.SAMPLE`
        record), the swing sole lifted."""
        gk.phase_row(self._params(), self.phase_time, self.t, self.step, row)
        swing = int(row["swing"])
        if swing < 2:
            row["feet"][swing]["pos"][2] = self.vertical(float(row["progress"]))

    def record(self, before: np.ndarray, rows: np.ndarray, n: int, upto: int) -> int:
        """Samples of the current phase into ``rows[n:upto]`` in one compiled call, up to the one
        that ends the phase, the same as :meth:`next_into` for a pattern with a zero lift.

        Args:
            before: Out: per sample the pattern before it (:data:`~hsrwalk.gait.kernels.BEFORE`).
            rows: Out: the samples (:data:`~hsrwalk.gait.kernels.SAMPLE`), the swing sole at z = 0.
            n: The first row to write.
            upto: One past the last row to write.

        Returns:
            The rows written so far (``n`` when the next sample ends the phase or the walk is done).
        """
        assert self._pending is None, "record() walks the plan in force"
        clock = np.zeros(1, gk.CLOCK)[0]
        clock["sample"], clock["t"], clock["phase_time"] = self.k, self.t, self.phase_time
        n = gk.phase_rows(
            self._params(), clock, self.dt, self._phase_duration(), self.step, upto, before, rows,
            n,
        )  # fmt: skip
        self.k, self.t, self.phase_time = (clock[f].item() for f in ("sample", "t", "phase_time"))
        return n

    def _sample(self) -> Sample:
        row = self._row
        self._fill(row)
        _, _, support, _, progress, com, vel, zmp, feet, swing = row.tolist()
        left, right = self.feet["left"], self.feet["right"]
        if swing < 2:
            pos, yaw = feet[swing]
            pose = FootPose(np.array(pos), yaw)
            left, right = (pose, right) if swing == 0 else (left, pose)
        return Sample(
            self.t,
            self.phase,
            _SIDE_NAMES[support] if support < 2 else "both",
            self.step,
            progress,
            np.array([com[0], com[1], self.zc]),
            np.array([vel[0], vel[1], 0.0]),
            np.array([zmp[0], zmp[1], 0.0]),
            left,
            right,
            _SIDE_NAMES[swing] if swing < 2 else None,
        )
