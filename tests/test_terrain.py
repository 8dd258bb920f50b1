"""The terrain's grid of heights and the ground both engines build from it: the rough field is
seeded and bounded by its amplitude and level where the robot starts, a slope and a step are their
formulas at the nodes, each engine's surface lies on the grid within a cell's spread, and a robot
standing on a slope of theta presses on it with sum(F_normal) = m g cos(theta) within 1 %, and a
robot standing still on a height field presses on it with a steady force."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pybullet
import pytest

from hsrwalk.sim.engines.engine import Engine
from hsrwalk.sim.engines.mujoco_engine import MujocoEngine
from hsrwalk.sim.engines.pybullet_engine import PybulletEngine
from hsrwalk.sim.engines.terrain import CLEAR_START, HeightGrid, height_grid
from hsrwalk.sim.engines.world import make_world
from hsrwalk.spec import SimSpec, validate
from hsrwalk.spec.disturbance import DisturbanceSpec

ENGINES = ["pybullet", "mujoco"]


def _grid(terrain: dict) -> HeightGrid:
    grid = height_grid(validate(DisturbanceSpec, {"terrain": terrain}))
    assert grid is not None
    return grid


ROUGH = {"kind": "rough", "amplitude": 0.01, "correlation_length": 0.05, "seed": 1}


def test_rough_is_seeded_bounded_and_level_at_the_start():
    """The largest |height| is the amplitude, the same seed gives the same field and another
    seed another, and the field is 0 where the robot stands (x < CLEAR_START)."""
    g = _grid(ROUGH)
    assert np.max(np.abs(g.heights)) == pytest.approx(0.01, rel=1e-12)
    assert np.array_equal(g.heights, _grid(ROUGH).heights)
    assert not np.array_equal(g.heights, _grid({**ROUGH, "seed": 2}).heights)
    x = g.x0 + g.resolution * np.arange(g.shape[0])
    assert np.all(g.heights[x < CLEAR_START] == 0.0)
    assert g.shape == (401, 201) and (g.x0, g.y0) == (-0.5, -0.5)


def test_slope_and_step_are_their_formulas():
    """A slope's node heights are x tan(theta) (sagittal) or y tan(theta) (lateral); a step's are
    0 before its distance and its height from it on."""
    g = _grid({"kind": "slope", "angle_deg": 5, "axis": "sagittal"})
    x = g.x0 + g.resolution * np.arange(g.shape[0])
    assert np.allclose(g.heights, (x * math.tan(math.radians(5)))[:, None], atol=1e-15)
    g = _grid({"kind": "slope", "angle_deg": -4, "axis": "lateral"})
    y = g.y0 + g.resolution * np.arange(g.shape[1])
    assert np.allclose(g.heights, (y * math.tan(math.radians(-4)))[None, :], atol=1e-15)
    g = _grid({"kind": "step", "height": 0.01, "distance": 0.2})
    x = g.x0 + g.resolution * np.arange(g.shape[0])
    assert np.array_equal(g.heights[:, 7], np.where(x >= 0.2, 0.01, 0.0))
    assert g.height_at(0.1, 0.0) == 0.0 and g.height_at(0.3, 0.1) == 0.01


def test_flat_terrains_have_no_grid():
    """Zero amplitude, slope or height build no grid: the engines keep their plane."""
    for t in ({**ROUGH, "amplitude": 0}, {"kind": "slope", "angle_deg": 0}, {"kind": "flat"}):
        assert height_grid(validate(DisturbanceSpec, {"terrain": t})) is None


def _surface(world: Engine, x: float, y: float) -> float:
    """The engine's ground height at (x, y), by a vertical ray [m]."""
    if isinstance(world, PybulletEngine):
        hit = pybullet.rayTest([x, y, 1.0], [x, y, -1.0], physicsClientId=world.cid)[0]
        assert hit[0] == world.plane
        return float(hit[3][2])
    assert isinstance(world, MujocoEngine)
    geom = np.zeros(1, np.int32)
    start, down = np.array([x, y, 1.0]), np.array([0.0, 0.0, -1.0])
    dist = mujoco.mj_ray(world.mjmodel, world.data, start, down, None, 1, -1, geom)
    assert geom[0] == world.mjmodel.geom("floor").id
    return 1.0 - dist


