"""The disturbance spec: the ground a walk crosses and the pushes on its torso.

Example::

    disturbances:
      terrain: {kind: rough, amplitude: 0.004, correlation_length: 0.05, seed: 0}
      # or {kind: slope, angle_deg: 3, axis: sagittal} or {kind: step, height: 0.01, distance: 0.2}
      pushes:
        - {step: 3, phase: 0.5, support: single, direction: inward, point: body_com,
           impulse: 0.5, duration: 0.1}        # N s, s  (or direction: [0, 1, 0], frame: world)

The MWPG still plans for flat ground: the terrain is the disturbance. Every non-flat terrain is a
grid of heights over a rectangle of the ground (:class:`GridSpec`), the same grid in both engines
(:mod:`hsrwalk.sim.engines.terrain`). A push is a constant force ``impulse / duration`` along ``direction``
(a vector, or a name relative to the support foot: :data:`DIRECTIONS`) at the whole body's COM
(``point: body_com``) or at the torso link's (``torso_com``), anchored to the gait (a step's single or double support, at a fraction of it)
or to the walk's clock; it acts for whole control samples (:mod:`hsrwalk.sim.disturb.pushes`).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from hsrwalk.spec.base import SpecModel, field
from hsrwalk.spec.gait import GaitSpec
from hsrwalk.spec.robot import RobotSpec
from hsrwalk.spec.sim import SimSpec

#: The most heights a terrain grid may hold (PyBullet and MuJoCo both copy it per world).
MAX_GRID_POINTS = 1 << 20
#: The push directions named relative to the support foot: lateral ones (``inward`` toward the
#: swing foot, i.e. the midline; ``outward`` away from it, over the support foot's outer edge) and
#: sagittal ones (``forward`` +x, ``backward`` -x). Each resolves to a unit vector in ``frame``
#: (the world's x is the walking direction of a straight walk) where the push is placed.
DIRECTIONS = ("inward", "outward", "forward", "backward")
Direction = tuple[float, float, float] | Literal["inward", "outward", "forward", "backward"]
#: The largest terrain height (rough amplitude, step height) [m]: a third of the COM height.
MAX_TERRAIN_HEIGHT = 0.08
#: The largest push impulse [N*s]: over three times m sqrt(g Zc) of a 100 kg humanoid with its
#: COM at 1 m (313 N*s), so that a push grid Froude-scaled to any biped fits.
MAX_IMPULSE = 1000.0


class GridSpec(SpecModel):
    """The rectangle of ground a non-flat terrain covers, and its grid's spacing.

    The grid spans x in [x_min, x_min + length] and y in [-width / 2, width / 2]; there is no
    ground beyond it, so it must hold the whole walk (the default 2 m ahead holds seven 16 cm
    steps with room to spare).
    """

    resolution: float = field("Spacing of the grid's heights in x and y", "m", default=0.005,
                              gt=0, le=0.1)  # fmt: skip
    length: float = field("Extent of the grid along x (walking direction)", "m", default=2.0,
                          gt=0, le=20)  # fmt: skip
    width: float = field("Extent of the grid along y", "m", default=1.0, gt=0, le=20)
    x_min: float = field("Where the grid starts along x", "m", default=-0.5, le=0)

    @property
    def shape(self) -> tuple[int, int]:
        """Heights along x and along y (nodes, edges included)."""
        return (round(self.length / self.resolution) + 1, round(self.width / self.resolution) + 1)


class FlatTerrain(SpecModel):
    """Flat ground: today's plane."""

    kind: Literal["flat"] = field("Flat ground", default="flat")


class RoughTerrain(GridSpec):
    """Seeded rough ground: white noise smoothed by a Gaussian of ``correlation_length``, scaled so
    that a largest height magnitude is ``amplitude``: with ``amplitude_of: footholds`` (default)
    the largest |h| under the soles the MWPG plans (:mod:`hsrwalk.sim.walk.footholds`; elsewhere
    on the grid heights may exceed it), with ``amplitude_of: grid`` the whole grid's (heights
    within +- amplitude)."""

    kind: Literal["rough"] = field("Rough ground")
    amplitude: float = field("Largest height magnitude", "m", ge=0, le=MAX_TERRAIN_HEIGHT)
    correlation_length: float = field(
        "Standard deviation of the Gaussian that smooths the noise", "m", gt=0, le=1.0
    )
    seed: int = field("Seed of the noise", "1", default=0, ge=0)
    amplitude_of: Literal["footholds", "grid"] = field(
        "What ``amplitude`` bounds: the largest |h| under the planned soles ('footholds') or "
        "over the whole grid ('grid')",
        default="footholds",
    )


