"""Where a walk plans to put its soles, and the terrain measured there.

The MWPG does not see the robot: its footholds depend on the command only, so they are known before
the walk (:func:`footholds`, from the walk's own pattern recorded with a zero lift). A foothold is a
sole rectangle (the robot spec's foot length and width, centred on the planned sole, turned by its
yaw) that some sample of the plan puts on the ground: the standing soles and each landing.

:func:`terrain_under` measures a terrain's heights at the grid nodes inside those rectangles (its
largest |h| and rms), :func:`walk_terrain` builds a walk's ground (a rough ground whose
``amplitude_of`` is ``footholds`` scaled so that the largest |h| under the soles is its amplitude),
and :func:`check_step` refuses a height step whose edge lies under a planned sole.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numpy.typing import NDArray

from hsrwalk.errors import SpecError
from hsrwalk.gait.tape import PatternRecorder
from hsrwalk.robot.inputs import robot_spec
from hsrwalk.sim.disturb.pushes import PushPlacer
from hsrwalk.sim.engines.terrain import HeightGrid, height_grid
from hsrwalk.sim.walk.setup import make_pattern, max_samples
from hsrwalk.spec.disturbance import RoughTerrain, StepTerrain
from hsrwalk.spec.walk import WalkSpec

Vec = NDArray[np.float64]
#: Two planned soles closer than this in x, y [m] and yaw [rad] are the same foothold.
SAME = 1e-9


class Footholds(NamedTuple):
    """A walk's planned sole rectangles.

    Attributes:
        poses: Each foothold's centre x, y [m] and yaw [rad], (n, 3), in the order planned.
        sides: Each foothold's side (0 left, 1 right), (n,).
        length: The soles' length (along their yaw) [m].
        width: Their width [m].
    """

    poses: Vec
    sides: NDArray[np.int64]
    length: float
    width: float

    def x_extent(self, i: int) -> tuple[float, float]:
        """The smallest and largest x of foothold ``i``'s rectangle [m]."""
        x, _, yaw = self.poses[i]
        half = (abs(math.cos(yaw)) * self.length + abs(math.sin(yaw)) * self.width) / 2
        return x - half, x + half

    def inside(self, x: Vec, y: Vec) -> NDArray[np.bool_]:
        """Whether each point (x, y) [m] (arrays of one shape) lies in any foothold's rectangle."""
        hit = np.zeros(np.shape(x), np.bool_)
        for fx, fy, yaw in self.poses:
            c, s = math.cos(yaw), math.sin(yaw)
            u, v = c * (x - fx) + s * (y - fy), -s * (x - fx) + c * (y - fy)
            hit |= (np.abs(u) <= self.length / 2 + 1e-12) & (np.abs(v) <= self.width / 2 + 1e-12)
        return hit


def footholds(spec: WalkSpec) -> Footholds:
    """The footholds the walk's MWPG plans (every sole a sample puts on the ground, each once).

    Args:
        spec: The walk (its gait and the controller's robot).

    Returns:
        The planned sole rectangles.
    """
    pattern = make_pattern(spec, lambda s: 0.0)
    tape = PatternRecorder(pattern, max_samples(spec, pattern))
    tape.extend(tape.n_max)
    rows = tape.samples[: tape.n]
    poses: list[tuple[float, float, float]] = []
    sides: list[int] = []
    for side in (0, 1):
        grounded = rows[rows["swing"] != side]["feet"][:, side]
        for pos, yaw in zip(grounded["pos"], grounded["yaw"], strict=True):
            pose = (float(pos[0]), float(pos[1]), float(yaw))
            if not any(_same(pose, p) for p, s in zip(poses, sides, strict=True) if s == side):
                poses.append(pose)
                sides.append(side)
    order = np.argsort([p[0] for p in poses], kind="stable")
    foot = robot_spec(spec.controller).legs.foot
    return Footholds(
        np.array(poses, np.float64).reshape(-1, 3)[order],
        np.array(sides, np.int64)[order],
        foot.length,
        foot.width,
    )


def _same(a: tuple[float, float, float], b: tuple[float, float, float]) -> bool:
    return all(abs(u - v) <= SAME for u, v in zip(a, b, strict=True))


def node_mask(grid: HeightGrid, feet: Footholds) -> NDArray[np.bool_]:
    """Whether each of the grid's nodes (nx, ny) lies under a planned sole."""
    nx, ny = grid.shape
    xs = grid.x0 + grid.resolution * np.arange(nx)
    ys = grid.y0 + grid.resolution * np.arange(ny)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    return feet.inside(X, Y)


