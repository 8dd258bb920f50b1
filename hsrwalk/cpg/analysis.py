"""Signal analysis of CPG outputs and the twelve equality constraints c1..c12 (paper sec. 2.3).

Per oscillator, a *period* runs from one upward zero crossing of the output to the next; its positive
half ends at the downward crossing in between. Crossing times are interpolated linearly between
samples. Within each half the time from its start to the maximum (minimum) is measured at the sample
of the extremum. The *amplitude* of a period is the peak of the output in its positive half (the
quantity that eq. 5 and 6 scale by A_com and A_foot), in output units.

The constraints (reconstructed from the OCR, method notes section 4), normalised by Tss, Tds or 1
(the amplitude A cancels: A (x - y) / A):

    c1, c2   (T^p_i - Tss) / Tss          c3, c4   (T^n_i - Tds) / Tds
    c5, c6   (T^max_i - Tss/2) / Tss      c7, c8   (T^min_i - Tds/2) / Tds
    c9, c10  amp_first_i - amp_final_i    c11, c12 amp_final_i - 1

Timing quantities are the mean over all complete periods of the trace (a walk has about seven). A
trace with no complete period gets the trace's duration for every time and 0 for the amplitudes, so
that its violations are large and finite, never NaN.
"""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass, field

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]


@dataclass(frozen=True)
class PeriodStats:
    """One period of one oscillator's output [s], amplitude in output units."""

    start_s: float
    positive_half_s: float
    negative_half_s: float
    time_to_max_s: float
    time_to_min_s: float
    amplitude: float


@dataclass(frozen=True)
class OscillatorStats:
    """Summary of one oscillator's output (means over the complete periods)."""

    positive_half_s: float
    negative_half_s: float
    time_to_max_s: float
    time_to_min_s: float
    amplitude_first: float
    amplitude_final: float
    periods: list[PeriodStats] = field(default_factory=list)

    def to_dict(self) -> dict[str, object]:
        """As a JSON-ready dict."""
        return asdict(self)


def _crossings(t: Vec, o: Vec, upward: bool) -> Vec:
    a, b = o[:-1], o[1:]
    idx = np.where((a <= 0) & (b > 0))[0] if upward else np.where((a > 0) & (b <= 0))[0]
    frac = a[idx] / (a[idx] - b[idx])
    return np.asarray(t[idx] + frac * (t[idx + 1] - t[idx]))


def _vertex(t: Vec, o: Vec, i: int) -> tuple[float, float]:
    """Time and value of the extremum at sample i, refined by the parabola through i-1, i, i+1."""
    if 0 < i < len(o) - 1:
        a, b, c = o[i - 1], o[i], o[i + 1]
        den = a - 2 * b + c
        if den != 0:
            shift = 0.5 * (a - c) / den
            if abs(shift) <= 1:
                h = t[i + 1] - t[i]
                return float(t[i] + shift * h), float(b - 0.25 * (a - c) * shift)
    return float(t[i]), float(o[i])


def oscillator_stats(t: Vec, o: Vec) -> OscillatorStats:
    """Periods, halves, times to the extrema and amplitudes of one output trace.

    Args:
        t: Sample times [s], increasing.
        o: Output samples.
    """
    t = np.asarray(t, dtype=float)
    o = np.asarray(o, dtype=float)
    span = float(t[-1] - t[0]) if len(t) > 1 else 0.0
    if len(t) < 3 or not np.all(np.isfinite(o)):
        return OscillatorStats(span, span, span, span, 0.0, 0.0, [])
    ups = _crossings(t, o, True)
    downs = _crossings(t, o, False)
    periods = []
    for start, end in itertools.pairwise(ups):
        mid = downs[(downs > start) & (downs < end)]
        if len(mid) != 1:
            continue
        d = float(mid[0])
        pos = (t > start) & (t <= d)
        neg = (t > d) & (t <= end)
        if not pos.any() or not neg.any():
            continue
        i_max = int(np.argmax(np.where(pos, o, -np.inf)))
        i_min = int(np.argmin(np.where(neg, o, np.inf)))
        t_max, v_max = _vertex(t, o, i_max)
        t_min, _ = _vertex(t, o, i_min)
        periods.append(
            PeriodStats(
                float(start),
                d - float(start),
                float(end) - d,
                t_max - float(start),
                t_min - d,
                v_max,
            )
        )
    if not periods:
        return OscillatorStats(span, span, span, span, 0.0, 0.0, [])

    def mean(name: str) -> float:
        return float(np.mean([getattr(p, name) for p in periods]))

    return OscillatorStats(
        mean("positive_half_s"),
        mean("negative_half_s"),
        mean("time_to_max_s"),
        mean("time_to_min_s"),
        periods[0].amplitude,
        periods[-1].amplitude,
        periods,
    )


def constraints(s1: OscillatorStats, s2: OscillatorStats, t_ss: float, t_ds: float) -> Vec:
    """The twelve normalised equality constraints c1..c12 (all zero when the CPG is as designed)."""
    c = np.array(
        [
            (s1.positive_half_s - t_ss) / t_ss,
            (s2.positive_half_s - t_ss) / t_ss,
            (s1.negative_half_s - t_ds) / t_ds,
            (s2.negative_half_s - t_ds) / t_ds,
            (s1.time_to_max_s - t_ss / 2) / t_ss,
            (s2.time_to_max_s - t_ss / 2) / t_ss,
            (s1.time_to_min_s - t_ds / 2) / t_ds,
            (s2.time_to_min_s - t_ds / 2) / t_ds,
            s1.amplitude_first - s1.amplitude_final,
            s2.amplitude_first - s2.amplitude_final,
            s1.amplitude_final - 1.0,
            s2.amplitude_final - 1.0,
        ]
    )
    return np.where(np.isfinite(c), c, 1e6)


@dataclass(frozen=True)
class CpgAnalysis:
    """Analysis of a two-oscillator trace."""

    o1: OscillatorStats
    o2: OscillatorStats
    constraints: Vec

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: per oscillator the six quantities (and periods), and c1..c12."""
        out: dict[str, object] = {}
        for name, s in (("o1", self.o1), ("o2", self.o2)):
            d = s.to_dict()
            out[name] = d
        out["constraints"] = {f"c{i + 1}": float(v) for i, v in enumerate(self.constraints)}
        out["max_violation"] = float(np.max(np.abs(self.constraints)))
        return out


def analyze(trace: Vec, t_ss: float, t_ds: float) -> CpgAnalysis:
    """Analyse an (n, 3) trace of (t, o1, o2) against the support times.

    Args:
        trace: Rows (t [s], o1, o2).
        t_ss: Single-support time [s].
        t_ds: Double-support time [s].
    """
    s1 = oscillator_stats(trace[:, 0], trace[:, 1])
    s2 = oscillator_stats(trace[:, 0], trace[:, 2])
    return CpgAnalysis(s1, s2, constraints(s1, s2, t_ss, t_ds))


__all__ = ["CpgAnalysis", "OscillatorStats", "PeriodStats", "analyze", "constraints"]