class SlopeTerrain(GridSpec):
    """A plane through the origin inclined by ``angle_deg``: rising along x (``sagittal``, uphill
    ahead for a positive angle) or along y (``lateral``, uphill to the left)."""

    kind: Literal["slope"] = field("An inclined plane")
    angle_deg: float = field("Inclination", "deg", ge=-30, le=30)
    axis: Literal["sagittal", "lateral"] = field(
        "'sagittal' (rising along the walking direction x) or 'lateral' (rising along y)",
        default="sagittal",
    )


class StepTerrain(GridSpec):
    """A single height step across the walking direction: ground at 0 before ``distance``, at
    ``height`` from it on (negative: a step down)."""

    kind: Literal["step"] = field("A single height step")
    height: float = field("Height of the step", "m", ge=-MAX_TERRAIN_HEIGHT,
                          le=MAX_TERRAIN_HEIGHT)  # fmt: skip
    distance: float = field("Where the step is along x", "m", gt=0)


Terrain = Annotated[
    FlatTerrain | RoughTerrain | SlopeTerrain | StepTerrain, Field(discriminator="kind")
]


class PushSpec(SpecModel):
    """A force pulse ``impulse / duration`` along ``direction`` at the body's or the torso's COM.

    Anchored to the gait (``step``, ``support``, ``phase``: the first control sample of that
    step's single or double support at least ``phase`` of the way through it; step 0 is the first
    single support) or, with ``time``, to the walk's clock. It acts over whole control samples:
    ``duration`` rounded to the nearest (at least one), with the force set so that the impulse is
    exactly ``impulse``. A named direction (:data:`DIRECTIONS`) is resolved against the support
    foot of the push's first sample; a lateral name needs a single support.
    """

    step: int | None = field("Index of the step (single support) the push is anchored to", "1",
                             default=None, ge=0)  # fmt: skip
    phase: float = field("Fraction of the support phase elapsed when the push starts", "1",
                         default=0.5, ge=0, lt=1)  # fmt: skip
    support: Literal["single", "double"] = field(
        "The step's single support, or the double support after it", default="single"
    )
    time: float | None = field("Start time since the walk began (instead of a step)", "s",
                               default=None, ge=0)  # fmt: skip
    direction: Direction = field(
        "Direction of the force (normalised): a vector, or inward/outward (lateral, toward or"
        " away from the swing foot) or forward/backward (+x/-x)",
        "1",
    )
    frame: Literal["world", "torso"] = field(
        "Frame of ``direction``: the world's, or the torso's (turning with it)", default="world"
    )
    point: Literal["body_com", "torso_com"] = field(
        "Where the force acts: the whole body's COM, or the torso link's", default="body_com"
    )
    impulse: float = field("Impulse of the push", "N*s", ge=0, le=MAX_IMPULSE)
    duration: float = field("How long the force acts", "s", gt=0, le=2)

    @model_validator(mode="after")
    def _anchored(self) -> PushSpec:
        if (self.step is None) == (self.time is None):
            raise ValueError(
                f"a push needs exactly one of step and time, got step={self.step}, time={self.time}"
            )
        check_direction(self.direction, self.support if self.step is not None else None)
        return self

    @property
    def unit(self) -> tuple[float, float, float]:
        """``direction`` normalised [1] (a vector direction's; see :meth:`unit_at`)."""
        return self.unit_at(SUPPORT_NONE)

    def unit_at(self, support: int) -> tuple[float, float, float]:
        """``direction`` as a unit vector [1] when ``support`` (0 left, 1 right, 2 both) supports.

        Raises:
            ValueError: A lateral name (``inward``, ``outward``) and no single support.
        """
        return direction_unit(self.direction, support)


#: Support codes of a pattern sample: the left foot, the right foot, both (or neither).
SUPPORT_LEFT, SUPPORT_RIGHT, SUPPORT_NONE = 0, 1, 2


def check_direction(direction: Direction, support: str | None, name: str = "direction") -> None:
    """Raise the one-line error of a zero vector, or of a lateral name in a double support."""
    if isinstance(direction, str):
        if direction in ("inward", "outward") and support == "double":
            raise ValueError(
                f"{name}: a lateral direction is relative to the support foot and needs a single "
                f"support (support: single), got {direction} with support: double"
            )
    elif math.hypot(*direction) < 1e-9:
        raise ValueError(f"{name} must not be zero, got {list(direction)}")


def direction_unit(direction: Direction, support: int) -> tuple[float, float, float]:
    """A direction (a vector or a :data:`DIRECTIONS` name) as a unit vector [1] given the support
    foot (0 left, 1 right, 2 both): inward is +y over the right foot, -y over the left.

    Raises:
        ValueError: A lateral name without a single support.
    """
    if not isinstance(direction, str):
        n = math.hypot(*direction)
        x, y, z = direction
        return (x / n, y / n, z / n)
    if direction == "forward":
        return (1.0, 0.0, 0.0)
    if direction == "backward":
        return (-1.0, 0.0, 0.0)
    if support not in (SUPPORT_LEFT, SUPPORT_RIGHT):
        raise ValueError(
            f"direction: {direction} is relative to the support foot, but the push starts in a "
            f"double support, got {direction}"
        )
    inward = 1.0 if support == SUPPORT_RIGHT else -1.0
    return (0.0, inward if direction == "inward" else -inward, 0.0)


