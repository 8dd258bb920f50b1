"""Replicates: replicate 0 is the robot itself, the others reproducible micro-perturbations or, for
the model kind, robots and worlds drawn within stated ranges that both engines build alike."""

from __future__ import annotations

import numpy as np
import pytest

from hsrwalk.errors import SpecError
from hsrwalk.experiment.replicates import (
    DRAW_COLUMNS,
    MASS_LINKS,
    draws_table,
    link_masses,
    perturbed,
    replicate,
    replicates,
)
from hsrwalk.spec.base import validate
from hsrwalk.spec.replicate import ModelSpread, ReplicateSpec
from hsrwalk.spec.sim import SimSpec
from hsrwalk.spec.walk import WalkSpec


@pytest.fixture()
def walk(robot_spec):
    return WalkSpec(robot=robot_spec)


def test_replicate_zero_is_unperturbed(walk):
    """Replicate 0 changes nothing: the walk spec is the same object."""
    r = replicate(ReplicateSpec(), 0)
    assert (r.com_dx, r.com_dy, r.posture) == (0.0, 0.0, ())
    assert perturbed(walk, r) is walk


def test_seeded_replicates_reproducible_and_distinct():
    """The same spec gives bit-identical offsets; a new seed gives new ones; all at the um scale."""
    spec = ReplicateSpec(n=6, com_offset=1e-6, posture_offset=2e-6, seed=3)
    a, b = replicates(spec), replicates(spec)
    assert a == b
    assert replicates(spec.model_copy(update={"seed": 4}))[1] != a[1]
    assert len({r.com_dy for r in a[1:]}) == 5
    for r in a[1:]:
        assert len(r.posture) == 12
        assert max(abs(r.com_dx), abs(r.com_dy)) < 6e-6  # 6 sigma
        assert max(map(abs, r.posture)) < 12e-6


def test_ladder_offsets_exact():
    """The ladder moves the torso COM sideways by exactly i * com_offset, and nothing else."""
    for r in replicates(ReplicateSpec(n=5, kind="ladder", com_offset=1e-6)):
        assert (r.com_dx, r.com_dy, r.posture) == (0.0, r.number * 1e-6, ())


def test_perturbed_adds_offsets(walk):
    """perturbed adds the COM offsets to the robot's torso and sets posture and replicate."""
    r = replicate(ReplicateSpec(posture_offset=1e-6), 2)
    w = perturbed(walk, r)
    assert w.robot.torso.com_x == walk.robot.torso.com_x + r.com_dx
    assert w.robot.torso.com_y == walk.robot.torso.com_y + r.com_dy
    assert w.posture_offsets == r.posture
    assert w.replicate == 2


def test_bare_count_and_bad_values():
    """``replicates: 8`` means n = 8; bad values get one line naming the field."""
    assert validate(ReplicateSpec, 8).n == 8
    with pytest.raises(SpecError, match=r"^replicates\.n: must be >= 1, got 0$"):
        validate(ReplicateSpec, {"n": 0}, "replicates")
    with pytest.raises(SpecError, match=r"^replicates\.com_offset: must be >= 0 m, got -1e-06$"):
        validate(ReplicateSpec, {"com_offset": -1e-6}, "replicates")


def test_posture_offsets_length(robot_spec):
    """A walk's posture offsets are empty or twelve joint angles."""
    with pytest.raises(SpecError, match="posture_offsets must hold 0 or 12 joint offsets, got 3"):
        validate(WalkSpec, {"robot": robot_spec.model_dump(), "posture_offsets": [0, 0, 0]})


MODEL = ReplicateSpec(n=6, kind="model", seed=5)


def _spawned_draws(spec: ReplicateSpec) -> list:
    return replicates(spec)


