"""The gait spec: the MWPG's command state (paper Definition 1) and the walk around it."""

from __future__ import annotations

from typing import Literal

from hsrwalk.spec.base import SpecModel, field


class CommandSpec(SpecModel):
    """Command state CS = [S, L, theta, Tss, Tds] (paper Definition 1)."""

    step_length: float = field("Sagittal step length S", "m", default=0.04, ge=0, le=0.5)
    lateral_step: float | None = field(
        "Lateral step length L (distance between the feet); default the robot's foot spacing",
        "m",
        default=None,
        gt=0,
        le=0.5,
    )
    turn: float = field(
        "Foot direction theta of the swing leg, relative to the support foot",
        "rad",
        default=0.0,
        ge=-0.8,
        le=0.8,
    )
    single_support: float = field("Single-support time Tss", "s", default=0.8, gt=0, le=5)
    double_support: float = field("Double-support time Tds", "s", default=0.4, gt=0, le=5)


class CommandChange(SpecModel):
    """A change of the command state at a given time during the walk (None keeps a value)."""

    time: float = field("When the change is given to the pattern generator", "s", ge=0)
    step_length: float | None = field("New S", "m", default=None, ge=0, le=0.5)
    lateral_step: float | None = field("New L", "m", default=None, gt=0, le=0.5)
    turn: float | None = field("New theta", "rad", default=None, ge=-0.8, le=0.8)
    single_support: float | None = field("New Tss", "s", default=None, gt=0, le=5)
    double_support: float | None = field("New Tds", "s", default=None, gt=0, le=5)


class GaitSpec(SpecModel):
    """The walk: from standing, weight shift, n steps (the last one closing), standing again."""

    command: CommandSpec = field("The initial command state", default_factory=CommandSpec)
    n_steps: int = field(
        "Single-support phases, the closing step included (paper: seven)",
        "1",
        default=7,
        ge=1,
        le=200,
    )
    foot_height: float = field(
        "Cycloid lift of the swing foot in the constant-height condition (paper Table 2: A_foot = 1 cm)",
        "m",
        default=0.01,
        gt=0,
        le=0.2,
    )
    foot_touchdown: Literal["eq6", "eased"] = field(
        "CPG conditions' swing foot: 'eq6' z_foot = A_foot [o2]+ as it is (it lands with the speed"
        " o2 has at the end of single support), or 'eased': eq. (6) times a smoothstep that goes to 0"
        " with zero slope over the last touchdown_time of single support (lands at zero speed)",
        default="eq6",
    )
    touchdown_time: float = field(
        "Easing time before touchdown of the 'eased' swing foot", "s", default=0.1, gt=0, le=1.0
    )
    start_time: float = field(
        "Weight shift from standing to the first single support", "s", default=1.0, gt=0
    )
    stop_time: float = field(
        "From the last single support to standing at rest", "s", default=1.0, gt=0
    )
    rest_time: float = field("Standing still after the walk, still scored", "s", default=0.5, ge=0)
    first_swing: Literal["left", "right"] = field("Which leg swings first", default="right")
    zmp_margin: float = field(
        "Allowable ZMP area: the sole shrunk by this on every side", "m", default=0.005, ge=0
    )
    zmp_family: Literal["two-level", "step"] = field(
        "ZMP variation function: 'two-level' (two constant levels, a 2x2 linear solve, default) or "
        "'step' (the method notes' closed-form step ZMP)",
        default="two-level",
    )
    min_replan_time: float = field(
        "A command change with less single-support time left than this waits for the next step",
        "s",
        default=0.1,
        gt=0,
    )
    changes: tuple[CommandChange, ...] = field("Command changes during the walk", default=())
