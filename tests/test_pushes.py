"""Pushes and the disturbances' zero: a free body pushed by an impulse J changes its velocity by
J / m (within 2 %) in both engines; a torso-frame push turns with the torso; a push anchored to a
step starts on that step's phase; and a zero terrain or a zero-impulse push walks bit for bit like
flat ground without a push (in both engines, and in MuJoCo's compiled loop as in its Python one)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from hsrwalk.errors import SpecError
from hsrwalk.gait.kernels import DOUBLE_SUPPORT, SINGLE_SUPPORT
from hsrwalk.sim.disturb.pushes import (
    FORCE,
    NO_PUSH,
    UNPLACED,
    WRENCH,
    PushPlacer,
    PushSchedule,
    push_force,
    push_wrench,
)
from hsrwalk.sim.engines.engine import Engine
from hsrwalk.sim.engines.mujoco_engine import MujocoEngine
from hsrwalk.sim.engines.terrain import height_grid
from hsrwalk.sim.engines.world import make_world
from hsrwalk.sim.walk.rollout import _walk, rollout
from hsrwalk.spec import SimSpec, validate
from hsrwalk.spec.walk import WalkSpec, load_walk

from .conftest import ROOT

ENGINES = ["pybullet", "mujoco"]
WALK = ROOT / "experiments" / "walk.yaml"
PUSH = {"step": 1, "phase": 0.5, "direction": [0, 1, 0], "impulse": 0.4, "duration": 0.1}


def _com(world: Engine) -> np.ndarray:
    """The whole robot's COM [m]."""
    if isinstance(world, MujocoEngine):
        return np.array(world.data.subtree_com[world.mj.torso])
    import pybullet

    cid, body = world.cid, world.body  # type: ignore[attr-defined]
    pos, _ = pybullet.getBasePositionAndOrientation(body, physicsClientId=cid)
    total = np.array(pos) * pybullet.getDynamicsInfo(body, -1, physicsClientId=cid)[0]
    for j in range(pybullet.getNumJoints(body, physicsClientId=cid)):
        m = pybullet.getDynamicsInfo(body, j, physicsClientId=cid)[0]
        total += m * np.array(pybullet.getLinkState(body, j, physicsClientId=cid)[0])
    return total / world.mass


def _com_speed(world: Engine, samples: int) -> np.ndarray:
    """The COM's mean velocity over ``samples`` unpushed control samples [m/s]."""
    before = _com(world)
    for _ in range(samples):
        world.step(world.nominal.q)
    return (_com(world) - before) / (samples * world.sim.control_period)


@pytest.mark.parametrize("engine", ENGINES)
def test_free_body_takes_the_impulse(robot_spec, engine):
    """Held in its posture 1 m above the ground, the robot falls freely; a horizontal push of
    impulse J over 20 samples changes its COM's velocity by J / m (within 2 %), and nothing
    along the other horizontal axis."""
    sim = validate(SimSpec, {"engine": engine})
    J, n = 0.5, 20
    with make_world(robot_spec, sim) as w:
        w.reset(p_torso=w.nominal.p_torso + np.array([0.0, 0.0, 1.0]))
        v0 = _com_speed(w, 4)
        force = np.array([0.0, J / (n * sim.control_period), 0.0])
        for _ in range(n):
            w.push(force)
            w.step(w.nominal.q)
        dv = _com_speed(w, 4) - v0
        assert w.sense().base_pos[2] > 0.5  # still in the air
    assert dv[1] == pytest.approx(J / w.mass, rel=0.02)
    assert abs(dv[0]) < 0.02 * J / w.mass


