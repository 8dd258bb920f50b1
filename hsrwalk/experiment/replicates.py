"""Replicates as perturbations of a walk (see :class:`~hsrwalk.spec.replicate.ReplicateSpec`).

A replicate is applied by :func:`perturbed`, which returns a modified :class:`WalkSpec` (robot and
sim fields): both engines build the perturbed robot from the spec, so that a model replicate is the
same robot in PyBullet and MuJoCo, and caching, the backends and the bit-identity across worker
counts see nothing but another spec.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
import pandas as pd
from scipy import special

from hsrwalk.spec.imported import ImportedRobotSpec
from hsrwalk.spec.replicate import ModelSpread, ReplicateSpec
from hsrwalk.spec.robot import LegLinkMasses, LegSpec, RobotSpec, joint_dynamics
from hsrwalk.spec.sim import SimSpec
from hsrwalk.spec.walk import WalkSpec

#: Joints whose initial angle a seeded replicate perturbs (all twelve).
N_JOINTS = 12
#: The leg links whose masses a model replicate draws (per leg).
LEG_LINKS: tuple[str, ...] = tuple(LegLinkMasses.model_fields)
#: Every link whose mass a model replicate draws, in the order of :attr:`ModelDraw.mass_scale`.
MASS_LINKS: tuple[str, ...] = ("torso", *(f"{s}_{k}" for s in "lr" for k in LEG_LINKS))
#: The drawn lengths, in the order of :attr:`ModelDraw.geometry`: (ModelSpread field, where in
#: the robot spec's ``legs`` it goes).
GEOMETRY: tuple[tuple[str, str], ...] = (
    ("thigh_length", "thigh_length"), ("shank_length", "shank_length"),
    ("hip_spacing", "hip_spacing"), ("ankle_height", "ankle_height"),
    ("foot_length", "foot.length"), ("foot_width", "foot.width"),
)  # fmt: skip
#: A truncated normal draw is N(0, 1) cut at +-this many standard deviations (then halved).
NORMAL_CUT = 2.0


class ModelDraw(NamedTuple):
    """One model replicate's robot and world, as changes of the nominal.

    Attributes:
        mass_scale: Factor of each link's mass, :data:`MASS_LINKS` order [1].
        pad_stiffness: Factor of the pads' Young's modulus [1].
        pad_damping: Factor of the pads' viscosity [1].
        servo_gain: Factor of the position-servo gain Kp [1].
        friction: Factor of the floor friction coefficient [1].
        fsr_noise: FSR noise added to the spec's, per reading [N].
        geometry: Changes of :data:`GEOMETRY` (thigh, shank, hip spacing, ankle height, sole
            length and width) [m].
        joint_offsets: The 12 joints' encoder zero offsets, URDF order [rad].
        joint_damping: Factors of the 12 joints' damping, URDF order [1] (empty: 1).
        joint_friction: Factors of the 12 joints' Coulomb friction, URDF order [1] (empty: 1).
        fsr_gain: The left and right soles' FSR gain errors [1].
    """

    mass_scale: tuple[float, ...]
    pad_stiffness: float
    pad_damping: float
    servo_gain: float
    friction: float
    fsr_noise: float
    geometry: tuple[float, ...] = (0.0,) * 6
    joint_offsets: tuple[float, ...] = ()
    joint_damping: tuple[float, ...] = ()
    joint_friction: tuple[float, ...] = ()
    fsr_gain: tuple[float, float] = (0.0, 0.0)


#: FSR gains drawn per replicate (one per sole).
N_FSR_GAINS = 2


class Replicate(NamedTuple):
    """One replicate's perturbation.

    Attributes:
        number: Replicate number (0 is the unperturbed robot).
        com_dx: Torso COM forward offset [m].
        com_dy: Torso COM lateral offset [m].
        posture: Initial joint-angle offsets [rad], empty for none.
        model: The drawn robot and world of a model replicate, None for the others.
        controller: What a model replicate's controller believes: ``"nominal"`` (the nominal
            robot) or ``"drawn"`` (the draw; see :attr:`ReplicateSpec.controller_model`).
    """

    number: int
    com_dx: float
    com_dy: float
    posture: tuple[float, ...]
    model: ModelDraw | None = None
    controller: str = "nominal"


def unit_draws(spread: ModelSpread, rng: np.random.Generator, n: int) -> np.ndarray:
    """``n`` independent draws in [-1, 1]: uniform, or a normal of sd 1/2 truncated at +-1.

    Both use one uniform number each (by inverse transform), so that the two distributions of one
    seed are the same quantiles.
    """
    u = rng.random(n)
    if spread.distribution == "uniform":
        return 2.0 * u - 1.0
    lo, hi = special.ndtr(-NORMAL_CUT), special.ndtr(NORMAL_CUT)
    return np.asarray(special.ndtri(lo + u * (hi - lo)) / NORMAL_CUT)


def model_replicate(spec: ReplicateSpec, i: int) -> Replicate:
    """Model replicate ``i >= 1`` of ``spec``: every factor drawn, seeded by (seed, i)."""
    m = spec.spread
    first = 7 + len(MASS_LINKS)  # the factors drawn before the geometry existed come first
    zeros = first + len(GEOMETRY)  # then the geometry, then the zero offsets
    dyn = zeros + N_JOINTS  # then (added last) the joints' damping and friction, the FSR gains
    n = dyn + 2 * N_JOINTS + N_FSR_GAINS
    t = unit_draws(m, np.random.default_rng([spec.seed, i]), n)
    dx, dy, k, c, kp, mu, noise = (float(v) for v in t[:7])
    geo = t[first : first + len(GEOMETRY)]
    damping, friction = t[dyn : dyn + N_JOINTS], t[dyn + N_JOINTS : dyn + 2 * N_JOINTS]
    gl, gr = (float(m.fsr_gain * v) for v in t[dyn + 2 * N_JOINTS :])
    draw = ModelDraw(
        mass_scale=tuple(float(1.0 + m.link_mass * v) for v in t[7:first]),
        pad_stiffness=1.0 + m.pad_stiffness * k,
        pad_damping=1.0 + m.pad_damping * c,
        servo_gain=1.0 + m.servo_gain * kp,
        friction=1.0 + m.friction * mu,
        fsr_noise=m.fsr_noise * abs(noise),
        geometry=tuple(float(getattr(m, f) * v) for (f, _), v in zip(GEOMETRY, geo, strict=True)),
        joint_offsets=tuple(float(m.joint_offset * v) for v in t[zeros:dyn]),
        joint_damping=tuple(float(1.0 + m.joint_damping * v) for v in damping),
        joint_friction=tuple(float(1.0 + m.joint_friction * v) for v in friction),
        fsr_gain=(gl, gr),
    )
    return Replicate(i, m.com_offset * dx, m.com_offset * dy, (), draw, spec.controller_model)


def replicate(spec: ReplicateSpec, i: int) -> Replicate:
    """Replicate ``i`` of ``spec`` (the same on every call, machine and worker count)."""
    if i == 0:
        return Replicate(0, 0.0, 0.0, ())
    if spec.kind == "ladder":
        return Replicate(i, 0.0, i * spec.com_offset, ())
    if spec.kind == "model":
        return model_replicate(spec, i)
    rng = np.random.default_rng([spec.seed, i])
    dx, dy = (float(v) for v in rng.normal(0.0, spec.com_offset, 2))
    q = tuple(float(v) for v in rng.normal(0.0, spec.posture_offset, N_JOINTS))
    return Replicate(i, dx, dy, q)


def replicates(spec: ReplicateSpec) -> list[Replicate]:
    """All ``spec.n`` replicates, in order."""
    return [replicate(spec, i) for i in range(spec.n)]


def perturbed(walk: WalkSpec, r: Replicate) -> WalkSpec:
    """``walk`` with replicate ``r`` applied: its torso COM and posture offsets, and a model
    replicate's drawn robot and world (:func:`drawn_robot`, :func:`drawn_sim`).

    A model replicate's drawn robot is the plant; with ``r.controller`` ``"nominal"`` the
    controller keeps ``walk``'s robot (``controller_robot``), with ``"drawn"`` it believes the draw.
    """
    if r.number == 0:
        return walk
    robot = walk.robot
    believed = walk.robot if r.model is not None and r.controller == "nominal" else None
    if r.model is not None:
        if isinstance(robot, RobotSpec):
            robot = drawn_robot(robot, r.model)
        else:
            robot = drawn_imported(robot, r.model)
    robot = shifted(robot, r.com_dx, r.com_dy)
    sim = walk.sim if r.model is None else drawn_sim(walk, r.model)
    return walk.model_copy(
        update={
            "robot": robot, "controller_robot": believed, "sim": sim,
            "posture_offsets": r.posture, "replicate": r.number,
        }
    )  # fmt: skip


def shifted(
    robot: RobotSpec | ImportedRobotSpec, dx: float, dy: float
) -> RobotSpec | ImportedRobotSpec:
    """``robot`` with its torso COM moved by ``dx``, ``dy`` [m] (an imported robot's base COM:
    :attr:`~hsrwalk.spec.imported.ImportedRobotSpec.base_com_offset`)."""
    if isinstance(robot, RobotSpec):
        torso = robot.torso
        torso = torso.model_copy(update={"com_x": torso.com_x + dx, "com_y": torso.com_y + dy})
        return robot.model_copy(update={"torso": torso})
    x, y = robot.base_com_offset
    return robot.model_copy(update={"base_com_offset": (x + dx, y + dy)})


def link_masses(robot: RobotSpec) -> tuple[float, ...]:
    """Every link's mass [kg], :data:`MASS_LINKS` order."""
    legs = robot.legs
    sides = [getattr(legs.side_masses(s), k) for s in "lr" for k in LEG_LINKS]
    return (robot.torso_mass, *sides)


