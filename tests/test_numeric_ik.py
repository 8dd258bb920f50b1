"""The numeric leg IK (Levenberg-Marquardt on a LegChain) against the closed form on HSR-IX, on
legs the closed form cannot solve, and against its own contracts (status, limits, determinism)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import assume, example, given
from hypothesis import strategies as st

from hsrwalk.robot.kinematics import kernels
from hsrwalk.robot.kinematics.chain import leg_chain, pack
from hsrwalk.robot.kinematics.ik import LegIK
from hsrwalk.robot.kinematics.numeric_ik import MAX_ITER, leg_ik_numeric
from hsrwalk.robot.kinematics.rotations import rot_x, rot_y, rot_z
from hsrwalk.robot.model import RobotModel
from tests.leg_variants import (
    BACKWARDS_SIGNS,
    backwards,
    hip_ankle_distance,
    joints,
    jvrc_like,
    knee_stop,
    model_of,
    offset_hip,
    pitch_roll_yaw,
    sole_fk,
)

#: A bent-knee start far from most targets (hip yaw, roll, pitch, knee, ankle pitch, roll) [rad].
BENT = np.array([0.0, 0.0, -0.4, 0.8, -0.4, 0.0])


@pytest.fixture(scope="module")
def hsrix(robot_spec):
    return RobotModel(robot_spec).model


@pytest.fixture(scope="module")
def chains(robot_spec, hsrix):
    """Per side "l"/"r": the chain of HSR-IX and of its backwards-base, negated-axes variant."""
    turned = model_of(backwards(robot_spec), robot_spec)
    out = {}
    for side in ("l", "r"):
        args = (joints(side), f"{side}_sole", robot_spec.knee_margin)
        out[side] = (leg_chain(hsrix, *args), leg_chain(turned, *args), turned)
    return out


targets = st.tuples(
    st.sampled_from(["l", "r"]),
    st.floats(-0.06, 0.06),  # sole x from the hip [m]
    st.floats(-0.03, 0.03),  # sole y offset from the hip, outwards [m]
    st.floats(0.15, 0.197),  # torso height above the ankle [m]
    st.floats(-0.4, 0.4),  # sole yaw [rad]
    st.floats(-0.15, 0.15),  # sole roll [rad]
    st.floats(-0.15, 0.15),  # sole pitch [rad]
    st.floats(-0.3, 0.3),  # torso yaw [rad]
    st.floats(-0.1, 0.1),  # torso roll [rad]
)


def _target(spec, t):
    """Torso pose and sole target of a drawn ``targets`` tuple."""
    side, x, dy, h, yaw, roll, pitch, tyaw, troll = t
    sign = 1.0 if side == "l" else -1.0
    p_torso = np.array([0.01, -0.02, h + spec.legs.ankle_height])
    R_torso = rot_z(tyaw) @ rot_x(troll)
    hip = p_torso + R_torso @ np.array([0.0, sign * spec.legs.hip_spacing / 2, 0.0])
    p_sole = np.array([hip[0] + x, hip[1] + sign * dy, 0.0])
    return side, sign, p_torso, R_torso, p_sole, rot_z(yaw) @ rot_x(roll) @ rot_y(pitch)


def _closed(spec, sign, p_torso, R_torso, p_sole, R_sole):
    q = np.empty(6)
    status, C = kernels.leg_ik(sign, p_torso, R_torso, p_sole, R_sole, LegIK(spec).params, q)
    return status, C, q


def _within(chain, q):
    return bool(np.all(q > chain.lower) and np.all(q < chain.upper))


def _fk_error(model, side, q, p_base, R_base, p_sole, R_sole):
    p, R = sole_fk(model, side, q, p_base, R_base)
    return max(np.max(np.abs(p - p_sole)), np.max(np.abs(R - R_sole)))


@given(targets, st.booleans())
def test_numeric_equals_closed_form_on_hsrix(robot_spec, hsrix, chains, t, cold):
    """On HSR-IX, for reachable targets within the joint limits, the numeric IK, started from a
    bent posture or from the closed form perturbed by up to 0.1 rad, finds the closed form's angles
    to 1e-9 rad and the same hip-ankle distance to the bit; pinocchio's FK of both is the target to
    1e-9 m (rad)."""
    side, sign, p_torso, R_torso, p_sole, R_sole = _target(robot_spec, t)
    status, C, closed = _closed(robot_spec, sign, p_torso, R_torso, p_sole, R_sole)
    chain = chains[side][0]
    assume(status == kernels.OK and _within(chain, closed))
    q = BENT.copy() if cold else closed + 0.1 * np.sin(np.arange(6.0) + 10 * t[1])
    status_n, C_n, steps = leg_ik_numeric(p_torso, R_torso, p_sole, R_sole, pack(chain), q)
    assert (status_n, C_n) == (kernels.OK, C) and steps <= 12
    assert np.max(np.abs(q - closed)) < 1e-9
    assert _fk_error(hsrix, side, q, p_torso, R_torso, p_sole, R_sole) < 1e-9
    assert _fk_error(hsrix, side, closed, p_torso, R_torso, p_sole, R_sole) < 1e-9


@given(
    st.sampled_from(["l", "r"]),
    st.floats(-1e-9, 1e-9),  # distance from the reach [m]
    st.floats(-0.5, 0.5),  # direction: forward tilt of the hip-ankle line [rad]
    st.floats(-0.3, 0.3),  # sideways tilt [rad]
    st.floats(-0.3, 0.3),  # sole yaw [rad]
)
def test_stretched_at_the_same_distance_as_the_closed_form(
    robot_spec, chains, side, offset, tilt_x, tilt_y, yaw
):
    """Within 1 nm of the knee-stretch limit, in any direction, both IKs return the same status
    and the same hip-ankle distance, to the bit."""
    chain = chains[side][0]
    sign = 1.0 if side == "l" else -1.0
    hip = chain.hip_base
    R_sole = rot_z(yaw)
    down = rot_y(tilt_x) @ rot_x(tilt_y) @ np.array([0.0, 0.0, -(chain.reach + offset)])
    p_sole = hip + down - R_sole @ chain.ankle_sole
    status, C, _ = _closed(robot_spec, sign, np.zeros(3), np.eye(3), p_sole, R_sole)
    q = BENT.copy()
    status_n, C_n, _ = leg_ik_numeric(np.zeros(3), np.eye(3), p_sole, R_sole, pack(chain), q)
    assert (status_n, C_n) == (status, C)
    assert status == (kernels.STRETCHED if chain.reach <= C else kernels.OK)


def test_status_codes_at_the_closed_forms_distances(robot_spec, chains):
    """Straight below the hip: STRETCHED at and beyond the limit, OK 1 um inside, FOLDED closer
    than the fold limit, for both IKs, with the same distances."""
    chain = chains["l"][0]
    ik = LegIK(robot_spec)
    for drop, expected in (
        (ik.limit, kernels.STRETCHED),
        (ik.limit + 1e-9, kernels.STRETCHED),
        (ik.limit - 1e-6, kernels.OK),
        (ik.min_distance / 2, kernels.FOLDED),
        (ik.min_distance * (1 - 1e-9), kernels.FOLDED),
    ):
        sole = chain.hip_base - np.array([0.0, 0.0, drop + ik.ankle_height])
        closed = _closed(robot_spec, 1.0, np.zeros(3), np.eye(3), sole, np.eye(3))[:2]
        numeric = leg_ik_numeric(np.zeros(3), np.eye(3), sole, np.eye(3), pack(chain), BENT.copy())
        assert closed == numeric[:2] and closed[0] == expected


@given(targets)
def test_backwards_base_and_negated_axes_solve_the_same_legs(robot_spec, hsrix, chains, t):
    """The variant whose base x points backwards, with a negated hip roll axis and a knee that bends
    negative: the same sole targets solve (pinocchio FK of the variant within 1e-9 m) to HSR-IX's
    closed-form angles with the hip roll and knee signs flipped (to 1e-9 rad)."""
    side, sign, p_torso, R_torso, p_sole, R_sole = _target(robot_spec, t)
    status, _, closed = _closed(robot_spec, sign, p_torso, R_torso, p_sole, R_sole)
    chain, turned_chain, turned = chains[side]
    assume(status == kernels.OK and _within(chain, closed))
    # the base frame that puts the variant's hips where HSR-IX's are
    hip = pin.SE3(np.eye(3), chain.place_p[0])
    base = (
        pin.SE3(R_torso, p_torso)
        * hip
        * pin.SE3(turned_chain.place_R[0], turned_chain.place_p[0]).inverse()
    )
    q = BACKWARDS_SIGNS * BENT
    status_n, _, _ = leg_ik_numeric(
        base.translation, base.rotation, p_sole, R_sole, pack(turned_chain), q
    )
    assert status_n == kernels.OK
    assert np.max(np.abs(q - BACKWARDS_SIGNS * closed)) < 1e-9
    assert q[3] < 0.0
    assert _fk_error(turned, side, q, base.translation, base.rotation, p_sole, R_sole) < 1e-9


angles = st.tuples(
    *(st.floats(-0.3, 0.3) for _ in range(3)),
    st.floats(0.3, 1.8),
    *(st.floats(-0.3, 0.3) for _ in range(2)),
)


@pytest.mark.parametrize("variant", [pitch_roll_yaw, offset_hip, jvrc_like, knee_stop])
@given(
    angles, st.lists(st.floats(-0.15, 0.15), min_size=6, max_size=6), st.sampled_from(["l", "r"])
)
# CI's hypothesis found it: the offset hip's start-angle pre-check 0.33 mm beyond the reach
@example((0.0, 0.28125, 0.0, 0.3046875, 0.0, 0.0), [-0.125, 0.0, 0.0, 0.0, 0.0, 0.0], "l")
def test_non_kajita_legs_solve(robot_spec, variant, q_true, start, side):
    """A pitch-roll-yaw hip with roll-pitch ankles (JVRC-1's order), with straight or bent links, a
    hip whose axes do not meet, bent links with a knee stop: a sole pose reached by pinocchio's FK
    at some angles is solved from angles up to 0.15 rad away, the solution's FK within 1e-9 m (rad)
    of it; STRETCHED exactly where those angles' hip-ankle distance is at the reach, and for a
    hip whose axes do not meet also where the start's is (the true one then within 1 mm of it)."""
    model = _variant_model(robot_spec, variant)
    chain = leg_chain(model, joints(side), f"{side}_sole", robot_spec.knee_margin)
    p_base, R_base = np.array([0.0, 0.0, 0.25]), rot_z(0.1)
    p_sole, R_sole = sole_fk(model, side, np.array(q_true), p_base, R_base)
    q = np.array(q_true) + np.array(start)
    status, c_start, steps = leg_ik_numeric(p_base, R_base, p_sole, R_sole, pack(chain), q)
    true_c = hip_ankle_distance(model, chain, side, np.array(q_true))
    if true_c >= chain.reach - 1e-12:
        assert status == kernels.STRETCHED
        return
    if status == kernels.STRETCHED and not chain.centred:
        # a hip whose axes do not meet: the pre-check takes the hip centre at the start's hip
        # angles (the module's reading), within 1 mm of the true one for starts 0.15 rad away
        assert c_start >= chain.reach - 1e-12 and true_c > chain.reach - 1e-3
        return
    assert status == kernels.OK and steps <= 12
    assert _fk_error(model, side, q, p_base, R_base, p_sole, R_sole) < 1e-9


_MODELS: dict = {}


def _variant_model(spec, variant):
    if variant not in _MODELS:
        _MODELS[variant] = model_of(variant(spec), spec)
    return _MODELS[variant]


@pytest.mark.parametrize("variant", [offset_hip, jvrc_like, knee_stop])
def test_other_legs_stretched_at_their_reach(robot_spec, variant):
    """On the hip whose axes do not meet and on bent links (full extension inside or beyond the
    knee's range), a sole target of a zero knee angle is STRETCHED, and one at 0.6 rad is not."""
    model = _variant_model(robot_spec, variant)
    chain = leg_chain(model, joints("l"), "l_sole", robot_spec.knee_margin)
    for knee, expected in ((0.0, kernels.STRETCHED), (0.6, kernels.OK)):
        q_true = np.array([0.1, 0.05, -0.2, knee, -0.1, 0.0])
        p_sole, R_sole = sole_fk(model, "l", q_true, np.zeros(3), np.eye(3))
        q = BENT.copy()
        assert leg_ik_numeric(np.zeros(3), np.eye(3), p_sole, R_sole, pack(chain), q)[0] == expected


def test_a_target_beyond_a_joint_limit_is_limited(robot_spec, hsrix, chains):
    """A sole yawed 1.0 rad (hip yaw limit 0.8 rad): LIMITED after the whole step budget, the hip
    yaw held at its limit."""
    chain = chains["l"][0]
    q_true = np.array([1.0, 0.0, -0.4, 0.8, -0.4, 0.0])
    p_sole, R_sole = sole_fk(hsrix, "l", q_true, np.zeros(3), np.eye(3))
    q = BENT.copy()
    status, _, steps = leg_ik_numeric(np.zeros(3), np.eye(3), p_sole, R_sole, pack(chain), q)
    assert status == kernels.LIMITED and steps == MAX_ITER
    assert q[0] == chain.upper[0]


def test_a_walk_needs_few_steps_per_sample(robot_spec, chains):
    """Warm-started from the previous sample's angles, samples 5 ms apart along a 0.2 m/s swing
    (with the torso moving and yawing) take 1 to 3 steps each and match the closed form."""
    chain = chains["l"][0]
    q = BENT.copy()
    for k in range(200):
        s = k * 0.005
        p_torso = np.array([0.1 * s, 0.01 * np.sin(3 * s), 0.2 + 0.005 * np.cos(5 * s)])
        R_torso = rot_z(0.2 * s)
        p_sole = np.array([0.2 * s - 0.05, 0.035 + 0.005 * s, 0.02 * np.sin(4 * s) ** 2])
        R_sole = rot_z(0.25 * s) @ rot_y(0.05 * np.sin(2 * s))
        status, _, steps = leg_ik_numeric(p_torso, R_torso, p_sole, R_sole, pack(chain), q)
        closed = _closed(robot_spec, 1.0, p_torso, R_torso, p_sole, R_sole)[2]
        assert status == kernels.OK and np.max(np.abs(q - closed)) < 1e-9
        assert 1 <= steps <= 3 or k == 0


@given(targets)
def test_deterministic(robot_spec, chains, t):
    """The same inputs give bit-identical angles, distance and step count, whatever ran between."""
    side, _, p_torso, R_torso, p_sole, R_sole = _target(robot_spec, t)
    chain = chains[side][1]
    start = BACKWARDS_SIGNS * BENT
    q1, q2 = start.copy(), start.copy()
    out1 = leg_ik_numeric(p_torso, R_torso, p_sole, R_sole, pack(chain), q1)
    leg_ik_numeric(p_torso, R_torso, p_sole + 0.01, R_sole, pack(chain), start.copy())
    out2 = leg_ik_numeric(
        p_torso.copy(), R_torso.copy(), p_sole.copy(), R_sole.copy(), pack(chain), q2
    )
    assert out1 == out2
    assert q1.tobytes() == q2.tobytes()
