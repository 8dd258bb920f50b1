"""The simulation spec: the physics engine, joint servo, contact and outcome-detection settings."""

from __future__ import annotations

from typing import Literal

from pydantic import model_validator

from hsrwalk.spec.base import SpecModel, field

#: Contact points PyBullet keeps between a box sole and the plane (one persistent manifold).
SOLE_CONTACT_POINTS = 4


class SolePadSpec(SpecModel):
    """The compliant sole: four rubber pads, one under each corner FSR, as a Kelvin-Voigt solid.

    [Reconstructed: the paper does not describe HSR-IX's soles.] Small humanoids' FSR soles carry
    the load through a pad over each sensor. A pad of area ``a``, thickness ``t``, Young's modulus
    ``E`` and viscosity ``eta`` is a spring ``k = E a / t`` beside a damper ``c = eta a / t``. PyBullet
    keeps one contact point per sole corner, so each contact point gets one pad's ``k`` and ``c``:
    the four in parallel give the whole sole ``4 k`` and ``4 c``.

    Defaults: solid high-damping rubber pads (Shore A about 45, E = 1.6 MPa; natural rubber of that
    hardness is 1.3 to 2 MPa) of 15 mm x 15 mm, 3 mm thick, with eta = 4 kPa s: k = 1.2e5 N/m and
    c = 300 N s/m per pad. The 5.5 kg robot then sinks 0.06 mm on both feet and 0.11 mm on one, with
    a damping ratio of 0.37 on one foot (loss factor 0.74 at that resonance, a high-damping
    elastomer's). Softer pads (E = 0.1 MPa, sponge rubber) tip the robot over at 5.6 cm steps.
    """

    side: float = field("Side of each square pad", "m", default=0.015, gt=0, le=0.05)
    thickness: float = field("Pad thickness", "m", default=0.003, gt=0, le=0.02)
    youngs_modulus: float = field(
        "Pad Young's modulus in compression", "Pa", default=1.6e6, gt=0, le=1e10
    )
    viscosity: float = field(
        "Pad viscosity (Kelvin-Voigt: stress = E strain + viscosity strain rate)",
        "Pa*s",
        default=4.0e3,
        ge=0,
    )

    @property
    def stiffness(self) -> float:
        """One pad's normal stiffness ``E a / t`` [N/m]."""
        return self.youngs_modulus * self.side**2 / self.thickness

    @property
    def damping(self) -> float:
        """One pad's normal damping ``eta a / t`` [N*s/m]."""
        return self.viscosity * self.side**2 / self.thickness


class ContactSpec(SpecModel):
    """Friction and normal compliance of the soles and the ground (set explicitly on both).

    ``model: compliant`` (default) gives every sole contact point one pad of :class:`SolePadSpec`
    (PyBullet ``contactStiffness``/``contactDamping``) on a rigid floor; ``model: rigid`` keeps
    PyBullet's hard contact, whose touchdowns chatter and make f chaotic.
    """

    model: Literal["compliant", "rigid"] = field(
        "'compliant' (rubber sole pads, default) or 'rigid' (PyBullet's hard contact)",
        default="compliant",
    )
    pad: SolePadSpec = field("The sole pads of the compliant model", default_factory=SolePadSpec)

    lateral_friction: float = field("Coulomb friction coefficient", "1", default=1.0, gt=0)
    spinning_friction: float = field("Torsional friction", "m", default=0.003, ge=0)
    rolling_friction: float = field("Rolling friction", "m", default=0.0, ge=0)
    restitution: float = field("Restitution coefficient", "1", default=0.0, ge=0, le=1)
    friction_anchor: bool = field(
        "PyBullet frictionAnchor: without it the robot slowly yaws and slips while standing (MuJoCo:"
        " no effect; its friction rows do not slip)",
        default=True,
    )


