"""MuJoCo's C step functions called from numba: a control sample's physics steps in one compiled loop.

The Python bindings cost about a microsecond per call and per array view; a sample makes five
physics steps of three calls each. :func:`substeps` runs them in one numba loop that calls
``mj_forwardSkip`` and ``mj_Euler`` of the very library the bindings load (``libmujoco.so``, found
next to the ``mujoco`` package) through their addresses, on the raw ``mjModel``/``mjData`` pointers
the bindings expose (``_address``). The calls are the same as the bindings' (``mj_forward`` is
``mj_forwardSkip(m, d, mjSTAGE_NONE, 0)``), so the results are bit-identical; the sensors are
skipped (``skipsensor``) on every step but a sample's last, whose sensor data are the only ones
read, and sensors do not feed back into the dynamics.

The servo forces are the first rows of ``efc_force``, whose array moves in MuJoCo's arena from step
to step with the number of contacts: the loop reads the ``mjData.efc_force`` pointer itself, at the
byte offset :func:`field_offset` finds (and checks) once per process. What this layer assumes of
MuJoCo is checked against ``mujoco.introspect`` (the headers the bindings were built from): the
two functions' C signatures (:data:`SIGNATURES`) and that the fields between ``qvel`` and the
``efc_*`` arrays are all pointers. When a check fails, :func:`native_functions` raises
:class:`NativeLayerError` and the engine falls back to the bindings with a logged warning.

Torque limits: :func:`limit_servos` re-solves a step whose servo forces exceed their limits; the
decision of each pass (:func:`active_set_change`) and the torques after it
(:func:`limited_torques`) are kernels that the bindings' path of the engine calls too.
"""

from __future__ import annotations

import ctypes
import functools
import math
from pathlib import Path
from typing import NamedTuple

import mujoco
import numpy as np
from llvmlite import ir
from mujoco.introspect import ast_nodes, functions, structs
from numba import njit, types
from numba.extending import intrinsic
from numpy.typing import NDArray

from hsrwalk.errors import HsrwalkError

Vec = NDArray[np.float64]
_PTR = ir.IntType(8).as_pointer()
#: Byte offsets of ``mjData`` fields found so far (:func:`field_offset`).
_OFFSETS: dict[str, int] = {}
#: The C signatures the compiled calls are written for, as ``mujoco.introspect`` prints them.
SIGNATURES = {
    "mj_forwardSkip": "void mj_forwardSkip(const mjModel * m, mjData * d, int skipstage, int skipsensor)",
    "mj_Euler": "void mj_Euler(const mjModel * m, mjData * d)",
    "mj_subtreeVel": "void mj_subtreeVel(const mjModel * m, mjData * d)",
}
#: The ``mjData`` fields the compiled calls read through their pointers.
EFC_FIELDS = ("efc_force", "efc_pos", "efc_vel")


class NativeLayerError(HsrwalkError, RuntimeError):
    """This MuJoCo's library or ``mjData`` is not what the compiled calls are written for."""


class ServoArgs(NamedTuple):
    """What :func:`limit_servos` reads and writes besides the constraint rows.

    Attributes:
        qvel: ``mjData.qvel`` (a view) [rad/s].
        qacc: ``mjData.qacc`` [rad/s^2].
        applied: ``mjData.qfrc_applied`` [N*m].
        active: ``mjData.eq_active`` (the servo equalities first).
        dof: Each servo's qvel address.
        kp_h: The position gain over the time step, Kp / h [1/s].
        kd: The velocity gain Kd [1].
        h: The physics time step [s].
    """

    qvel: Vec
    qacc: Vec
    applied: Vec
    active: NDArray[np.uint8]
    dof: NDArray[np.int64]
    kp_h: float
    kd: float
    h: float


