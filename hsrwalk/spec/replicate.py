"""The replicate spec: how a walk is repeated, so that a result is a mean with an interval.

One walk's f is partly chaos: a change far below anything physical moves it. A result is therefore
the mean over replicates, each the same walk with the robot perturbed at the micrometre/microradian
level (``seeded``, ``ladder``). That measures numerical chaos only; ``kind: model`` draws instead
each replicate's robot and world from stated ranges of model error (:class:`ModelSpread`), so that
an interval says whether a finding holds across what we do not know of the robot. Replicates are
shared by all conditions (common random numbers), so that comparisons between conditions are paired.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import GetJsonSchemaHandler, model_validator
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import CoreSchema

from hsrwalk.spec.base import SpecModel, field

#: Largest torso COM offset a model replicate may draw [m].
MAX_COM_SPREAD = 0.02


def _relative(description: str, default: float) -> Any:
    """A relative half-width: the nominal value is multiplied by 1 + x, |x| <= it (< 1)."""
    return field(
        f"{description}: half-width of the drawn relative change (0.25: within +-25 %)",
        "1",
        default=default,
        ge=0,
        lt=1,
    )


class ModelSpread(SpecModel):
    """How far a model replicate's robot and world may lie from the nominal (``kind: model``).

    Replicate 0 is the nominal robot. Replicate i >= 1 draws every factor independently, with a
    generator seeded by (seed, i): the torso COM offset in x and in y, each of the 13 link masses
    (the torso and the six links of each leg, the legs drawn apart, so that the robot is asymmetric
    as the real one was), the pads' stiffness (their Young's modulus) and damping (their
    viscosity), the position-servo gain Kp, the floor's friction coefficient and the FSR noise.
    Relative half-widths multiply the nominal value by 1 + x; they are below 1, so that no drawn
    mass, stiffness, gain or friction reaches 0. Every factor is drawn whatever its half-width, so
    that setting one to 0 leaves the others' draws as they were.

    The geometry is the reconstruction's least certain part (the paper gives the height, the mass
    and the foot's outline, not the links; see the README's reconstructions): the thigh and
    shank lengths, the hip spacing and the ankle height are drawn within +-2 mm each (a link
    measured off a photograph and the published height to about 1 %), the sole's length and width
    within +-5 mm (the foot plate's outline against its rubber pads), and each of the 12 joints'
    encoder zero within +-0.5 deg (0.0087 rad: the zeroing of a servo horn by eye, a few encoder
    counts of a 12-bit encoder being 0.09 deg each). A longer leg keeps the torso: the robot's
    height grows by the legs' change. A zero offset turns the joint's zero about its axis: the
    servo holds the commanded angle, the link sits that much beside it. These absolute
    half-widths are drawn after the others, so that adding them left the earlier factors' draws
    of every seed as they were.

    Last come each of the 12 joints' damping and its Coulomb friction, within +-30 % each (drawn
    per joint: a servo's viscous and dry friction vary from unit to unit, with its gear train's
    wear and lubrication, and with temperature, by tens of per cent; +-30 % is the spread of
    identified friction of one servo model, not a measured one of HSR-IX's), and the FSR gain
    error of each sole, within +-5 % (a force-sensing resistor's part-to-part repeatability is
    about +-6 % and a single part's about +-2 % (Interlink FSR 400 data sheet); a sole calibrated
    against a known load keeps a few per cent; one gain per foot, see
    :class:`~hsrwalk.spec.sim.FsrSpec`). The joint factors multiply the nominal damping and
    friction: the parametric robot's are 0 unless its spec gives them
    (:class:`~hsrwalk.spec.robot.JointLimit`), so there the factors are drawn and recorded but
    change nothing; an imported robot's nominal is its file's. The FSR gain reaches the
    controller's GRF feedback and the scored f alike (both read the sensed force), not the
    controller's weight tare. These three groups are drawn after all the others, so that adding
    them left every earlier factor's draws of every seed as they were.

    An imported robot (``kind: imported``) draws the same numbers and applies those that mean
    the same for it: the base COM offset (of the base and everything locked to it), the 13
    bodies' masses (the base, then each leg's six links; mass and rotational inertia scaled
    together), the pads, servo gain, floor friction and FSRs, the joint zero offsets, damping and
    friction. The thigh, shank, hip spacing, ankle height and sole size are not applied: they are
    the parametric model's lengths, an imported robot's file owns its geometry (its draws table
    shows them as not drawn, NaN).

    ``distribution: uniform`` (default) draws x uniformly within +- the half-width: a factor known
    only to lie in a range, no value preferred, which is what a reconstruction is. ``normal`` draws
    it from a normal of standard deviation half-width / 2 truncated at +- the half-width (values
    near the nominal preferred, the same bounds). The FSR noise is a standard deviation, so its
    draw is the half-width times |x / half-width|: within [0, fsr_noise].
    """

    distribution: Literal["uniform", "normal"] = field(
        "'uniform' within +- each half-width (default) or 'normal' (sd half-width / 2, truncated at "
        "+- the half-width)",
        default="uniform",
    )
    com_offset: float = field(
        "Torso COM offset, drawn in x and in y: half-width", "m", default=0.003, ge=0,
        le=MAX_COM_SPREAD,
    )  # fmt: skip
    link_mass: float = _relative("Each link's mass (13 links, each drawn)", 0.05)
    pad_stiffness: float = _relative("Sole pads' stiffness (their Young's modulus)", 0.25)
    pad_damping: float = _relative("Sole pads' damping (their viscosity)", 0.25)
    servo_gain: float = _relative("Position-servo gain Kp (sim.position_gain)", 0.20)
    friction: float = _relative("Floor friction coefficient (sim.contact.lateral_friction)", 0.20)
    thigh_length: float = field(
        "Thigh length (hip pitch to knee axis, both legs): half-width of the drawn change", "m",
        default=0.002, ge=0, le=0.02,
    )  # fmt: skip
    shank_length: float = field(
        "Shank length (knee to ankle axis, both legs): half-width", "m", default=0.002, ge=0,
        le=0.02,
    )  # fmt: skip
    hip_spacing: float = field(
        "Lateral distance of the hip joints: half-width", "m", default=0.002, ge=0, le=0.02
    )
    ankle_height: float = field(
        "Ankle axis to the sole's bottom: half-width", "m", default=0.002, ge=0, le=0.01
    )
    foot_length: float = field("Sole length: half-width", "m", default=0.005, ge=0, le=0.03)
    foot_width: float = field("Sole width: half-width", "m", default=0.005, ge=0, le=0.03)
    joint_offset: float = field(
        "Each joint's encoder zero offset (12 drawn): half-width", "rad", default=0.0087266,
        ge=0, le=0.05,
    )  # fmt: skip
    joint_damping: float = _relative("Each joint's damping (12 drawn)", 0.30)
    joint_friction: float = _relative("Each joint's Coulomb friction (12 drawn)", 0.30)
    fsr_gain: float = field(
        "Each sole's FSR gain error (2 drawn): half-width of the drawn relative error (0.05: "
        "readings within +-5 % of the force)",
        "1",
        default=0.05,
        ge=0,
        lt=0.5,
    )
    fsr_noise: float = field(
        "Largest FSR noise: each replicate's standard deviation per reading is drawn in [0, this] "
        "and added to sim.fsr.noise (0: the FSRs as the spec has them)",
        "N",
        default=0.0,
        ge=0,
        le=100,
    )


class ReplicateSpec(SpecModel):
    """Replicates of every walk (also written as a bare count: ``replicates: 8``).

    Replicate 0 is the unperturbed robot. ``kind: seeded`` draws, for replicate i >= 1, the torso
    COM offsets in x and y from N(0, com_offset^2) and the twelve initial joint-angle offsets from
    N(0, posture_offset^2), with a generator seeded by (seed, i). ``kind: ladder`` moves the torso
    COM sideways by i * com_offset and nothing else (the sensitivity probe of k micrometres).
    ``kind: model`` draws each replicate's robot and world from ``model`` (model uncertainty; see
    :class:`ModelSpread`; ``com_offset`` and ``posture_offset`` are not used): the drawn robot is
    the plant, simulated; the controller keeps the nominal robot (``controller_model: nominal``)
    unless told it knows the draw (``drawn``, the behaviour before the two were told apart).
    """

    n: int = field("Replicates of every walk", "1", default=8, ge=1, le=10_000)
    kind: Literal["seeded", "ladder", "model"] = field(
        "'seeded' (random COM and posture offsets), 'ladder' (COM y offset i * com_offset) or "
        "'model' (the robot and world drawn from the ranges of ``model``)",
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
    seed: int = field("Seed of the seeded offsets and of the model draws", "1", default=0, ge=0)
    controller_model: Literal["nominal", "drawn"] = field(
        "Model replicates: what the controller (pattern, IK, COM, CPG height) believes: 'nominal' "
        "(default; the drawn robot is model error it does not know) or 'drawn' (it knows each "
        "drawn robot exactly: a family of robots, not model error)",
        default="nominal",
    )
    model: ModelSpread | None = field(
        "The ranges of model error (kind 'model'; default the ModelSpread defaults)", default=None
    )

    @model_validator(mode="after")
    def _model_needs_kind(self) -> ReplicateSpec:
        if self.model is not None and self.kind != "model":
            raise ValueError(f"model ranges need kind 'model', got kind {self.kind!r}")
        if self.controller_model != "nominal" and self.kind != "model":
            raise ValueError(
                f"controller_model: only model replicates draw a robot, got kind {self.kind!r}"
            )
        return self

    @property
    def spread(self) -> ModelSpread:
        """The model kind's ranges (the defaults when ``model`` is not given)."""
        return self.model if self.model is not None else ModelSpread()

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