class FsrSpec(SpecModel):
    """What the FSRs add to the true corner forces: a lag, noise and the ADC's quantisation.

    [Reconstructed: the paper names the FSRs, not their electronics.] Each of the eight corner
    readings passes, at every control sample, through a first-order low-pass of ``bandwidth``
    (none: ideal), then gets seeded Gaussian noise of ``noise`` (per reading, per sample; seeded
    by the walk's seed and replicate), is clipped at 0 (an FSR reads no pull) and is rounded to
    ``resolution``. The sole's force, CoP and the total ZMP are then computed from those readings,
    so the feedback and f read them as the robot would. All defaults: ideal sensors.

    ``gain_error`` is a calibration error of each sole's FSRs: every corner force of the left
    (right) sole reads ``(1 + gain_error[0])`` (``[1]``) times the true force, before the lag,
    noise and ADC. It is one gain per foot, not per sensor and not one for both: each sole's
    four FSRs are calibrated together against a known load on that foot, so its error is the
    foot's; a per-foot error also moves the sensed ZMP towards the foot that over-reads, as a
    mis-calibrated foot does. A uniform gain on a sole leaves its CoP where it was. The
    controller is not told: its weight tare m g is not scaled. (0, 0): exact; it is a factor of
    the readings, so it keeps the compiled walk loop (not part of :attr:`ideal`).
    """

    bandwidth: float | None = field(
        "First-order low-pass cut-off of each reading; none for no lag", "Hz", default=None, gt=0
    )
    noise: float = field("Standard deviation of each reading's noise", "N", default=0.0, ge=0)
    resolution: float = field(
        "ADC quantisation step of each reading; 0 for none", "N", default=0.0, ge=0
    )
    gain_error: tuple[float, float] = field(
        "Relative gain error of the left and of the right sole's FSRs: each reads (1 + this) times "
        "the true force (a model replicate's draw); (0, 0): exact",
        "1",
        default=(0.0, 0.0),
        exclude_if=lambda v: not any(v),  # dumps (and cache keys) as they were without it
    )

    @model_validator(mode="after")
    def _gain_bounded(self) -> FsrSpec:
        for g in self.gain_error:
            if not -0.5 < g < 0.5:
                raise ValueError(f"gain_error must lie within +-0.5, got {self.gain_error}")
        return self

    @property
    def gains(self) -> tuple[float, float]:
        """The left and right soles' FSR gains, 1 + ``gain_error`` [1]."""
        return 1.0 + self.gain_error[0], 1.0 + self.gain_error[1]

    @property
    def ideal(self) -> bool:
        """Whether the readings are the true corner forces."""
        return self.bandwidth is None and self.noise == 0.0 and self.resolution == 0.0


class FallSpec(SpecModel):
    """When a run counts as fallen or numerically exploded."""

    min_torso_height: float = field(
        "Fall when the torso origin drops below this height", "m", default=0.12, gt=0
    )
    max_tilt: float = field(
        "Fall when the torso tilts more than this from upright", "rad", default=0.6, gt=0
    )
    max_speed: float = field(
        "Numerical blow-up when the torso or any joint speed exceeds this",
        "m/s or rad/s",
        default=1000.0,
        gt=0,
    )


class SimSpec(SpecModel):
    """Physics settings. Control runs at the paper's 5 ms sample; physics is finer.

    ``engine`` chooses PyBullet (the default) or MuJoCo; every other field means the same in both
    (see :mod:`hsrwalk.sim.engines.mujoco_engine` for how the servo gains and the pads are mapped).
    """

    engine: Literal["pybullet", "mujoco"] = field(
        "Physics engine: 'pybullet' (default) or 'mujoco'", default="pybullet"
    )
    time_step: float = field("Physics time step", "s", default=0.001, gt=0, le=0.01)
    control_period: float = field(
        "Controller sample time (the paper's 5 ms)", "s", default=0.005, gt=0, le=0.05
    )
    solver_iterations: int = field(
        "Constraint solver iterations (PyBullet's; in MuJoCo the bound on its Newton iterations)",
        "1",
        default=50,
        ge=1,
    )
    gravity: float = field("Gravitational acceleration g", "m/s^2", default=9.81, gt=0)
    position_gain: float = field(
        "Position-servo gain Kp of Bullet's motor law, per physics step (MuJoCo: the same law)",
        "1",
        default=0.3,
        gt=0,
    )
    velocity_gain: float = field(
        "Velocity-servo gain Kd of Bullet's motor law (MuJoCo: the same law)",
        "1",
        default=1.0,
        ge=0,
    )
    interpolate_targets: bool = field(
        "Ramp the joint targets linearly over the physics steps of each control sample (false: hold"
        " each sample's target, one motor command per sample; cheaper, and it changes the GRFs)",
        default=True,
    )
    gui: bool = field("Open the PyBullet GUI instead of DIRECT mode (PyBullet only)", default=False)
    contact: ContactSpec = field("Sole/ground contact", default_factory=ContactSpec)
    fsr: FsrSpec = field("The FSR readings' lag, noise and quantisation", default_factory=FsrSpec)
    fall: FallSpec = field("Fall and blow-up detection", default_factory=FallSpec)
    settle_time: float = field(
        "Standing time in the nominal posture before the walk starts", "s", default=0.5, ge=0
    )

    @model_validator(mode="after")
    def _period_multiple(self) -> SimSpec:
        ratio = self.control_period / self.time_step
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ValueError(
                f"control_period must be a whole multiple of time_step, got "
                f"control_period={self.control_period}, time_step={self.time_step}"
            )
        return self

    @property
    def substeps(self) -> int:
        """Physics steps per control sample."""
        return round(self.control_period / self.time_step)
