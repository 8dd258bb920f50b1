"""The robustness spec: which largest survived disturbances ``run-experiment`` searches.

Example::

    robustness:
      step_length: 0.04            # m, every robustness walk's
      tests:
        - {name: inward-push, kind: push, direction: inward, point: body_com, step: 3,
           phase: 0.5, low: 0, high: 2.0, resolution: 0.05}     # impulse grid [N s]
        - {name: rough, kind: rough, seeds: 2, low: 0, high: 0.02, resolution: 0.0005}  # m
        - {name: step-up, kind: step, distance: 0.2, low: 0, high: 0.03, resolution: 0.001}  # m

Each test is a grid of disturbance magnitudes (a push's impulse [N s], a rough ground's amplitude
[m] or a step's height [m]) walked, per condition and replicate, whole (``search: grid``) or by
bisection (``search: bisect``, monotone outcomes assumed; :mod:`hsrwalk.experiment.robustness`).

A rough test's ground is drawn per replicate: its ``seeds`` grounds of replicate seed ``r`` have
the seeds :func:`terrain_seed` ``(test, r, k)``, k < ``seeds``, the same for every condition of
that replicate. A step test's edge must not lie under a sole the MWPG plans
(:func:`hsrwalk.sim.walk.footholds.check_step`) unless ``allow_straddle``.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from pydantic import model_validator

from hsrwalk.spec.base import SpecModel, check_order, field
from hsrwalk.spec.disturbance import (
    MAX_IMPULSE,
    MAX_TERRAIN_HEIGHT,
    Direction,
    DisturbanceSpec,
    PushSpec,
    RoughTerrain,
    StepTerrain,
    check_direction,
)

#: The unit of each test kind's magnitude.
UNITS = {"push": "N*s", "rough": "m", "step": "m"}


class RobustnessTest(SpecModel):
    """One disturbance searched over a grid of magnitudes ``low + k * resolution``."""

    name: str = field("Label of the test in the outputs", min_length=1, pattern=r"^[a-z0-9-]+$")
    kind: Literal["push", "rough", "step"] = field(
        "'push' (the magnitude is the impulse [N*s]), 'rough' (the amplitude [m]) or 'step' (the"
        " step's height [m])"
    )
    low: float = field("Smallest magnitude searched (N*s or m)", ge=0)
    high: float = field("Largest magnitude searched (N*s or m)", gt=0)
    resolution: float = field("Grid spacing of the magnitudes (N*s or m)", gt=0)
    direction: Direction = field(
        "Push direction (push): a vector, or inward/outward/forward/backward relative to the"
        " support foot",
        "1",
        default=(0.0, 1.0, 0.0),
    )
    frame: Literal["world", "torso"] = field("Frame of the push direction", default="world")
    point: Literal["body_com", "torso_com"] = field(
        "Where the push acts (push): the whole body's COM or the torso link's",
        default="body_com",
    )
    step: int = field("Step the push is anchored to (push)", "1", default=3, ge=0)
    phase: float = field("Fraction of the support elapsed at the push (push)", "1", default=0.5,
                         ge=0, lt=1)  # fmt: skip
    support: Literal["single", "double"] = field("Support phase of the push", default="single")
    duration: float = field("Push duration (push)", "s", default=0.1, gt=0, le=2)
    correlation_length: float = field("Rough ground's correlation length (rough)", "m",
                                      default=0.05, gt=0, le=1)  # fmt: skip
    seed: int = field(
        "Rough ground's base seed (rough), mixed with each replicate's", "1", default=0, ge=0
    )
    seeds: int = field("Rough ground seeds per replicate (rough)", "1", default=1, ge=1, le=100)
    distance: float = field("Where the height step is (step)", "m", default=0.2, gt=0)
    allow_straddle: bool = field(
        "Accept a step edge (distance) that lies under a planned sole (step)", default=False
    )

    @model_validator(mode="after")
    def _grid(self) -> RobustnessTest:
        check_order(self.low, self.high, ("low", "high"))
        if self.resolution > self.high - self.low:
            raise ValueError(f"resolution must be <= high - low, got {self.resolution}")
        if self.kind == "push":
            check_direction(self.direction, self.support, f"test {self.name}: a push's direction")
        if self.kind == "push" and self.high > MAX_IMPULSE:
            raise ValueError(f"high must be <= {MAX_IMPULSE:g} N*s for a push, got {self.high}")
        if self.kind != "push" and self.high > MAX_TERRAIN_HEIGHT:
            raise ValueError(
                f"high must be <= {MAX_TERRAIN_HEIGHT} m for a terrain, got {self.high}"
            )
        return self

    @property
    def unit(self) -> str:
        """The magnitude's unit."""
        return UNITS[self.kind]

    def disturbance(
        self, base: DisturbanceSpec, value: float, terrain_seed: int | None = None
    ) -> DisturbanceSpec:
        """``base`` disturbed by this test at magnitude ``value``: the push added, or the
        terrain replaced.

        Args:
            base: The walk's own disturbances.
            value: The magnitude (N*s or m).
            terrain_seed: A rough ground's seed (:func:`terrain_seed` of a replicate); None:
                the test's ``seed``.
        """
        if self.kind == "push":
            push = PushSpec(
                step=self.step, phase=self.phase, support=self.support,
                direction=self.direction, frame=self.frame, point=self.point, impulse=value,
                duration=self.duration,
            )  # fmt: skip
            return base.model_copy(update={"pushes": (*base.pushes, push)})
        if self.kind == "rough":
            terrain: RoughTerrain | StepTerrain = RoughTerrain(
                kind="rough", amplitude=value, correlation_length=self.correlation_length,
                seed=self.seed if terrain_seed is None else terrain_seed,
            )  # fmt: skip
        else:
            terrain = StepTerrain(kind="step", height=value, distance=self.distance)
        return base.model_copy(update={"terrain": terrain})