def test_torso_frame_push_turns_with_the_torso():
    """A torso-frame push along x, the torso yawed 90 degrees, pushes along world y; a world-frame
    push does not turn; the force acts on samples [start, start + span) only."""
    s = PushSchedule(
        np.array([3, 3]), np.array([2, 2]), np.array([[2.0, 0, 0], [0, 0, 1.0]]),
        np.array([True, False]), np.array([False, False]), np.full((2, 3), np.nan),
    )  # fmt: skip
    yaw = np.array([0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4)])
    out = np.zeros(3)
    assert push_force(4, s, yaw, out)
    assert out == pytest.approx([0.0, 2.0, 1.0], abs=1e-12)
    assert not push_force(5, s, yaw, out) and not push_force(2, s, yaw, out)
    assert np.all(out == 0.0)


def _walk_spec(engine: str, disturbances: dict, **more: object) -> WalkSpec:
    over = {"sim.engine": engine, "gait.n_steps": 3, "condition": "cpg-feedback", **more}
    return load_walk(WALK, {**over, "disturbances": disturbances})


def _tape(spec: WalkSpec):
    """The walk's whole pattern recorded (what the compiled walk reads)."""
    from hsrwalk.gait.tape import PatternRecorder
    from hsrwalk.sim.walk.setup import make_pattern, max_samples

    pattern = make_pattern(spec, lambda x: 0.0)
    tape = PatternRecorder(pattern, max_samples(spec, pattern))
    tape.extend(tape.n_max)
    return tape


def test_anchors_resolve_to_their_phase():
    """A push anchored to step k's single (double) support at phase p starts on the first sample
    of that phase with progress >= p; its span is duration / T samples and its force J / (n T);
    the last single and double supports resolve."""
    pushes = [
        {**PUSH, "step": 2, "phase": 0.25},
        {**PUSH, "step": 1, "support": "double", "phase": 0.5, "duration": 0.0124},
        {**PUSH, "step": None, "time": 1.5},
    ]
    spec = _walk_spec("pybullet", {"pushes": pushes})
    tape = _tape(spec)
    placer = PushPlacer(spec)
    assert list(placer.schedule.start) == [UNPLACED] * 3
    placer.observe_rows(tape.samples, 0, tape.n)
    s, rows = placer.schedule, tape.samples
    k = int(s.start[0])
    assert (rows[k]["phase"], rows[k]["step"]) == (SINGLE_SUPPORT, 2)
    assert rows[k]["progress"] >= 0.25 > rows[k - 1]["progress"]
    k = int(s.start[1])
    assert (rows[k]["phase"], rows[k]["step"]) == (DOUBLE_SUPPORT, 1)
    assert rows[k]["progress"] >= 0.5 > rows[k - 1]["progress"]
    assert rows[int(s.start[2])]["t"] >= 1.5 > rows[int(s.start[2]) - 1]["t"]
    assert list(s.span) == [20, 2, 20]
    assert s.force[1] == pytest.approx([0.0, 0.4 / 0.01, 0.0])
    placer.check_reached()


def test_placed_alike_sample_by_sample_and_by_chunks():
    """Placing as the Python walk does (each sample as it is planned) and as the compiled walk
    does (recorded chunks of 7 samples) gives the same first samples; an unplaced push starts
    beyond every sample, so no push acts before its anchor."""
    pushes = [{**PUSH, "step": 2, "phase": 0.25}, {**PUSH, "step": None, "time": 1.5}]
    spec = _walk_spec("pybullet", {"pushes": pushes})
    tape = _tape(spec)
    one, chunks = PushPlacer(spec), PushPlacer(spec)
    out = np.zeros(3)
    for k, r in enumerate(tape.samples[: tape.n]):
        assert not push_force(k, one.schedule, np.array([0.0, 0, 0, 1]), out) or k >= min(
            one.schedule.start
        )
        one.observe(k, float(r["t"]), int(r["phase"]), int(r["step"]), float(r["progress"]))
    for first in range(0, tape.n, 7):
        chunks.observe_rows(tape.samples, first, min(first + 7, tape.n))
    assert list(one.schedule.start) == list(chunks.schedule.start)
    assert all(k < tape.n for k in one.schedule.start)