def drawn_robot(robot: RobotSpec, d: ModelDraw) -> RobotSpec:
    """``robot`` with each link's mass scaled by the draw (the total mass is the scaled links'
    sum, so the torso mass derived from it is the scaled torso), its leg and sole lengths changed
    by the draw (the height by the legs' change, so the torso keeps its own) and its joints'
    encoder zeros offset."""
    scaled = dict(zip(MASS_LINKS, np.multiply(link_masses(robot), d.mass_scale), strict=True))
    left, right = (LegLinkMasses(**{k: float(scaled[f"{s}_{k}"]) for k in LEG_LINKS}) for s in "lr")
    legs = robot.legs.model_copy(update={"masses": left, "right_masses": right})
    mass = float(scaled["torso"]) + left.total() + right.total()
    legs, height = _drawn_lengths(legs, d.geometry), robot.height
    height += (legs.thigh_length + legs.shank_length + legs.ankle_height) - robot.leg_length
    update: dict[str, object] = {"legs": legs, "mass": mass, "height": height}
    if any(d.joint_offsets):
        update["joint_zero_offsets"] = d.joint_offsets
    damping, friction = joint_dynamics(robot)
    return robot.model_copy(update=update | _joint_factors(d, any(damping), any(friction)))


def _joint_factors(d: ModelDraw, damped: bool, rubbed: bool) -> dict[str, tuple[float, ...]]:
    """The spec fields of the draw's joint damping and friction factors: none where not drawn or
    where the nominal has none (``damped``, ``rubbed``: a factor of 0 changes nothing, and
    leaving it out keeps the drawn robot's spec, and so its walks' cache keys, what they were
    before these factors were drawn)."""
    out = {}
    if d.joint_damping and damped:
        out["joint_damping_scale"] = d.joint_damping
    if d.joint_friction and rubbed:
        out["joint_friction_scale"] = d.joint_friction
    return out


