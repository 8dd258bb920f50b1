"""Planar geometry of footprints: sole rectangles, convex hulls, point-in-polygon."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numba import njit
from numpy.typing import NDArray

Vec = NDArray[np.float64]


@njit(cache=True)
def corners_into(foot: Vec, length: float, width: float, out: Vec) -> None:
    """The four corners (counter-clockwise) of the sole rectangle at ``foot`` (x, y [m], yaw
    [rad]) into ``out`` (4, 2) [m]."""
    c, s = math.cos(foot[2]), math.sin(foot[2])
    hl, hw = length / 2, width / 2
    for j, (lx, ly) in enumerate(((hl, hw), (-hl, hw), (-hl, -hw), (hl, -hw))):
        out[j, 0], out[j, 1] = lx * c - ly * s + foot[0], lx * s + ly * c + foot[1]


def sole_corners(cx: float, cy: float, yaw: float, length: float, width: float) -> Vec:
    """The four corners (counter-clockwise) of a sole rectangle centred at (cx, cy) [m]."""
    out = np.empty((4, 2))
    corners_into(np.array([cx, cy, yaw], dtype=np.float64), length, width, out)
    return out


#: Hull corners are snapped to a grid of 1 / SNAP m, so that touching corners of two soles merge.
SNAP = 1e12


@njit(cache=True)
def _snap(v: float) -> float:
    """``v`` [m] rounded to 12 decimals (as ``round(v, 12)`` but for ties; the same bits compiled
    or not)."""
    return math.floor(v * SNAP + 0.5) / SNAP


@njit(cache=True)
def _cross(ox: float, oy: float, ax: float, ay: float, bx: float, by: float) -> float:
    return (ax - ox) * (by - oy) - (ay - oy) * (bx - ox)


@njit(cache=True)
def hull_into(points: Vec, hull: Vec) -> int:
    """Andrew's monotone chain: the convex hull of ``points`` (n, 2), snapped to :data:`SNAP`,
    counter-clockwise into ``hull`` (at least (n + 1, 2)); returns its number of corners."""
    n = points.shape[0]
    pts = np.empty((n, 2))
    for i in range(n):
        pts[i, 0], pts[i, 1] = _snap(points[i, 0]), _snap(points[i, 1])
    for i in range(1, n):  # insertion sort by (x, y)
        j = i
        while j > 0 and (pts[j - 1, 0], pts[j - 1, 1]) > (pts[j, 0], pts[j, 1]):
            a0, a1 = pts[j - 1, 0], pts[j - 1, 1]
            pts[j - 1, 0], pts[j - 1, 1], pts[j, 0], pts[j, 1] = pts[j, 0], pts[j, 1], a0, a1
            j -= 1
    m = 0  # distinct points
    for i in range(n):
        if m == 0 or pts[i, 0] != pts[m - 1, 0] or pts[i, 1] != pts[m - 1, 1]:
            pts[m, 0], pts[m, 1] = pts[i, 0], pts[i, 1]
            m += 1
    if m <= 2:
        hull[:m] = pts[:m]
        return m
    k = 0
    for sweep in range(2):
        start = k
        for i in range(m):
            j = i if sweep == 0 else m - 1 - i
            px, py = pts[j, 0], pts[j, 1]
            while (
                k - start >= 2
                and _cross(hull[k - 2, 0], hull[k - 2, 1], hull[k - 1, 0], hull[k - 1, 1], px, py)
                <= 0
            ):
                k -= 1
            hull[k, 0], hull[k, 1] = px, py
            k += 1
        k -= 1  # each chain's last point starts the other
    return k


def convex_hull(points: Vec) -> Vec:
    """Convex hull of 2-D points, counter-clockwise (Andrew's monotone chain, :func:`hull_into`)."""
    pts = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    hull = np.empty((len(pts) + 1, 2))
    return hull[: hull_into(pts, hull)].copy()


@njit(cache=True)
def polygon_distance(x: float, y: float, hull: Vec, n: int) -> float:
    """How far (x, y) lies outside the convex polygon ``hull[:n]`` (counter-clockwise; 0 inside)
    [m]."""
    worst = -math.inf
    for i in range(n):
        j = (i + 1) % n
        ax, ay = hull[i, 0], hull[i, 1]
        ex, ey = hull[j, 0] - ax, hull[j, 1] - ay
        # outward normal (ey, -ex) / |e| for a counter-clockwise hull
        worst = max(worst, ((x - ax) * ey - (y - ay) * ex) / math.sqrt(ex * ex + ey * ey))
    return max(worst, 0.0)


def distance_outside(point: Vec, hull: Vec) -> float:
    """How far ``point`` lies outside the convex polygon ``hull`` (0 inside) [m]."""
    h = np.ascontiguousarray(hull, dtype=np.float64).reshape(-1, 2)
    return float(polygon_distance(float(point[0]), float(point[1]), h, len(h)))


@njit(cache=True)
def sole_distance(x: float, y: float, foot: Vec, length: float, width: float) -> float:
    """How far (x, y) lies outside the sole rectangle at ``foot`` (x, y [m], yaw [rad]) [m]."""
    c, s = math.cos(foot[2]), math.sin(foot[2])
    dx, dy = x - foot[0], y - foot[1]
    u, v = c * dx + s * dy, -s * dx + c * dy
    a, b = max(abs(u) - length / 2, 0.0), max(abs(v) - width / 2, 0.0)
    return math.sqrt(a * a + b * b)


@njit(cache=True)
def support_distance(x: float, y: float, feet: Vec, on: Vec, length: float, width: float) -> float:
    """How far the ZMP (x, y) lies outside the support polygon of the soles on the ground [m].

    Args:
        x, y: The ZMP [m].
        feet: Each sole's (x, y [m], yaw [rad]), (n, 3).
        on: Whether each sole is on the ground (n,).
        length: Sole length [m].
        width: Sole width [m].

    Returns:
        The distance to the one sole on the ground; with several, 0 inside any of them, else the
        distance to their convex hull; 0 with none (a plan always has one).
    """
    n, best, count = feet.shape[0], math.inf, 0
    for i in range(n):
        if on[i]:
            best = min(best, sole_distance(x, y, feet[i], length, width))
            count += 1
    if count <= 1 or best == 0.0:
        return best if count == 1 else 0.0
    corners = np.empty((4 * count, 2))
    k = 0
    for i in range(n):
        if on[i]:
            corners_into(feet[i], length, width, corners[k : k + 4])
            k += 4
    hull = np.empty((4 * count + 1, 2))
    return polygon_distance(x, y, hull, hull_into(corners, hull))


def outside_support(
    point: Sequence[float], feet: list[tuple[float, float, float]], length: float, width: float
) -> float:
    """Distance of a ZMP ``point`` outside the support polygon of the soles ``feet`` [m]
    (:func:`support_distance`).

    Args:
        point: (x, y) [m].
        feet: (x, y, yaw) of each sole on the ground.
        length: Sole length [m].
        width: Sole width [m].
    """
    f = np.array(feet, dtype=np.float64).reshape(-1, 3)
    on = np.ones(len(f))
    return float(support_distance(float(point[0]), float(point[1]), f, on, length, width))


@njit(cache=True)
def support_hull(feet: Vec, on: Vec, length: float, width: float, hull: Vec) -> int:
    """The support polygon of the soles on the ground: the convex hull of their corners into
    ``hull`` (at least (4 n + 1, 2)), counter-clockwise; returns its number of corners (0 with no
    sole on the ground).

    Args:
        feet: Each sole's (x, y [m], yaw [rad]), (n, 3).
        on: Whether each sole is on the ground (n,).
        length: Sole length [m].
        width: Sole width [m].
        hull: Out: the corners [m].
    """
    count = 0
    for i in range(feet.shape[0]):
        if on[i]:
            count += 1
    if count == 0:
        return 0
    corners = np.empty((4 * count, 2))
    k = 0
    for i in range(feet.shape[0]):
        if on[i]:
            corners_into(feet[i], length, width, corners[k : k + 4])
            k += 4
    return hull_into(corners, hull)


@njit(cache=True)
def ray_exit(x: float, y: float, ux: float, uy: float, hull: Vec, n: int) -> float:
    """How far along the unit direction (ux, uy) the line through (x, y) leaves the convex
    polygon ``hull[:n]`` (counter-clockwise) [m]: the largest t with (x, y) + t u in the polygon.

    Positive when the point is inside (the distance to the edge ahead), negative when the polygon
    lies wholly behind the point along u; NaN when the line misses the polygon (or n < 3).
    """
    if n < 3:
        return math.nan
    lo, hi = -math.inf, math.inf
    for i in range(n):
        j = (i + 1) % n
        ax, ay = hull[i, 0], hull[i, 1]
        ex, ey = hull[j, 0] - ax, hull[j, 1] - ay
        # inside: (p - a) . nout <= 0, nout = (ey, -ex)
        side = (x - ax) * ey - (y - ay) * ex
        rate = ux * ey - uy * ex
        if rate == 0.0:
            if side > 0.0:
                return math.nan
            continue
        t = -side / rate
        if rate > 0.0:
            hi = min(hi, t)
        else:
            lo = max(lo, t)
    return hi if lo <= hi else math.nan


@njit(cache=True)
def nearest_in_polygon(x: float, y: float, hull: Vec, n: int, out: Vec) -> None:
    """The point of the convex polygon ``hull[:n]`` (counter-clockwise) nearest to (x, y) into
    ``out`` (2,) [m]: (x, y) itself inside, else its projection on the nearest edge."""
    if n == 0:
        out[0], out[1] = x, y
        return
    if n >= 3 and polygon_distance(x, y, hull, n) == 0.0:
        out[0], out[1] = x, y
        return
    best = math.inf
    for i in range(n):
        j = (i + 1) % n if n > 1 else i
        ax, ay = hull[i, 0], hull[i, 1]
        ex, ey = hull[j, 0] - ax, hull[j, 1] - ay
        ee = ex * ex + ey * ey
        s = 0.0 if ee == 0.0 else min(max(((x - ax) * ex + (y - ay) * ey) / ee, 0.0), 1.0)
        px, py = ax + s * ex, ay + s * ey
        d = (x - px) * (x - px) + (y - py) * (y - py)
        if d < best:
            best, out[0], out[1] = d, px, py