def test_an_anchor_the_walk_never_reaches_is_refused():
    """A push anchored to a time after the walk's end: one line naming the push, once the walk's
    pattern has run to its end (the push is never placed), in both walk loops."""
    for engine in ENGINES:
        late = {**PUSH, "step": None, "time": 60.0}
        spec = _walk_spec(engine, {"pushes": [PUSH, late]})
        with pytest.raises(SpecError) as err:
            rollout(spec, keep_trace=False)
        msg = "disturbances.pushes.1: the walk never reaches its anchor, got time 60.0"
        assert str(err.value) == msg


def _fingerprint(spec: WalkSpec) -> str:
    """The walk's metrics and (PyBullet) its trace, as text."""
    r = rollout(spec, keep_trace=spec.sim.engine == "pybullet")
    trace = "" if r.trace is None else r.trace.to_json()
    return json.dumps(r.metrics.to_dict(), default=str) + trace


ZEROS = {
    "rough of amplitude 0": {
        "terrain": {"kind": "rough", "amplitude": 0.0, "correlation_length": 0.05}
    },
    "slope of 0 deg": {"terrain": {"kind": "slope", "angle_deg": 0.0}},
    "step of 0 m": {"terrain": {"kind": "step", "height": 0.0, "distance": 0.2}},
    "push of 0 N s": {"pushes": [{**PUSH, "impulse": 0.0}]},
}


@pytest.mark.parametrize("engine", ENGINES)
def test_zero_disturbances_walk_like_none(engine):
    """Every zero disturbance gives the undisturbed walk, bit for bit; a real push changes it."""
    plain = _fingerprint(_walk_spec(engine, {}))
    for name, zero in ZEROS.items():
        assert _fingerprint(_walk_spec(engine, zero)) == plain, name
    assert _fingerprint(_walk_spec(engine, {"pushes": [PUSH]})) != plain


@pytest.mark.parametrize(
    "disturbances",
    [
        {"pushes": [{**PUSH, "frame": "torso", "point": "torso_com"}]},
        {"pushes": [{**PUSH, "frame": "torso", "point": "body_com"}]},
        {"pushes": [{**PUSH, "direction": "outward", "point": "body_com"}]},
        {"terrain": {"kind": "rough", "amplitude": 0.003, "correlation_length": 0.05}},
    ],
)
def test_compiled_walk_is_pushed_like_the_python_one(disturbances):
    """MuJoCo's compiled walk on a terrain and with a push (at the torso's COM, at the body's, of
    a named direction) is the Python loop's, bit for bit, its push metrics included."""
    spec = _walk_spec("mujoco", disturbances)
    w = MujocoEngine(spec.robot, spec.sim, terrain=height_grid(spec.disturbances))
    a = rollout(spec, keep_trace=False, world=w)
    state = w.data.qpos.tobytes()
    b = _walk(spec, w, False)
    assert json.dumps(a.metrics.to_dict(), default=str) == json.dumps(
        b.metrics.to_dict(), default=str
    )
    assert w.data.qpos.tobytes() == state


def test_wrench_of_a_body_com_push():
    """A ``body_com`` push is the force at the torso's COM plus the torque (body COM - torso COM)
    x F; a ``torso_com`` push has no torque; each push's point is kept at its first sample."""
    s = PushSchedule(
        np.array([2, 2]), np.array([3, 3]), np.array([[0.0, 4.0, 0], [1.0, 0, 0]]),
        np.array([False, False]), np.array([True, False]), np.full((2, 3), np.nan),
    )  # fmt: skip
    up = np.array([0.0, 0, 0, 1])
    torso, body = np.array([0.0, 0, 0.3]), np.array([0.01, 0, 0.24])
    force, torque = np.zeros(3), np.zeros(3)
    assert push_wrench(1, s, up, torso, body, force, torque) == NO_PUSH
    assert np.isnan(s.at).all()
    assert push_wrench(2, s, up, torso, body, force, torque) == WRENCH
    assert force == pytest.approx([1.0, 4.0, 0.0])
    assert torque == pytest.approx(np.cross(body - torso, [0.0, 4.0, 0.0]))
    assert s.at[0] == pytest.approx(body) and s.at[1] == pytest.approx(torso)
    assert push_wrench(3, s, up, torso + 1, body + 1, force, torque) == WRENCH
    assert s.at[0] == pytest.approx(body)  # the first sample's point, kept
    s.body_com[:] = False
    assert push_wrench(3, s, up, torso, body, force, torque) == FORCE
    assert np.all(torque == 0.0)


