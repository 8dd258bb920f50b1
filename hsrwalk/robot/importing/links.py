"""A URDF's collision geometry read link by link: each link's points (the corners of its shapes'
bounding boxes) in the link's frame, for sizing a sole.

Primitives (box, cylinder, sphere) are read from the text; meshes by coal (the loader pinocchio
uses). A mesh that cannot be read costs its own shape only, with a warning naming the link and the
file (on the ``hsrwalk`` logger): the feet's boxes survive an unreadable arm mesh.
"""

from __future__ import annotations

import logging
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

Vec = NDArray[np.float64]

LOG = logging.getLogger("hsrwalk")
#: The prefix of a path inside a package.
PACKAGE_URL = "package://"


def link_points(path: Path, package_dirs: list[str]) -> dict[str, list[Vec]]:
    """Per link of the URDF at ``path``, the corners of its collision shapes' bounding boxes in
    the link's frame [m] (links without readable collision geometry absent)."""
    root = ET.parse(path).getroot()
    out: dict[str, list[Vec]] = {}
    for link in root.iter("link"):
        name = str(link.get("name"))
        for collision in link.iter("collision"):
            corners = _shape(collision, name, path, package_dirs)
            if corners is not None:
                out.setdefault(name, []).extend(_placed(collision, corners))
    return out


def _placed(collision: ET.Element, corners: list[Vec]) -> list[Vec]:
    """``corners`` moved by the collision's ``origin``."""
    origin = collision.find("origin")
    xyz = _floats(origin.get("xyz") if origin is not None else None, 3)
    rpy = _floats(origin.get("rpy") if origin is not None else None, 3)
    place = pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(xyz))
    return [np.asarray(place.act(c), dtype=np.float64) for c in corners]


def _floats(text: str | None, n: int, default: float = 0.0) -> list[float]:
    return [float(v) for v in text.split()] if text else [default] * n


def _shape(
    collision: ET.Element, link: str, path: Path, package_dirs: list[str]
) -> list[Vec] | None:
    """The bounding-box corners of a collision's geometry in its own frame, or None."""
    geometry = collision.find("geometry")
    if geometry is None or len(geometry) == 0:
        return None
    shape = geometry[0]
    if shape.tag == "box":
        half = np.array(_floats(shape.get("size"), 3)) / 2
        return corners(-half, half)
    if shape.tag == "cylinder":
        r, h = float(shape.get("radius", "0")), float(shape.get("length", "0"))
        return corners(np.array([-r, -r, -h / 2]), np.array([r, r, h / 2]))
    if shape.tag == "sphere":
        r = float(shape.get("radius", "0"))
        return corners(-np.full(3, r), np.full(3, r))
    if shape.tag == "mesh":
        return _mesh(shape, link, path, package_dirs)
    return None


def _mesh(shape: ET.Element, link: str, path: Path, package_dirs: list[str]) -> list[Vec] | None:
    """A mesh's bounding-box corners (scaled), or None with a warning where coal cannot read it."""
    import coal

    name = str(shape.get("filename", ""))
    file = _mesh_file(name, path, package_dirs)
    scale = np.array(_floats(shape.get("scale"), 3, 1.0))
    try:
        if file is None:
            raise ValueError("not found")
        mesh = coal.MeshLoader().load(str(file), np.ones(3))
        mesh.computeLocalAABB()
    except (ValueError, RuntimeError):
        LOG.warning(
            f"link {link}: cannot read its collision mesh {name}; the link is sized without it"
        )
        return None
    lo, hi = np.asarray(mesh.aabb_local.min_), np.asarray(mesh.aabb_local.max_)
    return [c * scale for c in corners(lo, hi)]


def _mesh_file(name: str, path: Path, package_dirs: list[str]) -> Path | None:
    """The file of a mesh filename: package:// over ``package_dirs``, file://, or relative to the
    URDF."""
    if name.startswith(PACKAGE_URL):
        package, _, rest = name.removeprefix(PACKAGE_URL).partition("/")
        for d in map(Path, package_dirs):
            for candidate in (d / package / rest, d / rest):
                if candidate.is_file():
                    return candidate
        return None
    file = Path(name.removeprefix("file://"))
    file = file if file.is_absolute() else path.parent / file
    return file if file.is_file() else None


def corners(lo: Vec, hi: Vec) -> list[Vec]:
    """The eight corners of the box [lo, hi]."""
    return [
        np.array([x, y, z]) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])
    ]
