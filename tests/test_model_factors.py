"""The model replicates' last factors: each joint's damping and friction, each sole's FSR gain, and
model replicates of an imported robot (its plant drawn, its controller nominal)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hsrwalk.experiment.replicates import (
    GEOMETRY,
    N_JOINTS,
    NOMINAL_DRAW,
    draws_table,
    perturbed,
    replicate,
    replicates,
    unit_draws,
)
from hsrwalk.robot.urdf import generate_urdf
from hsrwalk.spec import load_robot
from hsrwalk.spec.replicate import ModelSpread, ReplicateSpec
from hsrwalk.spec.robot import RobotSpec, joint_dynamics
from hsrwalk.spec.sim import FsrSpec, SimSpec
from hsrwalk.spec.walk import WalkSpec

from .conftest import ROOT

CALIBRATED = ROOT / "data" / "robots" / "hsrix-calibrated.yaml"
MODEL = ReplicateSpec(n=6, kind="model", seed=3)


def _damped(robot: RobotSpec, damping: float = 0.2, friction: float = 0.05) -> RobotSpec:
    """``robot`` with every joint type given a nominal damping [N*m*s/rad] and friction [N*m]."""
    joints = robot.joints.model_copy(
        update={
            name: getattr(robot.joints, name).model_copy(
                update={"damping": damping * (k + 1), "friction": friction * (k + 1)}
            )
            for k, name in enumerate(type(robot.joints).model_fields)
        }
    )
    return robot.model_copy(update={"joints": joints})


def test_the_new_factors_left_the_earlier_draws_as_they_were():
    """The joints' damping and friction and the FSR gains are drawn after every earlier factor:
    each replicate's COM, masses, pads, servo, friction, FSR noise, geometry and zero offsets
    are those of the first 38 unit draws of its generator, as before the new factors existed."""
    m = MODEL.spread
    for r in replicates(MODEL)[1:]:
        t = unit_draws(m, np.random.default_rng([MODEL.seed, r.number]), 38)
        d = r.model
        assert (r.com_dx, r.com_dy) == (m.com_offset * t[0], m.com_offset * t[1])
        assert (d.pad_stiffness, d.pad_damping) == (
            1 + m.pad_stiffness * t[2],
            1 + m.pad_damping * t[3],
        )
        assert (d.servo_gain, d.friction) == (1 + m.servo_gain * t[4], 1 + m.friction * t[5])
        assert d.fsr_noise == m.fsr_noise * abs(t[6])
        assert d.mass_scale == tuple(1.0 + m.link_mass * v for v in t[7:20])
        assert d.geometry == tuple(
            getattr(m, f) * v for (f, _), v in zip(GEOMETRY, t[20:26], strict=True)
        )
        assert d.joint_offsets == tuple(m.joint_offset * v for v in t[26:38])


@pytest.mark.parametrize("distribution", ["uniform", "normal"])
def test_the_new_factors_are_drawn_within_their_ranges(distribution):
    """12 damping and 12 friction factors within +-30 %, two FSR gain errors within +-5 %; a
    half-width set to 0 draws the nominal and leaves the other factors' draws as they were."""
    spec = ReplicateSpec(n=100, kind="model", model=ModelSpread(distribution=distribution))
    reps = replicates(spec)[1:]
    for r in reps:
        d = r.model
        assert len(d.joint_damping) == len(d.joint_friction) == N_JOINTS
        assert max(abs(s - 1) for s in d.joint_damping + d.joint_friction) <= 0.30
        assert len(d.fsr_gain) == 2 and max(map(abs, d.fsr_gain)) <= 0.05
    assert np.ptp([r.model.fsr_gain[0] for r in reps]) > 0.05  # spread, not constant
    still = spec.model_copy(update={"model": spec.spread.model_copy(update={"fsr_gain": 0.0})})
    for a, b in zip(reps, replicates(still)[1:], strict=True):
        assert b.model.fsr_gain == (0.0, 0.0)
        assert b.model._replace(fsr_gain=a.model.fsr_gain) == a.model


