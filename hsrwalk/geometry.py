"""Planar geometry of footprints: sole rectangles, convex hulls, point-in-polygon."""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import NDArray

Vec = NDArray[np.float64]


Point = tuple[float, float]


def _corners(cx: float, cy: float, yaw: float, length: float, width: float) -> list[Point]:
    c, s = math.cos(yaw), math.sin(yaw)
    hl, hw = length / 2, width / 2
    return [
        (lx * c - ly * s + cx, lx * s + ly * c + cy)
        for lx, ly in ((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))
    ]


def sole_corners(cx: float, cy: float, yaw: float, length: float, width: float) -> Vec:
    """The four corners (counter-clockwise) of a sole rectangle centred at (cx, cy) [m]."""
    return np.array(_corners(cx, cy, yaw, length, width))


def _cross(o: Point, a: Point, b: Point) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _hull(points: list[Point]) -> list[Point]:
    """Andrew's monotone chain on points rounded to 1e-12 m (so that touching corners merge)."""
    pts = sorted({(round(x, 12), round(y, 12)) for x, y in points})
    if len(pts) <= 2:
        return pts
    lower: list[Point] = []
    for p in pts:
        while len(lower) >= 2 and _cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[Point] = []
    for p in reversed(pts):
        while len(upper) >= 2 and _cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def convex_hull(points: Vec) -> Vec:
    """Convex hull of 2-D points, counter-clockwise (Andrew's monotone chain)."""
    return np.array(_hull([(float(x), float(y)) for x, y in points]))


def _distance_outside(x: float, y: float, hull: Sequence[Point]) -> float:
    n = len(hull)
    worst = -math.inf
    for i in range(n):
        (ax, ay), (bx, by) = hull[i], hull[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        # outward normal (ey, -ex) / |e| for a counter-clockwise hull
        worst = max(worst, ((x - ax) * ey - (y - ay) * ex) / math.hypot(ex, ey))
    return max(worst, 0.0)


def distance_outside(point: Vec, hull: Vec) -> float:
    """How far ``point`` lies outside the convex polygon ``hull`` (0 inside) [m]."""
    return _distance_outside(
        float(point[0]), float(point[1]), [(float(x), float(y)) for x, y in hull]
    )


def _outside_sole(
    point: Sequence[float], foot: tuple[float, float, float], length: float, width: float
) -> float:
    cx, cy, yaw = foot
    c, s = math.cos(yaw), math.sin(yaw)
    dx, dy = point[0] - cx, point[1] - cy
    u, v = c * dx + s * dy, -s * dx + c * dy
    return math.hypot(max(abs(u) - length / 2, 0.0), max(abs(v) - width / 2, 0.0))


def outside_support(
    point: Sequence[float], feet: list[tuple[float, float, float]], length: float, width: float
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
    hull = _support_hull(
        tuple((float(x), float(y), float(yaw)) for x, y, yaw in feet), length, width
    )
    return _distance_outside(float(point[0]), float(point[1]), hull)


@functools.lru_cache(maxsize=64)
def _support_hull(
    feet: tuple[tuple[float, float, float], ...], length: float, width: float
) -> tuple[Point, ...]:
    # cached: the soles stay put for a whole double support
    return tuple(_hull([c for x, y, yaw in feet for c in _corners(x, y, yaw, length, width)]))