@pytest.mark.parametrize("engine", ENGINES)
def test_engine_ground_lies_on_the_grid(robot_spec, engine):
    """At 300 random points of a rough field the engine's ground is the grid's bilinear height
    within the spread of the cell's four heights (the most a triangulation can differ)."""
    g = _grid(ROUGH)
    pts = np.random.default_rng(0).uniform([0.15, -0.45], [1.45, 0.45], (300, 2))
    with make_world(robot_spec, validate(SimSpec, {"engine": engine}), terrain=g) as w:
        for x, y in pts:
            err = abs(_surface(w, x, y) - g.height_at(x, y))
            assert err <= g.cell_spread(x, y) + 1e-6, (x, y, err)


def _contacts(world: Engine) -> list[tuple[float, float, float]]:
    """The robot's contact points with the ground (x, y, z) [m]."""
    if isinstance(world, PybulletEngine):
        pts = pybullet.getContactPoints(world.body, world.plane, physicsClientId=world.cid)
        return [tuple(p[6]) for p in pts]
    assert isinstance(world, MujocoEngine)
    d = world.data
    return [tuple(d.contact[i].pos) for i in range(d.ncon)]


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize(("axis", "angle"), [("lateral", 12.0), ("sagittal", 8.0)])
def test_standing_on_a_slope(robot_spec, engine, axis, angle):
    """Standing 2 s in the nominal posture on a slope of theta, the soles' normal forces sum to
    m g cos(theta) within 1 % (averaged over the last 0.5 s), and the contacts lie on the grid's
    heights within its resolution (resolution tan(theta))."""
    g = _grid({"kind": "slope", "angle_deg": angle, "axis": axis})
    sim = validate(SimSpec, {"engine": engine})
    with make_world(robot_spec, sim, terrain=g) as w:
        normal = []
        for k in range(400):
            w.step(w.nominal.q)
            s = w.sense()
            assert w.outcome(s) is None
            if k >= 300:
                normal.append(s.left.force + s.right.force)
        mg = w.mass * sim.gravity
        assert np.mean(normal) == pytest.approx(mg * math.cos(math.radians(angle)), rel=0.01)
        tol = g.resolution * math.tan(math.radians(angle))
        points = _contacts(w)
        assert len(points) >= 4
        for x, y, z in points:
            assert abs(z - g.height_at(x, y)) <= tol, (x, y, z)


@pytest.mark.parametrize(("engine", "limit"), [("pybullet", 0.05), ("mujoco", 1e-6)])
def test_standing_still_on_a_height_field_is_steady(robot_spec, engine, limit):
    """Standing 5 s on a height field that is flat under the soles (a step 1 m ahead), the soles'
    summed normal force over the last 2 s has a standard deviation within ``limit`` of m g: 0 in
    MuJoCo, and in PyBullet within 5 % only with its terrain contact breaking threshold (Bullet's
    default 2 cm gives 28 %)."""
    g = _grid({"kind": "step", "height": 0.01, "distance": 1.0})
    sim = validate(SimSpec, {"engine": engine})
    with make_world(robot_spec, sim, terrain=g) as w:
        total = []
        for _ in range(1000):
            w.step(w.nominal.q)
            s = w.sense()
            total.append(s.left.force + s.right.force)
        mg = w.mass * sim.gravity
        assert np.std(total[-400:]) <= limit * mg
        assert np.mean(total[-400:]) == pytest.approx(mg, rel=0.01)


def test_a_terrain_world_leaves_later_flat_walks_alone(robot_spec):
    """Bullet's contact breaking threshold is one global per process: a PyBullet world on a
    height field must not change the flat walk that a later world in the same process walks
    (the same f to the bit before and after it)."""
    from hsrwalk.sim.walk.rollout import rollout
    from hsrwalk.spec.walk import load_walk

    root = Path(__file__).resolve().parents[1]
    spec = load_walk(root / "experiments" / "walk.yaml", {"gait.n_steps": 2})
    before = rollout(spec, keep_trace=False).metrics.f_N
    sim = validate(SimSpec, {"engine": "pybullet"})
    with make_world(robot_spec, sim, terrain=_grid(ROUGH)) as w:
        w.step(w.nominal.q)
    assert rollout(spec, keep_trace=False).metrics.f_N == before
