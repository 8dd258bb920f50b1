"""The disturbance spec: every bad value is refused with one line naming the field and the value,
the terrain's kinds are a discriminated union whose errors name the YAML's path (no tag in it), and
a zero terrain or a zero-impulse push counts as no disturbance."""

from __future__ import annotations

import pytest

from hsrwalk.errors import SpecError
from hsrwalk.spec.base import validate
from hsrwalk.spec.disturbance import (
    MAX_GRID_POINTS,
    DisturbanceSpec,
    RoughTerrain,
    SlopeTerrain,
)
from hsrwalk.spec.experiment import load_experiment
from hsrwalk.spec.walk import load_walk

from .conftest import ROOT

WALK = ROOT / "experiments" / "walk.yaml"
PUSH = {"step": 3, "phase": 0.5, "direction": [0, 1, 0], "impulse": 0.5, "duration": 0.1}


def _error(data: dict) -> str:
    with pytest.raises(SpecError) as info:
        validate(DisturbanceSpec, data, "disturbances")
    return str(info.value)


def _walk_error(overrides: dict) -> str:
    with pytest.raises(SpecError) as info:
        load_walk(WALK, overrides)
    return str(info.value)


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ({"pushes": [{**PUSH, "impulse": -0.5}]},
         "disturbances.pushes.0.impulse: must be >= 0 N*s, got -0.5"),
        ({"pushes": [PUSH, {**PUSH, "duration": 0}]},
         "disturbances.pushes.1.duration: must be > 0 s, got 0"),
        ({"pushes": [{**PUSH, "direction": [0, 0, 0]}]},
         "disturbances.pushes.0: direction must not be zero, got [0.0, 0.0, 0.0]"),
        ({"pushes": [{**PUSH, "time": 1.0}]},
         "disturbances.pushes.0: a push needs exactly one of step and time, got step=3, time=1.0"),
        ({"terrain": {"kind": "rough", "amplitude": -0.001, "correlation_length": 0.05}},
         "disturbances.terrain.amplitude: must be >= 0 m, got -0.001"),
        ({"terrain": {"kind": "rough", "amplitude": 0.2, "correlation_length": 0.05}},
         "disturbances.terrain.amplitude: must be <= 0.08 m, got 0.2"),
        ({"terrain": {"kind": "slope", "angle_deg": 3, "axis": "diagonal"}},
         "disturbances.terrain.axis: input should be 'sagittal' or 'lateral', got 'diagonal'"),
        ({"terrain": {"kind": "bumpy"}},
         "disturbances.terrain.kind: must be one of flat, rough, slope, step, got 'bumpy'"),
        ({"terrain": {"kind": "step", "height": 0.01, "distance": 0.2, "size": 3}},
         "disturbances.terrain.size: unknown key, got 3 (allowed: resolution, length, width, "
         "x_min, kind, height, distance)"),
    ],
)  # fmt: skip
def test_bad_values_are_one_line_errors(data, message):
    """Each bad value gives exactly the message naming its YAML path, unit and value."""
    assert _error(data) == message


def test_whole_walk_checks():
    """A push past the last step, a grid too large, a step beyond the grid and a slope the robot
    cannot stand on are refused by the walk spec, naming the field and the value."""
    assert _walk_error({"disturbances.pushes": [{**PUSH, "step": 7}]}) == (
        "disturbances.pushes.0.step: past the walk's last single support (gait.n_steps = 7: at "
        "most 6), got 7"
    )
    assert _walk_error({"disturbances.pushes": [{**PUSH, "step": 6, "support": "double"}]}) == (
        "disturbances.pushes.0.step: past the walk's last double support (gait.n_steps = 7: at "
        "most 5), got 6"
    )
    fine = {"kind": "rough", "amplitude": 0.01, "correlation_length": 0.05, "resolution": 0.001}
    assert _walk_error({"disturbances.terrain": fine}) == (
        f"disturbances.terrain.resolution: a 2.0 m x 1.0 m grid at this resolution holds 2003001 "
        f"heights, more than the {MAX_GRID_POINTS} allowed, got 0.001"
    )
    beyond = {"kind": "step", "height": 0.01, "distance": 3.0}
    assert _walk_error({"disturbances.terrain": beyond}) == (
        "disturbances.terrain.distance: the step must lie on the grid, before x_min + length "
        "= 1.5 m, got 3.0"
    )
    # foot 10 cm long, COM at 23.95 cm: atan(0.05 / 0.2395) = 11.8 deg
    assert _walk_error({"disturbances.terrain": {"kind": "slope", "angle_deg": -12}}) == (
        "disturbances.terrain.angle_deg: the robot cannot stand on a sagittal slope steeper than "
        "11.8 deg, got -12.0"
    )
    spec = load_walk(WALK, {"disturbances.terrain": {"kind": "slope", "angle_deg": 11}})
    assert isinstance(spec.disturbances.terrain, SlopeTerrain)


def test_experiment_error_names_the_field():
    """The experiment spec carries the same section and the same checks."""
    with pytest.raises(SpecError, match=r"^disturbances\.pushes\.0\.impulse: must be >= 0 N\*s"):
        load_experiment(
            ROOT / "experiments" / "paper.yaml", {"disturbances.pushes": [{**PUSH, "impulse": -1}]}
        )


@pytest.mark.parametrize(
    "data",
    [
        {},
        {"terrain": {"kind": "rough", "amplitude": 0, "correlation_length": 0.05}},
        {"terrain": {"kind": "slope", "angle_deg": 0}},
        {"terrain": {"kind": "step", "height": 0.0, "distance": 0.2}},
        {"pushes": [{**PUSH, "impulse": 0.0}]},
    ],
)
def test_zero_disturbances_are_none(data):
    """Zero amplitude, slope or height and zero impulse disturb nothing."""
    assert validate(DisturbanceSpec, data).none


def test_disturbed_and_grid_shape():
    """A non-zero terrain or push disturbs; the grid holds length / resolution + 1 nodes in x."""
    d = validate(DisturbanceSpec, {"pushes": [PUSH]})
    assert not d.none and d.active_pushes[0].unit == (0.0, 1.0, 0.0)
    t = RoughTerrain(kind="rough", amplitude=0.004, correlation_length=0.05)
    assert t.shape == (401, 201)
    assert not DisturbanceSpec(terrain=t).none


def test_sweep_disturbances_reach_every_point():
    """A sweep's top-level disturbances replace the experiment's at every point, and a grid may
    sweep a disturbance field by its dotted path."""
    from hsrwalk.experiment.sweep import check
    from hsrwalk.spec.sweep import load_sweep

    overrides = {
        "disturbances": {"pushes": [PUSH]},
        "grid": {"disturbances.pushes": [[PUSH], [{**PUSH, "impulse": 1.0}]]},
        "cases": {},
    }
    sweep = load_sweep(ROOT / "experiments" / "sweep-fsr-noise.yaml", overrides)
    specs = check(sweep)
    assert [s.disturbances.pushes[0].impulse for s in specs] == [0.5, 1.0]
