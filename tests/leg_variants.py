"""Legs that are not HSR-IX's layout, made by editing HSR-IX's generated URDF text (test helpers).

- :func:`backwards`: the base frame turned by 180 deg about z (x points backwards), the hip roll
  axis negated and the knee axis negated (the knee bends negative), limits mirrored with the axes.
  Physically the same legs: its angles are :data:`BACKWARDS_SIGNS` times HSR-IX's.
- :func:`negated`: the same without turning the base.
- :func:`tilted_axes`: hip roll and ankle roll axes that are no principal axis.
- :func:`pitch_roll_yaw`: hip pitch-roll-yaw and ankle roll-pitch (JVRC-1's order): the first and
  third hip joints, and the two ankle joints, swap axes and limits.
- :func:`jvrc_like`: that with JVRC-1's bent thigh and shank.
- :func:`knee_stop`: bent links whose full extension is beyond the knee's stop.
- :func:`longer_thigh`: the closed form's layout, but not the spec's thigh length.
- :func:`offset_hip`: the hip roll axis 1 cm ahead of the hip yaw axis (the hip axes do not meet).
"""

from __future__ import annotations

import math
import re

import numpy as np
import pinocchio as pin

from hsrwalk.robot.urdf import generate_urdf
from hsrwalk.spec.robot import JOINT_ORDER, RobotSpec

#: HSR-IX's angles times these are :func:`backwards`'s (hip roll and knee negated).
BACKWARDS_SIGNS = np.array([1.0, -1.0, 1.0, -1.0, 1.0, 1.0])


def joints(side: str) -> list[str]:
    """One leg's six joint names, hip to ankle (``side`` "l" or "r")."""
    return [f"{side}_{j}" for j in JOINT_ORDER]


def _joint_re(name: str) -> re.Pattern[str]:
    return re.compile(rf'<joint name="{name}" type="revolute">.*?</joint>')


def _element(urdf: str, name: str) -> str:
    found = _joint_re(name).search(urdf)
    assert found is not None, name
    return found.group(0)


def _sub(text: str, pattern: str, repl: str) -> str:
    out, n = re.subn(pattern, repl, text)
    assert n == 1, pattern
    return out


def edit_joint(urdf: str, name: str, **attrs: str) -> str:
    """``urdf`` with joint ``name``'s ``xyz``/``rpy`` (origin), ``axis`` or ``lower``/``upper``."""
    old = new = _element(urdf, name)
    for key, value in attrs.items():
        if key in ("xyz", "rpy"):
            new = _sub(new, rf'(<origin[^>]*{key}=")[^"]*', rf"\g<1>{value}")
        elif key == "axis":
            new = _sub(new, r'(<axis xyz=")[^"]*', rf"\g<1>{value}")
        else:
            new = _sub(new, rf'( {key}=")[^"]*', rf"\g<1>{value}")
    return urdf.replace(old, new)


def _limits(urdf: str, name: str) -> tuple[str, str]:
    element = _element(urdf, name)
    lower = re.search(r' lower="([^"]*)"', element)
    upper = re.search(r' upper="([^"]*)"', element)
    assert lower is not None and upper is not None
    return lower.group(1), upper.group(1)


def _negate(urdf: str, name: str, axis: str) -> str:
    """Joint ``name`` with the axis ``axis`` (the negated one) and mirrored limits."""
    lower, upper = _limits(urdf, name)
    return edit_joint(urdf, name, axis=axis, lower=repr(-float(upper)), upper=repr(-float(lower)))


def _swap(urdf: str, a: str, b: str) -> str:
    """Joints ``a`` and ``b`` with each other's axis and limits."""
    ea, eb = _element(urdf, a), _element(urdf, b)
    axis = {n: re.search(r'<axis xyz="([^"]*)"', e).group(1) for n, e in ((a, ea), (b, eb))}  # type: ignore[union-attr]
    lim = {a: _limits(urdf, a), b: _limits(urdf, b)}
    urdf = edit_joint(urdf, a, axis=axis[b], lower=lim[b][0], upper=lim[b][1])
    return edit_joint(urdf, b, axis=axis[a], lower=lim[a][0], upper=lim[a][1])


def backwards(spec: RobotSpec, turn: bool = True) -> str:
    """HSR-IX's URDF with the base turned 180 deg about z (unless not ``turn``), hip roll and knee
    axes negated."""
    urdf = generate_urdf(spec)
    half = spec.legs.hip_spacing / 2
    for side, sign in (("l", 1.0), ("r", -1.0)):
        if turn:
            xyz, rpy = f"0 {-sign * half!r} 0", f"0 0 {math.pi!r}"
            urdf = edit_joint(urdf, f"{side}_hip_yaw", xyz=xyz, rpy=rpy)
        urdf = _negate(urdf, f"{side}_hip_roll", "-1 0 0")
        urdf = _negate(urdf, f"{side}_knee", "0 -1 0")
    return urdf


def negated(spec: RobotSpec) -> str:
    """HSR-IX's URDF with the hip roll and knee axes negated (the knee bends negative), the base
    as it is."""
    return backwards(spec, turn=False)