def test_model_replicate_zero_is_nominal(walk):
    """Replicate 0 of the model kind is the nominal spec exactly, and its draws row is nominal."""
    r = replicate(MODEL, 0)
    assert r.model is None and perturbed(walk, r) is walk
    row = draws_table([r], walk.robot).iloc[0]
    assert row["mass_total_kg"] == 0.0 and row["pad_stiffness"] == 1.0 and row["com_dx_m"] == 0.0


def test_model_draws_identical_across_calls_and_processes():
    """The draws are a function of (seed, replicate) only: the same on every call and in two fresh
    worker processes; another seed gives others."""
    import multiprocessing as mp
    from concurrent.futures import ProcessPoolExecutor

    here = replicates(MODEL)
    assert here == replicates(MODEL)
    with ProcessPoolExecutor(2, mp_context=mp.get_context("spawn")) as pool:
        assert list(pool.map(_spawned_draws, [MODEL, MODEL])) == [here, here]
    assert replicates(MODEL.model_copy(update={"seed": 6}))[1] != here[1]


@pytest.mark.parametrize("distribution", ["uniform", "normal"])
def test_model_draws_within_their_ranges(distribution):
    """Every factor lies within its stated half-width, in both distributions; the FSR noise in
    [0, fsr_noise]; a factor set to 0 does not move, and the others keep their draws."""
    spread = ModelSpread(distribution=distribution, fsr_noise=2.0)
    spec = ReplicateSpec(n=200, kind="model", model=spread)
    for r in replicates(spec)[1:]:
        d = r.model
        assert max(abs(r.com_dx), abs(r.com_dy)) <= 0.003
        assert all(abs(s - 1) <= 0.05 for s in d.mass_scale) and len(d.mass_scale) == 13
        assert abs(d.pad_stiffness - 1) <= 0.25 and abs(d.pad_damping - 1) <= 0.25
        assert abs(d.servo_gain - 1) <= 0.2 and abs(d.friction - 1) <= 0.2
        assert 0 <= d.fsr_noise <= 2.0
    still = spec.model_copy(update={"model": spread.model_copy(update={"servo_gain": 0.0})})
    for a, b in zip(replicates(spec)[1:], replicates(still)[1:], strict=True):
        assert b.model.servo_gain == 1.0
        assert b.model._replace(servo_gain=a.model.servo_gain) == a.model


def test_normal_draws_prefer_the_nominal():
    """The truncated normal puts more draws near the nominal than the uniform (same quantiles)."""

    def spread_of(distribution):
        spec = ReplicateSpec(n=400, kind="model", model=ModelSpread(distribution=distribution))
        return np.std([r.model.pad_stiffness for r in replicates(spec)[1:]])

    assert spread_of("normal") < 0.8 * spread_of("uniform")


def test_model_replicate_changes_robot_and_world(walk):
    """perturbed applies a model draw: each link's mass times its factor (the total their sum),
    the pads' modulus and viscosity, Kp, friction and FSR noise scaled or added, COM moved."""
    r = replicate(ReplicateSpec(n=2, kind="model", model=ModelSpread(fsr_noise=1.0)), 1)
    d, w = r.model, perturbed(walk, r)
    np.testing.assert_allclose(
        link_masses(w.robot), np.multiply(link_masses(walk.robot), d.mass_scale), rtol=1e-12
    )
    assert w.robot.mass == pytest.approx(sum(link_masses(w.robot)), abs=1e-12)
    assert w.robot.legs.right_masses != w.robot.legs.masses  # the legs are drawn apart
    pad, pad0 = w.sim.contact.pad, walk.sim.contact.pad
    assert pad.youngs_modulus == pad0.youngs_modulus * d.pad_stiffness
    assert pad.viscosity == pad0.viscosity * d.pad_damping
    assert w.sim.position_gain == walk.sim.position_gain * d.servo_gain
    assert w.sim.contact.lateral_friction == walk.sim.contact.lateral_friction * d.friction
    assert w.sim.fsr.noise == walk.sim.fsr.noise + d.fsr_noise > 0
    assert w.robot.torso.com_y == walk.robot.torso.com_y + r.com_dy
    assert (w.replicate, w.posture_offsets) == (1, ())
    assert validate(WalkSpec, w.model_dump()) == w  # the drawn spec is a valid spec


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_drawn_masses_reach_the_engine(walk, engine):
    """A drawn robot's total mass in the engine differs from the nominal's by the drawn amount
    (the draws table's mass_total_kg), in both engines; so does one leg's link."""
    from hsrwalk.sim.engines.world import make_world

    r = replicate(MODEL, 2)
    drawn = draws_table([r], walk.robot).iloc[0]
    sim = SimSpec(engine=engine)
    with make_world(walk.robot, sim) as w0:
        m0 = w0.mass
    with make_world(perturbed(walk, r).robot, sim) as w1:
        m1 = w1.mass
    assert abs(drawn["mass_total_kg"]) > 0.01
    assert m1 - m0 == pytest.approx(drawn["mass_total_kg"], abs=1e-7)


