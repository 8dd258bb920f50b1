"""The ground's heights: one grid of heights per terrain spec, which both engines build their ground
from (PyBullet a ``GEOM_HEIGHTFIELD``, MuJoCo an ``hfield``).

A :class:`HeightGrid` holds heights at the nodes of a regular grid, node ``(i, j)`` at
``(x0 + i * resolution, y0 + j * resolution)``. Between the nodes each engine triangulates the cells
its own way, so the surface is the grid's to within the heights' spread over a cell
(:meth:`HeightGrid.cell_spread`). Flat ground (and every terrain whose heights are all 0) has no
grid: the engines keep their plane, so that such a walk is bit for bit a flat one.

- ``rough``: white noise (seeded) smoothed by a Gaussian of ``correlation_length``, scaled so that
  the largest height magnitude is ``amplitude``, and faded in along x from 0 where the robot stands
  (x < :data:`CLEAR_START`) over one correlation length, so that it starts on level ground;
- ``slope``: ``x tan(theta)`` (``sagittal``) or ``y tan(theta)`` (``lateral``); the grid keeps
  the plane it samples (:attr:`HeightGrid.plane`), which MuJoCo builds as an inclined plane (its
  ``hfield`` collides a pad sphere with each triangular prism the pad touches, so that a pad on a
  shared edge gets two contacts and an edge's normal: the slope check's m g cos(theta) is then
  1 % off at 12 degrees);
- ``step``: 0 before ``distance`` along x and ``height`` from the first node at or past it on.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.ndimage import gaussian_filter

from hsrwalk.spec.disturbance import (
    DisturbanceSpec,
    GridSpec,
    RoughTerrain,
    SlopeTerrain,
    StepTerrain,
)

Vec = NDArray[np.float64]
#: Rough ground is level for x below this (where the robot stands before it walks) [m].
CLEAR_START = 0.1


@dataclass(frozen=True)
class HeightGrid:
    """Ground heights at the nodes of a regular grid.

    Attributes:
        heights: Heights (nx, ny) [m], x index first.
        x0: x of node (0, 0) [m].
        y0: y of node (0, 0) [m].
        resolution: Node spacing in x and y [m].
        plane: (h0 [m], gx [1], gy [1]) when the heights are the plane ``h0 + gx x + gy y``
            (a slope), else None.
    """

    heights: Vec
    x0: float
    y0: float
    resolution: float
    plane: tuple[float, float, float] | None = None

    @property
    def shape(self) -> tuple[int, int]:
        """Nodes along x and y."""
        nx, ny = self.heights.shape
        return int(nx), int(ny)

    @property
    def half_extent(self) -> tuple[float, float]:
        """Half the grid's extent in x and y [m]."""
        nx, ny = self.shape
        return (nx - 1) * self.resolution / 2, (ny - 1) * self.resolution / 2

    @property
    def centre(self) -> tuple[float, float]:
        """The grid's centre (x, y) [m]."""
        hx, hy = self.half_extent
        return self.x0 + hx, self.y0 + hy

    def _cell(self, x: float, y: float) -> tuple[int, int, float, float]:
        nx, ny = self.shape
        u, v = (x - self.x0) / self.resolution, (y - self.y0) / self.resolution
        i, j = min(max(math.floor(u), 0), nx - 2), min(max(math.floor(v), 0), ny - 2)
        return i, j, u - i, v - j

    def height_at(self, x: float, y: float) -> float:
        """The bilinear interpolation of the heights at (x, y) [m] (clamped to the grid)."""
        i, j, a, b = self._cell(x, y)
        h = self.heights
        low = (1 - a) * h[i, j] + a * h[i + 1, j]
        high = (1 - a) * h[i, j + 1] + a * h[i + 1, j + 1]
        return float((1 - b) * low + b * high)

    def cell_spread(self, x: float, y: float) -> float:
        """The spread (max - min) of the four heights of the cell holding (x, y) [m]: how far
        any triangulation of the cell may lie from :meth:`height_at`."""
        i, j, _, _ = self._cell(x, y)
        cell = self.heights[i : i + 2, j : j + 2]
        return float(cell.max() - cell.min())


def _nodes(g: GridSpec) -> tuple[Vec, Vec]:
    """The nodes' x and y coordinates [m]."""
    nx, ny = g.shape
    step = np.float64(g.resolution)
    return g.x_min + step * np.arange(nx, dtype=np.float64), -g.width / 2 + step * np.arange(
        ny, dtype=np.float64
    )


def _rough(t: RoughTerrain, x: Vec, y: Vec) -> Vec:
    rng = np.random.default_rng(t.seed)
    noise = rng.standard_normal((x.size, y.size))
    field = gaussian_filter(noise, t.correlation_length / t.resolution, mode="wrap")
    fade = np.clip((x - CLEAR_START) / t.correlation_length, 0.0, 1.0)
    field = field * (fade * fade * (3 - 2 * fade))[:, None]
    top = float(np.max(np.abs(field)))
    return field * (t.amplitude / top) if top > 0 else field


def _heights(g: GridSpec) -> Vec:
    x, y = _nodes(g)
    if isinstance(g, RoughTerrain):
        return _rough(g, x, y)
    if isinstance(g, SlopeTerrain):
        tan = math.tan(math.radians(g.angle_deg))
        along = x[:, None] if g.axis == "sagittal" else y[None, :]
        return np.broadcast_to(tan * along, (x.size, y.size)).copy()
    assert isinstance(g, StepTerrain)
    return np.broadcast_to(
        np.where(x >= g.distance, g.height, 0.0)[:, None], (x.size, y.size)
    ).copy()


def height_grid(d: DisturbanceSpec) -> HeightGrid | None:
    """The grid of the spec's terrain, or None for flat ground (every height 0)."""
    t = d.terrain
    if d.flat or not isinstance(t, GridSpec):
        return None
    plane = None
    if isinstance(t, SlopeTerrain):
        tan = math.tan(math.radians(t.angle_deg))
        plane = (0.0, tan, 0.0) if t.axis == "sagittal" else (0.0, 0.0, tan)
    return HeightGrid(_heights(t), t.x_min, -t.width / 2, t.resolution, plane)


def ground_plane(
    grid: HeightGrid, x: tuple[float, float], y: tuple[float, float]
) -> tuple[float, float, float]:
    """The least-squares plane ``h = h0 + gx x + gy y`` of the grid's nodes in a rectangle.

    Args:
        grid: The heights.
        x: The rectangle's x range [m].
        y: Its y range [m].

    Returns:
        (h0 [m], gx [1], gy [1]).
    """
    nx, ny = grid.shape
    xs = grid.x0 + grid.resolution * np.arange(nx)
    ys = grid.y0 + grid.resolution * np.arange(ny)
    i = (xs >= x[0]) & (xs <= x[1])
    j = (ys >= y[0]) & (ys <= y[1])
    X, Y = np.meshgrid(xs[i], ys[j], indexing="ij")
    H = grid.heights[np.ix_(i, j)]
    A = np.column_stack([np.ones(X.size), X.ravel(), Y.ravel()])
    (h0, gx, gy), *_ = np.linalg.lstsq(A, H.ravel(), rcond=None)
    return float(h0), float(gx), float(gy)
