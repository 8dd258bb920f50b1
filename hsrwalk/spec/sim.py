"""The simulation spec: PyBullet physics, joint servo, contact and outcome-detection settings."""

from __future__ import annotations

from pydantic import model_validator

from hsrwalk.spec.base import SpecModel, field


class ContactSpec(SpecModel):
    """Friction and contact stiffness of the soles and the ground (set explicitly on both)."""

    lateral_friction: float = field("Coulomb friction coefficient", "1", default=1.0, gt=0)
    spinning_friction: float = field("Torsional friction", "m", default=0.003, ge=0)
    rolling_friction: float = field("Rolling friction", "m", default=0.0, ge=0)
    restitution: float = field("Restitution coefficient", "1", default=0.0, ge=0, le=1)
    friction_anchor: bool = field(
        "PyBullet frictionAnchor: without it the robot slowly yaws and slips while standing",
        default=True,
    )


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
    """PyBullet world settings. Control runs at the paper's 5 ms sample; physics is finer."""

    time_step: float = field("Physics time step", "s", default=0.001, gt=0, le=0.01)
    control_period: float = field(
        "Controller sample time (the paper's 5 ms)", "s", default=0.005, gt=0, le=0.05
    )
    solver_iterations: int = field("PyBullet constraint solver iterations", "1", default=50, ge=1)
    gravity: float = field("Gravitational acceleration g", "m/s^2", default=9.81, gt=0)
    position_gain: float = field(
        "PyBullet position-control gain (Kp, per physics step)", "1", default=0.3, gt=0
    )
    velocity_gain: float = field("PyBullet velocity-control gain (Kd)", "1", default=1.0, ge=0)
    interpolate_targets: bool = field(
        "Ramp the joint targets linearly over the physics steps of each control sample (false: hold"
        " each sample's target, one motor command per sample; cheaper, and it changes the GRFs)",
        default=True,
    )
    gui: bool = field("Open the PyBullet GUI instead of DIRECT mode", default=False)
    contact: ContactSpec = field("Sole/ground contact", default_factory=ContactSpec)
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
