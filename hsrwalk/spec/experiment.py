"""The experiment spec: the paper's three conditions, the maximum-step search, the walks, repeats."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import AfterValidator, model_validator

from hsrwalk.spec.balance import BALANCE_KINDS, BalanceSpec
from hsrwalk.spec.base import SpecModel, check_order, field, load_spec
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.disturbance import DisturbanceSpec, check_disturbances
from hsrwalk.spec.gait import GaitSpec
from hsrwalk.spec.imported import ROBOT_PATHS, AnyRobotSpec, ImportedRobotSpec
from hsrwalk.spec.replicate import ReplicateSpec
from hsrwalk.spec.robustness import RobustnessSpec
from hsrwalk.spec.sim import SimSpec
from hsrwalk.spec.walk import MetricsSpec

#: The height-matched controls: ``constant`` at the ``cpg`` walk's mean and at its lowest COM
#: height (:mod:`hsrwalk.experiment.controls`).
HEIGHT_MATCHED: tuple[str, ...] = ("constant-mean", "constant-low")
ExperimentCondition = Literal[
    "constant", "cpg", "cpg-feedback", "cpg-com", "cpg-foot", "constant-mean", "constant-low"
]
#: The vertical motions, in the order tables and figures show them.
VERTICALS: tuple[str, ...] = (
    "constant", "constant-mean", "constant-low", "cpg-foot", "cpg-com", "cpg", "cpg-feedback",
)  # fmt: skip
#: Every condition, in the order tables and figures show them: each vertical motion open loop
#: (its bare name), then under each balance law (``vertical+law``).
ORDER: tuple[str, ...] = VERTICALS + tuple(
    f"{v}+{law}" for law in BALANCE_KINDS[1:] for v in VERTICALS
)


def split_condition(name: str) -> tuple[str, str]:
    """A condition's vertical motion and balance law: ``cpg+dcm`` is (``cpg``, ``dcm``), a bare
    ``cpg`` is (``cpg``, ``open-loop``).

    Raises:
        ValueError: An unknown vertical motion or balance law (naming both lists).
    """
    vertical, _, law = name.partition("+")
    law = law or "open-loop"
    if vertical not in VERTICALS or law not in BALANCE_KINDS:
        raise ValueError(
            f"unknown condition {name!r} (vertical motions: {', '.join(VERTICALS)}; balance laws:"
            f" {', '.join(BALANCE_KINDS)}, as e.g. 'cpg+dcm')"
        )
    return vertical, law


def condition_name(vertical: str, law: str) -> str:
    """The condition of a vertical motion under a balance law (the bare name open loop)."""
    return vertical if law == "open-loop" else f"{vertical}+{law}"


def _known(name: str) -> str:
    """A condition checked (:func:`split_condition`), its '+open-loop' dropped."""
    return condition_name(*split_condition(name))


#: A condition of an experiment: a vertical motion, open loop or ``+law``.
Condition = Annotated[str, AfterValidator(_known)]


class FindingsSpec(SpecModel):
    """How a paired ratio's interval becomes a verdict (:func:`hsrwalk.stats.verdict`).

    A change smaller than the margin is no effect anyone would call one: an interval wholly inside
    [1/(1 + margin), 1 + margin] is "no material effect", one that excludes 1 but reaches into
    that band a "small effect"; only an interval beyond the band reproduces or contradicts a
    claim. An interval narrower than ``min_spread`` of its ratio is "no spread" (the replicates
    could not vary the outcome) and gives no verdict.
    """

    margin: float = field(
        "Margin of 'no material effect': ratios within [1/(1+m), 1+m]", "1", default=0.02, ge=0,
        le=1,
    )  # fmt: skip
    min_spread: float = field(
        "Relative half-width below which an interval has no spread (no verdict)", "1",
        default=1e-4, ge=0, le=0.1,
    )  # fmt: skip


class MaxStepSpec(SpecModel):
    """The paper's maximum step length: raise S until the knee-stretch singularity or a fall."""

    low: float = field("Smallest step length searched", "m", default=0.01, gt=0)
    high: float = field("Largest step length searched", "m", default=0.16, gt=0)
    resolution: float = field("Grid of step lengths searched", "m", default=0.001, gt=0)
    method: Literal["bisect", "stepped"] = field(
        "'bisect' (binary search on the grid; assumes that a step that works makes every shorter one "
        "work) or 'stepped' (raise S one grid step at a time until the first failure, as the paper did)",
        default="bisect",
    )
    fraction: float = field(
        "The maximum step is the largest grid step that at least this fraction of the replicates "
        "complete",
        "1",
        default=0.9,
        gt=0,
        le=1,
    )
    walk_at: Literal["replicates", "nominal"] = field(
        "The step the protocols walk: 'replicates' (the largest that the fraction of them"
        " complete) or 'nominal' (replicate 0's maximum: the experiment designed on the nominal"
        " robot and walked by every drawn one, a fall there scored)",
        default="replicates",
    )
    window: int | None = field(
        "How many grid steps the replicates' window may grow below replicate 0's maximum (none:"
        " down to low); bounds the cost where replicates fail at random step lengths (outcomes"
        " not monotone), and max_step.json says when it stopped there (window_truncated)",
        "1",
        default=None,
        ge=1,
    )

    @model_validator(mode="after")
    def _ordered(self) -> MaxStepSpec:
        check_order(self.low, self.high, ("low", "high"))
        if self.resolution > self.high - self.low:
            raise ValueError(f"resolution must be <= high - low, got {self.resolution}")
        return self