class DisturbanceSpec(SpecModel):
    """What disturbs a walk: the terrain and the pushes (default: flat ground, no push)."""

    terrain: Terrain = field("The ground", default_factory=FlatTerrain)
    pushes: tuple[PushSpec, ...] = field("Force pulses on the torso", default=())

    @property
    def flat(self) -> bool:
        """Whether the ground is today's plane: flat, or a terrain whose heights are all 0."""
        t = self.terrain
        if isinstance(t, RoughTerrain):
            return t.amplitude == 0.0
        if isinstance(t, SlopeTerrain):
            return t.angle_deg == 0.0
        if isinstance(t, StepTerrain):
            return t.height == 0.0
        return True

    @property
    def active_pushes(self) -> tuple[PushSpec, ...]:
        """The pushes of non-zero impulse (a zero-impulse push is no push)."""
        return tuple(p for p in self.pushes if p.impulse > 0.0)

    @property
    def none(self) -> bool:
        """Whether nothing disturbs the walk (it walks exactly as without this section)."""
        return self.flat and not self.active_pushes


def check_grid(terrain: GridSpec) -> None:
    """Raise the spec's one-line error if the grid holds more than :data:`MAX_GRID_POINTS`, or a
    step lies beyond it (its grid would be flat)."""
    nx, ny = terrain.shape
    if nx * ny > MAX_GRID_POINTS:
        raise ValueError(
            f"disturbances.terrain.resolution: a {terrain.length} m x {terrain.width} m grid at "
            f"this resolution holds {nx * ny} heights, more than the {MAX_GRID_POINTS} allowed, "
            f"got {terrain.resolution}"
        )
    end = terrain.x_min + terrain.length
    if isinstance(terrain, StepTerrain) and terrain.height != 0 and terrain.distance >= end:
        raise ValueError(
            f"disturbances.terrain.distance: the step must lie on the grid, before x_min + length "
            f"= {end:g} m, got {terrain.distance}"
        )


def check_pushes(pushes: tuple[PushSpec, ...], n_steps: int) -> None:
    """Raise the spec's one-line error for a push anchored past the walk's last step (a double
    support follows every step but the last)."""
    for i, p in enumerate(pushes):
        if p.step is None:
            continue
        last = n_steps - 1 if p.support == "single" else n_steps - 2
        if p.step > last:
            raise ValueError(
                f"disturbances.pushes.{i}.step: past the walk's last {p.support} support "
                f"(gait.n_steps = {n_steps}: at most {last}), got {p.step}"
            )


def check_slope(terrain: SlopeTerrain, com_height: float, half_support: float,
                friction: float) -> None:  # fmt: skip
    """Raise the spec's one-line error for a slope the robot cannot stand on: steeper than its
    friction holds (tan theta >= mu), or tilting its COM past the support's edge.

    Args:
        terrain: The slope.
        com_height: The COM height above the soles [m].
        half_support: Half the support's extent along the slope's rise [m].
        friction: The soles' Coulomb coefficient [1].
    """
    tan = abs(math.tan(math.radians(terrain.angle_deg)))
    limit = math.degrees(math.atan(min(friction, half_support / com_height)))
    if tan >= min(friction, half_support / com_height):
        raise ValueError(
            f"disturbances.terrain.angle_deg: the robot cannot stand on a {terrain.axis} slope "
            f"steeper than {limit:.1f} deg, got {terrain.angle_deg}"
        )


def check_disturbances(d: DisturbanceSpec, robot: object, sim: SimSpec, gait: GaitSpec) -> None:
    """The whole-spec checks of ``d`` against the walk it disturbs (a ``ValueError`` naming the
    field and the value): the grid's size, the pushes' anchors and the slope's steepness.

    The slope is checked against a parametric ``robot`` only: an imported robot's numbers are known
    once its file is read, and the walk checks it then
    (:func:`hsrwalk.experiment.walk.check_reachable`)."""
    t = d.terrain
    if isinstance(t, GridSpec):
        check_grid(t)
    check_pushes(d.pushes, gait.n_steps)
    if isinstance(t, SlopeTerrain) and isinstance(robot, RobotSpec):
        foot = robot.legs.foot
        spacing = robot.foot_spacing
        half = foot.length / 2 if t.axis == "sagittal" else (spacing + foot.width) / 2
        check_slope(t, robot.nominal.com_height, half, sim.contact.lateral_friction)
