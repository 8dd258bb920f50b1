"""Footprint geometry: sole rectangles, hulls and distances against analytic values."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.geometry import convex_hull, distance_outside, outside_support, sole_corners

L, W = 0.10, 0.06


@given(st.lists(st.tuples(st.floats(-1, 1), st.floats(-1, 1)), min_size=3, max_size=30))
def test_hull_contains_its_points(pts):
    """Every input point lies inside (or on) the hull, and every hull vertex is an input point."""
    P = np.array(pts)
    hull = convex_hull(P)
    if len(hull) < 3:
        return
    for p in P:
        assert distance_outside(p, hull) < 1e-9
    # each vertex is an input point on the hull's 1e-12 m grid
    assert all(min(abs(x - px) + abs(y - py) for px, py in pts) <= 2e-12 for x, y in hull)


@given(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-math.pi, math.pi))
def test_sole_corners_are_a_rectangle(cx, cy, yaw):
    """The corners are L x W apart, counter-clockwise, centred on (cx, cy)."""
    c = sole_corners(cx, cy, yaw, L, W)
    assert np.allclose(c.mean(axis=0), [cx, cy], atol=1e-12)
    assert np.linalg.norm(c[0] - c[1]) == pytest.approx(L)
    assert np.linalg.norm(c[1] - c[2]) == pytest.approx(W)
    area = 0.5 * sum(c[i, 0] * c[i - 3, 1] - c[i - 3, 0] * c[i, 1] for i in range(4))
    assert area == pytest.approx(L * W)  # positive: counter-clockwise


def test_outside_one_sole_is_the_rectangle_distance():
    """Beyond a corner the distance is Euclidean to the corner; beside an edge, to the edge."""
    foot = [(0.0, 0.0, 0.0)]
    assert outside_support(np.array([L / 2 + 0.03, W / 2 + 0.04]), foot, L, W) == pytest.approx(
        0.05
    )
    assert outside_support(np.array([0.0, -W / 2 - 0.01]), foot, L, W) == pytest.approx(0.01)
    assert outside_support(np.array([0.01, 0.01]), foot, L, W) == 0.0


def test_double_support_polygon_spans_the_gap():
    """Between two side-by-side soles the ZMP is inside the support polygon; in front, it is out by
    exactly its distance to the front edge, and a diagonal stance measures to the hull's edge."""
    feet = [(0.0, 0.05, 0.0), (0.0, -0.05, 0.0)]
    assert outside_support(np.array([0.0, 0.0]), feet, L, W) == 0.0
    assert outside_support(np.array([L / 2 + 0.02, 0.0]), feet, L, W) == pytest.approx(0.02)
    stagger = [(0.04, 0.05, 0.0), (-0.04, -0.05, 0.0)]
    assert outside_support(np.array([0.0, 0.0]), stagger, L, W) == 0.0
    # the hull's diagonal edge joins the front-right corners, counter-clockwise from the right sole's
    # (0.01, -0.08) to the left sole's (0.09, 0.02); a point beyond it is out by its distance to it
    a, b = np.array([0.01, -0.08]), np.array([0.09, 0.02])
    p = np.array([0.06, -0.06])
    n = np.array([(b - a)[1], -(b - a)[0]]) / np.linalg.norm(b - a)
    assert outside_support(p, stagger, L, W) == pytest.approx(float(np.dot(p - a, n)))


@given(
    st.floats(-0.04, 0.04), st.floats(-0.02, 0.02), st.floats(-math.pi, math.pi),
    st.floats(-math.pi, math.pi),
)  # fmt: skip
def test_ray_exit_lands_on_the_edge(px, py, yaw, heading):
    """From a point inside a sole, the ray leaves it at a point on its boundary: that point is
    inside (distance 0) and a millimetre further along is outside by about the ray's slant."""
    from hsrwalk.geometry import ray_exit

    hull = convex_hull(sole_corners(0.0, 0.0, yaw, L, W))
    x, y = px * math.cos(yaw) - py * math.sin(yaw), px * math.sin(yaw) + py * math.cos(yaw)
    ux, uy = math.cos(heading), math.sin(heading)
    t = ray_exit(x, y, ux, uy, hull, len(hull))
    assert t > 0
    assert distance_outside((x + t * ux, y + t * uy), hull) < 1e-12
    assert distance_outside((x + (t + 1e-3) * ux, y + (t + 1e-3) * uy), hull) > 0


def test_ray_exit_of_a_square_and_its_signs():
    """The unit square from its centre: 0.5 along each axis, √2 / 2 along a diagonal; behind the
    square, negative; a line that misses it, NaN."""
    from hsrwalk.geometry import ray_exit

    sq = convex_hull(np.array([[0, 0], [1, 0], [1, 1], [0, 1]], dtype=float))
    assert ray_exit(0.5, 0.5, 1.0, 0.0, sq, 4) == pytest.approx(0.5)
    assert ray_exit(0.5, 0.5, 0.0, -1.0, sq, 4) == pytest.approx(0.5)
    r = math.sqrt(0.5)
    assert ray_exit(0.5, 0.5, r, r, sq, 4) == pytest.approx(r)
    assert ray_exit(2.0, 0.5, 1.0, 0.0, sq, 4) == pytest.approx(-1.0)
    assert ray_exit(-1.0, 0.5, 1.0, 0.0, sq, 4) == pytest.approx(2.0)
    assert math.isnan(ray_exit(0.5, 2.0, 1.0, 0.0, sq, 4))


@given(st.floats(-0.2, 0.2), st.floats(-0.2, 0.2))
def test_nearest_in_polygon_is_the_projection(x, y):
    """The nearest point of a sole is the point itself inside it, else a point of its boundary
    no farther than any of 4000 points spread along the boundary."""
    from hsrwalk.geometry import nearest_in_polygon

    hull = convex_hull(sole_corners(0.01, -0.02, 0.3, L, W))
    out = np.empty(2)
    nearest_in_polygon(x, y, hull, len(hull), out)
    assert distance_outside(out, hull) < 1e-12
    if distance_outside((x, y), hull) == 0:
        assert (out[0], out[1]) == (x, y)
        return
    s = np.linspace(0, 1, 1000)[:, None]
    edges = [hull[i] + s * (hull[(i + 1) % 4] - hull[i]) for i in range(4)]
    brute = np.min(np.hypot(*(np.vstack(edges) - [x, y]).T))
    assert math.hypot(x - out[0], y - out[1]) <= brute + 1e-12