def test_named_directions_resolve_against_the_support_foot():
    """Inward is toward the swing foot (+y over the right foot, -y over the left), outward the
    opposite, forward +x and backward -x, whichever foot supports; the push's support is kept."""
    names = ("inward", "outward", "forward", "backward")
    pushes = [{**PUSH, "step": k, "direction": d} for k in (1, 2) for d in names]
    spec = _walk_spec("pybullet", {"pushes": pushes})
    tape = _tape(spec)
    placer = PushPlacer(spec)
    placer.observe_rows(tape.samples, 0, tape.n)
    f = placer.schedule.force / (0.4 / 0.1)
    for i, p in enumerate(pushes):
        support = int(tape.samples[int(placer.schedule.start[i])]["support"])
        inward = 1.0 if support == 1 else -1.0
        want = {"inward": [0, inward, 0], "outward": [0, -inward, 0], "forward": [1, 0, 0],
                "backward": [-1, 0, 0]}[p["direction"]]  # fmt: skip
        assert f[i] == pytest.approx(want), p
        assert placer.placed[i][1] == support
    assert {placer.placed[i][1] for i in range(8)} == {0, 1}


def test_a_lateral_name_in_double_support_is_refused():
    """A lateral name anchored to a double support is refused in one line naming the field and
    the value; one anchored to a time that falls in a double support is refused where it is
    placed, naming the push."""
    with pytest.raises(SpecError) as err:
        _walk_spec("pybullet", {"pushes": [{**PUSH, "direction": "inward", "support": "double"}]})
    assert "direction: a lateral direction is relative to the support foot and needs a single " \
        "support (support: single), got inward with support: double" in str(err.value)  # fmt: skip
    spec = _walk_spec("pybullet", {"pushes": [{**PUSH, "step": None, "time": 0.0,
                                                "direction": "outward"}]})  # fmt: skip
    with pytest.raises(SpecError) as err:
        rollout(spec, keep_trace=False)
    assert str(err.value) == (
        "disturbances.pushes.0.direction: outward is relative to the support foot, but the push "
        "starts in a double support, got outward"
    )


@pytest.mark.parametrize("engine", ENGINES)
def test_a_body_com_push_does_not_turn_a_free_body(robot_spec, engine):
    """Held in its posture in free fall, the robot pushed forward at its whole-body COM gains the
    same COM velocity as pushed at the torso's COM (J / m), but turns far less: the torso's COM
    lies above the body's, so the torso push pitches it."""
    sim = validate(SimSpec, {"engine": engine})
    J, n = 0.5, 20
    spin = {}
    for point in ("torso_com", "body_com"):
        with make_world(robot_spec, sim) as w:
            w.reset(p_torso=w.nominal.p_torso + np.array([0.0, 0.0, 1.0]))
            assert w.com_points()[1] == pytest.approx(_com(w), abs=1e-9)
            v0 = _com_speed(w, 4)
            q0 = w.sense().base_quat
            force = np.array([J / (n * sim.control_period), 0.0, 0.0])
            for _ in range(n):
                torso, body = w.com_points()
                w.push(force, None if point == "torso_com" else np.cross(body - torso, force))
                w.step(w.nominal.q)
            dv = _com_speed(w, 4) - v0
            assert dv[0] == pytest.approx(J / w.mass, rel=0.02)
            q1 = w.sense().base_quat
            spin[point] = 2 * math.acos(min(1.0, abs(float(np.dot(q0, q1)))))
    assert spin["torso_com"] > 0.01
    assert spin["body_com"] < 0.2 * spin["torso_com"]