def terrain_seed(test: RobustnessTest, replicate_seed: int, k: int = 0) -> int:
    """The seed of rough ground ``k`` (< ``test.seeds``) of the replicate of seed
    ``replicate_seed``: the same for every condition, different across replicates, tests' base
    seeds and ``k`` (``SeedSequence([test.seed, replicate_seed, k])``'s first 31-bit word).

    Raises:
        ValueError: ``k`` is not below ``test.seeds``.
    """
    if not 0 <= k < test.seeds:
        raise ValueError(f"test {test.name}: seeds: k must be in [0, {test.seeds}), got {k}")
    words = np.random.SeedSequence([test.seed, replicate_seed, k]).generate_state(1, np.uint32)
    return int(words[0]) >> 1


def terrain_seeds(test: RobustnessTest, replicate_seed: int) -> tuple[int, ...]:
    """The ``test.seeds`` rough ground seeds of a replicate (:func:`terrain_seed`)."""
    return tuple(terrain_seed(test, replicate_seed, k) for k in range(test.seeds))


class RobustnessSpec(SpecModel):
    """The robustness protocol: per condition and replicate, each test's grid of magnitudes
    walked (a walk survives when it completes all its steps: no fall, no singularity)."""

    step_length: float | None = field(
        "Step length of every robustness walk; None: the gait's", "m", default=None, gt=0
    )
    search: Literal["grid", "bisect"] = field(
        "'grid' walks every magnitude of every test's grid for every condition and replicate"
        " (nothing assumed); 'bisect' bisects on replicate 0, then grows the window every"
        " replicate walks (assumes that surviving a magnitude means surviving every smaller one)",
        default="grid",
    )
    fraction: float = field(
        "bisect only: a magnitude passes for a condition when at least this fraction of the"
        " replicates survive",
        "1",
        default=0.9,
        gt=0,
        le=1,
    )
    tests: tuple[RobustnessTest, ...] = field("The disturbances searched", min_length=1)

    @model_validator(mode="after")
    def _unique(self) -> RobustnessSpec:
        names = [t.name for t in self.tests]
        if len(set(names)) != len(names):
            raise ValueError(f"test names must be unique, got {names}")
        return self
