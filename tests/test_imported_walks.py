"""Imported robots walk: HSR-IX through the import path walks bit-identically to the parametric
robot in both engines and all three conditions; JVRC-1 and TALOS walk their experiments' settings
(experiments/jvrc1.yaml, experiments/talos.yaml, Froude-scaled from HSR-IX's) without falling in
both engines. The robot packages are in the dev extra: these tests do not skip without them."""

from __future__ import annotations

from pathlib import Path

import pytest

from hsrwalk.experiment.replicates import perturbed, replicate
from hsrwalk.experiment.run import walk_spec
from hsrwalk.robot.inputs import robot_inputs, robot_spec
from hsrwalk.sim.walk.rollout import rollout
from hsrwalk.spec import load_robot
from hsrwalk.spec.base import load_yaml
from hsrwalk.spec.experiment import load_experiment
from hsrwalk.spec.walk import load_walk
from tests.imported_robots import HSRIX, hsrix

ROOT = Path(__file__).resolve().parents[1]
CONDITIONS = ("constant", "cpg", "cpg-feedback")
ENGINES = ("mujoco", "pybullet")


@pytest.fixture(scope="module")
def hsrix_imported(tmp_path_factory):
    """HSR-IX's generated URDF imported, its walking COM height the parametric spec's."""
    spec = hsrix(tmp_path_factory.mktemp("hsrix"))
    zc = load_robot(HSRIX).nominal.com_height
    return spec.model_copy(update={"posture": spec.posture.model_copy(update={"com_height": zc})})


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("condition", CONDITIONS)
def test_hsrix_import_walks_like_parametric(hsrix_imported, engine, condition):
    """experiments/walk.yaml (HSR-IX, S = 4 cm, seven steps; the CPG of
    data/cpg/optimized-table3-gains.yaml) walked by the imported HSR-IX gives the parametric robot's
    f to the bit (the issue asks for 0.5 %), and the same outcome and torso advance."""
    cpg = load_yaml(ROOT / "data" / "cpg" / "optimized-table3-gains.yaml")
    spec = load_walk(
        ROOT / "experiments" / "walk.yaml",
        {"condition": condition, "cpg": cpg, "sim.engine": engine},
    )
    a = rollout(spec, keep_trace=False).metrics
    b = rollout(spec.model_copy(update={"robot": hsrix_imported}), keep_trace=False).metrics
    assert a.outcome == b.outcome == "completed"
    assert b.f_N == a.f_N, f"relative difference {(b.f_N - a.f_N) / a.f_N:.3g}"
    assert b.advance_m == a.advance_m


@pytest.mark.parametrize("engine", ENGINES)
@pytest.mark.parametrize("condition", ["constant", "cpg-feedback"])
@pytest.mark.parametrize("name", ["jvrc1", "talos"])
def test_imported_experiment_walks(name, engine, condition):
    """Three steps of experiments/<robot>.yaml's walk at its step length (4 cm scaled by lambda):
    every single support done, no fall, and the torso advanced the pattern's (n - 1) S = 2 S along x
    (the soles' forward axis) to within 10 % of S."""
    spec = load_experiment(ROOT / "experiments" / f"{name}.yaml", {"sim.engine": engine})
    spec = spec.model_copy(update={"gait": spec.gait.model_copy(update={"n_steps": 3})})
    step = spec.gait.command.step_length
    walk = walk_spec(spec, spec.perturbations[0], condition, step)
    m = rollout(walk, keep_trace=False).metrics
    assert (m.outcome, m.fell, m.n_steps) == ("completed", False, 3)
    assert m.advance_m == pytest.approx(2 * step, abs=0.1 * step)


def test_replicate_moves_imported_base_com():
    """A seeded replicate of an imported robot moves the simulated base body's COM by its drawn
    (dx, dy) along the base's x and y [m] (to 1e-12 m), and nothing in z."""
    spec = load_experiment(ROOT / "experiments" / "jvrc1.yaml", {"replicates.com_offset": 1e-3})
    walk = walk_spec(spec, spec.perturbations[0], "constant", 0.1)
    rep = replicate(spec.replicates, 1)
    moved = perturbed(walk, rep).robot
    lever = robot_inputs(moved)[1].model.inertias[1].lever
    nominal = robot_inputs(walk.robot)[1].model.inertias[1].lever
    assert lever - nominal == pytest.approx([rep.com_dx, rep.com_dy, 0.0], abs=1e-12)


def test_robot_inputs_cached_once():
    """An imported robot is resolved once per process: the same spec gives the same (spec, model)
    objects; a parametric spec gives itself and a model of it."""
    spec = load_experiment(ROOT / "experiments" / "talos.yaml").robot
    first = robot_inputs(spec)
    again = robot_inputs(spec.model_copy())
    assert again[0] is first[0] and again[1] is first[1]
    parametric = load_robot(HSRIX)
    assert robot_spec(parametric) is parametric
    assert robot_inputs(parametric)[1].spec is parametric


@pytest.mark.parametrize("engine", ENGINES)
def test_backwards_base_walks_forward(tmp_path, engine):
    """HSR-IX with its base turned 180 deg about z (tests.leg_variants.backwards: x points
    backwards, hip roll and knee axes negated), imported: the walking frame is taken from the soles,
    so experiments/walk.yaml's constant walk advances the torso along the soles' x by the parametric
    robot's advance (to 1 mm: 0.24 m), and in MuJoCo f is the parametric robot's to 1e-4 (its
    numeric leg IK stops the COM passes at another point within their 1e-7 m tolerance)."""
    from tests.leg_variants import backwards

    parametric = load_robot(HSRIX)
    urdf = tmp_path / "backwards.urdf"
    urdf.write_text(backwards(parametric))
    spec = hsrix(tmp_path)
    bend = {"hip_pitch": -0.3, "knee": -0.6, "ankle_pitch": -0.3}
    posture = {"joints": {f"{s}_{j}": a for s in "lr" for j, a in bend.items()}}
    posture["com_height"] = parametric.nominal.com_height
    turned = spec.model_copy(
        update={"description": str(urdf), "posture": spec.posture.model_validate(posture)}
    )
    walk = load_walk(ROOT / "experiments" / "walk.yaml", {"sim.engine": engine})
    a = rollout(walk, keep_trace=False).metrics
    b = rollout(walk.model_copy(update={"robot": turned}), keep_trace=False).metrics
    assert a.outcome == b.outcome == "completed"
    assert b.advance_m == pytest.approx(a.advance_m, abs=1e-3)
    assert b.advance_m > 0.9 * 6 * walk.gait.command.step_length
    if engine == "mujoco":
        assert b.f_N == pytest.approx(a.f_N, rel=1e-4)
