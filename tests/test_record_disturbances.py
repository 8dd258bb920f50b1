"""The recording of a disturbed walk: the push as an arrow on the torso on exactly the samples it
acts (cleared after), and the terrain as a static mesh of the grid's nodes."""

from __future__ import annotations

import numpy as np

from hsrwalk.record.rerun import entity_rows, record_walk, terrain_mesh
from hsrwalk.sim.engines.terrain import height_grid
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

PUSH = {"step": 1, "phase": 0.5, "direction": [0, 1, 0], "impulse": 0.3, "duration": 0.05}
# a 2-step walk's soles stay on the level start: the amplitude is the grid's
ROUGH = {"kind": "rough", "amplitude": 0.002, "correlation_length": 0.05, "amplitude_of": "grid"}


def test_push_arrow_and_terrain_mesh(tmp_path):
    """A 2-step walk on rough ground with one push of 10 samples: the trace's push columns are
    J / (10 T) along y on 10 samples, 0 elsewhere; the recording logs 10 arrows and one clear,
    and the terrain once."""
    spec = load_walk(
        ROOT / "experiments" / "walk.yaml",
        {"gait.n_steps": 2, "disturbances": {"pushes": [PUSH], "terrain": ROUGH}},
    )
    r = rollout(spec, keep_trace=True)
    assert r.trace is not None
    push = r.trace[["push_x", "push_y", "push_z"]].to_numpy()
    acting = np.any(push != 0.0, axis=1)
    assert acting.sum() == 10
    assert np.allclose(push[acting], [0.0, 0.3 / (10 * 0.005), 0.0])
    grid = height_grid(spec.disturbances)
    assert grid is not None
    path = record_walk(r.trace, spec.robot, tmp_path / "run.rrd", terrain=grid)
    rows = entity_rows(path)
    assert rows["/world/push"] == 11
    assert rows["/world/terrain"] == 1


def test_terrain_mesh_holds_the_grid():
    """The mesh's vertices are grid nodes with their heights (subsampled to 200 per axis at
    most), two triangles per cell, every index a vertex."""
    grid = height_grid(load_walk(ROOT / "experiments" / "walk.yaml",
                                 {"disturbances": {"terrain": ROUGH}}).disturbances)  # fmt: skip
    assert grid is not None
    verts, tris = terrain_mesh(grid)
    nx, ny = grid.shape  # 401 x 201: every third node in x, every second in y
    assert len(verts) == len(range(0, nx, 3)) * len(range(0, ny, 2))
    assert len(tris) == 2 * (len(range(0, nx, 3)) - 1) * (len(range(0, ny, 2)) - 1)
    assert tris.min() == 0 and tris.max() == len(verts) - 1
    i, j = 3 * 5, 2 * 7
    k = 5 * len(range(0, ny, 2)) + 7
    assert verts[k, 2] == grid.heights[i, j]
    assert verts[k, 0] == grid.x0 + grid.resolution * i