def terrain_under(grid: HeightGrid | None, feet: Footholds) -> tuple[float, float]:
    """The largest |h| and the rms of h [m] over the grid's nodes under the planned soles.

    Args:
        grid: The ground's heights; None for flat ground (both 0).
        feet: The planned soles.

    Returns:
        (largest |h| [m], rms [m]); NaN both when no node lies under a sole.
    """
    if grid is None:
        return 0.0, 0.0
    h = grid.heights[node_mask(grid, feet)]
    if h.size == 0:
        return math.nan, math.nan
    return float(np.max(np.abs(h))), float(np.sqrt(np.mean(h * h)))


def walk_terrain(spec: WalkSpec) -> HeightGrid | None:
    """The walk's ground: :func:`~hsrwalk.sim.engines.terrain.height_grid` of its disturbances,
    a rough ground of ``amplitude_of: footholds`` scaled so that its largest |h| under the planned
    soles is its ``amplitude``.

    Raises:
        SpecError: A rough ground that is level under every planned sole (nothing to scale).
    """
    d = spec.disturbances
    t = d.terrain
    if not (isinstance(t, RoughTerrain) and t.amplitude_of == "footholds") or d.flat:
        return height_grid(d)
    raw = height_grid(d.model_copy(update={"terrain": t.model_copy(update={"amplitude": 1.0})}))
    assert raw is not None
    top, _ = terrain_under(raw, footholds(spec))
    if not top > 0.0:
        raise SpecError(
            "disturbances.terrain.amplitude_of: the rough ground is level under every planned "
            "sole (it starts at x = 0.1 m; amplitude_of: grid scales the whole grid), got "
            "footholds"
        )
    return HeightGrid(raw.heights * (t.amplitude / top), raw.x0, raw.y0, raw.resolution)


def terrain_metrics(spec: WalkSpec, grid: HeightGrid | None) -> dict[str, float | int]:
    """The walk metrics of its terrain: its seed (-1 but for rough ground) and the largest |h| and
    rms under the planned soles [m] (NaN on flat ground)."""
    t = spec.disturbances.terrain
    seed = t.seed if isinstance(t, RoughTerrain) else -1
    if spec.disturbances.flat:
        top, rms = math.nan, math.nan
    else:
        top, rms = terrain_under(grid, footholds(spec))
    return {"terrain_seed": seed, "foothold_max_abs_m": top, "foothold_rms_m": rms}


def disturbance_metrics(
    spec: WalkSpec, grid: HeightGrid | None, placer: PushPlacer
) -> dict[str, Any]:
    """The walk metrics of its disturbances: its terrain's (:func:`terrain_metrics`, skipped on
    flat ground: the defaults) and its first push's (:meth:`PushPlacer.metrics`)."""
    out: dict[str, Any] = placer.metrics() if placer.pushes else {}
    if not spec.disturbances.flat:
        out.update(terrain_metrics(spec, grid))
    return out


def straddled(distance: float, feet: Footholds) -> int | None:
    """The first foothold whose rectangle straddles the line x = ``distance`` [m], else None."""
    for i in range(feet.poses.shape[0]):
        lo, hi = feet.x_extent(i)
        if lo < distance < hi:
            return i
    return None


def check_step(
    spec: WalkSpec,
    name: str = "disturbances.terrain",
    allow: bool = False,
    distance: float | None = None,
) -> None:
    """Refuse a height step whose edge lies under a planned sole (the sole would rest on the edge).

    A robustness runner calls it once per step test with a robustness walk's spec (its
    ``robustness.step_length``), ``name`` the test's name, ``allow`` its ``allow_straddle`` and
    ``distance`` its ``distance``.

    Args:
        spec: The walk (its footholds; without ``distance``, its step terrain of non-zero height
            is checked, and any other ground passes).
        name: What the message names (a robustness test's name, or the spec's field).
        allow: Accept a straddled edge (a test's ``allow_straddle``).
        distance: The edge's x [m] to check instead of the spec's terrain's.

    Raises:
        SpecError: The edge lies under a planned sole (naming ``name``, the distance and the
            sole's x).
    """
    if distance is None:
        t = spec.disturbances.terrain
        if not isinstance(t, StepTerrain) or t.height == 0.0:
            return
        distance = t.distance
    if allow:
        return
    feet = footholds(spec)
    i = straddled(distance, feet)
    if i is not None:
        raise SpecError(
            f"{name}: distance {distance:g} m lies under the sole planned at "
            f"x = {feet.poses[i, 0]:.3g} m (allow_straddle: true to accept)"
        )


def gaps(feet: Footholds) -> list[tuple[float, float]]:
    """The x intervals [m] that lie under no planned sole, between the first and the last."""
    spans = sorted(feet.x_extent(i) for i in range(feet.poses.shape[0]))
    out, reach = [], spans[0][1]
    for lo, hi in spans[1:]:
        if lo > reach:
            out.append((reach, lo))
        reach = max(reach, hi)
    return out