def drawn_imported(robot: ImportedRobotSpec, d: ModelDraw) -> ImportedRobotSpec:
    """An imported ``robot`` with the draw's factors that apply to it: its 13 bodies' masses
    (:data:`MASS_LINKS` order: the base, then each leg's links from the hip down), its joints'
    encoder zero offsets, damping and friction. The geometry of the draw is not applied (see
    :class:`~hsrwalk.spec.replicate.ModelSpread`)."""
    update: dict[str, object] = {"link_mass_scale": d.mass_scale}
    if any(d.joint_offsets):
        update["joint_zero_offsets"] = d.joint_offsets
    # the file's damping and friction are known after the import only: the factors always go in
    return robot.model_copy(update=update | _joint_factors(d, True, True))


def _drawn_lengths(legs: LegSpec, geometry: tuple[float, ...]) -> LegSpec:
    """``legs`` with each length of :data:`GEOMETRY` changed by the drawn amount [m]."""
    foot = legs.foot
    changes: dict[str, float] = {}
    for (_, where), delta in zip(GEOMETRY, geometry, strict=True):
        if where.startswith("foot."):
            name = where.split(".")[1]
            foot = foot.model_copy(update={name: getattr(foot, name) + delta})
        else:
            changes[where] = getattr(legs, where) + delta
    return legs.model_copy(update={**changes, "foot": foot})


