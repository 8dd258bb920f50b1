"""The walk spec: one walking run (robot, simulation, gait, condition, CPG) as `hsrwalk simulate` takes it."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import model_validator

from hsrwalk.spec.balance import BalanceSpec
from hsrwalk.spec.base import SpecModel, field, load_spec
from hsrwalk.spec.cpg import CpgParams
from hsrwalk.spec.disturbance import DisturbanceSpec, check_disturbances
from hsrwalk.spec.gait import GaitSpec
from hsrwalk.spec.imported import ROBOT_PATHS, AnyRobotSpec
from hsrwalk.spec.sim import SimSpec

Condition = Literal["constant", "cpg", "cpg-feedback", "cpg-com", "cpg-foot"]
CONDITIONS: tuple[str, ...] = ("constant", "cpg", "cpg-feedback")
#: The ablations of ``cpg``: the CPG's COM height with the cycloid foot, and the constant COM
#: height with the CPG's foot (which of the two motions a difference comes from).
ABLATIONS: tuple[str, ...] = ("cpg-com", "cpg-foot")


class MetricsSpec(SpecModel):
    """How a walk is scored."""

    window: Literal["steps", "walk"] = field(
        "Samples scored: 'steps' from the first single support to the end of the closing step "
        "(the paper's seven walking steps, default), 'walk' everything from the weight shift on",
        default="steps",
    )
    transition_window: float = field(
        "Length of the touchdown and lift-off windows of f's split by gait phase: the first "
        "samples of each double support (touchdown) and of each single support (lift-off)",
        "s",
        default=0.05,
        gt=0,
        le=0.4,
    )


class WalkSpec(SpecModel):
    """One walking run: the paper's three conditions differ only in ``condition``."""

    robot: AnyRobotSpec = field(
        "The robot, parametric or imported (kind: imported), or a path to its YAML (relative to this "
        "file; an imported spec's own paths are relative to its YAML)"
    )
    controller_robot: AnyRobotSpec | None = field(
        "The robot the controller believes (its pattern, IK, COM and CPG height) when it is not the"
        " simulated one (model error the controller does not know); none: the simulated robot",
        default=None,
        exclude_if=lambda v: v is None,  # dumps (and cache keys) as they were without it
    )
    sim: SimSpec = field(
        "Physics settings (engine, time step, contact, FSRs)", default_factory=SimSpec
    )
    gait: GaitSpec = field(
        "The MWPG's command state and the walk around it", default_factory=GaitSpec
    )
    condition: Condition = field(
        "'constant' (constant COM height, cycloid foot), 'cpg' (CPG vertical COM and foot, no "
        "feedback), 'cpg-feedback' (with the GRF feedback of eq. 7); the ablations 'cpg-com' "
        "(the CPG's COM height, the cycloid foot) and 'cpg-foot' (constant COM height, the "
        "CPG's foot), both without feedback",
        default="constant",
    )
    balance: BalanceSpec = field(
        "The balance law beside the vertical motion: 'open-loop' (the paper's walk, default) or"
        " 'dcm' (a DCM stabilizer on the measured state)",
        default_factory=BalanceSpec,
        exclude_if=lambda v: v == BalanceSpec(),  # the default dumps as before: open loop
    )
    cpg: CpgParams | None = field(
        "CPG parameters (or a path to a CPG file such as data/cpg/paper-table3.yaml); needed by the "
        "CPG conditions",
        default=None,
    )
    cpg_warmup: float = field(
        "The CPG runs open loop this long from Table 1's initial states before the walk, which then "
        "starts it at the last start of a positive half (the limit-cycle phase of single support)",
        "s",
        default=3.6,
        ge=0,
    )
    metrics: MetricsSpec = field("Scoring", default_factory=MetricsSpec)
    disturbances: DisturbanceSpec = field(
        "Terrain and pushes that disturb every walk (default: flat ground, no push)",
        default_factory=DisturbanceSpec,
    )
    posture_offsets: tuple[float, ...] = field(
        "Offsets added to the nominal joint angles at the start, joint order of the URDF (a"
        " replicate's micro-perturbation); empty for none, else 12 values",
        "rad",
        default=(),
    )
    seed: int = field(
        "Seed of every random choice (kept in the run's provenance)", "1", default=0, ge=0
    )
    replicate: int = field(
        "Which replicate this walk is (0: unperturbed); seeds the FSR noise with ``seed``",
        "1",
        default=0,
        ge=0,
    )

    @property
    def controller(self) -> AnyRobotSpec:
        """The robot the controller believes: ``controller_robot``, else the simulated one."""
        return self.robot if self.controller_robot is None else self.controller_robot

    @model_validator(mode="after")
    def _cpg_needed(self) -> WalkSpec:
        if self.condition != "constant" and self.cpg is None:
            raise ValueError(f"condition {self.condition!r} needs cpg parameters, got cpg=None")
        if len(self.posture_offsets) not in (0, 12):
            raise ValueError(
                f"posture_offsets must hold 0 or 12 joint offsets, got {len(self.posture_offsets)}"
            )
        check_disturbances(self.disturbances, self.robot, self.sim, self.gait)
        return self


def load_walk(path: str | Path, overrides: dict[str, Any] | None = None) -> WalkSpec:
    """Load a WalkSpec file; ``robot:`` and ``cpg:`` may be paths relative to it (see
    :func:`hsrwalk.spec.base.load_spec`)."""
    return load_spec(WalkSpec, path, overrides, resolve=ROBOT_PATHS)