class Perturbation(SpecModel):
    """One repeat of the experiment: a seed and a perturbation of the robot."""

    name: str = field("Label of this repeat in the results", default="nominal", min_length=1)
    seed: int = field("Seed of the repeat", "1", default=0, ge=0)
    torso_com_y: float | None = field(
        "Torso COM lateral offset (mass asymmetry, as on the real robot); None keeps the robot's",
        "m",
        default=None,
    )
    torso_com_x: float | None = field(
        "Torso COM forward offset; None keeps the robot's", "m", default=None
    )


class ExperimentSpec(SpecModel):
    """The paper's experiment: constant COM height, CPG without feedback, CPG with feedback."""

    robot: AnyRobotSpec = field(
        "The robot, parametric or imported (kind: imported), or a path to its YAML (relative to this "
        "file; an imported spec's own paths are relative to its YAML)"
    )
    sim: SimSpec = field(
        "Physics settings (engine, time step, contact, FSRs)", default_factory=SimSpec
    )
    gait: GaitSpec = field(
        "The walk (its step length is set by the protocols)", default_factory=GaitSpec
    )
    cpg: CpgParams = field(
        "CPG parameters (or a path): the shipped optimised ones, or data/cpg/paper-table3.yaml"
    )
    cpg_warmup: float = field("Open-loop CPG time before each walk", "s", default=3.6, ge=0)
    conditions: tuple[Condition, ...] = field(
        "Conditions to run: the paper's constant, cpg and cpg-feedback; the ablations cpg-com"
        " (CPG COM height, cycloid foot) and cpg-foot (constant COM height, CPG foot); the"
        " height-matched controls constant-mean and constant-low (constant COM height at the"
        " cpg walk's mean and lowest commanded height); each open loop, or under a balance law"
        " as 'vertical+law' (e.g. cpg-feedback+dcm: the stabilizer of ``balance``)",
        default=("constant", "cpg", "cpg-feedback"),
        min_length=1,
    )
    balance: BalanceSpec = field(
        "The stabilizer of the '+dcm' conditions (its kind is theirs: the gains, limits and"
        " estimator are taken from here)",
        default_factory=lambda: BalanceSpec(kind="dcm"),
        exclude_if=lambda v: v == BalanceSpec(kind="dcm"),  # the default dumps as before
    )
    max_step: MaxStepSpec = field("Maximum-step search", default_factory=MaxStepSpec)
    feedback_step: Literal["same-as-cpg", "own"] = field(
        "Paper protocol: the feedback condition walks at the CPG condition's maximum step (the paper's "
        "choice) or at its own",
        default="same-as-cpg",
    )
    common_step: float | None = field(
        "Step length of the common-step comparison; None: the largest that every condition with"
        " a maximum step reaches",
        "m",
        default=None,
        gt=0,
    )
    perturbations: tuple[Perturbation, ...] = field(
        "Named perturbations of the robot (mass asymmetries), each walked with every replicate",
        default=(Perturbation(),),
        min_length=1,
    )
    replicates: ReplicateSpec = field(
        "Micro-perturbed replicates of every walk, shared by all conditions (paired comparisons); "
        "also a bare count",
        default_factory=ReplicateSpec,
    )
    metrics: MetricsSpec = field("Scoring", default_factory=MetricsSpec)
    findings: FindingsSpec = field(
        "How the paired ratios' intervals become verdicts (margin, spread)",
        default_factory=FindingsSpec,
    )
    disturbances: DisturbanceSpec = field(
        "Terrain and pushes that disturb every walk (default: flat ground, no push)",
        default_factory=DisturbanceSpec,
    )
    robustness: RobustnessSpec | None = field(
        "The largest disturbances each condition survives (pushes, rough ground, a height step);"
        " none: not searched",
        default=None,
    )
    backend: Literal["serial", "pool", "ray"] = field("Where walks are simulated", default="pool")
    workers: int | None = field("Workers; default one per core", "1", default=None, ge=1)
    ray_address: str | None = field("Existing Ray cluster; none starts a local one", default=None)
    record: bool = field("Write a rerun recording of every final walk", default=True)

    @model_validator(mode="after")
    def _unique(self) -> ExperimentSpec:
        names = [p.name for p in self.perturbations]
        if len(set(names)) != len(names):
            raise ValueError(f"perturbation names must be unique, got {names}")
        if len(set(self.conditions)) != len(self.conditions):
            raise ValueError(f"conditions must be unique, got {list(self.conditions)}")
        check_disturbances(self.disturbances, self.robot, self.sim, self.gait)
        self._imported_perturbations()
        self._robustness_anchors()
        return self

    def _imported_perturbations(self) -> None:
        """An imported robot's torso COM is its file's: a perturbation that sets it is refused."""
        if not isinstance(self.robot, ImportedRobotSpec):
            return
        for i, p in enumerate(self.perturbations):
            for name in ("torso_com_y", "torso_com_x"):
                if getattr(p, name) is not None:
                    raise ValueError(
                        f"perturbations.{i}.{name}: an imported robot's torso COM is its file's "
                        f"(leave it out), got {getattr(p, name)}"
                    )

    def _robustness_anchors(self) -> None:
        """A push test anchored past the walk's last step is refused, naming the test's field."""
        for i, t in enumerate(self.robustness.tests if self.robustness else ()):
            last = self.gait.n_steps - (1 if t.support == "single" else 2)
            if t.kind == "push" and t.step > last:
                raise ValueError(
                    f"robustness.tests.{i}.step: past the walk's last {t.support} support "
                    f"(gait.n_steps = {self.gait.n_steps}: at most {last}), got {t.step}"
                )


def load_experiment(path: str | Path, overrides: dict[str, Any] | None = None) -> ExperimentSpec:
    """Load a ExperimentSpec file; ``robot:`` and ``cpg:`` may be paths relative to it (see
    :func:`hsrwalk.spec.base.load_spec`)."""
    return load_spec(ExperimentSpec, path, overrides, resolve=ROBOT_PATHS)