def test_push_metrics_record_where_and_when():
    """A walk's push metrics hold its first sample's time, its support foot, and its point: the
    body's COM (below the torso's) for ``body_com``, the torso's for ``torso_com``; none: NaN."""
    m = {}
    for point in ("body_com", "torso_com"):
        spec = _walk_spec("mujoco", {"pushes": [{**PUSH, "point": point}]})
        m[point] = rollout(spec, keep_trace=False).metrics
    body, torso = m["body_com"], m["torso_com"]
    assert body.push_start_s == torso.push_start_s > 0
    assert body.push_support == torso.push_support == "right"  # step 1: the right foot supports
    assert 0.2 < body.push_point_z_m < torso.push_point_z_m - 0.03
    plain = rollout(_walk_spec("mujoco", {}), keep_trace=False).metrics
    assert math.isnan(plain.push_point_x_m) and plain.push_support == ""


@pytest.mark.parametrize("engine", ENGINES)
def test_com_state_velocity_is_the_com_s_rate(robot_spec, engine):
    """The engine's COM velocity is the rate of its COM: within 1 % (and 1 mm/s) of the central
    difference of the COM over two control samples, in free fall after a sideways push; its COM
    is the one :func:`_com` sums."""
    sim = validate(SimSpec, {"engine": engine})
    with make_world(robot_spec, sim) as w:
        w.reset(p_torso=w.nominal.p_torso + np.array([0.0, 0.0, 1.0]))
        for _ in range(10):
            w.push(np.array([1.0, 2.0, 0.0]))
            w.step(w.nominal.q)
        before, _ = w.com_state()
        w.step(w.nominal.q)
        com, vel = w.com_state()
        assert com == pytest.approx(_com(w), abs=1e-9)
        w.step(w.nominal.q)
        after, _ = w.com_state()
    rate = (after - before) / (2 * sim.control_period)
    assert np.abs(vel - rate).max() < 0.01 * np.abs(rate).max() + 1e-3
    assert abs(vel[1]) > 0.015  # pushed by 0.1 N s: J / m = 0.018 m/s, not a body at rest


def test_capture_bound_of_a_walk_is_m_omega_d(tmp_path):
    """A pushed walk records the capture point and J₀ at the push's first sample: ξ = c + ċ/ω
    inside the support sole, J₀ = m ω d, the same in the compiled loop as in the Python one and
    independent of the push's impulse (it is measured before the push acts)."""
    spec = _walk_spec("mujoco", {"pushes": [{**PUSH, "direction": "inward"}]})
    world = make_world(spec.robot, spec.sim)
    try:
        walks = [
            _walk(spec, world, keep_trace=False).metrics,
            rollout(spec, keep_trace=False).metrics,
        ]
    finally:
        world.close()
    harder = _walk_spec("mujoco", {"pushes": [{**PUSH, "direction": "inward", "impulse": 0.8}]})
    walks.append(rollout(harder, keep_trace=False).metrics)
    m = walks[0]
    for other in walks[1:]:
        assert other.push_capture_bound_ns == m.push_capture_bound_ns
        assert other.push_capture_x_m == m.push_capture_x_m
    assert 0 < m.push_capture_margin_m < 0.06
    assert m.push_omega_per_s == pytest.approx(math.sqrt(9.81 / 0.2395), rel=0.05)
    mass = spec.robot.mass  # type: ignore[union-attr]
    assert m.push_capture_bound_ns == pytest.approx(
        mass * m.push_omega_per_s * m.push_capture_margin_m, rel=0.01
    )