class NativeStep(NamedTuple):
    """One engine's physics as :func:`native_step` runs it.

    Attributes:
        fns: :func:`native_functions` of its ``mjData``.
        model: The ``mjModel`` address.
        data: The ``mjData`` address.
        goal: The servo targets, ``eq_data[:, 0]`` (a view) [rad].
        target: The targets reached at the end of the last sample, updated [rad].
        fractions: Each physics step's fraction of the sample (k / n, k = 1..n) [1].
        limits: Each servo's torque limit [N*m].
        servo: :class:`ServoArgs`.
        torque: Out: the servo torques of the last limited step [N*m].
        interpolate: Ramp the targets over the sample (else hold the new ones).
    """

    fns: NDArray[np.uintp]
    model: int
    data: int
    goal: Vec
    target: Vec
    fractions: Vec
    limits: Vec
    servo: ServoArgs
    torque: Vec
    interpolate: bool


@intrinsic
def _call_forward(typingctx, fn, m, d, skipsensor):
    """``fn(m, d, mjSTAGE_NONE, skipsensor)`` with fn the address of ``mj_forwardSkip``."""
    sig = types.void(types.uintp, types.uintp, types.uintp, types.intc)

    def codegen(context, builder, signature, args):
        i32 = ir.IntType(32)
        fnty = ir.FunctionType(ir.VoidType(), [_PTR, _PTR, i32, i32])
        f = builder.inttoptr(args[0], fnty.as_pointer())
        m_, d_ = (builder.inttoptr(a, _PTR) for a in args[1:3])
        builder.call(f, [m_, d_, ir.Constant(i32, 0), args[3]])
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _call_integrate(typingctx, fn, m, d):
    """``fn(m, d)`` with fn the address of ``mj_Euler``."""
    sig = types.void(types.uintp, types.uintp, types.uintp)

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.VoidType(), [_PTR, _PTR])
        f = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(f, [builder.inttoptr(a, _PTR) for a in args[1:]])
        return context.get_dummy_value()

    return sig, codegen


@intrinsic
def _load_row(typingctx, field, i):
    """``(*(double **) field)[i]``: row i of the array whose pointer is stored at ``field``."""
    sig = types.float64(types.uintp, types.intp)

    def codegen(context, builder, signature, args):
        f64p = ir.DoubleType().as_pointer()
        slot = builder.inttoptr(args[0], f64p.as_pointer())
        return builder.load(builder.gep(builder.load(slot), [args[1]]))

    return sig, codegen


@njit(cache=True)
def substeps(
    fns: NDArray[np.uintp],
    m: int,
    d: int,
    goal: Vec,
    ramp: tuple[Vec, Vec, Vec],
    start: int,
    limits: Vec,
) -> int:
    """Physics steps ``start`` to the last of one sample, until a servo force exceeds its limit.

    Each step k writes its targets ``q0 + fractions[k] * (q1 - q0)`` (numpy's order of operations)
    into the servo equalities' ``goal`` (a view into the model), runs the forward dynamics and,
    unless a servo force is over its torque limit, integrates.

    Args:
        fns: Addresses of ``mj_forwardSkip`` and ``mj_Euler``, and the address of the
            ``mjData.efc_force`` field (``d`` + :func:`efc_force_offset`).
        m: The ``mjModel`` address.
        d: The ``mjData`` address.
        goal: The servo targets, ``eq_data[:, 0]`` [rad].
        ramp: (q0, q1, fractions): the targets at the sample's start and end [rad] and each
            physics step's fraction of the way (k / n for k = 1..n) [1].
        start: The first step to run.
        limits: Each servo's torque limit [N*m].

    Returns:
        The step whose forward dynamics are done but whose servo forces exceed a limit (not
        integrated), or the number of steps when all are integrated.
    """
    q0, q1, fractions = ramp
    n = fractions.shape[0]
    for k in range(start, n):
        for j in range(goal.shape[0]):
            goal[j] = q0[j] + fractions[k] * (q1[j] - q0[j])
        _call_forward(fns[0], m, d, np.intc(k < n - 1))  # type: ignore[call-arg]
        for i in range(limits.shape[0]):
            if abs(_load_row(fns[2], i)) > limits[i]:
                return k
        _call_integrate(fns[1], m, d)
    return n