def test_the_draws_table_records_the_new_factors():
    """The draws table has the joints' mean damping and friction factors and the soles' FSR gain
    errors (and their mean) of each replicate; replicate 0's are the nominal (1, 1, 0)."""
    reps = replicates(MODEL)
    t = draws_table(reps, load_robot(CALIBRATED))
    assert tuple(t.loc[0, ["joint_damping_mean", "joint_friction_mean", "fsr_gain_mean"]]) == (
        1,
        1,
        0,
    )
    for r in reps[1:]:
        row = t.iloc[r.number]
        assert row["joint_damping_mean"] == pytest.approx(np.mean(r.model.joint_damping), abs=1e-15)
        assert row["joint_friction_mean"] == pytest.approx(
            np.mean(r.model.joint_friction), abs=1e-15
        )
        assert (row["fsr_gain_left"], row["fsr_gain_right"]) == r.model.fsr_gain
        assert row["fsr_gain_mean"] == pytest.approx(sum(r.model.fsr_gain) / 2, abs=1e-15)


def test_the_draws_table_s_earlier_columns_are_as_they_were():
    """The draws table of replicates 1..3 (seed 0) holds, in the columns it had before the new
    factors, the values it had then (written by the code before them)."""
    t = draws_table(replicates(ReplicateSpec(n=4, kind="model")), load_robot(CALIBRATED))
    before = {  # replicates.csv of ReplicateSpec(n=4, kind='model') before this change
        "com_dx_m": (0.0023384327476688054, -0.002515055764960875, 0.0023698364447390322),
        "pad_stiffness": (1.150454043445986, 1.050644603118883, 0.9106874111687566),
        "thigh_length_dm": (-0.0009456636414410471, 0.0012240066747286832, -0.0015256055900008864),
        "joint_offset_rms_rad": (0.0040263559141905676, 0.005145249894982625, 0.004314045116303465),
        "mass_total_kg": (-0.2085106451681517, -0.03561586623273129, 0.07075008165614279),
    }
    for column, values in before.items():
        assert tuple(t[column].iloc[1:]) == values, column


def test_nominal_dynamics_of_zero_leave_the_robot_as_it_was():
    """With the parametric robot's nominal damping and friction (0), a replicate's drawn factors
    are left out of its drawn robot (a factor of 0 changes nothing): its URDF, the one source of
    both engines' joints, is byte for byte what it was, and so, with no FSR gain drawn, are its
    walks' cache keys (those of the code before these factors); with nominal dynamics the
    factors go in; replicate 0 is the walk itself."""
    from hsrwalk.experiment.cache import walk_key

    walk = WalkSpec(robot=load_robot(CALIBRATED))
    r = replicate(MODEL, 2)
    drawn = perturbed(walk, r).robot
    assert (drawn.joint_damping_scale, drawn.joint_friction_scale) == ((), ())
    scaled = drawn.model_copy(update={"joint_damping_scale": r.model.joint_damping})
    assert generate_urdf(scaled) == generate_urdf(drawn)  # 0 times a factor: the same text
    assert "damping" not in walk.robot.model_dump()["joints"]["knee"]  # dumps unchanged
    damped = WalkSpec(robot=_damped(walk.robot))
    assert perturbed(damped, r).robot.joint_damping_scale == r.model.joint_damping
    no_gain = ReplicateSpec(n=4, kind="model", seed=1, model=ModelSpread(fsr_gain=0.0))
    keys = [walk_key(perturbed(walk, replicate(no_gain, i)), "walk") for i in (1, 2, 3)]
    assert keys == ["099927f832190c102f50", "fdd61d448a0ce82915e4", "e8cf29a3772ccbf9e890"]
    assert perturbed(walk, replicate(MODEL, 0)) is walk


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_drawn_joint_damping_and_friction_reach_the_engine(engine):
    """A robot with nominal joint damping and friction, drawn: each joint's damping and friction
    in the engine are its nominal times its factor (PyBullet's getJointInfo, MuJoCo's
    dof_damping and dof_frictionloss, to the URDF's 9 digits), and MuJoCo's dampers are on."""
    import mujoco

    from hsrwalk.sim.engines.world import make_world

    walk = WalkSpec(robot=_damped(load_robot(CALIBRATED)))
    r = replicate(MODEL, 4)
    plant = perturbed(walk, r).robot
    damping, friction = joint_dynamics(plant)
    nominal = joint_dynamics(walk.robot)
    np.testing.assert_allclose(damping, np.multiply(nominal[0], r.model.joint_damping), rtol=1e-15)
    np.testing.assert_allclose(
        friction, np.multiply(nominal[1], r.model.joint_friction), rtol=1e-15
    )
    with make_world(plant, SimSpec(engine=engine)) as w:
        if engine == "pybullet":
            info = [w.client.getJointInfo(w.body, j) for j in w.joints]
            got = [i[6] for i in info], [i[7] for i in info]
            assert w.friction == got[1]
        else:
            m = w.mjmodel
            got = m.dof_damping[w.mj.dof], m.dof_frictionloss[w.mj.dof]
            assert not m.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_DAMPER
    np.testing.assert_allclose(got[0], damping, rtol=1e-8)
    np.testing.assert_allclose(got[1], friction, rtol=1e-8)