def tilted_axes(spec: RobotSpec) -> str:
    """HSR-IX's URDF with unit axes that are no principal axis: hip roll and ankle roll tilted."""
    urdf = generate_urdf(spec)
    a = np.array([0.96, 0.1, 0.26])
    b = np.array([0.9, -0.2, -0.3])
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    for side in ("l", "r"):
        urdf = edit_joint(urdf, f"{side}_hip_roll", axis=" ".join(repr(float(x)) for x in a))
        urdf = edit_joint(urdf, f"{side}_ankle_roll", axis=" ".join(repr(float(x)) for x in b))
    return urdf


def pitch_roll_yaw(spec: RobotSpec) -> str:
    """HSR-IX's URDF with hip pitch-roll-yaw and ankle roll-pitch axes (JVRC-1's order)."""
    urdf = generate_urdf(spec)
    for side in ("l", "r"):
        urdf = _swap(urdf, f"{side}_hip_yaw", f"{side}_hip_pitch")
        urdf = _swap(urdf, f"{side}_ankle_pitch", f"{side}_ankle_roll")
    return urdf


def jvrc_like(spec: RobotSpec) -> str:
    """:func:`pitch_roll_yaw` with JVRC-1's bent links, scaled to HSR-IX: the knee 5 mm behind the
    hip and the ankle 1 cm ahead of the knee (JVRC-1: 2 and 4 cm), the knee's lower limit 0 (as
    JVRC-1's). Full extension is at a knee angle of about +0.15 rad, inside the knee's range."""
    return _bent(pitch_roll_yaw(spec), spec, -0.005, 0.01)


def knee_stop(spec: RobotSpec) -> str:
    """HSR-IX's URDF with the knee 5 mm ahead of the hip and the ankle 1 cm behind the knee, the
    knee's lower limit 0: full extension (about -0.15 rad) is beyond the knee's stop."""
    return _bent(generate_urdf(spec), spec, 0.005, -0.01)


def _bent(urdf: str, spec: RobotSpec, knee_x: float, ankle_x: float) -> str:
    legs = spec.legs
    for side in ("l", "r"):
        urdf = edit_joint(
            urdf, f"{side}_knee", xyz=f"{knee_x!r} 0 {-legs.thigh_length!r}", lower="0"
        )
        urdf = edit_joint(urdf, f"{side}_ankle_pitch", xyz=f"{ankle_x!r} 0 {-legs.shank_length!r}")
    return urdf


def longer_thigh(spec: RobotSpec, dz: float = 0.01) -> str:
    """HSR-IX's URDF (the closed form's layout) with each thigh ``dz`` [m] longer than the spec's."""
    urdf = generate_urdf(spec)
    for side in ("l", "r"):
        urdf = edit_joint(urdf, f"{side}_knee", xyz=f"0 0 {-(spec.legs.thigh_length + dz)!r}")
    return urdf


def offset_hip(spec: RobotSpec, dx: float = 0.01) -> str:
    """HSR-IX's URDF with each hip roll joint ``dx`` [m] ahead of its hip yaw joint."""
    urdf = generate_urdf(spec)
    for side in ("l", "r"):
        urdf = edit_joint(urdf, f"{side}_hip_roll", xyz=f"{dx!r} 0 0")
    return urdf


def model_of(urdf: str, spec: RobotSpec) -> pin.Model:
    """The pinocchio model of ``urdf`` (free-flyer root) with the sole frames ``l_sole``/``r_sole``
    placed as :class:`hsrwalk.robot.model.RobotModel` places them."""
    model = pin.buildModelFromXML(urdf, pin.JointModelFreeFlyer())
    placement = pin.SE3(
        np.eye(3), np.array([spec.legs.foot.ankle_x_offset, 0.0, -spec.legs.ankle_height])
    )
    for side in ("l", "r"):
        joint = model.getJointId(f"{side}_ankle_roll")
        foot = model.getFrameId(f"{side}_foot")
        model.addFrame(pin.Frame(f"{side}_sole", joint, foot, placement, pin.FrameType.OP_FRAME))
    return model


def sole_fk(model: pin.Model, side: str, q6: np.ndarray, p_base: np.ndarray, R_base: np.ndarray):
    """The world pose (position [m], rotation) of leg ``side``'s sole at its angles ``q6`` [rad],
    the base at (p_base, R_base): pinocchio's forward kinematics."""
    data = model.createData()
    q = pin.neutral(model)
    for name, angle in zip(joints(side), q6, strict=True):
        q[model.joints[model.getJointId(name)].idx_q] = angle
    pin.framesForwardKinematics(model, data, q)
    placement = data.oMf[model.getFrameId(f"{side}_sole")]
    return p_base + R_base @ placement.translation, R_base @ placement.rotation


def hip_ankle_distance(model: pin.Model, chain, side: str, q6: np.ndarray) -> float:
    """|H - K| [m] by pinocchio's FK at leg ``side``'s angles ``q6`` [rad]: the chain's hip centre
    in joint 2 (hip's last), its ankle centre in joint 4 (ankle's first)."""
    data = model.createData()
    q = pin.neutral(model)
    for name, angle in zip(joints(side), q6, strict=True):
        q[model.joints[model.getJointId(name)].idx_q] = angle
    pin.forwardKinematics(model, data, q)
    names = joints(side)
    H = data.oMi[model.getJointId(names[2])].act(chain.hip)
    K = data.oMi[model.getJointId(names[4])].act(chain.ankle)
    return float(np.linalg.norm(H - K))