@njit(cache=True)
def subtree_velocity(fns: NDArray[np.uintp], m: int, d: int) -> None:
    """``mj_subtreeVel(m, d)``: the subtrees' COM velocities (``subtree_linvel``) from the last
    forward pass, as :meth:`~hsrwalk.sim.engines.mujoco_engine.MujocoEngine.com_state` calls it
    through the bindings (it writes only its own outputs, which the dynamics never read)."""
    _call_integrate(fns[5], m, d)  # type: ignore[call-arg]


@njit(cache=True)
def _efc(slot: int, i: int) -> float:
    """Row ``i`` of the ``efc_*`` array whose pointer is stored at address ``slot``."""
    value: float = _load_row(slot, i)  # type: ignore[call-arg]
    return value


@njit(cache=True)
def active_set_change(
    sign: Vec, force: Vec, wanted: Vec, now: Vec, qacc: Vec, dof, limits: Vec, h: float
) -> bool:
    """One change of the active set of the torque-limit re-solve; False when it is final.

    A limited servo whose limit torque overshoots the velocity its motor asks for is switched back
    on (the first such); else the servo most over its limit is switched to its limit torque (the
    first of the largest ratios); no change when none is over (or a ratio is NaN).

    Args:
        sign: Per servo 0 (on) or +-1 (at +- its limit), updated.
        force: The constraint forces of the servos that are on, in order [N*m].
        wanted: Each servo's velocity its motor asks for [rad/s].
        now: Each servo joint's velocity at the step's start [rad/s].
        qacc: ``mjData.qacc`` of the last solve [rad/s^2].
        dof: Each servo's qvel address.
        limits: Each servo's torque limit [N*m].
        h: The time step [s].
    """
    n = limits.shape[0]
    for i in range(n):
        if sign[i] * (now[i] + h * qacc[dof[i]] - wanted[i]) > 0.0:
            sign[i] = 0.0
            return True
    row, best, at, best_row, nan = 0, 0.0, -1, 0, False
    for i in range(n):
        if sign[i] == 0.0:
            ratio = abs(force[row]) / limits[i]
            nan |= math.isnan(ratio)
            if at < 0 or ratio > best:
                best, at, best_row = ratio, i, row
            row += 1
    if at < 0 or nan or not best > 1.0:
        return False
    f = force[best_row]
    sign[at] = 1.0 if f > 0.0 else -1.0 if f < 0.0 else 0.0
    return True


@njit(cache=True)
def limited_torques(sign: Vec, force: Vec, limits: Vec, torque: Vec) -> None:
    """Each servo's torque after the re-solve into ``torque`` [N*m]: its constraint force when
    on (``force``, the on servos in order), its limit torque when limited."""
    row = 0
    for i in range(limits.shape[0]):
        if sign[i] == 0.0:
            torque[i] = force[row]
            row += 1
        else:
            torque[i] = sign[i] * limits[i]


@njit(cache=True)
def _rows(slot: int, n: int) -> Vec:
    """The first ``n`` rows of the ``efc_*`` array whose pointer is stored at address ``slot``."""
    out = np.empty(n)
    for i in range(n):
        out[i] = _efc(slot, i)
    return out


