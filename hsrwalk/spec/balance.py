"""The balance law: open loop (the paper's walk) or a DCM stabilizer on the measured state."""

from __future__ import annotations

from typing import Literal

from hsrwalk.spec.base import SpecModel, field

#: The balance laws, ``open-loop`` first (the paper's: no feedback on the horizontal state).
BALANCE_KINDS: tuple[str, ...] = ("open-loop", "dcm")


class EstimatorSpec(SpecModel):
    """How the stabilizer knows the COM: from what the robot senses, or the simulator's truth.

    ``kinematic``: the COM from the joint encoders and the torso's IMU orientation through the
    controller's model, placed by the feet in contact (leg odometry: a sole is anchored where the
    kinematics put it when it touched down), blended by the soles' FSR forces; its velocity from
    an alpha-beta filter whose prediction is the LIPM driven by the FSRs' ZMP,
    ``c̈ = ω² (c - p)``, exact over the sample (:mod:`hsrwalk.balance.estimator`). ``ground-truth``: the engine's COM and
    COM velocity (for tests and for measuring the estimator's error, never the default).
    """

    kind: Literal["kinematic", "ground-truth"] = field(
        "'kinematic' (encoders, IMU orientation, FSRs) or 'ground-truth' (the simulator's state)",
        default="kinematic",
    )
    position_gain: float = field(
        "Alpha of the alpha-beta filter: the share of the kinematic COM's residual taken into"
        " the position each control sample",
        "1",
        default=0.3,
        gt=0,
        le=1,
    )
    velocity_gain: float = field(
        "Beta of the alpha-beta filter: the share of the residual per control period taken into"
        " the velocity each control sample",
        "1",
        default=0.05,
        ge=0,
        le=1,
    )


class BalanceSpec(SpecModel):
    """The balance law beside the vertical motion (issue 38's ``dcm``, after Englsberger et al.
    2015, Kajita et al. 2010 and Caron et al. 2019; :mod:`hsrwalk.balance.dcm`).

    Gains are in the robot's own units of time, 1/ω with ω = √(g / Zc) (Zc its nominal COM
    height), so one set of numbers is the same law on a robot of any size (the Froude rule of
    ``hsrwalk robot scale``): ``k_i`` is in ω, ``com_admittance`` in ω², ``com_damping`` in ω,
    ``foot_damping`` in ω per Zc of CoP error (weighted by the sole's share of the weight),
    ``foot_leak`` and ``force_leak`` in ω, ``force_difference`` in √(g Zc) per share of the
    weight, the limits in Zc.
    """

    kind: Literal["open-loop", "dcm"] = field(
        "'open-loop' (the paper's walk: the MWPG's COM tracked by IK, no feedback on the"
        " horizontal state) or 'dcm' (DCM feedback to a desired ZMP, realised by the COM and by"
        " foot damping)",
        default="open-loop",
    )
    k_p: float = field(
        "DCM gain: p_d = p_ref + k_p (xi - xi_ref) + k_i omega integral(xi - xi_ref) dt; the DCM"
        " error decays at omega (k_p - 1)",
        "1",
        default=2.0,
        ge=1,
        le=10,
    )
    k_i: float = field("DCM integral gain, in units of omega", "1", default=0.0, ge=0, le=10)
    integral_limit: float = field(
        "Largest |integral of the DCM error| per axis, in units of the COM height Zc", "s",
        default=0.05, ge=0, le=1,
    )  # fmt: skip
    com_admittance: float = field(
        "COM admittance on the measured ZMP (Caron et al. 2019): the COM reference accelerates"
        " at this gain times p_measured - p_d, in units of omega squared",
        "1",
        default=3.0,
        ge=0,
        le=10,
    )
    com_lipm: float = field(
        "Share of the LIPM's COM acceleration omega^2 ((c - c_ref) - (p_d - p_ref)) that moves"
        " the COM reference (1: a robot tracking it puts its ZMP at p_d; 0: none, the default:"
        " with the servos' lag it destabilises the walk at k_p > 1.2 on HSR-IX)",
        "1",
        default=0.0,
        ge=0,
        le=1,
    )
    com_damping: float = field(
        "Damping of the COM reference's shift, in units of omega", "1", default=3.0, ge=0, le=10
    )
    com_limit: float = field(
        "Largest shift of the COM reference per axis, in units of Zc", "1", default=0.15, ge=0,
        le=1,
    )  # fmt: skip
    foot_damping: float = field(
        "Foot damping gain (Kajita 2010): each sole's roll and pitch turn at this gain times its"
        " share of the weight times its CoP error, in units of omega per Zc of CoP error",
        "1",
        default=0.25,
        ge=0,
        le=100,
    )
    foot_leak: float = field(
        "Each sole's damping angle returns to zero at this rate, in units of omega", "1",
        default=0.2, ge=0, le=10,
    )  # fmt: skip
    ankle_limit: float = field(
        "Largest foot damping angle per axis", "rad", default=0.1, ge=0, le=0.5
    )
    force_difference: float = field(
        "Foot force difference gain (Kajita 2010, Caron et al. 2019): the soles' height"
        " difference moves at this gain times sqrt(g Zc) times the error of the left-minus-right"
        " force split as a share of the soles' total (0: off); the default is Caron's 1e-4 s/kg"
        " on HRP-4 in these units",
        "1",
        default=0.014,
        ge=0,
        le=1,
    )
    force_leak: float = field(
        "The soles' height difference returns to zero at this rate, in units of omega (0, the"
        " default as Caron's: a leg-length error is learned and held)",
        "1",
        default=0.0,
        ge=0,
        le=10,
    )
    height_limit: float = field(
        "Largest |height difference| of the soles, in units of Zc", "1", default=0.02, ge=0,
        le=0.2,
    )  # fmt: skip
    reach: Literal["saturate", "fail"] = field(
        "What a COM shift that puts a leg at the knee-stretch singularity does: 'saturate' (the"
        " default: the shift shrinks to the largest of 3/4, 1/2, 1/4 and 0 of itself that the"
        " legs reach, its rate zeroed, as a real stabilizer limits its command to the robot's"
        " workspace) or 'fail' (the walk ends at the singularity, as the plan's own does)",
        default="saturate",
    )
    estimator: EstimatorSpec = field(
        "Where the measured DCM comes from", default_factory=EstimatorSpec
    )

    @property
    def open_loop(self) -> bool:
        """Whether this is the paper's walk (no balance feedback)."""
        return self.kind == "open-loop"