def drawn_sim(walk: WalkSpec, d: ModelDraw) -> SimSpec:
    """The walk's sim with the drawn pad stiffness and damping, servo gain, friction, FSR noise
    and FSR gain errors (added to the spec's)."""
    sim = walk.sim
    contact, pad = sim.contact, sim.contact.pad
    pad = pad.model_copy(
        update={
            "youngs_modulus": pad.youngs_modulus * d.pad_stiffness,
            "viscosity": pad.viscosity * d.pad_damping,
        }
    )
    contact = contact.model_copy(
        update={"pad": pad, "lateral_friction": contact.lateral_friction * d.friction}
    )
    gain = tuple(g + e for g, e in zip(sim.fsr.gain_error, d.fsr_gain, strict=True))
    fsr = sim.fsr.model_copy(update={"noise": sim.fsr.noise + d.fsr_noise, "gain_error": gain})
    return sim.model_copy(
        update={
            "contact": contact,
            "fsr": fsr,
            "position_gain": sim.position_gain * d.servo_gain,
        }
    )


#: Columns of the draws table besides the per-link mass factors (see :func:`draws_table`).
DRAW_COLUMNS = (
    "replicate", "com_dx_m", "com_dy_m", "mass_total_kg", "mass_left_minus_right_kg",
    "pad_stiffness", "pad_damping", "servo_gain", "friction", "fsr_noise_N",
    *(f"{name}_dm" for name, _ in GEOMETRY), "joint_offset_rms_rad", "joint_damping_mean",
    "joint_friction_mean", "fsr_gain_left", "fsr_gain_right", "fsr_gain_mean", "controller",
)  # fmt: skip
#: The draw of replicate 0 and of the kinds that draw no model: the nominal.
NOMINAL_DRAW = ModelDraw((1.0,) * len(MASS_LINKS), 1.0, 1.0, 1.0, 1.0, 0.0)


def draws_table(reps: list[Replicate], robot: RobotSpec | ImportedRobotSpec) -> pd.DataFrame:
    """One row per replicate: what it changes (nominal values for replicate 0).

    Columns: :data:`DRAW_COLUMNS`, then ``mass_<link>`` (the factor of each link's mass). The
    total mass change and the left leg's minus the right leg's [kg] are of ``robot``'s links
    (an imported robot's: its equivalent spec's, :func:`~hsrwalk.robot.inputs.robot_spec`). The
    joints' damping and friction are the means of their 12 factors, the FSR gains the soles'
    errors and their mean. An imported robot's geometry is not drawn: its ``*_dm`` columns are
    NaN.
    """
    imported = isinstance(robot, ImportedRobotSpec)
    if imported:
        from hsrwalk.robot.inputs import robot_spec

        robot = robot_spec(robot)
    assert isinstance(robot, RobotSpec)
    nominal = np.array(link_masses(robot))
    rows = []
    for r in reps:
        d = r.model or NOMINAL_DRAW
        delta = nominal * (np.array(d.mass_scale) - 1.0)
        half = len(LEG_LINKS)
        geometry = [math.nan] * len(GEOMETRY) if imported else d.geometry
        rows.append(
            {"replicate": r.number, "com_dx_m": r.com_dx, "com_dy_m": r.com_dy,
             "mass_total_kg": float(delta.sum()),
             "mass_left_minus_right_kg": float(delta[1:1 + half].sum() - delta[1 + half:].sum()),
             "pad_stiffness": d.pad_stiffness, "pad_damping": d.pad_damping,
             "servo_gain": d.servo_gain, "friction": d.friction, "fsr_noise_N": d.fsr_noise,
             **{f"{name}_dm": g for (name, _), g in zip(GEOMETRY, geometry, strict=True)},
             "joint_offset_rms_rad": float(np.sqrt(np.mean(np.square(d.joint_offsets))))
             if d.joint_offsets else 0.0,
             "joint_damping_mean": float(np.mean(d.joint_damping)) if d.joint_damping else 1.0,
             "joint_friction_mean": float(np.mean(d.joint_friction)) if d.joint_friction else 1.0,
             "fsr_gain_left": d.fsr_gain[0], "fsr_gain_right": d.fsr_gain[1],
             "fsr_gain_mean": (d.fsr_gain[0] + d.fsr_gain[1]) / 2,
             "controller": r.controller if r.model is not None else "same",
             **{f"mass_{k}": s for k, s in zip(MASS_LINKS, d.mass_scale, strict=True)}}
        )  # fmt: skip
    return pd.DataFrame(rows)
