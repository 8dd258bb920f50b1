"""The imported robot spec (``kind: imported``): a biped described by a URDF or MJCF file.

The spec names only what the file cannot tell: the file itself, the base link, each leg's six joints
in chain order from the base (they take hsrwalk's role names hip yaw, hip roll, hip pitch, knee,
ankle pitch, ankle roll by position, whatever their axes), each foot's sole frame and rectangle (the
four FSRs sit at its corners, as on HSR-IX), and the standing posture. Every joint that is not a leg
joint (arms, waist, head) is locked at that posture. Masses, inertias, axes, offsets and limits are
read from the file by :mod:`hsrwalk.robot.importing.imported`.

:data:`AnyRobotSpec` is the discriminated union of this spec and the parametric
:class:`~hsrwalk.spec.robot.RobotSpec`; a mapping without ``kind`` is parametric.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Discriminator, Tag, field_validator, model_validator

from hsrwalk.spec.base import SpecModel, drawn_values, field, load_yaml, validate
from hsrwalk.spec.robot import RobotSpec, check_scales

#: The pydantic error type of an unknown ``kind`` (:func:`~hsrwalk.spec.base.format_validation_error`
#: names the key and its value).
KIND_ERROR = "robot_kind"
#: The prefix of a path inside a package (``package://<package>/<path>``): found in ``package_dirs``
#: or as an installed Python package (:func:`hsrwalk.robot.importing.imported.locate`).
PACKAGE_URL = "package://"
#: File suffixes read as MJCF (any other is read as URDF).
MJCF_SUFFIXES = (".xml", ".mjcf")


class SoleSpec(SpecModel):
    """A foot's sole: a frame at the centre of its bottom face (z out of the sole, x forward) and its
    rectangle. The frame is a frame of the file (``frame``) or a pose on a link (``parent`` and
    ``xyz``/``rpy``)."""

    frame: str | None = field("A frame (link) of the file at the sole centre", default=None)
    parent: str | None = field("The link the sole frame is fixed to (with xyz, rpy)", default=None)
    xyz: tuple[float, float, float] = field(
        "Sole frame origin in the parent link's frame", "m", default=(0.0, 0.0, 0.0)
    )
    rpy: tuple[float, float, float] = field(
        "Sole frame orientation in the parent link's frame (roll, pitch, yaw)",
        "rad",
        default=(0.0, 0.0, 0.0),
    )
    length: float = field("Sole length along the sole frame's x", "m", gt=0)
    width: float = field("Sole width along the sole frame's y", "m", gt=0)
    thickness: float = field("Sole box thickness above the sole frame", "m", gt=0, default=0.01)

    @model_validator(mode="after")
    def _one_frame(self) -> SoleSpec:
        if (self.frame is None) == (self.parent is None):
            raise ValueError(
                f"give either frame or parent, got frame={self.frame}, parent={self.parent}"
            )
        if self.frame is not None and (any(self.xyz) or any(self.rpy)):
            raise ValueError(f"xyz and rpy go with parent, not frame, got frame={self.frame}")
        return self


class ImportedLeg(SpecModel):
    """One leg: its six joints from the base down (or none: found from the sole up) and its sole."""

    joints: tuple[str, ...] | None = field(
        "The leg's six joints in chain order from the base; none: the six joints above the sole",
        default=None,
    )
    sole: SoleSpec = field("The foot's sole frame and rectangle")

    @field_validator("joints")
    @classmethod
    def _six_distinct(cls, joints: tuple[str, ...] | None) -> tuple[str, ...] | None:
        if joints is None:
            return None
        if len(joints) != 6:
            raise ValueError(f"{len(joints)} joints, a 6-DoF leg needs 6")
        for k, name in enumerate(joints):
            if name in joints[:k]:
                raise ValueError(f"joint {name} named twice")
        return joints


class ImportedLegs(SpecModel):
    """The two legs."""

    left: ImportedLeg = field("The left leg (on +y of the base)")
    right: ImportedLeg = field("The right leg")
    root: str | None = field(
        "The link both hips hang on where it is below a waist (the joints between the base and it "
        "are locked at the posture, like the arms); none: the base link",
        default=None,
    )

    @model_validator(mode="after")
    def _disjoint(self) -> ImportedLegs:
        both = set(self.left.joints or ()) & set(self.right.joints or ())
        if both:
            raise ValueError(f"joint {sorted(both)[0]} is in both legs, got legs.left, legs.right")
        return self


class PostureSpec(SpecModel):
    """The standing posture: joint angles, from an SRDF group state or an MJCF keyframe and/or
    given here (these win). Joints named nowhere stand at zero."""

    srdf: str | None = field(
        "An SRDF file (relative to the spec file, or package://<pkg>/<path>) holding the state",
        default=None,
    )
    state: str | None = field("The SRDF group_state (e.g. half_sitting)", default=None)
    keyframe: str | None = field("An MJCF description's keyframe (key name)", default=None)
    joints: dict[str, float] = field("Joint name -> angle", "rad", default_factory=dict)
    com_height: float | None = field(
        "Nominal walking COM height above the ground; none: the posture's", "m", default=None, gt=0
    )

    @model_validator(mode="after")
    def _state_with_file(self) -> PostureSpec:
        if (self.srdf is None) != (self.state is None):
            raise ValueError(
                f"srdf and state go together, got srdf={self.srdf}, state={self.state}"
            )
        if self.srdf is not None and self.keyframe is not None:
            raise ValueError(
                f"give an SRDF state or a keyframe, got srdf={self.srdf}, keyframe={self.keyframe}"
            )
        return self


class ImportedRobotSpec(SpecModel):
    """A biped read from a URDF or MJCF file: 12 leg joints, every other joint locked."""

    kind: Literal["imported"] = field("Spec kind: a robot read from a description file")
    name: str = field("Robot name, used for the cleaned URDF's robot element", default="imported")
    description: str = field(
        "The URDF (or MJCF: .xml, .mjcf) file, relative to the spec file, or package://<pkg>/<path>"
    )
    package_dirs: tuple[str, ...] = field(
        "Directories that hold the packages of package:// paths, relative to the spec file",
        default=(),
    )
    base_link: str = field("The base (torso) link: the URDF's root or a link fixed to it")
    legs: ImportedLegs = field("The two legs")
    posture: PostureSpec = field("The standing posture", default_factory=PostureSpec)
    knee_margin: float = field(
        "Knee-stretch margin: a hip-ankle distance within this of the reach is a singularity",
        "m",
        default=0.002,
        ge=0,
    )
    base_com_offset: tuple[float, float] = field(
        "Offset added to the COM of the base and everything locked to it, along the base link's x "
        "and y (a replicate's torso-COM perturbation)",
        "m",
        default=(0.0, 0.0),
    )
    link_mass_scale: tuple[float, ...] = drawn_values(
        "Factors of the 13 simulated bodies' masses and inertias (the base with everything locked "
        "to it, then the left leg's six links from the hip down, then the right's; a model "
        "replicate's draw); empty: 1",
        "1",
    )
    joint_damping_scale: tuple[float, ...] = drawn_values(
        "Factors of each leg joint's damping as the file gives it (left leg from the hip down, then "
        "the right); empty: 1",
        "1",
    )
    joint_friction_scale: tuple[float, ...] = drawn_values(
        "Factors of each leg joint's friction as the file gives it (the same order); empty: 1",
        "1",
    )
    joint_zero_offsets: tuple[float, ...] = drawn_values(
        "Encoder zero offsets of the simulated robot's leg joints (the same order): each joint's "
        "zero turned about its axis by this; empty: none",
        "rad",
    )

    @model_validator(mode="after")
    def _drawn_sizes(self) -> ImportedRobotSpec:
        check_scales(self.link_mass_scale, "link_mass_scale", 13)
        check_scales(self.joint_damping_scale, "joint_damping_scale")
        check_scales(self.joint_friction_scale, "joint_friction_scale")
        offsets = self.joint_zero_offsets
        if len(offsets) not in (0, 12) or any(abs(x) > 0.1 for x in offsets):
            raise ValueError(
                f"joint_zero_offsets must hold 0 or 12 offsets within +-0.1 rad, got {offsets}"
            )
        return self

    @property
    def is_mjcf(self) -> bool:
        """The description is an MJCF file (by its suffix)."""
        return Path(self.description).suffix.lower() in MJCF_SUFFIXES

    def resolved(self, base: str | Path) -> ImportedRobotSpec:
        """The spec with its file paths made absolute against the directory ``base``."""
        posture = self.posture
        if posture.srdf is not None:
            posture = posture.model_copy(update={"srdf": absolute(posture.srdf, base)})
        return self.model_copy(
            update={
                "description": absolute(self.description, base),
                "package_dirs": tuple(absolute(p, base) for p in self.package_dirs),
                "posture": posture,
            }
        )


def absolute(path: str, base: str | Path) -> str:
    """``path`` made absolute against the directory ``base`` (a ``package://`` path as it is)."""
    if path.startswith(PACKAGE_URL):
        return path
    return str((Path(base) / Path(path).expanduser()).resolve())


def resolved_data(data: Any, base: str | Path) -> Any:
    """A robot mapping read from a file in ``base``, its paths made absolute if it is an imported
    spec's (``kind: imported``); anything else as it is (validation names what is wrong)."""
    if not isinstance(data, dict) or data.get("kind") != "imported":
        return data
    out = dict(data)
    if isinstance(out.get("description"), str):
        out["description"] = absolute(out["description"], base)
    dirs = out.get("package_dirs")
    if isinstance(dirs, list | tuple) and all(isinstance(d, str) for d in dirs):
        out["package_dirs"] = [absolute(d, base) for d in dirs]
    posture = out.get("posture")
    if isinstance(posture, dict) and isinstance(posture.get("srdf"), str):
        out["posture"] = {**posture, "srdf": absolute(posture["srdf"], base)}
    return out


def _kind(data: Any) -> str:
    """The discriminator: ``kind`` of a mapping or a model, ``parametric`` where absent."""
    kind = data.get("kind", "parametric") if isinstance(data, dict) else getattr(data, "kind", None)
    return str(kind)


#: A robot spec of either kind, told apart by ``kind`` (absent: parametric).
AnyRobotSpec = Annotated[
    Annotated[RobotSpec, Tag("parametric")] | Annotated[ImportedRobotSpec, Tag("imported")],
    Discriminator(
        _kind, custom_error_type=KIND_ERROR, custom_error_message="must be parametric or imported"
    ),
]


#: The resolver of a spec file's ``robot`` key (:func:`hsrwalk.spec.base.load_spec`).
ROBOT_PATHS = {"robot": resolved_data}


class _Robot(SpecModel):
    robot: AnyRobotSpec


def load_any_robot(path: str | Path) -> RobotSpec | ImportedRobotSpec:
    """Load a robot spec file of either kind; an imported one's paths made absolute (relative to
    the file).

    Raises:
        SpecError: The file or a value is malformed (one line naming the field and value).
    """
    p = Path(path)
    spec = validate(_Robot, {"robot": load_yaml(p)}).robot
    if isinstance(spec, ImportedRobotSpec):
        return spec.resolved(p.resolve().parent)
    return spec
