"""FSR model: the four corner readings keep the total force and the CoP of the contact forces."""

from __future__ import annotations

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from hsrwalk.robot.kinematics.rotations import rot_z
from hsrwalk.sim.engines.sensors import FootReading, cop_from_fsr, fsr_split, zmp

L, W = 0.10, 0.06


@given(
    st.lists(
        st.tuples(st.floats(-L / 2, L / 2), st.floats(-W / 2, W / 2), st.floats(0.1, 50.0)),
        min_size=1,
        max_size=8,
    ),
    st.floats(-np.pi, np.pi),
)
def test_fsr_keeps_force_and_cop(points, yaw):
    """Sum of readings = sum of forces; CoP from the readings = force-weighted contact position."""
    u, v, f = (np.array(c) for c in zip(*points, strict=True))
    fsr = fsr_split(u, v, f, L, W)
    assert np.isclose(fsr.sum(), f.sum())
    centre = np.array([0.3, -0.1, 0.0])
    R = rot_z(yaw)
    cop = cop_from_fsr(fsr, centre, R, L, W)
    expected = centre + R @ np.array([np.sum(f * u) / f.sum(), np.sum(f * v) / f.sum(), 0.0])
    assert np.allclose(cop, expected, atol=1e-12)


def test_zmp_is_force_weighted_cops():
    """The total ZMP of two feet is the force-weighted mean of their CoPs."""
    a = FootReading(30.0, np.zeros(4), np.array([0.0, 0.05, 0.0]), True)
    b = FootReading(10.0, np.zeros(4), np.array([0.04, -0.05, 0.0]), True)
    assert np.allclose(zmp(a, b), [0.01, 0.025, 0.0])
    none = FootReading(0.0, np.zeros(4), np.full(3, np.nan), False)
    assert np.all(np.isnan(zmp(none, none)))
    assert np.allclose(zmp(a, none), a.cop)


def test_world_sensing_matches_reference(robot_spec):
    """The world's FSR readings (one contact query for both soles, plain-float arithmetic) equal
    fsr_split / cop_from_fsr on the left sole's own contact query."""
    from hsrwalk.sim.engines.pybullet_engine import PybulletEngine as World
    from hsrwalk.spec import SimSpec

    with World(robot_spec, SimSpec()) as w:
        q = w.nominal.q.copy()
        q[5] += 0.05  # tilt the left ankle: an uneven pressure
        for _ in range(50):
            w.step(q)
        reading = w.sense().left
        c = w.client
        pts = c.getContactPoints(bodyA=w.body, bodyB=w.plane, linkIndexA=w.feet["left"])
        state = c.getLinkState(w.body, w.feet["left"], computeForwardKinematics=True)
        R = np.array(c.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        centre = np.array(state[4]) + R @ np.array([0.0, 0.0, -robot_spec.legs.ankle_height])
        local = (np.array([p[6] for p in pts]) - centre) @ R
        f = np.array([p[9] for p in pts])
        fsr = fsr_split(local[:, 0], local[:, 1], f, L, W)
        assert np.allclose(reading.fsr, fsr, rtol=1e-12, atol=1e-12)
        assert np.allclose(reading.cop, cop_from_fsr(fsr, centre, R, L, W), atol=1e-12)
        assert len(pts) >= 1


contact_lists = st.lists(
    st.tuples(st.floats(-L / 2, L / 2), st.floats(-W / 2, W / 2), st.floats(0.1, 50.0)),
    min_size=0,
    max_size=8,
)


@given(contact_lists, contact_lists, st.floats(-np.pi, np.pi), st.floats(-np.pi, np.pi))
def test_compiled_readings_equal_the_reference(left, right, yaw_l, yaw_r):
    """foot_reading (compiled) gives fsr_split / cop_from_fsr's readings and CoP for contacts on a
    yawed sole, and sole_readings (both soles from quaternions, one call) gives the same two readings
    and zmp() of them; a sole without contacts reads NO_CONTACT."""
    from hsrwalk.sim.engines.sensors import NO_CONTACT, foot_reading, sole_readings
    from hsrwalk.spec.robot import FootSpec

    foot = FootSpec(length=L, width=W, thickness=0.005, ankle_x_offset=0.0)
    ankle = 0.03
    frames, flat, singles = [], [], []
    for pts, yaw, y in ((left, yaw_l, 0.05), (right, yaw_r, -0.05)):
        R = rot_z(yaw)
        link = np.array([0.01, y, ankle])
        rows = [[*(link + R @ [u, v, -ankle]), f] for u, v, f in pts]
        flat.append([x for row in rows for x in row])
        frames += [*link, 0.0, 0.0, np.sin(yaw / 2), np.cos(yaw / 2)]
        reading = foot_reading(np.array(rows).reshape(-1, 4), link, R.ravel(), foot, ankle)
        singles.append(reading)
        if not pts:
            assert reading is NO_CONTACT
            continue
        u, v, f = (np.array(c) for c in zip(*pts, strict=True))
        fsr = fsr_split(u, v, f, L, W)
        assert np.allclose(reading.fsr, fsr, rtol=1e-12, atol=1e-12)
        assert np.isclose(reading.force, f.sum(), rtol=1e-12)
        centre = link + R @ np.array([0.0, 0.0, -ankle])
        assert np.allclose(reading.cop, cop_from_fsr(fsr, centre, R, L, W), atol=1e-12)
    both_l, both_r, total = sole_readings(flat[0], flat[1], frames, foot, ankle)
    for a, b in ((both_l, singles[0]), (both_r, singles[1])):
        assert a.contact == b.contact
        assert np.isclose(a.force, b.force, rtol=1e-12)
        if a.contact:
            assert np.allclose(a.fsr, b.fsr, atol=1e-12) and np.allclose(a.cop, b.cop, atol=1e-12)
    assert np.allclose(total, zmp(*singles), atol=1e-12, equal_nan=True)
