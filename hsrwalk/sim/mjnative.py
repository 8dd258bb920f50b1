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
byte offset :func:`efc_force_offset` finds (and checks) once per engine.
"""

from __future__ import annotations

import ctypes
import functools
import math
import re
from pathlib import Path

import mujoco
import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.extending import intrinsic
from numpy.typing import NDArray

Vec = NDArray[np.float64]
_PTR = ir.IntType(8).as_pointer()
#: Byte offsets of ``mjData`` fields found so far (:func:`field_offset`).
_OFFSETS: dict[str, int] = {}
#: Words of ``mjData`` read at a time looking for the ``qvel`` field (fewer than the ~180 pointer
#: fields that follow it, so a read never passes the struct's end).
_CHUNK = 64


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
def _efc(slot: int, i: int) -> float:
    """Row ``i`` of the ``efc_*`` array whose pointer is stored at address ``slot``."""
    value: float = _load_row(slot, i)  # type: ignore[call-arg]
    return value


@njit(cache=True)
def limit_servos(fns, m, d, state, dof, limits, gains, torque) -> None:
    """Re-solve a step's forward dynamics with the saturated servos torque-limited (Bullet's
    clamped impulses): :meth:`MujocoEngine._limit_servos
    <hsrwalk.sim.mujoco_engine.MujocoEngine._limit_servos>`, the same search and arithmetic.

    Args:
        fns: :func:`native_functions`.
        m: The ``mjModel`` address.
        d: The ``mjData`` address.
        state: Views of ``qvel``, ``qacc``, ``qfrc_applied`` and ``eq_active``.
        dof: Each servo's qvel address.
        limits: Each servo's torque limit [N*m].
        gains: (Kp / h [1/s], Kd [1], h [s]).
        torque: Out: each servo's torque in this step [N*m].
    """
    qvel, qacc, applied, active = state
    kp_h, kd, h = gains
    n = limits.shape[0]
    wanted, now, sign = np.empty(n), np.empty(n), np.zeros(n)
    for i in range(n):  # the velocity each motor asks for: v+ = v - (Kp / h) r - Kd v
        v = _efc(fns[4], i)
        wanted[i] = v - kp_h * _efc(fns[3], i) - kd * v
        now[i] = qvel[dof[i]]
    for _ in range(4 * n):
        back = -1
        for i in range(n):
            if sign[i] * (now[i] + h * qacc[dof[i]] - wanted[i]) > 0.0:
                back = i
                break
        if back >= 0:
            sign[back] = 0.0
        else:
            row, best, at, best_row, nan = 0, 0.0, -1, 0, False
            for i in range(n):
                if sign[i] == 0.0:
                    ratio = abs(_efc(fns[2], row)) / limits[i]
                    nan |= math.isnan(ratio)
                    if at < 0 or ratio > best:
                        best, at, best_row = ratio, i, row
                    row += 1
            if at < 0 or nan or not best > 1.0:
                break
            f = _efc(fns[2], best_row)
            sign[at] = 1.0 if f > 0.0 else -1.0 if f < 0.0 else 0.0
        for i in range(n):
            active[i] = sign[i] == 0.0
            applied[dof[i]] = sign[i] * limits[i]
        _call_forward(fns[0], m, d, np.intc(0))  # type: ignore[call-arg]
    row = 0
    for i in range(n):
        if sign[i] == 0.0:
            torque[i] = _efc(fns[2], row)
            row += 1
        else:
            torque[i] = sign[i] * limits[i]
    active[:] = True
    applied[:] = 0.0


@njit(cache=True)
def sample_steps(fns, m, d, goal, ramp, limits, servo, torque) -> int:
    """All the physics steps of one sample, a servo over its limit re-solved by :func:`limit_servos`.

    Args:
        fns, m, d, goal, ramp, limits: As :func:`substeps`.
        servo: (state, dof, gains) of :func:`limit_servos`.
        torque: Out: the servo torques of the last limited step [N*m].

    Returns:
        The last step that was limited, or -1.
    """
    state, dof, gains = servo
    n, last = ramp[2].shape[0], -1
    k = substeps(fns, m, d, goal, ramp, 0, limits)
    while k < n:
        limit_servos(fns, m, d, state, dof, limits, gains, torque)
        _call_integrate(fns[1], m, d)  # type: ignore[call-arg]
        last = k
        k = substeps(fns, m, d, goal, ramp, k + 1, limits)
    return last


def _library() -> ctypes.CDLL:
    """The MuJoCo library the bindings load (the same file: dlopen returns the loaded one)."""
    (path,) = sorted(Path(mujoco.__file__).parent.glob("libmujoco.so.*"))
    return ctypes.CDLL(str(path))


@functools.cache
def _pointer_index(anchor: str, field: str) -> int:
    """How many fields of ``mjData`` come between ``anchor`` and ``field``, all pointers (mjdata.h)."""
    text = (Path(mujoco.__file__).parent / "include" / "mujoco" / "mjdata.h").read_text()
    body = text[text.index("struct mjData_") : text.index("} mjData;")]
    decls = [
        line.split("//")[0].strip() for line in body.splitlines() if ";" in line.split("//")[0]
    ]
    names = [re.findall(r"(\w+)\s*(?:\[[^]]*\])?\s*;", d)[0] for d in decls]
    block = decls[names.index(anchor) : names.index(field) + 1]
    if not all("*" in d and "[" not in d for d in block):
        raise RuntimeError(f"mjData: not all pointers from {anchor} to {field}")
    return len(block) - 1


def efc_force_offset(data: mujoco.MjData) -> int:
    """The byte offset of the ``efc_force`` pointer in ``mjData`` (:func:`field_offset`)."""
    return field_offset(data, "efc_force")


def field_offset(data: mujoco.MjData, field: str) -> int:
    """The byte offset of the pointer field ``field`` (an ``efc_*`` array) in ``mjData``.

    The ``qvel`` field is found by its value (the first word that holds the ``qvel`` array's
    address: the struct's fixed-size statistics come before it, and nothing else points there),
    and ``field`` is the pointer field mjdata.h declares :func:`_pointer_index` fields after.

    Raises:
        RuntimeError: That field does not hold its array's address (a MuJoCo whose ``mjData``
            differs).
    """
    address = getattr(data, field).ctypes.data
    known = _OFFSETS.get(field)  # the layout is the library's: found once, checked every time
    if known is not None and ctypes.c_uint64.from_address(data._address + known).value == address:
        return known
    chunk = ctypes.c_uint64 * _CHUNK  # short: it never reads past the fields after qvel
    qvel, word = data.qvel.ctypes.data, 0  # word: the chunk's first word
    while not np.any(
        hits := np.ctypeslib.as_array(chunk.from_address(data._address + 8 * word)) == qvel
    ):
        word += _CHUNK
    offset = 8 * (word + int(np.argmax(hits)) + _pointer_index("qvel", field))
    if ctypes.c_uint64.from_address(data._address + offset).value != address:
        raise RuntimeError(f"mjData.{field}: the field mjdata.h names does not hold its address")
    _OFFSETS[field] = offset
    return offset


def native_functions(data: mujoco.MjData) -> NDArray[np.uintp]:
    """The ``fns`` argument of :func:`substeps` and :func:`sample_steps` for ``data``: the
    addresses of ``mj_forwardSkip`` and ``mj_Euler``, then of the ``efc_force``, ``efc_pos`` and
    ``efc_vel`` fields of ``data``."""
    lib = _library()
    fields = [data._address + field_offset(data, f) for f in ("efc_force", "efc_pos", "efc_vel")]
    return np.array(
        [
            ctypes.cast(lib.mj_forwardSkip, ctypes.c_void_p).value,
            ctypes.cast(lib.mj_Euler, ctypes.c_void_p).value,
            *fields,
        ],
        dtype=np.uintp,
    )
