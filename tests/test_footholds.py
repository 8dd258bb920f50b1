"""The footholds the MWPG plans and the terrain under them: the 4 cm walk's soles land every 4 cm
on alternating sides, the heights under them are measured over the grid nodes inside the soles, a
rough ground of ``amplitude_of: footholds`` has exactly its amplitude as the largest |h| under the
soles (``grid``: the grid's own, as before), a step edge under a sole is refused in one line, and
the walk metrics carry the terrain's seed and heights in both walk loops."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hsrwalk.errors import SpecError
from hsrwalk.sim.engines.terrain import HeightGrid, height_grid
from hsrwalk.sim.walk import footholds as fh
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.spec.walk import WalkSpec, load_walk

from .conftest import ROOT

WALK = ROOT / "experiments" / "walk.yaml"
ROUGH = {"kind": "rough", "amplitude": 0.004, "correlation_length": 0.05, "seed": 3}


def _spec(step: float = 0.04, **more: object) -> WalkSpec:
    return load_walk(WALK, {"gait.n_steps": 7, "gait.command.step_length": step, **more})


def test_footholds_of_the_four_centimetre_walk():
    """Seven 4 cm steps: the standing soles at x = 0, then a landing every 4 cm up to 0.24 m
    (where the closing step joins the other sole), sides alternating, the robot's 10 x 6 cm
    soles."""
    f = fh.footholds(_spec())
    assert (f.length, f.width) == (0.1, 0.06)
    assert f.poses[:, 0] == pytest.approx([0, 0, 0.04, 0.08, 0.12, 0.16, 0.2, 0.24, 0.24])
    assert set(np.sign(f.poses[:, 1])) == {-1.0, 1.0}
    assert list(f.sides[2:8]) == [1, 0, 1, 0, 1, 0]  # the right foot swings first here
    assert fh.gaps(f) == []  # 4 cm steps under 10 cm soles: no x between footholds


def test_terrain_under_counts_the_nodes_inside_the_soles():
    """On a grid that is 1 cm high only inside the sole at x = 0.08 (left), the largest |h| under
    the soles is 1 cm and the rms the root of that sole's share of the nodes; flat ground: 0."""
    f = fh.footholds(_spec())
    xs, ys = -0.5 + 0.005 * np.arange(401), -0.5 + 0.005 * np.arange(201)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    one = fh.Footholds(f.poses[3:4], f.sides[3:4], f.length, f.width)
    heights = np.where(one.inside(X, Y), 0.01, 0.0)
    grid = HeightGrid(heights, -0.5, -0.5, 0.005)
    top, rms = fh.terrain_under(grid, f)
    n_all, n_one = fh.node_mask(grid, f).sum(), one.inside(X, Y).sum()
    assert top == pytest.approx(0.01)
    assert rms == pytest.approx(0.01 * math.sqrt(n_one / n_all))
    assert fh.terrain_under(None, f) == (0.0, 0.0)


def test_rough_amplitude_is_that_under_the_soles():
    """``amplitude_of: footholds`` (the default) scales the ground so that its largest |h| under
    the planned soles is the amplitude (the grid elsewhere may exceed it); ``grid`` is the
    grid's own largest |h|, the heights of :func:`height_grid` unchanged; a walk whose soles all
    stay on the level start is refused in one line."""
    spec = _spec(disturbances={"terrain": ROUGH})
    grid = fh.walk_terrain(spec)
    assert grid is not None
    top, rms = fh.terrain_under(grid, fh.footholds(spec))
    assert top == pytest.approx(0.004, rel=1e-12) and 0 < rms < top
    assert np.max(np.abs(grid.heights)) >= 0.004
    spec = _spec(disturbances={"terrain": {**ROUGH, "amplitude_of": "grid"}})
    g = fh.walk_terrain(spec)
    ref = height_grid(spec.disturbances)
    assert g is not None and ref is not None
    assert np.array_equal(g.heights, ref.heights) and np.max(np.abs(g.heights)) == 0.004
    short = _spec(**{"gait.n_steps": 2}, disturbances={"terrain": ROUGH})
    with pytest.raises(SpecError, match=r"^disturbances\.terrain\.amplitude_of: the rough"):
        fh.walk_terrain(short)  # its soles stay on the level start


def test_a_step_edge_under_a_sole_is_refused():
    """An edge at 0.1 m lies under the soles planned at 0.08 and 0.12 m: refused in one line
    naming the test and the value, unless allowed; an edge past every sole passes; with 12 cm
    steps there are gaps between footholds, and an edge in one passes."""
    spec = _spec()
    with pytest.raises(SpecError) as err:
        fh.check_step(spec, "step-up", distance=0.1)
    assert str(err.value) == (
        "step-up: distance 0.1 m lies under the sole planned at x = 0.08 m "
        "(allow_straddle: true to accept)"
    )
    fh.check_step(spec, "step-up", allow=True, distance=0.1)
    fh.check_step(spec, "step-up", distance=0.35)
    stepped = _spec(disturbances={"terrain": {"kind": "step", "height": 0.01, "distance": 0.1}})
    with pytest.raises(SpecError, match=r"^disturbances\.terrain: distance 0\.1 m"):
        fh.check_step(stepped)
    long = _spec(0.12)
    lo, hi = fh.gaps(fh.footholds(long))[0]
    fh.check_step(long, "step-up", distance=(lo + hi) / 2)


@pytest.mark.parametrize("keep_trace", [False, True])
def test_walk_metrics_carry_the_terrain(keep_trace):
    """A rough walk's metrics (the compiled loop's and the Python one's) hold its seed and the
    heights under the planned soles (the largest is the amplitude); a flat walk's are -1 and NaN."""
    spec = _spec(**{"sim.engine": "mujoco", "gait.n_steps": 3}, disturbances={"terrain": ROUGH})
    m = rollout(spec, keep_trace=keep_trace).metrics
    assert m.terrain_seed == 3 and m.foothold_max_abs_m == pytest.approx(0.004, rel=1e-12)
    assert 0 < m.foothold_rms_m < 0.004
    flat = rollout(_spec(**{"sim.engine": "mujoco", "gait.n_steps": 1}), keep_trace=False)
    d = json.loads(json.dumps(flat.metrics.to_dict()))
    assert d["terrain_seed"] == -1 and math.isnan(d["foothold_max_abs_m"])
