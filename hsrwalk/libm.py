"""The C library's ``pow``, called from numba exactly as CPython's ``x ** y`` calls it.

LLVM rewrites ``pow(x, 2.0)`` as ``x * x``, which is correctly rounded; glibc's ``pow`` is not quite
(it differs from ``x * x`` in the last bit for about one ``x`` in a thousand). A compiled kernel that
must reproduce Python's ``s**2`` bit for bit therefore calls ``pow`` through its address, which the
optimiser cannot see through: :func:`call_pow` with :data:`POW`.
"""

from __future__ import annotations

import ctypes
import ctypes.util

from llvmlite import ir
from numba import config, types
from numba.extending import intrinsic

_LIBM = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")
#: The address of the C library's ``pow`` (the one CPython's float power calls).
POW: int = ctypes.cast(_LIBM.pow, ctypes.c_void_p).value or 0


@intrinsic
def call_pow(typingctx, fn, x, y):
    """``fn(x, y)`` with ``fn`` the address of ``pow`` (double, double) -> double."""
    sig = types.float64(types.uintp, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        f = builder.inttoptr(args[0], ir.FunctionType(d, [d, d]).as_pointer())
        return builder.call(f, [args[1], args[2]])

    return sig, codegen


#: Whether numba runs the kernels as Python (``NUMBA_DISABLE_JIT=1``).
JIT_DISABLED = bool(getattr(config, "DISABLE_JIT", False))


def _python_pow(fn: int, x: float, y: float) -> float:
    """``x ** y``: CPython's float power calls that same ``pow``."""
    return float(x) ** float(y)


if JIT_DISABLED:  # the kernels run as Python, where an intrinsic cannot
    call_pow = _python_pow  # type: ignore[assignment]
