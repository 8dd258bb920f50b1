"""Physically impossible numbers in a URDF or MJCF, refused before any parser or engine sees them.

The engines would explode on them or silently fix them. :func:`check_physics` reads the file's
text (the main file; an MJCF's ``<include>`` files are read by the parser alone): a NaN or infinite
number anywhere, a negative mass, a negative principal moment, a joint whose lower limit lies above
its upper one. :func:`check_body` checks each body the engines simulate (the torso with everything
locked to it, each leg link): a positive mass, a positive definite inertia within the triangle
inequality (no moment larger than the other two together). A massless frame link, or an arm link
whose moments break the triangle inequality, is harmless in the file: it is fused into a body
before any engine sees it. Each raises one line naming the link or joint and the value.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from hsrwalk.errors import RobotImportError

#: Relative slack of positive definiteness (files round their moments) [1].
INERTIA_TOL = 1e-6
#: Relative slack of the triangle inequality (a thin rod's I_yy + I_zz = I_xx exactly; files
#: round) [1].
TRIANGLE_TOL = 1e-3


def check_physics(path: Path, is_mjcf: bool) -> None:
    """Refuse the file at ``path`` if a number in it is impossible (see the module's docstring).

    Raises:
        RobotImportError: Naming the element, its name and the value. An unreadable XML file is
            left to the parser (its own message).
    """
    try:
        root = ET.parse(path).getroot()
    except (ET.ParseError, OSError):
        return
    _finite(root, path)
    if is_mjcf:
        _mjcf(root)
    else:
        _urdf(root)


def _finite(root: ET.Element, path: Path) -> None:
    """Every number of every attribute finite."""
    for element in root.iter():
        for key, text in element.attrib.items():
            for word in text.replace(",", " ").split():
                try:
                    value = float(word)
                except ValueError:
                    continue
                if not math.isfinite(value):
                    raise RobotImportError(
                        f"robot.description: <{element.tag} name={_name(element)!r}> {key}="
                        f"{text!r} is not a finite number in {path.name}"
                    )


def _name(element: ET.Element) -> str:
    return element.get("name") or "(unnamed)"


def _urdf(root: ET.Element) -> None:
    for link in root.iter("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        mass = inertial.find("mass")
        m = float(mass.get("value", "0")) if mass is not None else 0.0
        inertia = inertial.find("inertia")
        keys = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
        i = [float(inertia.get(k, "0")) for k in keys] if inertia is not None else [0.0] * 6
        matrix = np.array([[i[0], i[1], i[2]], [i[1], i[3], i[4]], [i[2], i[4], i[5]]])
        _body("link", _name(link), m, matrix)
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        if limit is not None and joint.get("type") in ("revolute", "prismatic"):
            _range(
                "joint",
                _name(joint),
                float(limit.get("lower", "0")),
                float(limit.get("upper", "0")),
            )


def _mjcf(root: ET.Element) -> None:
    for body in root.iter("body"):
        inertial = body.find("inertial")
        if inertial is None:
            continue
        m = float(inertial.get("mass", "0"))
        if inertial.get("fullinertia"):
            xx, yy, zz, xy, xz, yz = (float(v) for v in inertial.get("fullinertia", "").split())
            matrix = np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]])
        else:
            diag = [float(v) for v in (inertial.get("diaginertia") or "0 0 0").split()]
            matrix = np.diag(diag)
        _body("body", _name(body), m, matrix)
    for joint in root.iter("joint"):
        text = joint.get("range")
        if text and joint.get("limited", "auto") != "false":
            lo, hi = (float(v) for v in text.split()[:2])
            _range("joint", _name(joint), lo, hi)


def _body(kind: str, name: str, mass: float, inertia: np.ndarray) -> None:
    """A file body's mass not negative, its inertia not negative (a massless frame link and a point
    mass are common and harmless: they fuse into their parent)."""
    if mass < 0.0:
        raise RobotImportError(
            f"robot.description: {kind} {name} has mass {mass:g} kg, it must be positive"
        )
    moments = np.linalg.eigvalsh(inertia)
    scale = max(float(np.max(np.abs(moments))), 1e-300)
    if moments[0] < -INERTIA_TOL * scale:
        raise RobotImportError(
            f"robot.description: {kind} {name}'s inertia is not positive definite (principal "
            f"moments {_moments(moments)} kg*m^2)"
        )


def check_body(name: str, mass: float, inertia: np.ndarray) -> None:
    """A body the engines simulate (the torso with all locked to it, a leg link): its mass
    positive, its inertia positive definite and within the triangle inequality.

    Raises:
        RobotImportError: Naming the link and the value.
    """
    if not mass > 0.0:
        raise RobotImportError(
            f"robot.description: link {name} has mass {mass:g} kg (with every link fixed to it), "
            "it must be positive"
        )
    moments = np.linalg.eigvalsh(inertia)
    scale = max(float(np.max(np.abs(moments))), 1e-300)
    if moments[0] <= INERTIA_TOL * scale:
        raise RobotImportError(
            f"robot.description: link {name}'s inertia (with every link fixed to it) is not "
            f"positive definite (principal moments {_moments(moments)} kg*m^2)"
        )
    if moments[0] + moments[1] < moments[2] * (1.0 - TRIANGLE_TOL):
        raise RobotImportError(
            f"robot.description: link {name}'s inertia (with every link fixed to it) breaks the "
            f"triangle inequality ({moments[0]:.3g} + {moments[1]:.3g} < {moments[2]:.3g} kg*m^2)"
        )


def _moments(m: np.ndarray) -> str:
    return ", ".join(f"{v:.3g}" for v in m)


def _range(kind: str, name: str, lower: float, upper: float) -> None:
    if lower > upper:
        raise RobotImportError(
            f"robot.description: {kind} {name}'s lower limit {lower:g} is above its upper "
            f"limit {upper:g}"
        )