@njit(cache=True)
def limit_servos(fns, m, d, servo, limits, torque) -> None:
    """Re-solve a step's forward dynamics with the saturated servos torque-limited (Bullet's
    clamped impulses): an active-set search (:func:`active_set_change`) over MuJoCo's C calls.

    Args:
        fns: :func:`native_functions`.
        m: The ``mjModel`` address.
        d: The ``mjData`` address.
        servo: :class:`ServoArgs`.
        limits: Each servo's torque limit [N*m].
        torque: Out: each servo's torque in this step [N*m].
    """
    n = limits.shape[0]
    vel, pos = _rows(fns[4], n), _rows(fns[3], n)
    wanted = vel - servo.kp_h * pos - servo.kd * vel  # the velocity each motor asks for
    now, sign = np.empty(n), np.zeros(n)
    for i in range(n):
        now[i] = servo.qvel[servo.dof[i]]
    for _ in range(4 * n):
        force = _rows(fns[2], int(np.sum(sign == 0.0)))  # the rows of the servos that are on
        if not active_set_change(sign, force, wanted, now, servo.qacc, servo.dof, limits, servo.h):
            break
        for i in range(n):
            servo.active[i] = sign[i] == 0.0
            servo.applied[servo.dof[i]] = sign[i] * limits[i]
        _call_forward(fns[0], m, d, np.intc(0))  # type: ignore[call-arg]
    limited_torques(sign, _rows(fns[2], int(np.sum(sign == 0.0))), limits, torque)
    servo.active[:] = True
    servo.applied[:] = 0.0


@njit(cache=True)
def sample_steps(fns, m, d, goal, ramp, limits, servo, torque) -> int:
    """All the physics steps of one sample, a servo over its limit re-solved by :func:`limit_servos`.

    Args:
        fns, m, d, goal, ramp, limits: As :func:`substeps`.
        servo: :class:`ServoArgs`.
        torque: Out: the servo torques of the last limited step [N*m].

    Returns:
        The last step that was limited, or -1.
    """
    n, last = ramp[2].shape[0], -1
    k = substeps(fns, m, d, goal, ramp, 0, limits)
    while k < n:
        limit_servos(fns, m, d, servo, limits, torque)
        _call_integrate(fns[1], m, d)  # type: ignore[call-arg]
        last = k
        k = substeps(fns, m, d, goal, ramp, k + 1, limits)
    return last


@njit(cache=True)
def native_step(s, q: Vec) -> int:
    """One control sample of the engine ``s`` (a :class:`NativeStep`) towards the joint targets
    ``q`` [rad]: the targets ramped from the last ones (or held), the physics steps of
    :func:`sample_steps`; ``s.target`` becomes ``q``. Returns the last limited step, or -1."""
    q0 = s.target if s.interpolate else q
    last = sample_steps(
        s.fns, s.model, s.data, s.goal, (q0, q, s.fractions), s.limits, s.servo, s.torque
    )
    s.target[:] = q
    return last


def _library() -> ctypes.CDLL:
    """The MuJoCo library the bindings load (the same file: dlopen returns the loaded one)."""
    (path,) = sorted(Path(mujoco.__file__).parent.glob("libmujoco.so.*"))
    return ctypes.CDLL(str(path))


def _words(t: object) -> int:
    """An upper bound of a C type's size in 8-byte words (every scalar counted as a word)."""
    if isinstance(t, ast_nodes.ArrayType):
        return int(np.prod(t.extents)) * _words(t.inner_type)
    if isinstance(t, ast_nodes.ValueType) and t.name in structs.STRUCTS:
        return sum(_words(f.type) for f in structs.STRUCTS[t.name].fields)
    return 1


@functools.cache
def _layout() -> tuple[int, int, dict[str, int]]:
    """From ``mujoco.introspect``: the most words of ``mjData`` before ``qvel``, the pointer fields
    after it (the most words a read from before ``qvel`` may take), and each ``efc_*`` field's
    index among the pointer fields after ``qvel``.

    Raises:
        NativeLayerError: A field between ``qvel`` and an ``efc_*`` array is not a pointer.
    """
    fields = structs.STRUCTS["mjData"].fields
    names = [f.name for f in fields]
    start = names.index("qvel")
    before = sum(_words(f.type) for f in fields[:start])
    after = fields[start:]
    pointers = next(
        (i for i, f in enumerate(after) if not isinstance(f.type, ast_nodes.PointerType)),
        len(after),
    )
    index = {}
    for name in EFC_FIELDS:
        i = names.index(name) - start
        if i >= pointers:
            raise NativeLayerError(f"mjData: not all pointers from qvel to {name}")
        index[name] = i
    return before, pointers, index


