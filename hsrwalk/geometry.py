"""Planar geometry of footprints: sole rectangles, convex hulls, point-in-polygon."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]


def sole_corners(cx: float, cy: float, yaw: float, length: float, width: float) -> Vec:
    """The four corners (counter-clockwise) of a sole rectangle centred at (cx, cy) [m]."""
    c, s = math.cos(yaw), math.sin(yaw)
    local = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * [length / 2, width / 2]
    return np.asarray(local @ np.array([[c, s], [-s, c]]) + [cx, cy])


def convex_hull(points: Vec) -> Vec:
    """Convex hull of 2-D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted({(float(x), float(y)) for x, y in np.round(points, 12)})
    if len(pts) <= 2:
        return np.array(pts)

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def distance_outside(point: Vec, hull: Vec) -> float:
    """How far ``point`` lies outside the convex polygon ``hull`` (0 inside) [m]."""
    n = len(hull)
    worst = -math.inf
    for i in range(n):
        a, b = hull[i], hull[(i + 1) % n]
        edge = b - a
        normal = np.array([edge[1], -edge[0]]) / math.hypot(edge[0], edge[1])  # outward for CCW
        worst = max(worst, float(np.dot(point - a, normal)))
    return max(worst, 0.0)


def _outside_sole(
    point: Vec, foot: tuple[float, float, float], length: float, width: float
) -> float:
    cx, cy, yaw = foot
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = point[0] - cx, point[1] - cy
    u, v = c * dx + s * dy, -s * dx + c * dy
    return math.hypot(max(abs(u) - length / 2, 0.0), max(abs(v) - width / 2, 0.0))


def outside_support(
    point: Vec, feet: list[tuple[float, float, float]], length: float, width: float
) -> float:
    """Distance of a ZMP ``point`` outside the support polygon of the soles ``feet`` [m].

    Args:
        point: (x, y) [m].
        feet: (x, y, yaw) of each sole on the ground.
        length: Sole length [m].
        width: Sole width [m].
    """
    dists = [_outside_sole(point, f, length, width) for f in feet]
    if len(feet) == 1 or min(dists) == 0.0:
        return dists[0] if len(feet) == 1 else 0.0
    corners = np.vstack([sole_corners(x, y, yaw, length, width) for x, y, yaw in feet])
    return distance_outside(np.asarray(point[:2]), convex_hull(corners))
