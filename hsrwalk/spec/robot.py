"""The robot spec: geometry, masses and joint limits of a HanSaRam-IX-like humanoid.

HSR-IX's link lengths are not public (method notes, section 1); the shipped values in
``data/robots/hsrix.yaml`` are documented choices. The torso height and torso mass are derived
(total height minus the leg stack, total mass minus the legs), so that the two numbers the paper
gives, 52.8 cm and 5.5 kg, are what the user sets.
"""

from __future__ import annotations

from typing import Literal

from pydantic import model_validator

from hsrwalk.spec.base import SpecModel, check_order, drawn_values, field

JointName = Literal["hip_yaw", "hip_roll", "hip_pitch", "knee", "ankle_pitch", "ankle_roll"]
#: Per leg, from the pelvis down (the URDF's joint order).
JOINT_ORDER: tuple[JointName, ...] = (
    "hip_yaw",
    "hip_roll",
    "hip_pitch",
    "knee",
    "ankle_pitch",
    "ankle_roll",
)


#: The nominal joint damping and friction of a joint type (the spec's default: none; see
#: :class:`JointLimit`).
NO_JOINT_DYNAMICS = 0.0


class JointLimit(SpecModel):
    """Limits of one joint type (applied to the left and the right leg alike), and its passive
    dynamics: a viscous damping (torque ``-damping * qdot``) and a Coulomb friction (a torque of
    at most ``friction`` against the motion).

    [Reconstructed: the paper gives neither.] Both default to 0, the model every walk has been
    simulated with (the generated URDF's ``<dynamics damping="0" friction="0"/>``): a default
    above 0 would change every walk. For scale, the MuJoCo Menagerie's Robotis OP3 (Dynamixel
    XM430 servos, a small humanoid's legs) has ``damping="1.084"`` N m s/rad (motor back-EMF and
    gear train at the servo's shaft), ``frictionloss="0.03"`` N m and ``armature="0.045"``
    kg m^2: a reconstruction that sets them may start there. A model replicate's ``joint_damping``
    and ``joint_friction`` factors multiply these nominal values: with the default 0 they draw a
    factor of nothing (recorded in the draws table, no effect on the walk).
    """

    lower: float = field("Lower position limit", "rad")
    upper: float = field("Upper position limit", "rad")
    velocity: float = field("Velocity limit", "rad/s", gt=0)
    torque: float = field("Torque limit of the motor and harmonic drive", "N*m", gt=0)
    damping: float = field(
        "Viscous joint damping (torque -damping * joint speed); 0: none",
        "N*m*s/rad",
        default=NO_JOINT_DYNAMICS,
        ge=0,
        le=100,
        exclude_if=lambda v: v == 0.0,  # dumps (and cache keys) as they were without it
    )
    friction: float = field(
        "Coulomb joint friction (a torque of at most this against the joint's motion); 0: none",
        "N*m",
        default=NO_JOINT_DYNAMICS,
        ge=0,
        le=100,
        exclude_if=lambda v: v == 0.0,
    )

    @model_validator(mode="after")
    def _ordered(self) -> JointLimit:
        check_order(self.lower, self.upper, ("lower", "upper"))
        return self


class JointLimits(SpecModel):
    """Limits for each of the six joint types of a leg."""

    hip_yaw: JointLimit = field("Hip yaw (z axis)")
    hip_roll: JointLimit = field("Hip roll (x axis)")
    hip_pitch: JointLimit = field("Hip pitch (y axis)")
    knee: JointLimit = field("Knee pitch (y axis); positive bends the knee")
    ankle_pitch: JointLimit = field("Ankle pitch (y axis)")
    ankle_roll: JointLimit = field("Ankle roll (x axis)")

    def of(self, name: JointName) -> JointLimit:
        """The limit of joint type ``name``."""
        limit: JointLimit = getattr(self, name)
        return limit


class LegLinkMasses(SpecModel):
    """Masses of one leg's links (the same for both legs)."""

    hip_yaw: float = field("Hip yaw link (yaw motor bracket)", "kg", gt=0)
    hip_roll: float = field("Hip roll link (roll/pitch motor block)", "kg", gt=0)
    thigh: float = field("Thigh, including the knee motor", "kg", gt=0)
    shank: float = field("Shank, including the ankle pitch motor", "kg", gt=0)
    ankle: float = field("Ankle pitch link (ankle roll motor)", "kg", gt=0)
    foot: float = field("Foot with its sole and FSRs", "kg", gt=0)

    def total(self) -> float:
        """Mass of one leg [kg]."""
        return self.hip_yaw + self.hip_roll + self.thigh + self.shank + self.ankle + self.foot


class FootSpec(SpecModel):
    """Box-shaped sole (mesh soles make contact forces oscillate)."""

    length: float = field("Sole length along x", "m", gt=0)
    width: float = field("Sole width along y", "m", gt=0)
    thickness: float = field("Sole plate thickness", "m", gt=0)
    ankle_x_offset: float = field(
        "x of the sole centre relative to the ankle axis (positive: sole centre ahead)",
        "m",
        default=0.0,
    )


class LegSpec(SpecModel):
    """Leg geometry. Hip yaw/roll/pitch axes meet in one point, ankle pitch/roll in another."""

    thigh_length: float = field("Hip pitch axis to knee axis", "m", gt=0)
    shank_length: float = field("Knee axis to ankle axis", "m", gt=0)
    ankle_height: float = field("Ankle axis to the bottom of the sole", "m", gt=0)
    hip_spacing: float = field("Lateral distance between the left and right hip joints", "m", gt=0)
    masses: LegLinkMasses
    right_masses: LegLinkMasses | None = field(
        "The right leg's link masses where they differ from the left's (a model replicate's drawn "
        "robot); none: both legs have ``masses``",
        default=None,
    )
    foot: FootSpec

    def side_masses(self, side: str) -> LegLinkMasses:
        """The link masses of the ``side`` ('l' or 'r') leg."""
        return self.right_masses if side == "r" and self.right_masses is not None else self.masses

    def mass(self) -> float:
        """Mass of both legs [kg]."""
        return self.side_masses("l").total() + self.side_masses("r").total()