def test_pybullet_joint_friction_acts():
    """PyBullet's joint friction is applied (Bullet reads the URDF's but does not apply it): the
    engine takes each joint's from the URDF, none without it, and a robot settling into its
    stance moves otherwise with it than without."""
    from hsrwalk.sim.engines.world import make_world

    robot = load_robot(CALIBRATED)
    sim = SimSpec(engine="pybullet")
    q = []
    for r in (robot, _damped(robot, 0.0, 0.05)):
        with make_world(r, sim) as w:
            assert (w.friction == []) == (r is robot) and all(f >= 0 for f in w.friction)
            for _ in range(40):
                w.step(w.nominal.q)
            q.append(w.sense().q)
    assert np.max(np.abs(q[1] - q[0])) > 1e-9


def _standing(engine: str, gain: tuple[float, float], samples: int = 60):
    """The sensed soles of the nominal robot standing ``samples`` control samples."""
    from hsrwalk.sim.engines.world import make_world

    sim = SimSpec(engine=engine, fsr=FsrSpec(gain_error=gain))
    with make_world(load_robot(CALIBRATED), sim) as w:
        q = w.nominal.q
        for _ in range(samples):
            w.step(q)
        s = w.sense()
        return s.left.force, s.right.force, s.left.cop.copy()


@pytest.mark.parametrize("engine", ["pybullet", "mujoco"])
def test_the_fsr_gain_scales_the_sensed_force(engine):
    """A standing robot's sensed sole forces with FSR gain errors (g_l, g_r) are (1 + g) times
    those without (the physics is the same: the gain is sensing only), each foot by its own
    gain, and a sole's CoP is where it was."""
    gain = (0.04, -0.03)
    fl0, fr0, cop0 = _standing(engine, (0.0, 0.0))
    fl, fr, cop = _standing(engine, gain)
    assert fl0 > 1 and fr0 > 1
    assert fl == pytest.approx((1 + gain[0]) * fl0, rel=1e-12)
    assert fr == pytest.approx((1 + gain[1]) * fr0, rel=1e-12)
    np.testing.assert_allclose(cop, cop0, atol=1e-12)


def test_the_fsr_gain_is_drawn_into_the_sim():
    """A model replicate's sim carries its drawn FSR gain errors (added to the spec's); the FSR
    spec without gain errors dumps as it did, and a gain error of 50 % is refused in one line."""
    walk = WalkSpec(robot=load_robot(CALIBRATED))
    r = replicate(MODEL, 1)
    assert perturbed(walk, r).sim.fsr.gain_error == r.model.fsr_gain
    assert "gain_error" not in FsrSpec().model_dump()
    with pytest.raises(ValueError, match=r"gain_error must lie within \+-0.5, got \(0.5, 0.0\)"):
        FsrSpec(gain_error=(0.5, 0.0))


JVRC = ROOT / "data" / "robots" / "jvrc1.yaml"


