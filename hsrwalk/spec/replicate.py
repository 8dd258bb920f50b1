"""The replicate spec: how a walk is repeated under micro-perturbations, so that a result is a mean.

One walk's f is partly chaos: a change far below anything physical moves it. A result is therefore
the mean over replicates, each the same walk with the robot perturbed at the micrometre/microradian
level. Replicates are shared by all conditions (common random numbers), so that comparisons between
conditions are paired.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import GetJsonSchemaHandler, model_validator
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import CoreSchema

from hsrwalk.spec.base import SpecModel, field


class ReplicateSpec(SpecModel):
    """Micro-perturbed replicates of every walk (also written as a bare count: ``replicates: 8``).

    Replicate 0 is the unperturbed robot. ``kind: seeded`` draws, for replicate i >= 1, the torso
    COM offsets in x and y from N(0, com_offset^2) and the twelve initial joint-angle offsets from
    N(0, posture_offset^2), with a generator seeded by (seed, i). ``kind: ladder`` moves the torso
    COM sideways by i * com_offset and nothing else (the sensitivity probe of k micrometres).
    """

    n: int = field("Replicates of every walk", "1", default=8, ge=1, le=10_000)
    kind: Literal["seeded", "ladder"] = field(
        "'seeded' (random COM and posture offsets) or 'ladder' (COM y offset i * com_offset)",
        default="seeded",
    )
    com_offset: float = field(
        "Torso COM offset scale: the standard deviation of the seeded x and y offsets, or the "
        "ladder's step in y",
        "m",
        default=1e-6,
        ge=0,
        le=1e-3,
    )
    posture_offset: float = field(
        "Standard deviation of the seeded initial joint-angle offsets (seeded kind)",
        "rad",
        default=1e-6,
        ge=0,
        le=1e-2,
    )
    seed: int = field("Seed of the seeded offsets", "1", default=0, ge=0)

    @model_validator(mode="before")
    @classmethod
    def _count(cls, data: Any) -> Any:
        if isinstance(data, int) and not isinstance(data, bool):
            return {"n": data}
        return data

    @classmethod
    def __get_pydantic_json_schema__(
        cls, core_schema: CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        """The JSON Schema: the mapping, or its shorthand, a bare count (``n``)."""
        mapping = handler(core_schema)
        n = dict(handler.resolve_ref_schema(mapping)["properties"]["n"])
        n.pop("default", None)
        return {"anyOf": [mapping, n]}
