"""The sweep spec: a grid over dotted spec fields, every point walked with paired replicates.

Example::

    experiment: paper.yaml               # the base experiment (path relative to this file)
    grid:
      sim.contact.model: [rigid, compliant]
      condition: [constant, cpg, cpg-feedback]
    step_length: 0.056                   # m, or per condition
    replicates: 8

``cases`` (named variants, each a mapping of dotted paths to values) may replace or cross the
grid. Grid keys are dotted paths into the experiment spec (``sim.time_step``, ``cpg.k_com``, ...) or one
of the two walk axes ``condition`` and ``step_length`` [m]. The grid is the Cartesian product of
the lists, in the order written.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import model_validator

from hsrwalk.spec.balance import BALANCE_KINDS
from hsrwalk.spec.base import SpecModel, field, load_yaml, validate
from hsrwalk.spec.disturbance import DisturbanceSpec
from hsrwalk.spec.experiment import VERTICALS, split_condition
from hsrwalk.spec.imported import ROBOT_PATHS
from hsrwalk.spec.replicate import ReplicateSpec

#: Grid keys that are not spec paths but the walk's own axes.
WALK_AXES = ("condition", "step_length")


class SweepSpec(SpecModel):
    """A declarative sweep over spec fields (see the module docstring)."""

    experiment: dict[str, Any] = field(
        "The base experiment spec (or a path to its YAML, relative to this file)"
    )
    grid: dict[str, list[Any]] = field(
        "Dotted spec paths (or 'condition', 'step_length' [m]) to the values to sweep",
        default_factory=dict,
    )
    cases: dict[str, dict[str, Any]] = field(
        "Named variants, each a mapping of dotted spec paths to values, crossed with the grid "
        "(one-factor-at-a-time studies)",
        default_factory=dict,
    )
    step_length: float | dict[str, float] = field(
        "Step length of every walk, or per condition, unless 'step_length' is swept", "m",
        default=0.04,
    )  # fmt: skip
    disturbances: DisturbanceSpec | None = field(
        "Terrain and pushes of every point, replacing the experiment's; none keeps the experiment's",
        default=None,
    )
    max_step: bool = field(
        "Also search every point's maximum step over the replicates (costs a search per point)",
        default=False,
    )
    replicates: ReplicateSpec = field(
        "Replicates of every point (paired across points)", default_factory=ReplicateSpec
    )
    replicates_of: Literal["sweep", "experiment"] = field(
        "Whose replicates every point walks: the sweep's 'replicates', or 'experiment': each"
        " point's experiment's, so that a grid over 'replicates.model.*' sweeps the model error"
        " (every factor is drawn whatever its half-width: the robots differ in the swept one only)",
        default="sweep",
    )
    seed: int = field("Seed of the bootstrap intervals", "1", default=0, ge=0)
    backend: Literal["serial", "pool", "ray"] = field("Where walks are simulated", default="pool")
    workers: int | None = field("Workers; default one per core", "1", default=None, ge=1)
    ray_address: str | None = field("Existing Ray cluster; none starts a local one", default=None)

    @model_validator(mode="after")
    def _grid(self) -> SweepSpec:
        if not self.grid and not self.cases:
            raise ValueError("a sweep needs a grid or cases, got neither")
        for name, case in self.cases.items():
            if not case:
                raise ValueError(f"cases.{name}: must set at least one field, got {{}}")
            clash = sorted(set(case) & set(self.grid))
            if clash:
                raise ValueError(f"cases.{name}: {clash[0]} is also swept by the grid")
        for key, values in self.grid.items():
            if not values:
                raise ValueError(f"grid.{key}: must list at least one value, got []")
            if len({repr(v) for v in values}) != len(values):
                raise ValueError(f"grid.{key}: values must be unique, got {values}")
        for c in self.grid.get("condition", []):
            try:
                split_condition(c)
            except ValueError:
                raise ValueError(
                    f"grid.condition: must be a vertical motion ({', '.join(VERTICALS)}), open"
                    f" loop or under a balance law ('+{BALANCE_KINDS[-1]}'), got {c!r}"
                ) from None
        own = [k for k in (*self.grid, *(k for c in self.cases.values() for k in c))
               if k.split(".")[0] == "replicates"]  # fmt: skip
        if own and self.replicates_of != "experiment":
            raise ValueError(
                f"replicates_of: must be 'experiment' to sweep {own[0]} (the experiment's model"
                f" error), got {self.replicates_of!r}"
            )
        for s in self.grid.get("step_length", []):
            if not isinstance(s, int | float) or isinstance(s, bool) or not s > 0:
                raise ValueError(f"grid.step_length: must be numbers > 0 m, got {s!r}")
        return self


def load_sweep(path: str | Path, overrides: dict[str, Any] | None = None) -> SweepSpec:
    """Load a sweep spec; ``experiment:`` may be a path (relative to the file), whose own
    ``robot:`` and ``cpg:`` paths are relative to it."""
    from hsrwalk.errors import SpecError
    from hsrwalk.spec.base import load_data, set_path

    p = Path(path)
    data = load_yaml(p)
    exp = data.get("experiment")
    if isinstance(exp, str):
        try:
            data["experiment"] = load_data(
                (p.resolve().parent / exp).resolve(), resolve=ROBOT_PATHS
            )
        except SpecError as exc:
            raise SpecError(f"experiment: {exc}") from None
    for key, value in (overrides or {}).items():
        set_path(data, key.split("."), value)
    return validate(SweepSpec, data)