def test_an_imported_robot_s_model_replicate():
    """An imported robot (JVRC-1) takes model replicates: its drawn plant's bodies in the engine
    are the nominal's times the drawn factors (the base and the 12 leg links), its controller is
    the nominal robot, and its draws table shows the geometry as not drawn (NaN)."""
    from hsrwalk.robot.inputs import robot_inputs
    from hsrwalk.sim.engines.world import make_world
    from hsrwalk.spec.experiment import load_experiment
    from hsrwalk.spec.imported import load_any_robot

    spec = load_experiment(
        ROOT / "experiments" / "jvrc1.yaml", {"replicates": {"kind": "model", "n": 3}}
    )
    nominal = load_any_robot(JVRC)
    walk = WalkSpec(robot=nominal)
    r = replicate(spec.replicates, 1)
    w = perturbed(walk, r)
    assert w.controller_robot == nominal and w.robot != nominal
    sim = SimSpec(engine="pybullet")
    masses = []
    for robot, controller in ((nominal, None), (w.robot, w.controller_robot)):
        with make_world(robot, sim, controller=controller) as world:
            c = world.client
            links = [-1, *world.joints]
            masses.append(np.array([c.getDynamicsInfo(world.body, j)[0] for j in links]))
            assert world.controller_spec == robot_inputs(nominal)[0]
    np.testing.assert_allclose(masses[1], masses[0] * np.array(r.model.mass_scale), rtol=1e-10)
    t = draws_table(replicates(spec.replicates), nominal)
    assert all(math.isnan(v) for v in t["thigh_length_dm"])
    assert t.loc[1, "mass_torso"] == r.model.mass_scale[0]


def test_an_imported_robot_s_model_replicate_walks():
    """An imported robot's model replicate walks the experiment's walk (JVRC-1, MuJoCo, constant
    height at the protocols' 0.1434 m step) with another f than the nominal's; its drawn masses
    alone walk it to the end, as the nominal does. (With every factor drawn it falls: the
    +-0.5 deg zero offsets tilt JVRC-1's 25 cm soles onto an edge.)"""
    from hsrwalk.experiment.run import walk_spec
    from hsrwalk.sim.walk.rollout import rollout
    from hsrwalk.spec.experiment import load_experiment

    spec = load_experiment(
        ROOT / "experiments" / "jvrc1.yaml", {"replicates": {"kind": "model", "n": 2}}
    )
    pert, step = spec.perturbations[0], spec.gait.command.step_length
    r = replicate(spec.replicates, 1)
    masses = r._replace(
        com_dx=0.0, com_dy=0.0, model=NOMINAL_DRAW._replace(mass_scale=r.model.mass_scale)
    )
    a, b, c = (
        rollout(walk_spec(spec, pert, "constant", step, x)).metrics for x in (None, r, masses)
    )
    assert a.outcome == c.outcome == "completed"
    assert b.outcome in ("completed", "fall") and len({a.f_N, b.f_N, c.f_N}) == 3


def test_the_weight_is_tared_through_the_fsrs():
    """The GRF error is taken against the weight as the FSRs read it standing evenly (m g times
    the soles' mean gain): with the same gain error on both soles, a walk whose control does not
    read the FSRs (constant height) keeps its motion and its f scales by exactly 1 + e."""
    from hsrwalk.sim.walk.rollout import rollout
    from hsrwalk.spec.walk import load_walk

    from .conftest import ROOT

    walk = load_walk(
        ROOT / "experiments" / "walk.yaml", {"gait.n_steps": 2, "sim.engine": "mujoco"}
    )
    fsr = walk.sim.fsr.model_copy(update={"gain_error": (0.04, 0.04)})
    gained = walk.model_copy(update={"sim": walk.sim.model_copy(update={"fsr": fsr})})
    a, b = rollout(walk, keep_trace=False).metrics, rollout(gained, keep_trace=False).metrics
    assert b.f_N == pytest.approx(1.04 * a.f_N, rel=1e-9)
    assert b.advance_m == a.advance_m