class TorsoSpec(SpecModel):
    """The torso, with the upper body (16 RC servos, not simulated) lumped into it."""

    width: float = field("Torso width (y) for collision and inertia", "m", gt=0)
    depth: float = field("Torso depth (x) for collision and inertia", "m", gt=0)
    com_height: float = field("Torso COM above the hip joint axis", "m", gt=0)
    com_x: float = field("Torso COM ahead of the hip joints", "m", default=0.0)
    com_y: float = field(
        "Torso COM lateral offset (positive: left); non-zero makes left and right GRFs differ, "
        "as on the real robot",
        "m",
        default=0.0,
    )


class NominalPosture(SpecModel):
    """The standing / walking posture from which every walk starts."""

    com_height: float = field("Nominal walking COM height Zc above the ground", "m", gt=0)
    foot_spacing: float | None = field(
        "Lateral distance between the sole centres; default the hip spacing",
        "m",
        default=None,
        gt=0,
    )


def check_scales(scales: tuple[float, ...], name: str, n: int = 12) -> None:
    """A per-joint (or per-link) factor tuple holds 0 or ``n`` factors, each in (0, 2]."""
    if len(scales) not in (0, n):
        raise ValueError(f"{name} must hold 0 or {n} factors, got {len(scales)}")
    bad = [x for x in scales if not 0.0 < x <= 2.0]
    if bad:
        raise ValueError(f"{name} must lie in (0, 2], got {bad[0]}")


def joint_dynamics(spec: RobotSpec) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Each joint's (damping [N*m*s/rad], friction [N*m]) of the simulated robot, URDF joint order:
    its type's nominal (``spec.joints``) times the joint's factor."""
    nominal = [spec.joints.of(j) for _ in "lr" for j in JOINT_ORDER]
    ds = spec.joint_damping_scale or (1.0,) * 12
    fs = spec.joint_friction_scale or (1.0,) * 12
    damping = tuple(lim.damping * s for lim, s in zip(nominal, ds, strict=True))
    friction = tuple(lim.friction * s for lim, s in zip(nominal, fs, strict=True))
    return damping, friction


class RobotSpec(SpecModel):
    """A small humanoid with 12 revolute leg joints and a lumped upper body."""

    kind: Literal["parametric"] = field(
        "Spec kind: a robot generated from these parameters (left out of dumps: the default)",
        default="parametric",
        exclude=True,
    )
    name: str = field("Robot name, used for the URDF's robot element", default="hsrix")
    height: float = field("Total height standing with straight legs (sole to torso top)", "m", gt=0)
    mass: float = field("Total mass", "kg", gt=0)
    legs: LegSpec
    torso: TorsoSpec
    joints: JointLimits
    nominal: NominalPosture
    knee_margin: float = field(
        "Knee-stretch margin: a hip-ankle distance within this of thigh+shank is a singularity",
        "m",
        default=0.002,
        ge=0,
    )
    joint_zero_offsets: tuple[float, ...] = drawn_values(
        "Encoder zero offsets of the simulated robot, in URDF joint order (left hip yaw to ankle"
        " roll, then the right): each joint's zero turned about its axis by this, the servo"
        " holding the commanded angle beside it (a model replicate's draw); empty: none",
        "rad",
    )
    joint_damping_scale: tuple[float, ...] = drawn_values(
        "Factors of each joint's damping (joints' damping) in the simulated robot, URDF joint "
        "order (a model replicate's draw); empty: 1",
        "1",
    )
    joint_friction_scale: tuple[float, ...] = drawn_values(
        "Factors of each joint's friction (joints' friction) in the simulated robot, URDF joint "
        "order (a model replicate's draw); empty: 1",
        "1",
    )

    @model_validator(mode="after")
    def _derived_positive(self) -> RobotSpec:
        if len(self.joint_zero_offsets) not in (0, 12):
            raise ValueError(
                f"joint_zero_offsets must hold 0 or 12 offsets, got {len(self.joint_zero_offsets)}"
            )
        check_scales(self.joint_damping_scale, "joint_damping_scale")
        check_scales(self.joint_friction_scale, "joint_friction_scale")
        if any(abs(x) > 0.1 for x in self.joint_zero_offsets):
            raise ValueError(
                f"joint_zero_offsets must lie within +-0.1 rad, got {self.joint_zero_offsets}"
            )
        if self.torso_height <= 0:
            raise ValueError(
                f"height must exceed the leg stack of {self.leg_length:.4f} m, got {self.height}"
            )
        if self.torso_mass <= 0:
            raise ValueError(
                f"mass must exceed both legs' {self.legs.mass():.4f} kg, got {self.mass}"
            )
        return self

    @property
    def leg_length(self) -> float:
        """Hip axis to sole with straight legs [m]."""
        return self.legs.thigh_length + self.legs.shank_length + self.legs.ankle_height

    @property
    def torso_height(self) -> float:
        """Hip axis to the top of the torso [m] (derived)."""
        return self.height - self.leg_length

    @property
    def torso_mass(self) -> float:
        """Torso and upper-body mass [kg] (derived)."""
        return self.mass - self.legs.mass()

    @property
    def foot_spacing(self) -> float:
        """Lateral distance between the sole centres in the nominal posture [m]."""
        spacing = self.nominal.foot_spacing
        return self.legs.hip_spacing if spacing is None else spacing