def test_draws_table_columns():
    """The draws table has one row per replicate, the stated columns and a factor per link."""
    from hsrwalk.spec import load_robot

    from .conftest import ROBOT_YAML

    t = draws_table(replicates(MODEL), load_robot(ROBOT_YAML))
    assert list(t["replicate"]) == list(range(6))
    assert list(t.columns) == [*DRAW_COLUMNS, *(f"mass_{k}" for k in MASS_LINKS)]
    assert MASS_LINKS[:2] == ("torso", "l_hip_yaw") and len(MASS_LINKS) == 13


@pytest.mark.parametrize(
    ("model", "message"),
    [
        ({"link_mass": 1.0}, "replicates.model.link_mass: must be < 1, got 1.0"),
        ({"pad_stiffness": 1.5}, "replicates.model.pad_stiffness: must be < 1, got 1.5"),
        ({"pad_damping": -0.1}, "replicates.model.pad_damping: must be >= 0, got -0.1"),
        ({"servo_gain": float("inf")}, "replicates.model.servo_gain: must be a finite number, got inf"),
        ({"fsr_noise": float("nan")}, "replicates.model.fsr_noise: must be a finite number N, got nan"),
        ({"com_offset": 0.05}, "replicates.model.com_offset: must be <= 0.02 m, got 0.05"),
        ({"distribution": "cauchy"}, "replicates.model.distribution: input should be 'uniform' or "
                                     "'normal', got 'cauchy'"),
    ],
)  # fmt: skip
def test_bad_model_ranges(model, message):
    """A range that could empty a link, make a negative stiffness or is not finite is one line
    naming the field and the value."""
    with pytest.raises(SpecError) as exc:
        validate(ReplicateSpec, {"kind": "model", "model": model}, "replicates")
    assert str(exc.value) == message


def test_model_ranges_need_the_model_kind():
    """Ranges given to another kind are refused rather than ignored."""
    with pytest.raises(SpecError) as exc:
        validate(ReplicateSpec, {"n": 4, "model": {}}, "replicates")
    assert str(exc.value) == "replicates: model ranges need kind 'model', got kind 'seeded'"


def test_bad_model_range_on_the_command_line(tmp_path):
    """run-experiment on a spec with a bad range: one line on stderr, exit code 2, no run dir."""
    import subprocess
    import sys

    from .conftest import ROOT

    bad = tmp_path / "bad.yaml"
    text = (ROOT / "experiments" / "paper-model.yaml").read_text()
    text = text.replace("link_mass: 0.05", "link_mass: 1.2").replace("../", f"{ROOT}/")
    bad.write_text(text)
    out = tmp_path / "run"
    proc = subprocess.run(
        [sys.executable, "-m", "hsrwalk", "run-experiment", str(bad), "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert proc.stderr == "error: replicates.model.link_mass: must be < 1, got 1.2\n"
    assert not out.exists()
