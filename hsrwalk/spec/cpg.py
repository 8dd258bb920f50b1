"""CPG parameter files: paper Table 1 (weights, initial states) and Table 3 (c, tau, tau', a, gains)."""

from __future__ import annotations

from typing import Literal

from hsrwalk.spec.base import SpecModel, field


class OscillatorState(SpecModel):
    """Initial inner and self-inhibition states of one oscillator (paper Table 1)."""

    u_e: float = field("Extensor inner state u^e", "1")
    u_f: float = field("Flexor inner state u^f", "1")
    v_e: float = field("Extensor self-inhibition v^e", "1")
    v_f: float = field("Flexor self-inhibition v^f", "1")


class CrossWeights(SpecModel):
    """Connecting weights from the other oscillator j to oscillator i (paper Table 1, Notation 1).

    ``ef`` is the weight from the extensor of j to the flexor of i, ``fe`` from the flexor of j to the
    extensor of i, and so on. The same weights are used in both directions (1->2 and 2->1).
    """

    ee: float = field("From the extensor of j to the extensor of i", "1", ge=0)
    ef: float = field("From the extensor of j to the flexor of i", "1", ge=0)
    fe: float = field("From the flexor of j to the extensor of i", "1", ge=0)
    ff: float = field("From the flexor of j to the flexor of i", "1", ge=0)


class FeedbackSpec(SpecModel):
    """How the GRF error enters the oscillators (paper eq. 7).

    The OCR'd paper prints feed = k |F_l + F_r - m g| (``absolute``, the default): the oscillators
    are pushed the same way by an overload and an unload. ``signed``, feed = k (F_l + F_r - m g),
    is the reading of a reader who takes the bars for an OCR artefact: it opposes an overload and
    an unload alike, as a damping term would.
    """

    law: Literal["absolute", "signed"] = field(
        "'absolute': feed = k |F_l + F_r - m g| (eq. 7 as printed, default); 'signed': feed = "
        "k (F_l + F_r - m g)",
        default="absolute",
    )


class CpgParams(SpecModel):
    """The CPG of two Matsuoka oscillators: NO1 drives the vertical COM, NO2 the swing foot.

    The optimised six (c, tau, tau_prime, a, k_com, k_foot) are the decision vector of paper eq. (8);
    the others are Table 1's settings.
    """

    c: float = field("External input c (sets the output amplitude)", "1", gt=0)
    tau: float = field("Time constant tau of the inner states", "s", gt=0)
    tau_prime: float = field("Time constant tau' of the self-inhibition states", "s", gt=0)
    a: float = field(
        "Asymmetry a: tau and tau' are multiplied by a while the output is negative", "1", gt=0
    )
    k_com: float = field("Feedback gain k_com of NO1 (eq. 7)", "1/N")
    k_foot: float = field("Feedback gain k_foot of NO2 (eq. 7)", "1/N")
    feedback: FeedbackSpec = field(
        "The feedback's law (eq. 7): absolute or signed GRF error", default_factory=FeedbackSpec
    )
    beta: float = field("Self-inhibition weight beta (Table 1)", "1", default=2.5, gt=0)
    w_fe: float = field(
        "Mutual inhibition of extensor and flexor inside an oscillator (Table 1)",
        "1",
        default=2.0,
        ge=0,
    )
    cross: CrossWeights = field(
        "Connecting weights between the oscillators (Table 1)",
        default_factory=lambda: CrossWeights(ee=0.0, ef=0.5, fe=0.5, ff=0.0),
    )
    init1: OscillatorState = field(
        "Initial state of NO1 (Table 1)",
        default_factory=lambda: OscillatorState(u_e=0.768, u_f=-0.028, v_e=0.442, v_f=0.258),
    )
    init2: OscillatorState = field(
        "Initial state of NO2 (Table 1)",
        default_factory=lambda: OscillatorState(u_e=0.767, u_f=-0.026, v_e=0.442, v_f=0.258),
    )
    a_com: float = field(
        "Amplitude scaling A_com of z_com (Table 2: 1.0 cm)", "m", default=0.01, gt=0
    )
    a_foot: float = field(
        "Amplitude scaling A_foot of z_foot (Table 2: 1.0 cm)", "m", default=0.01, gt=0
    )
    com_reading: Literal["dip", "centred"] = field(
        "Reading of eq. (5): 'dip' z_com = Zc + A_com (o1 - 1), the COM at Zc at its highest (the OCR's "
        "reading, default); 'centred' z_com = Zc + A_com o1",
        default="dip",
    )