def check_signatures() -> None:
    """Check the C signatures of the compiled calls against ``mujoco.introspect``.

    Raises:
        NativeLayerError: A function is missing or its signature differs from :data:`SIGNATURES`.
    """
    for name, want in SIGNATURES.items():
        fn = functions.FUNCTIONS.get(name)
        got = str(fn) if fn is not None else "missing"
        if got != want:
            raise NativeLayerError(f"MuJoCo {mujoco.__version__}: {name} is {got!r}, want {want!r}")


def _find_qvel(data: mujoco.MjData) -> int:
    """The word of ``mjData`` holding the ``qvel`` array's address (the struct's fixed-size part
    comes before it, and nothing else points there), read a bounded chunk at a time.

    Raises:
        NativeLayerError: Not found within the bound ``mujoco.introspect`` gives.
    """
    bound, chunk, _ = _layout()
    qvel, word = data.qvel.ctypes.data, 0
    while word <= bound:
        n = min(chunk, bound + 1 - word)  # never past qvel's word + the pointers after it
        words = np.ctypeslib.as_array((ctypes.c_uint64 * n).from_address(data._address + 8 * word))
        hits = np.flatnonzero(words == qvel)
        if len(hits):
            return word + int(hits[0])
        word += n
    raise NativeLayerError(f"mjData: no qvel pointer within its first {bound + 1} words")


def efc_force_offset(data: mujoco.MjData) -> int:
    """The byte offset of the ``efc_force`` pointer in ``mjData`` (:func:`field_offset`)."""
    return field_offset(data, "efc_force")


def field_offset(data: mujoco.MjData, field: str) -> int:
    """The byte offset of the pointer field ``field`` (an ``efc_*`` array) in ``mjData``: the
    ``qvel`` field found by its value (:func:`_find_qvel`), then ``field`` the number of pointer
    fields after it that ``mujoco.introspect`` declares.

    Raises:
        NativeLayerError: That field does not hold its array's address (an ``mjData`` whose layout
            differs from its headers).
    """
    address = getattr(data, field).ctypes.data
    known = _OFFSETS.get(field)  # the layout is the library's: found once, checked every time
    if known is not None and ctypes.c_uint64.from_address(data._address + known).value == address:
        return known
    offset = 8 * (_find_qvel(data) + _layout()[2][field])
    if ctypes.c_uint64.from_address(data._address + offset).value != address:
        raise NativeLayerError(
            f"mjData.{field}: the field introspect names does not hold its address"
        )
    _OFFSETS[field] = offset
    return offset


def native_functions(data: mujoco.MjData) -> NDArray[np.uintp]:
    """The ``fns`` argument of :func:`substeps` and :func:`sample_steps` for ``data``: the
    addresses of ``mj_forwardSkip`` and ``mj_Euler``, then of the ``efc_force``, ``efc_pos`` and
    ``efc_vel`` fields of ``data``, then of ``mj_subtreeVel`` (:func:`subtree_velocity`).

    Raises:
        NativeLayerError: The signatures or the layout are not what the calls are written for, or
            the library cannot be loaded.
    """
    check_signatures()
    try:
        lib = _library()
    except (OSError, ValueError) as exc:
        raise NativeLayerError(f"MuJoCo's library: {exc}") from None
    fields = [data._address + field_offset(data, f) for f in EFC_FIELDS]
    return np.array(
        [
            ctypes.cast(lib.mj_forwardSkip, ctypes.c_void_p).value,
            ctypes.cast(lib.mj_Euler, ctypes.c_void_p).value,
            *fields,
            ctypes.cast(lib.mj_subtreeVel, ctypes.c_void_p).value,
        ],
        dtype=np.uintp,
    )
