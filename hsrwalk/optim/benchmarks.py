"""Classic constrained test problems with published optima, as picklable batch problems.

Each problem has its bounds, its source, the published best value ``f_star`` and, where published, a
best point ``x_star``. Most come from the CEC 2006 suite (J. J. Liang, T. P. Runarsson,
E. Mezura-Montes, M. Clerc, P. N. Suganthan, C. A. Coello Coello and K. Deb, "Problem definitions
and evaluation criteria for the CEC 2006 special session on constrained real-parameter
optimization", Technical report, Nanyang Technological University, 2006; cited as *CEC 2006*
below), which counts an equality as met when ``|h| <= 1e-4``; its f* of problems with equalities are
the best values within that tolerance (so g03's f* is -1.0005, not -1). :data:`SUITE` is the suite
the bench scores TPEP on (see :mod:`hsrwalk.optim.scoring`).

Conventions: equalities ``h(x) = 0``, inequalities ``g(x) <= 0``, variables x1..xn stored as
``x[0]..x[n-1]``.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from hsrwalk.optim.problem import Evaluation, Vec

#: f, h, g of a decision vector.
Parts = tuple[float, tuple[float, ...], tuple[float, ...]]


@dataclass(frozen=True)
class Benchmark:
    """A constrained problem with a published optimum.

    Attributes:
        name: Short name (``g05``, ``hs071``...).
        parts: Module-level function x -> (f, h, g) (module-level so the problem pickles).
        n_eq: Number of equalities.
        n_ineq: Number of inequalities.
        bounds: (low, high) per variable.
        f_star: Published best value.
        x_star: A published best point, or () when none is published.
        source: Where the problem and its optimum are published.
    """

    name: str
    parts: Callable[[Vec], Parts]
    n_eq: int
    n_ineq: int
    bounds: tuple[tuple[float, float], ...]
    f_star: float
    x_star: tuple[float, ...]
    source: str

    @property
    def dim(self) -> int:
        """Number of variables."""
        return len(self.bounds)

    def evaluate(self, x: Vec) -> Evaluation:
        """f, h and g at ``x``."""
        f, h, g = self.parts(np.asarray(x, dtype=float))
        return Evaluation(float(f), tuple(map(float, h)), tuple(map(float, g)))


def _bracken_mccormick(x: Vec) -> Parts:
    return (
        (x[0] - 2) ** 2 + (x[1] - 1) ** 2,
        (x[0] - 2 * x[1] + 1,),
        (x[0] ** 2 / 4 + x[1] ** 2 - 1,),
    )


def _g01(x: Vec) -> Parts:
    f = 5 * np.sum(x[:4]) - 5 * np.sum(x[:4] ** 2) - np.sum(x[4:13])
    g = (
        2 * x[0] + 2 * x[1] + x[9] + x[10] - 10,
        2 * x[0] + 2 * x[2] + x[9] + x[11] - 10,
        2 * x[1] + 2 * x[2] + x[10] + x[11] - 10,
        -8 * x[0] + x[9],
        -8 * x[1] + x[10],
        -8 * x[2] + x[11],
        -2 * x[3] - x[4] + x[9],
        -2 * x[5] - x[6] + x[10],
        -2 * x[7] - x[8] + x[11],
    )
    return float(f), (), g


def _g03(x: Vec) -> Parts:
    n = len(x)
    return float(-(math.sqrt(n) ** n) * np.prod(x)), (float(np.sum(x**2)) - 1,), ()


def _g04(x: Vec) -> Parts:
    f = 5.3578547 * x[2] ** 2 + 0.8356891 * x[0] * x[4] + 37.293239 * x[0] - 40792.141
    u = 85.334407 + 0.0056858 * x[1] * x[4] + 0.0006262 * x[0] * x[3] - 0.0022053 * x[2] * x[4]
    v = 80.51249 + 0.0071317 * x[1] * x[4] + 0.0029955 * x[0] * x[1] + 0.0021813 * x[2] ** 2
    w = 9.300961 + 0.0047026 * x[2] * x[4] + 0.0012547 * x[0] * x[2] + 0.0019085 * x[2] * x[3]
    return f, (), (-u, u - 92, -v + 90, v - 110, -w + 20, w - 25)


def _g05(x: Vec) -> Parts:
    f = 3 * x[0] + 1e-6 * x[0] ** 3 + 2 * x[1] + (2e-6 / 3) * x[1] ** 3
    h = (
        1000 * math.sin(-x[2] - 0.25) + 1000 * math.sin(-x[3] - 0.25) + 894.8 - x[0],
        1000 * math.sin(x[2] - 0.25) + 1000 * math.sin(x[2] - x[3] - 0.25) + 894.8 - x[1],
        1000 * math.sin(x[3] - 0.25) + 1000 * math.sin(x[3] - x[2] - 0.25) + 1294.8,
    )
    return f, h, (-x[3] + x[2] - 0.55, -x[2] + x[3] - 0.55)


def _g06(x: Vec) -> Parts:
    return (
        (x[0] - 10) ** 3 + (x[1] - 20) ** 3,
        (),
        (-((x[0] - 5) ** 2) - (x[1] - 5) ** 2 + 100, (x[0] - 6) ** 2 + (x[1] - 5) ** 2 - 82.81),
    )


def _g07(x: Vec) -> Parts:
    f = (
        x[0] ** 2 + x[1] ** 2 + x[0] * x[1] - 14 * x[0] - 16 * x[1] + (x[2] - 10) ** 2
        + 4 * (x[3] - 5) ** 2 + (x[4] - 3) ** 2 + 2 * (x[5] - 1) ** 2 + 5 * x[6] ** 2
        + 7 * (x[7] - 11) ** 2 + 2 * (x[8] - 10) ** 2 + (x[9] - 7) ** 2 + 45
    )  # fmt: skip
    g = (
        -105 + 4 * x[0] + 5 * x[1] - 3 * x[6] + 9 * x[7],
        10 * x[0] - 8 * x[1] - 17 * x[6] + 2 * x[7],
        -8 * x[0] + 2 * x[1] + 5 * x[8] - 2 * x[9] - 12,
        3 * (x[0] - 2) ** 2 + 4 * (x[1] - 3) ** 2 + 2 * x[2] ** 2 - 7 * x[3] - 120,
        5 * x[0] ** 2 + 8 * x[1] + (x[2] - 6) ** 2 - 2 * x[3] - 40,
        x[0] ** 2 + 2 * (x[1] - 2) ** 2 - 2 * x[0] * x[1] + 14 * x[4] - 6 * x[5],
        0.5 * (x[0] - 8) ** 2 + 2 * (x[1] - 4) ** 2 + 3 * x[4] ** 2 - x[5] - 30,
        -3 * x[0] + 6 * x[1] + 12 * (x[8] - 8) ** 2 - 7 * x[9],
    )
    return f, (), g


def _g09(x: Vec) -> Parts:
    f = (
        (x[0] - 10) ** 2 + 5 * (x[1] - 12) ** 2 + x[2] ** 4 + 3 * (x[3] - 11) ** 2
        + 10 * x[4] ** 6 + 7 * x[5] ** 2 + x[6] ** 4 - 4 * x[5] * x[6] - 10 * x[5] - 8 * x[6]
    )  # fmt: skip
    g = (
        -127 + 2 * x[0] ** 2 + 3 * x[1] ** 4 + x[2] + 4 * x[3] ** 2 + 5 * x[4],
        -282 + 7 * x[0] + 3 * x[1] + 10 * x[2] ** 2 + x[3] - x[4],
        -196 + 23 * x[0] + x[1] ** 2 + 6 * x[5] ** 2 - 8 * x[6],
        4 * x[0] ** 2 + x[1] ** 2 - 3 * x[0] * x[1] + 2 * x[2] ** 2 + 5 * x[5] - 11 * x[6],
    )
    return f, (), g


def _g11(x: Vec) -> Parts:
    return x[0] ** 2 + (x[1] - 1) ** 2, (x[1] - x[0] ** 2,), ()


def _g13(x: Vec) -> Parts:
    h = (
        float(np.sum(x**2)) - 10,
        x[1] * x[2] - 5 * x[3] * x[4],
        x[0] ** 3 + x[1] ** 3 + 1,
    )
    return math.exp(min(float(np.prod(x)), 700.0)), h, ()


_G14_C = np.array(
    [-6.089, -17.164, -34.054, -5.914, -24.721, -14.986, -24.1, -10.708, -26.662, -22.179]
)


def _g14(x: Vec) -> Parts:
    f = float(np.sum(x * (_G14_C + np.log(x / np.sum(x)))))
    h = (
        x[0] + 2 * x[1] + 2 * x[2] + x[5] + x[9] - 2,
        x[3] + 2 * x[4] + x[5] + x[6] - 1,
        x[2] + x[6] + x[7] + 2 * x[8] + x[9] - 1,
    )
    return f, h, ()


def _g15(x: Vec) -> Parts:
    f = 1000 - x[0] ** 2 - 2 * x[1] ** 2 - x[2] ** 2 - x[0] * x[1] - x[0] * x[2]
    return f, (float(np.sum(x**2)) - 25, 8 * x[0] + 14 * x[1] + 7 * x[2] - 56), ()


def _g17(x: Vec) -> Parts:
    f1 = 30 * x[0] if x[0] < 300 else 31 * x[0]
    f2 = 28 * x[1] if x[1] < 100 else (29 * x[1] if x[1] < 200 else 30 * x[1])
    a = x[2] * x[3] / 131.078
    b3, b4 = 0.90798 * x[2] ** 2 / 131.078, 0.90798 * x[3] ** 2 / 131.078
    c, s = math.cos(1.47588), math.sin(1.47588)
    h = (
        -x[0] + 300 - a * math.cos(1.48477 - x[5]) + b3 * c,
        -x[1] - a * math.cos(1.48477 + x[5]) + b4 * c,
        -x[4] - a * math.sin(1.48477 + x[5]) + b4 * s,
        200 - a * math.sin(1.48477 - x[5]) + b3 * s,
    )
    return f1 + f2, h, ()


def _g21(x: Vec) -> Parts:
    g = (-x[0] + 35 * x[1] ** 0.6 + 35 * x[2] ** 0.6,)
    h = (
        -300 * x[2] + 7500 * x[4] - 7500 * x[5] - 25 * x[3] * x[4] + 25 * x[3] * x[5]
        + x[2] * x[3],
        100 * x[1] + 155.365 * x[3] + 2500 * x[6] - x[1] * x[3] - 25 * x[3] * x[6] - 15536.5,
        -x[4] + math.log(-x[3] + 900),
        -x[5] + math.log(x[3] + 300),
        -x[6] + math.log(-2 * x[3] + 700),
    )  # fmt: skip
    return x[0], h, g


def _hs071(x: Vec) -> Parts:
    f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]
    return f, (float(np.sum(x**2)) - 40,), (25 - x[0] * x[1] * x[2] * x[3],)


CEC = "CEC 2006 (Liang et al. 2006)"

BRACKEN_MCCORMICK = Benchmark(
    "bracken-mccormick", _bracken_mccormick, 1, 1, ((-10.0, 10.0), (-10.0, 10.0)), 1.393465,
    (0.8228757, 0.9114378),
    "J. Bracken and G. P. McCormick, Selected Applications of Nonlinear Programming, Wiley 1968",
)  # fmt: skip
G01 = Benchmark(
    "g01", _g01, 0, 9, ((0.0, 1.0),) * 9 + ((0.0, 100.0),) * 3 + ((0.0, 1.0),), -15.0,
    (1, 1, 1, 1, 1, 1, 1, 1, 1, 3, 3, 3, 1), f"{CEC}, problem g01 (Floudas & Pardalos 1987)",
)  # fmt: skip
G03 = Benchmark(
    "g03", _g03, 1, 0, ((0.0, 1.0),) * 10, -1.0005001,
    (0.31624357647283069, 0.316243577414338339, 0.316243578012345927, 0.316243575664017895,
     0.316243578205526066, 0.31624357738855069, 0.316243575472949512, 0.316243577164883938,
     0.316243578155920302, 0.316243576147374916),
    f"{CEC}, problem g03 (Michalewicz et al. 1996); f* within |h| <= 1e-4 (-1 when met exactly)",
)  # fmt: skip
G04 = Benchmark(
    "g04", _g04, 0, 6, ((78.0, 102.0), (33.0, 45.0), (27.0, 45.0), (27.0, 45.0), (27.0, 45.0)),
    -30665.538671783, (78.0, 33.0, 29.9952560256815985, 45.0, 36.7758129057882073),
    f"{CEC}, problem g04 (Himmelblau 1972, problem 11)",
)  # fmt: skip
G05 = Benchmark(
    "g05", _g05, 3, 2, ((0.0, 1200.0), (0.0, 1200.0), (-0.55, 0.55), (-0.55, 0.55)),
    5126.4967140071,
    (679.945148297028709, 1026.06697600004691, 0.118876369094410433, -0.39623348521517826),
    f"{CEC}, problem g05 (Hock & Schittkowski 1981, problem 74)",
)  # fmt: skip
G06 = Benchmark(
    "g06", _g06, 0, 2, ((13.0, 100.0), (0.0, 100.0)), -6961.81387558015,
    (14.095, 0.8429607892154795668), f"{CEC}, problem g06 (Floudas & Pardalos 1987)",
)  # fmt: skip
G07 = Benchmark(
    "g07", _g07, 0, 8, ((-10.0, 10.0),) * 10, 24.30620906818,
    (2.17199634142692, 2.3636830416034, 8.77392573913157, 5.09598443745173, 0.990654756560493,
     1.43057392853463, 1.32164415364306, 9.82872576524495, 8.2800915887356, 8.3759266477347),
    f"{CEC}, problem g07 (Hock & Schittkowski 1981, problem 113)",
)  # fmt: skip
G09 = Benchmark(
    "g09", _g09, 0, 4, ((-10.0, 10.0),) * 7, 680.630057374402,
    (2.33049935147405174, 1.95137236847114592, -0.477541399510615805, 4.36572624923625874,
     -0.624486959100388983, 1.03813099410962173, 1.5942266780671519),
    f"{CEC}, problem g09 (Hock & Schittkowski 1981, problem 100)",
)  # fmt: skip
G11 = Benchmark(
    "g11", _g11, 1, 0, ((-1.0, 1.0), (-1.0, 1.0)), 0.7499,
    (-0.707036070037170616, 0.500000004333606807),
    f"{CEC}, problem g11 (Koziel & Michalewicz 1999); f* within |h| <= 1e-4 (0.75 exactly)",
)  # fmt: skip
G13 = Benchmark(
    "g13", _g13, 3, 0, ((-2.3, 2.3),) * 2 + ((-3.2, 3.2),) * 3, 0.053941514041898,
    (-1.71714224003, 1.59572124049468, 1.8272502406271, -0.763659881912867, -0.76365986736498),
    f"{CEC}, problem g13 (Hock & Schittkowski 1981, problem 80)",
)  # fmt: skip
G14 = Benchmark(
    "g14", _g14, 3, 0, ((1e-6, 10.0),) * 10, -47.7648884594915,
    (0.0406684113216282, 0.147721240492452, 0.783205732104114, 0.00141433931889084,
     0.485293636780388, 0.000693183051556082, 0.0274052040687766, 0.0179509660214818,
     0.0373268186859717, 0.0968844604336845),
    f"{CEC}, problem g14 (Himmelblau 1972, problem 6); lower bounds 0 raised to 1e-6 for the log",
)  # fmt: skip
G15 = Benchmark(
    "g15", _g15, 2, 0, ((0.0, 10.0),) * 3, 961.715022289961,
    (3.51212812611795133, 0.216987510429556135, 3.55217854929179921),
    f"{CEC}, problem g15 (Himmelblau 1972, problem 7)",
)  # fmt: skip
G17 = Benchmark(
    "g17", _g17, 4, 0,
    ((0.0, 400.0), (0.0, 1000.0), (340.0, 420.0), (340.0, 420.0), (-1000.0, 1000.0), (0.0, 0.5236)),
    8853.53967480648,
    (201.784467214523659, 99.9999999999999005, 383.071034852773266, 420.0, -10.9076584514292652,
     0.0731482312084287128),
    f"{CEC}, problem g17 (Himmelblau 1972, problem 17); f1, f2 extended to their upper bounds",
)  # fmt: skip
G21 = Benchmark(
    "g21", _g21, 5, 1,
    ((0.0, 1000.0), (0.0, 40.0), (0.0, 40.0), (100.0, 300.0), (6.3, 6.7), (5.9, 6.4), (4.5, 6.25)),
    193.724510070035,
    (193.724510070034967, 5.56944131553368433e-27, 17.3191887294084914, 100.047897801386839,
     6.68445185362377892, 5.99168428444264833, 6.21451648886070451),
    f"{CEC}, problem g21 (Xia 1996)",
)  # fmt: skip
HS071 = Benchmark(
    "hs071", _hs071, 1, 1, ((1.0, 5.0),) * 4, 17.0140173,
    (1.0, 4.74299963, 3.82114998, 1.37940829),
    "W. Hock and K. Schittkowski, Test Examples for Nonlinear Programming Codes, Springer 1981, "
    "problem 71",
)  # fmt: skip

#: The bench suite: 15 problems, 2 to 13 variables, 0 to 5 equalities.
SUITE: dict[str, Benchmark] = {
    b.name: b
    for b in (
        BRACKEN_MCCORMICK, G01, G03, G04, G05, G06, G07, G09, G11, G13, G14, G15, G17, G21, HS071
    )
}  # fmt: skip


@dataclass(frozen=True)
class Faulty:
    """A test problem whose evaluations fail on purpose (to exercise the backends' retries).

    Attributes:
        inner: The problem to evaluate.
        raise_above: Raise for x[0] above this (every time).
        die_marker: If set, the first evaluation that finds this file missing creates it and kills
            its own process (``os._exit``), as a crashing simulation would.
    """

    inner: Benchmark = BRACKEN_MCCORMICK
    raise_above: float = np.inf
    die_marker: str | None = None
    n_eq: int = 1
    n_ineq: int = 1

    def evaluate(self, x: Vec) -> Evaluation:
        if x[0] > self.raise_above:
            raise RuntimeError(f"simulated failure at x0={x[0]:.3f}")
        if self.die_marker is not None and not os.path.exists(self.die_marker):
            with open(self.die_marker, "w") as fh:
                fh.write("died\n")
            os._exit(17)
        return self.inner.evaluate(x)


PROBLEMS = {"bracken-mccormick": BRACKEN_MCCORMICK, "g06": G06, "g11": G11}
